/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/MapSpec.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "srm/Exceptions.h"

namespace srm::evaluation
{
    namespace magic
    {
        /** \brief Tolerance of geometric comparisons [m]; spec coordinates are given to the millimetre. */
        constexpr double EPS = 1e-6;
        /** \brief How far outside a door's side the region it opens onto is probed [m]. */
        constexpr double DOOR_PROBE = 0.01;
        /** \brief Number of probes along each side of a door. */
        constexpr int DOOR_PROBES = 9;
        /** \brief Largest region id a 16-bit label layer holds. */
        constexpr int MAX_REGION_ID = 65535;
        /** \brief Largest grid renderMap makes [cells]: 100 million, e.g. 500 m x 500 m at 0.05 m. */
        constexpr double MAX_CELLS = 1e8;
    }  // namespace magic

    namespace
    {
        /** \brief Boundary tolerance of Rect::contains [m]. */
        constexpr double CONTAINS_TOL = 1e-9;
    }  // namespace

    bool Rect::contains(const Position &p) const
    {
        return p.x() >= x0 - CONTAINS_TOL && p.x() < x1 - CONTAINS_TOL && p.y() >= y0 - CONTAINS_TOL &&
               p.y() < y1 - CONTAINS_TOL;
    }

    PlaceType placeTypeOf(RegionKind kind)
    {
        return kind == RegionKind::Room ? PlaceType::Room : PlaceType::Connection;
    }

    const RegionSpec *MapSpec::region(int id) const
    {
        for (const auto &r : regions)
            if (r.id == id)
                return &r;
        return nullptr;
    }

    namespace
    {
        // ---------------------------------------------------------------- formatting

        std::string num(double v)
        {
            char buf[64];
            std::snprintf(buf, sizeof(buf), "%.2f", v);
            return buf;
        }

        std::string rectString(const Rect &r)
        {
            return "[" + num(r.x0) + ", " + num(r.y0) + ", " + num(r.x1) + ", " + num(r.y1) + "]";
        }

        std::string pointString(const Position &p)
        {
            return "[" + num(p.x()) + ", " + num(p.y()) + "]";
        }

        std::string regionsField(std::size_t i)
        {
            return "regions[" + std::to_string(i) + "]";
        }

        std::string rectField(std::size_t region, std::size_t rect)
        {
            return regionsField(region) + ".rects[" + std::to_string(rect) + "]";
        }

        std::string doorField(std::size_t door)
        {
            return "doors[" + std::to_string(door) + "]";
        }

        std::string describeRegion(const RegionSpec &r)
        {
            return "'" + r.name + "' (id " + std::to_string(r.id) + ")";
        }

        // ---------------------------------------------------------------- YAML reading

        /** \brief Reads typed values out of YAML nodes; every error names the source and the field path. */
        class Reader
        {
        public:
            explicit Reader(std::string source) : source_(std::move(source))
            {
            }

            [[noreturn]] void fail(const std::string &field, const std::string &what) const
            {
                throw FileError(source_, field, what);
            }

            static std::string scalarText(const YAML::Node &node)
            {
                if (node.IsScalar())
                    return node.Scalar();
                if (node.IsSequence())
                    return "a sequence";
                if (node.IsMap())
                    return "a mapping";
                return "null";
            }

            void requireMap(const YAML::Node &node, const std::string &field) const
            {
                if (!node.IsMap())
                    fail(field, "expected a mapping, got " + scalarText(node));
            }

            void checkKeys(const YAML::Node &node, const std::string &field, const std::set<std::string> &allowed) const
            {
                for (auto it = node.begin(); it != node.end(); ++it)
                {
                    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
                    if (allowed.count(key) == 0)
                    {
                        std::string list;
                        for (const auto &a : allowed)
                            list += (list.empty() ? "" : ", ") + a;
                        fail(field.empty() ? key : field + "." + key, "unknown field (expected one of " + list + ")");
                    }
                }
            }

