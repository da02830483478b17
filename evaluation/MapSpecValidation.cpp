/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// validateMapSpec(): the rules of a map spec (ids, names, rect sizes, walls between regions, doors, obstacles), then
// the start's clearance and the connectivity of the free space, checked on the rendered map.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/evaluation/MapSpec.h"

#include "MapSpecGeometry.h"

namespace srm::evaluation
{
    using namespace mapspec;

    namespace
    {
        void checkInsideOutline(const MapSpec &spec, const MapSpecRules &rules, const Rect &r, const std::string &field)
        {
            const Rect &o = spec.outline;
            const double margin = std::min({r.x0 - o.x0, r.y0 - o.y0, o.x1 - r.x1, o.y1 - r.y1});
            if (margin < -magic::EPS)
                throw FileError(spec.source, field,
                                "rect " + rectString(r) + " extends outside the outline " + rectString(o));
            if (margin < rules.minWallThickness - magic::EPS)
                throw FileError(spec.source, field,
                                "rect " + rectString(r) + " leaves an outer wall of " + num(margin) +
                                    " m to the outline " + rectString(o) + ", below the minimum " +
                                    num(rules.minWallThickness) + " m");
        }

        /** \brief Distance from \a p to the square of cell \a c [m]. */
        double distanceToCell(const GridGeometry &g, const Index &c, const Position &p)
        {
            const Position lo = g.cellCenter(c) - Position::Constant(0.5 * g.resolution);
            const Position hi = lo + Position::Constant(g.resolution);
            const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
            const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
            return std::hypot(dx, dy);
        }

        void checkStartAndConnectivity(const MapSpec &spec, const MapSpecRules &rules)
        {
            const RenderedMap rendered = renderMap(spec, rules.checkResolution, 0.0);
            const GridGeometry &g = rendered.map.geometry;
            const Position s = spec.start.position();
            const std::string where = "start " + pointString(s);
            if (!spec.outline.contains(s))
                throw FileError(spec.source, "start", where + " lies outside the outline " + rectString(spec.outline));
            const auto cell = g.worldToCell(s);
            if (!cell || rendered.map.data[g.linear(*cell)] != 0)
                throw FileError(spec.source, "start", where + " lies in a wall");

            // Clearance: distance to the nearest non-free cell square.
            const double r = rules.minStartClearance;
            const int reach = static_cast<int>(std::ceil(r / g.resolution)) + 1;
            double clearance = std::numeric_limits<double>::infinity();
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx)
                {
                    const Index c(cell->x() + dx, cell->y() + dy);
                    const bool blocked = !g.contains(c) || rendered.map.data[g.linear(c)] != 0;
                    if (blocked)
                        clearance = std::min(clearance, distanceToCell(g, c, s));
                }
            if (clearance < r - magic::EPS)
                throw FileError(
                    spec.source, "start",
                    where + " has a clearance of " + num(clearance) + " m to the nearest wall, below " + num(r) + " m");

