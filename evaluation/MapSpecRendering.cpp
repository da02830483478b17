/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// renderMap(): a map spec as an occupancy grid and a label layer (walls, regions, doors, obstacles), and the
// statistics of a rendered map.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "srm/Exceptions.h"
#include "srm/evaluation/MapSpec.h"

#include "MapSpecGeometry.h"

namespace srm::evaluation
{
    using namespace mapspec;

    namespace
    {
        /** \brief Range of cell indices [lo, hi) along one axis whose centres may lie in [a, b). */
        void cellRange(double a, double b, double origin, double res, int count, int &lo, int &hi)
        {
            lo = std::max(0, static_cast<int>(std::floor((a - origin) / res)) - 1);
            hi = std::min(count, static_cast<int>(std::ceil((b - origin) / res)) + 1);
        }

        /** \brief Call f(linear index) for every cell whose centre lies in \a r (as Rect::contains). Scalar code: this
            runs over every cell of a map. */
        template <typename F>
        void forCellsIn(const GridGeometry &g, const Rect &r, F &&f)
        {
            int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
            cellRange(r.x0, r.x1, g.origin.x(), g.resolution, g.width, x0, x1);
            cellRange(r.y0, r.y1, g.origin.y(), g.resolution, g.height, y0, y1);
            const double ox = g.origin.x(), oy = g.origin.y(), res = g.resolution;
            for (int y = y0; y < y1; ++y)
            {
                const double cy = oy + (y + 0.5) * res;
                if (!(cy >= r.y0 - magic::CONTAINS_TOL && cy < r.y1 - magic::CONTAINS_TOL))
                    continue;
                const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width);
                for (int x = x0; x < x1; ++x)
                {
                    const double cx = ox + (x + 0.5) * res;
                    if (cx >= r.x0 - magic::CONTAINS_TOL && cx < r.x1 - magic::CONTAINS_TOL)
                        f(row + static_cast<std::size_t>(x));
                }
            }
        }
    }  // namespace

    // -------------------------------------------------------------------- rendering

    RenderedMap renderMap(const MapSpec &spec, double resolution, double margin)
    {
        if (!std::isfinite(resolution) || resolution <= 0.0 || resolution > 1.0)
            throw InvalidArgument("renderMap: resolution " + std::to_string(resolution) + " m outside (0, 1]");
        if (!std::isfinite(margin) || margin < 0.0)
            throw InvalidArgument("renderMap: margin " + std::to_string(margin) + " m must be >= 0");

        const Rect &o = spec.outline;
        if (!(o.width() > 0.0 && o.height() > 0.0) ||
            (o.width() + 2.0 * margin) * (o.height() + 2.0 * margin) / (resolution * resolution) > magic::MAX_CELLS)
            throw InvalidArgument("renderMap: outline " + rectString(o) + " at " + num(resolution) +
                                  " m/cell is empty or larger than 1e8 cells");
        const int marginCells = static_cast<int>(std::ceil(margin / resolution - 1e-9));
        GridGeometry g;
        g.resolution = resolution;
        g.origin = Position(o.x0 - marginCells * resolution, o.y0 - marginCells * resolution);
        g.width = static_cast<int>(std::ceil(o.width() / resolution - 1e-9)) + 2 * marginCells;
        g.height = static_cast<int>(std::ceil(o.height() / resolution - 1e-9)) + 2 * marginCells;

        RenderedMap out;
        out.name = spec.name;
        out.description = spec.description;
        out.start = spec.start;
        out.footprintArea = o.area();
        out.map.geometry = g;
        out.map.data.assign(g.cellCount(), -1);
        out.map.meta.image = spec.name + ".pgm";
        out.map.meta.resolution = resolution;
        out.map.meta.originX = g.origin.x();
        out.map.meta.originY = g.origin.y();
        out.labels.geometry = g;
        out.labels.cells.assign(g.cellCount(), 0);

        forCellsIn(g, o, [&](std::size_t i) { out.map.data[i] = 100; });
        for (const auto &region : spec.regions)
        {
            const auto label = static_cast<std::uint16_t>(std::clamp(region.id, 0, magic::MAX_REGION_ID));
            for (const auto &r : region.rects)
                forCellsIn(g, r,
                           [&](std::size_t i)
                           {
                               if (out.map.data[i] == 100)
                               {
                                   out.map.data[i] = 0;
                                   out.labels.cells[i] = label;
                               }
                           });
        }
        for (const auto &door : spec.doors)
        {
            int label = door.region;
            if (label == 0)
            {
                const DoorAnalysis a = analyseDoor(spec, door.rect);
                label = a.ok ? defaultDoorRegion(spec, a.connects) : 0;
            }
            forCellsIn(g, door.rect,
                       [&](std::size_t i)
                       {
                           if (out.map.data[i] == 100)
                           {
                               out.map.data[i] = 0;
                               out.labels.cells[i] =
                                   static_cast<std::uint16_t>(std::clamp(label, 0, magic::MAX_REGION_ID));
                               out.doorCells.push_back(i);
                           }
                       });
        }
        for (const auto &r : spec.obstacles)
            forCellsIn(g, r,
                       [&](std::size_t i)
                       {
                           if (out.map.data[i] == 0)
                           {
                               out.map.data[i] = 100;
                               out.labels.cells[i] = 0;
                           }
                       });
        std::sort(out.doorCells.begin(), out.doorCells.end());
        out.doorCells.erase(std::remove_if(out.doorCells.begin(), out.doorCells.end(),
                                           [&out](std::size_t i) { return out.map.data[i] != 0; }),
                            out.doorCells.end());

        for (const auto &region : spec.regions)
            out.labels.regions.push_back(RegionInfo{region.id, region.name, region.type()});
        std::sort(out.labels.regions.begin(), out.labels.regions.end(),
                  [](const RegionInfo &a, const RegionInfo &b) { return a.id < b.id; });
        return out;
    }

    MapStatistics computeStatistics(const RenderedMap &rendered)
    {
        MapStatistics s;
        const double cell = rendered.map.geometry.cellArea();
        for (std::size_t i = 0; i < rendered.map.data.size(); ++i)
        {
            const std::int8_t v = rendered.map.data[i];
            if (v < 0)
                continue;
            s.knownArea += cell;
            if (v != 0)
            {
                s.wallArea += cell;
                continue;
            }
            s.freeArea += cell;
            const RegionInfo *r =
                i < rendered.labels.cells.size() ? rendered.labels.region(rendered.labels.cells[i]) : nullptr;
            if (r && r->type == PlaceType::Room)
                s.roomArea += cell;
            else if (r)
                s.connectionArea += cell;
        }
        for (const auto &r : rendered.labels.regions)
            ++(r.type == PlaceType::Room ? s.roomCount : s.connectionCount);
        return s;
    }
}  // namespace srm::evaluation