            YAML::Node required(const YAML::Node &map, const std::string &key, const std::string &field) const
            {
                const YAML::Node node = map[key];
                if (!node.IsDefined() || node.IsNull())
                    fail(field, "missing");
                return node;
            }

            double number(const YAML::Node &node, const std::string &field) const
            {
                if (!node.IsScalar())
                    fail(field, "expected a number, got " + scalarText(node));
                double v = 0.0;
                try
                {
                    v = node.as<double>();
                }
                catch (const YAML::Exception &)
                {
                    fail(field, "expected a number, got '" + node.Scalar() + "'");
                }
                if (!std::isfinite(v))
                    fail(field, "expected a finite number, got '" + node.Scalar() + "'");
                return v;
            }

            int integer(const YAML::Node &node, const std::string &field) const
            {
                if (!node.IsScalar())
                    fail(field, "expected an integer, got " + scalarText(node));
                try
                {
                    return node.as<int>();
                }
                catch (const YAML::Exception &)
                {
                    fail(field, "expected an integer, got '" + node.Scalar() + "'");
                }
            }

            std::string string(const YAML::Node &node, const std::string &field) const
            {
                if (!node.IsScalar())
                    fail(field, "expected a string, got " + scalarText(node));
                return node.Scalar();
            }

            std::vector<double> numbers(const YAML::Node &node, const std::string &field, std::size_t minCount,
                                        std::size_t maxCount) const
            {
                const std::string expected =
                    minCount == maxCount ? std::to_string(minCount) + " numbers"
                                         : std::to_string(minCount) + " or " + std::to_string(maxCount) + " numbers";
                if (!node.IsSequence())
                    fail(field, "expected a sequence of " + expected + ", got " + scalarText(node));
                if (node.size() < minCount || node.size() > maxCount)
                    fail(field, "expected " + expected + ", got " + std::to_string(node.size()));
                std::vector<double> values;
                for (std::size_t i = 0; i < node.size(); ++i)
                    values.push_back(number(node[i], field + "[" + std::to_string(i) + "]"));
                return values;
            }

            Rect rect(const YAML::Node &node, const std::string &field) const
            {
                const std::vector<double> v = numbers(node, field, 4, 4);
                Rect r{v[0], v[1], v[2], v[3]};
                if (r.x1 <= r.x0 + magic::EPS || r.y1 <= r.y0 + magic::EPS)
                    fail(field,
                         "rect " + rectString(r) + " is empty: expected [x0, y0, x1, y1] with x1 > x0 and y1 > y0");
                return r;
            }

        private:
            std::string source_;
        };

        RegionKind parseKind(const Reader &reader, const YAML::Node &node, const std::string &field)
        {
            const std::string s = reader.string(node, field);
            if (s == "room")
                return RegionKind::Room;
            if (s == "corridor" || s == "connection")
                return RegionKind::Corridor;
            if (s == "hall")
                return RegionKind::Hall;
            reader.fail(field, "unknown type '" + s + "' (expected room, corridor, connection or hall)");
        }

        // ---------------------------------------------------------------- geometry

        /** \brief Per axis gaps between two rects [m]: positive when apart, negative when their projections overlap. */
        void gaps(const Rect &a, const Rect &b, double &gx, double &gy)
        {
            gx = std::max(a.x0, b.x0) - std::min(a.x1, b.x1);
            gy = std::max(a.y0, b.y0) - std::min(a.y1, b.y1);
        }

        bool interiorsOverlap(const Rect &a, const Rect &b)
        {
            double gx = 0.0, gy = 0.0;
            gaps(a, b, gx, gy);
            return gx < -magic::EPS && gy < -magic::EPS;
        }

        /** \brief True when the two rects share an edge segment of positive length without overlapping. */
        bool shareEdge(const Rect &a, const Rect &b)
        {
            double gx = 0.0, gy = 0.0;
            gaps(a, b, gx, gy);
            return (std::abs(gx) <= magic::EPS && gy < -magic::EPS) || (std::abs(gy) <= magic::EPS && gx < -magic::EPS);
        }