            // Flood fill (4-connected) over free cells from the start.
            const auto &data = rendered.map.data;
            const std::size_t w = static_cast<std::size_t>(g.width), h = static_cast<std::size_t>(g.height);
            std::vector<std::uint8_t> seen(g.cellCount(), 0);
            std::vector<std::size_t> stack{g.linear(*cell)};
            seen[stack.back()] = 1;
            auto visit = [&](std::size_t n)
            {
                if (seen[n] == 0 && data[n] == 0)
                {
                    seen[n] = 1;
                    stack.push_back(n);
                }
            };
            while (!stack.empty())
            {
                const std::size_t i = stack.back();
                stack.pop_back();
                const std::size_t x = i % w, y = i / w;
                if (x + 1 < w)
                    visit(i + 1);
                if (x > 0)
                    visit(i - 1);
                if (y + 1 < h)
                    visit(i + w);
                if (y > 0)
                    visit(i - w);
            }
            for (std::size_t i = 0; i < g.cellCount(); ++i)
            {
                if (rendered.map.data[i] != 0 || seen[i] != 0)
                    continue;
                const int id = rendered.labels.cells[i];
                std::size_t index = 0;
                while (index < spec.regions.size() && spec.regions[index].id != id)
                    ++index;
                const std::string field = index < spec.regions.size() ? regionsField(index) : std::string("doors");
                const std::string name = index < spec.regions.size() ? "region " + describeRegion(spec.regions[index])
                                                                     : std::string("a door");
                throw FileError(spec.source, field,
                                name + ": free space around " + pointString(g.cellCenter(g.fromLinear(i))) +
                                    " is not reachable from the " + where);
            }
        }
    }  // namespace

    // -------------------------------------------------------------------- validation

    void validateMapSpec(const MapSpec &spec, const MapSpecRules &rules)
    {
        const std::string &src = spec.source;
        auto fail = [&](const std::string &field, const std::string &what) { throw FileError(src, field, what); };

        if (!(rules.checkResolution > 0.0 && rules.checkResolution <= 1.0))
            throw InvalidArgument("MapSpecRules::checkResolution " + num(rules.checkResolution) + " m outside (0, 1]");
        if (spec.name.empty())
            fail("name", "empty");
        for (const char c : spec.name)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
                fail("name", "'" + spec.name + "' has characters other than letters, digits, '_' and '-'");
        if (spec.outline.width() <= magic::EPS || spec.outline.height() <= magic::EPS)
            fail("outline", "rect " + rectString(spec.outline) + " is empty");
        if (spec.outline.area() / (rules.checkResolution * rules.checkResolution) > magic::MAX_CELLS)
            fail("outline", "rect " + rectString(spec.outline) + " is too large for an indoor map");
        if (spec.regions.empty())
            fail("regions", "no regions");

        // Regions on their own.
        std::set<int> ids;
        std::set<std::string> names;
        for (std::size_t i = 0; i < spec.regions.size(); ++i)
        {
            const RegionSpec &region = spec.regions[i];
            const std::string field = regionsField(i);
            if (region.id < 1 || region.id > magic::MAX_REGION_ID)
                fail(field + ".id",
                     "id " + std::to_string(region.id) + " outside [1, " + std::to_string(magic::MAX_REGION_ID) + "]");
            if (!ids.insert(region.id).second)
                fail(field + ".id", "id " + std::to_string(region.id) + " used twice");
            if (region.name.empty())
                fail(field + ".name", "empty");
            if (!names.insert(region.name).second)
                fail(field + ".name", "name '" + region.name + "' used twice");
            if (region.rects.empty())
                fail(field + ".rects", "region " + describeRegion(region) + " has no rects");
            for (std::size_t j = 0; j < region.rects.size(); ++j)
            {
                const Rect &r = region.rects[j];
                const std::string rf = rectField(i, j);
                if (!(r.width() > magic::EPS && r.height() > magic::EPS))
                    fail(rf, "rect " + rectString(r) + " is empty");
                checkInsideOutline(spec, rules, r, rf);
                const double w = r.shortSide();
                switch (region.kind)
                {
                    case RegionKind::Corridor:
                        if (w < rules.minCorridorWidth - magic::EPS || w > rules.maxCorridorWidth + magic::EPS)
                            fail(rf, "corridor width " + num(w) + " m outside [" + num(rules.minCorridorWidth) + ", " +
                                         num(rules.maxCorridorWidth) + "] (rect " + rectString(r) + ")");
                        break;
                    case RegionKind::Hall:
                        if (w < rules.minCorridorWidth - magic::EPS)
                            fail(rf, "hall width " + num(w) + " m below " + num(rules.minCorridorWidth) + " (rect " +
                                         rectString(r) + ")");
                        break;
                    case RegionKind::Room:
                        if (w < rules.minRoomWidth - magic::EPS)
                            fail(rf, "room width " + num(w) + " m below " + num(rules.minRoomWidth) + " (rect " +
                                         rectString(r) + ")");
                        break;
                }
            }
        }

        // Walls between different regions; two connections may share an open boundary.
        for (std::size_t i = 0; i < spec.regions.size(); ++i)
            for (std::size_t k = 0; k < i; ++k)
            {
                const RegionSpec &a = spec.regions[i];
                const RegionSpec &b = spec.regions[k];
                const bool open = a.type() == PlaceType::Connection && b.type() == PlaceType::Connection;
                for (std::size_t j = 0; j < a.rects.size(); ++j)
                    for (std::size_t l = 0; l < b.rects.size(); ++l)
                    {
                        const Rect &ra = a.rects[j];
                        const Rect &rb = b.rects[l];
                        const std::string other = rectField(k, l) + " of region " + describeRegion(b);
                        if (interiorsOverlap(ra, rb))
                            fail(rectField(i, j), "rect " + rectString(ra) + " overlaps " + other);
                        if (open && shareEdge(ra, rb))
                            continue;
                        double gx = 0.0, gy = 0.0;
                        gaps(ra, rb, gx, gy);
                        const double wall = std::max(gx, gy);
                        if (wall < rules.minWallThickness - magic::EPS)
                            fail(rectField(i, j), "rect " + rectString(ra) + " leaves a wall of " +
                                                      num(std::max(0.0, wall)) + " m to " + other +
                                                      ", below the minimum " + num(rules.minWallThickness) + " m" +
                                                      (open ? " (connections may also share an edge)" : ""));
                    }
            }

        std::size_t rooms = countRegions(spec, PlaceType::Room);
        if (rooms < static_cast<std::size_t>(std::max(0, rules.minRooms)))
            fail("regions", std::to_string(rooms) + " rooms, at least " + std::to_string(rules.minRooms) + " required");

        // Doors.
        for (std::size_t i = 0; i < spec.doors.size(); ++i)
        {
            const DoorSpec &door = spec.doors[i];
            const std::string field = doorField(i) + ".rect";
            const Rect &d = door.rect;
            if (!(d.width() > magic::EPS && d.height() > magic::EPS))
                fail(field, "rect " + rectString(d) + " is empty");
            checkInsideOutline(spec, rules, d, field);
            const DoorAnalysis a = analyseDoor(spec, d);
            if (!a.ok)
                fail(field, "door " + rectString(d) + " " + a.error);
            if (a.width < rules.minDoorWidth - magic::EPS || a.width > rules.maxDoorWidth + magic::EPS)
                fail(field, "width " + num(a.width) + " m outside [" + num(rules.minDoorWidth) + ", " +
                                num(rules.maxDoorWidth) + "] (door " + rectString(d) + ")");
            for (std::size_t k = 0; k < spec.regions.size(); ++k)
            {
                const RegionSpec &r = spec.regions[k];
                if (r.id == a.connects[0] || r.id == a.connects[1])
                    continue;
                for (std::size_t l = 0; l < r.rects.size(); ++l)
                    if (interiorsOverlap(d, r.rects[l]))
                        fail(field, "door " + rectString(d) + " overlaps " + rectField(k, l) + " of region " +
                                        describeRegion(r) + ", a third region");
            }
            if (door.region != 0 && door.region != a.connects[0] && door.region != a.connects[1])
                fail(doorField(i) + ".region",
                     "region " + std::to_string(door.region) + " is not one of the two regions the door connects (" +
                         std::to_string(a.connects[0]) + ", " + std::to_string(a.connects[1]) + ")");
        }

        // Obstacles: inside the outline, in some region, clear of the doors.
        MapSpecRules touching = rules;
        touching.minWallThickness = 0.0;
        for (std::size_t i = 0; i < spec.obstacles.size(); ++i)
        {
            const Rect &r = spec.obstacles[i];
            const std::string field = "obstacles[" + std::to_string(i) + "]";
            if (!(r.width() > magic::EPS && r.height() > magic::EPS))
                fail(field, "rect " + rectString(r) + " is empty");
            checkInsideOutline(spec, touching, r, field);
            bool inRegion = false;
            for (const auto &region : spec.regions)
                for (const auto &rr : region.rects)
                    inRegion = inRegion || interiorsOverlap(r, rr);
            if (!inRegion)
                fail(field, "obstacle " + rectString(r) + " lies in no region");
            for (std::size_t k = 0; k < spec.doors.size(); ++k)
                if (interiorsOverlap(r, spec.doors[k].rect))
                    fail(field, "obstacle " + rectString(r) + " blocks " + doorField(k) + " " +
                                    rectString(spec.doors[k].rect));
        }

        checkStartAndConnectivity(spec, rules);
    }
}  // namespace srm::evaluation
