/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The map spec's own types, the texts and the geometry its parts share (MapSpecGeometry.h), and its areas and region
// adjacency. Parsing: MapSpecParsing.cpp; validation: MapSpecValidation.cpp; rendering: MapSpecRendering.cpp.

#include "srm/evaluation/MapSpec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "MapSpecGeometry.h"

namespace srm::evaluation::mapspec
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

    namespace
    {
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
    }  // namespace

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
}  // namespace srm::evaluation::mapspec

namespace srm::evaluation
{
    using namespace mapspec;

    bool Rect::contains(const Position &p) const
    {
        return p.x() >= x0 - magic::CONTAINS_TOL && p.x() < x1 - magic::CONTAINS_TOL &&
               p.y() >= y0 - magic::CONTAINS_TOL && p.y() < y1 - magic::CONTAINS_TOL;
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
}  // namespace srm::evaluation