        /** \brief Id of the region containing \a p, or 0. */
        int regionAtPoint(const MapSpec &spec, const Position &p)
        {
            for (const auto &region : spec.regions)
                for (const auto &r : region.rects)
                    if (r.contains(p))
                        return region.id;
            return 0;
        }

        /** \brief Region covering the whole segment a-b (probed at a few points), 0 when it is (partly) wall, -1 when
            several regions. */
        int regionAlongSegment(const MapSpec &spec, const Position &a, const Position &b)
        {
            int found = 0;
            for (int i = 0; i < magic::DOOR_PROBES; ++i)
            {
                const double t = (i + 0.5) / magic::DOOR_PROBES;
                const int id = regionAtPoint(spec, a + t * (b - a));
                if (id == 0)
                    return 0;
                if (found != 0 && id != found)
                    return -1;
                found = id;
            }
            return found;
        }

        std::string sideString(const MapSpec &spec, int id)
        {
            if (id == 0)
                return "wall";
            if (id < 0)
                return "several regions";
            const RegionSpec *r = spec.region(id);
            return r ? "'" + r->name + "'" : "?";
        }

        /** \brief The two regions a door opens onto and its width, or an error message. */
        struct DoorAnalysis
        {
            bool ok{false};
            std::array<int, 2> connects{{0, 0}};
            double width{0.0};
            std::string error;
        };

        DoorAnalysis analyseDoor(const MapSpec &spec, const Rect &d)
        {
            const double p = magic::DOOR_PROBE;
            // Passage along x: the left and right sides open onto the regions; along y: the bottom and top sides.
            const int left = regionAlongSegment(spec, Position(d.x0 - p, d.y0), Position(d.x0 - p, d.y1));
            const int right = regionAlongSegment(spec, Position(d.x1 + p, d.y0), Position(d.x1 + p, d.y1));
            const int bottom = regionAlongSegment(spec, Position(d.x0, d.y0 - p), Position(d.x1, d.y0 - p));
            const int top = regionAlongSegment(spec, Position(d.x0, d.y1 + p), Position(d.x1, d.y1 + p));
            const bool alongX = left > 0 && right > 0 && left != right;
            const bool alongY = bottom > 0 && top > 0 && bottom != top;
            DoorAnalysis result;
            if (alongX == alongY)
            {
                result.error = std::string(alongX ? "ambiguous: opens onto two regions both across x and across y"
                                                  : "does not span a wall between two different regions") +
                               " (left: " + sideString(spec, left) + ", right: " + sideString(spec, right) +
                               ", bottom: " + sideString(spec, bottom) + ", top: " + sideString(spec, top) + ")";
                return result;
            }
            result.ok = true;
            result.connects = alongX ? std::array<int, 2>{{left, right}} : std::array<int, 2>{{bottom, top}};
            result.width = alongX ? d.height() : d.width();
            return result;
        }

        /** \brief Default label of a door: the room side when exactly one side is a room, else the lower id. */
        int defaultDoorRegion(const MapSpec &spec, const std::array<int, 2> &connects)
        {
            const RegionSpec *a = spec.region(connects[0]);
            const RegionSpec *b = spec.region(connects[1]);
            const bool roomA = a && a->kind == RegionKind::Room;
            const bool roomB = b && b->kind == RegionKind::Room;
            if (roomA != roomB)
                return roomA ? connects[0] : connects[1];
            return std::min(connects[0], connects[1]);
        }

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

