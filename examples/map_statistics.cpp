// The shortest program that uses the installed SRM toolkit: render an embedded test map, drive a simulated laser
// through it, build the occupancy grid and print its entropy and explored area.
//   map_statistics [map-name]   (default map1)
#include <cstdio>
#include <string>

#include <srm/OccupancyGrid.h>
#include <srm/evaluation/EmbeddedMaps.h>
#include <srm/evaluation/Laser.h>
#include <srm/evaluation/World.h>

int main(int argc, char **argv)
{
    const std::string name = argc > 1 ? argv[1] : "map1";
    const auto rendered = srm::evaluation::renderEmbeddedMap(name);
    const srm::evaluation::World world(rendered.map, rendered.labels, rendered.name, rendered.start);
    srm::evaluation::Laser laser(srm::evaluation::LaserConfig(), 42);
    srm::OccupancyGrid grid(world.geometry());
    const double before = grid.entropy();
    grid.integrateScan(laser.scan(world, rendered.start));
    const double cell = world.geometry().cellArea();
    std::printf("%s: %dx%d cells, free area %.1f m2; one scan from the start: entropy %.0f -> %.0f bits, "
                "%.1f m2 seen free\n",
                name.c_str(), world.geometry().width, world.geometry().height, world.freeArea(), before,
                grid.entropy(), static_cast<double>(grid.count(srm::CellState::Free)) * cell);
    return grid.entropy() < before ? 0 : 1;
}