        // ---------------------------------------------------------------- rendering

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
                if (!(cy >= r.y0 - CONTAINS_TOL && cy < r.y1 - CONTAINS_TOL))
                    continue;
                const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width);
                for (int x = x0; x < x1; ++x)
                {
                    const double cx = ox + (x + 0.5) * res;
                    if (cx >= r.x0 - CONTAINS_TOL && cx < r.x1 - CONTAINS_TOL)
                        f(row + static_cast<std::size_t>(x));
                }
            }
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

    // -------------------------------------------------------------------- parsing

    MapSpec parseMapSpec(const std::string &yamlText, const std::string &sourceName, const MapSpecRules &rules)
    {
        const Reader reader(sourceName);
        YAML::Node root;
        try
        {
            root = YAML::Load(yamlText);
        }
        catch (const YAML::Exception &e)
        {
            throw FileError(sourceName, "",
                            "malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                                std::to_string(e.mark.column + 1) + ": " + e.msg);
        }
        if (!root.IsMap())
            reader.fail("", "expected a mapping at the top level, got " + Reader::scalarText(root));
        reader.checkKeys(root, "", {"name", "description", "outline", "start", "regions", "doors", "obstacles"});

        MapSpec spec;
        spec.source = sourceName;
        spec.name = reader.string(reader.required(root, "name", "name"), "name");
        if (const YAML::Node d = root["description"]; d.IsDefined() && !d.IsNull())
            spec.description = reader.string(d, "description");
        spec.outline = reader.rect(reader.required(root, "outline", "outline"), "outline");
        const std::vector<double> start = reader.numbers(reader.required(root, "start", "start"), "start", 2, 3);
        spec.start = Pose2D{start[0], start[1], start.size() > 2 ? start[2] : 0.0};

        const YAML::Node regions = reader.required(root, "regions", "regions");
        if (!regions.IsSequence())
            reader.fail("regions", "expected a sequence of regions, got " + Reader::scalarText(regions));
        for (std::size_t i = 0; i < regions.size(); ++i)
        {
            const std::string field = regionsField(i);
            const YAML::Node node = regions[i];
            reader.requireMap(node, field);
            reader.checkKeys(node, field, {"id", "name", "type", "rects"});
            RegionSpec region;
            region.id = reader.integer(reader.required(node, "id", field + ".id"), field + ".id");
            region.name = reader.string(reader.required(node, "name", field + ".name"), field + ".name");
            region.kind = parseKind(reader, reader.required(node, "type", field + ".type"), field + ".type");
            const YAML::Node rects = reader.required(node, "rects", field + ".rects");
            if (!rects.IsSequence())
                reader.fail(field + ".rects", "expected a sequence of rects, got " + Reader::scalarText(rects));
            for (std::size_t j = 0; j < rects.size(); ++j)
                region.rects.push_back(reader.rect(rects[j], rectField(i, j)));
            spec.regions.push_back(std::move(region));
        }

        if (const YAML::Node doors = root["doors"]; doors.IsDefined() && !doors.IsNull())
        {
            if (!doors.IsSequence())
                reader.fail("doors", "expected a sequence of doors, got " + Reader::scalarText(doors));
            for (std::size_t i = 0; i < doors.size(); ++i)
            {
                const std::string field = doorField(i);
                const YAML::Node node = doors[i];
                reader.requireMap(node, field);
                reader.checkKeys(node, field, {"rect", "region"});
                DoorSpec door;
                door.rect = reader.rect(reader.required(node, "rect", field + ".rect"), field + ".rect");
                if (const YAML::Node r = node["region"]; r.IsDefined() && !r.IsNull())
                    door.region = reader.integer(r, field + ".region");
                spec.doors.push_back(door);
            }
        }

        if (const YAML::Node obstacles = root["obstacles"]; obstacles.IsDefined() && !obstacles.IsNull())
        {
            if (!obstacles.IsSequence())
                reader.fail("obstacles", "expected a sequence of rects, got " + Reader::scalarText(obstacles));
            for (std::size_t i = 0; i < obstacles.size(); ++i)
                spec.obstacles.push_back(reader.rect(obstacles[i], "obstacles[" + std::to_string(i) + "]"));
        }

        validateMapSpec(spec, rules);
        for (auto &door : spec.doors)
        {
            const DoorAnalysis a = analyseDoor(spec, door.rect);
            door.connects = a.connects;
            door.width = a.width;
            if (door.region == 0)
                door.region = defaultDoorRegion(spec, a.connects);
        }
        return spec;
    }

    MapSpec loadMapSpec(const std::string &path, const MapSpecRules &rules)
    {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            throw FileError(path, "", "cannot open the file");
        std::ostringstream text;
        text << in.rdbuf();
        if (in.bad())
            throw FileError(path, "", "cannot read the file");
        return parseMapSpec(text.str(), path, rules);
    }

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

    // -------------------------------------------------------------------- statistics

    namespace
    {
        /** \brief Area covered by \a rects and not by \a holes [m^2], exact by coordinate compression. */
        double coveredArea(const std::vector<Rect> &rects, const std::vector<Rect> &holes)
        {
            std::vector<double> xs, ys;
            for (const auto *list : {&rects, &holes})
                for (const auto &r : *list)
                {
                    if (!(r.width() > 0.0 && r.height() > 0.0))
                        continue;
                    xs.insert(xs.end(), {r.x0, r.x1});
                    ys.insert(ys.end(), {r.y0, r.y1});
                }
            std::sort(xs.begin(), xs.end());
            xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
            std::sort(ys.begin(), ys.end());
            ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
            auto inside = [](const std::vector<Rect> &list, double cx, double cy)
            {
                return std::any_of(list.begin(), list.end(),
                                   [&](const Rect &r) { return cx > r.x0 && cx < r.x1 && cy > r.y0 && cy < r.y1; });
            };
            double area = 0.0;
            for (std::size_t i = 0; i + 1 < xs.size(); ++i)
                for (std::size_t j = 0; j + 1 < ys.size(); ++j)
                {
                    const double cx = 0.5 * (xs[i] + xs[i + 1]);
                    const double cy = 0.5 * (ys[j] + ys[j + 1]);
                    if (inside(rects, cx, cy) && !inside(holes, cx, cy))
                        area += (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]);
                }
            return area;
        }
    }  // namespace

    double unionArea(const std::vector<Rect> &rects)
    {
        return coveredArea(rects, {});
    }

    double regionArea(const RegionSpec &region)
    {
        return unionArea(region.rects);
    }

    double freeArea(const MapSpec &spec)
    {
        std::vector<Rect> all;
        for (const auto &region : spec.regions)
            all.insert(all.end(), region.rects.begin(), region.rects.end());
        for (const auto &door : spec.doors)
            all.push_back(door.rect);
        return coveredArea(all, spec.obstacles);
    }

    std::size_t countRegions(const MapSpec &spec, PlaceType type)
    {
        return static_cast<std::size_t>(std::count_if(spec.regions.begin(), spec.regions.end(),
                                                      [type](const RegionSpec &r) { return r.type() == type; }));
    }

    std::vector<std::pair<int, int>> regionAdjacency(const MapSpec &spec)
    {
        std::set<std::pair<int, int>> pairs;
        auto add = [&pairs](int a, int b)
        {
            if (a > 0 && b > 0 && a != b)
                pairs.insert(std::minmax(a, b));
        };
        for (const auto &door : spec.doors)
        {
            const DoorAnalysis a = analyseDoor(spec, door.rect);
            if (a.ok)
                add(a.connects[0], a.connects[1]);
        }
        for (std::size_t i = 0; i < spec.regions.size(); ++i)
            for (std::size_t k = 0; k < i; ++k)
            {
                const RegionSpec &a = spec.regions[i];
                const RegionSpec &b = spec.regions[k];
                if (a.type() != PlaceType::Connection || b.type() != PlaceType::Connection)
                    continue;
                for (const auto &ra : a.rects)
                    for (const auto &rb : b.rects)
                        if (shareEdge(ra, rb))
                            add(a.id, b.id);
            }
        return {pairs.begin(), pairs.end()};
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
