/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/World.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/TiledMaps.h"

namespace srm::evaluation
{
    namespace magic
    {
        /** \brief Truncation of the world's distance field [m]: beyond any robot radius of interest. */
        constexpr double clearanceRange = 3.0;
    }  // namespace magic

    namespace
    {
        std::string describe(const GridGeometry &g)
        {
            std::ostringstream s;
            s << g.width << " x " << g.height << " cells at " << g.resolution << " m, origin (" << g.origin.x() << ", "
              << g.origin.y() << ")";
            return s.str();
        }

        const GridGeometry &validGeometry(const GridGeometry &g)
        {
            if (!(g.resolution > 0.0) || !std::isfinite(g.resolution))
                throw InvalidArgument("World: map resolution must be positive and finite, got " +
                                      std::to_string(g.resolution));
            if (g.width < 1 || g.height < 1)
                throw InvalidArgument("World: map must have at least one cell, got " + std::to_string(g.width) + " x " +
                                      std::to_string(g.height));
            if (!std::isfinite(g.origin.x()) || !std::isfinite(g.origin.y()))
                throw InvalidArgument("World: map origin must be finite, got " + describe(g));
            return g;
        }
    }  // namespace

    World::World(const MapFile &map, std::optional<LabelMap> labels, std::string name, std::optional<Pose2D> start)
      : geometry_(validGeometry(map.geometry))
      , labels_(std::move(labels))
      , name_(std::move(name))
      , start_(start)
      , distanceField_(geometry_, magic::clearanceRange)
    {
        const std::size_t n = geometry_.cellCount();
        if (map.data.size() != n)
            throw InvalidArgument("World: map data has " + std::to_string(map.data.size()) + " values for " +
                                  std::to_string(n) + " cells");
        if (labels_)
        {
            if (labels_->geometry != geometry_)
                throw InvalidArgument("World: label layer geometry (" + describe(labels_->geometry) +
                                      ") differs from the map's (" + describe(geometry_) + ")");
            if (labels_->cells.size() != n)
                throw InvalidArgument("World: label layer has " + std::to_string(labels_->cells.size()) +
                                      " values for " + std::to_string(n) + " cells");
        }
        if (start_ && (!std::isfinite(start_->x) || !std::isfinite(start_->y) || !std::isfinite(start_->yaw)))
            throw InvalidArgument("World: start pose must be finite, got (" + std::to_string(start_->x) + ", " +
                                  std::to_string(start_->y) + ", " + std::to_string(start_->yaw) + ")");

        states_.resize(n);
        obstacles_.resize(n);
        for (std::size_t i = 0; i < n; ++i)
        {
            const CellState s = map.state(geometry_.fromLinear(i));
            states_[i] = s;
            obstacles_[i] = s == CellState::Free ? 0 : 1;
            freeCells_ += s == CellState::Free ? 1 : 0;
            knownCells_ += s != CellState::Unknown ? 1 : 0;
        }
        distanceField_.compute([this](const Index &cell) { return obstacles_[geometry_.linear(cell)] != 0; });
    }

    World World::load(const std::string &mapYaml, const std::string &labelsYaml)
    {
        MapFile map = loadMap(mapYaml);
        std::optional<LabelMap> labels;
        if (!labelsYaml.empty())
            labels = loadLabelMap(labelsYaml);
        return World(map, std::move(labels), std::filesystem::path(mapYaml).stem().string());
    }

    bool World::isObstacle(const Position &position) const
    {
        const auto cell = geometry_.worldToCell(position);
        return !cell || isObstacle(*cell);
    }

    int World::regionAt(const Position &position) const
    {
        if (!labels_)
            return 0;
        const auto cell = geometry_.worldToCell(position);
        return cell ? labels_->regionAt(*cell) : 0;
    }

    std::optional<PlaceType> World::placeTypeAt(const Position &position) const
    {
        const int id = regionAt(position);
        if (id == 0)
            return std::nullopt;
        const RegionInfo *info = labels_->region(id);
        if (info == nullptr)
            return std::nullopt;
        return info->type;
    }

    double World::clearance(const Position &position) const
    {
        const auto cell = geometry_.worldToCell(position);
        return cell ? distanceField_.distance(*cell) : 0.0;
    }

    bool World::discFits(const Position &center, double radius) const
    {
        if (!(radius >= 0.0) || !std::isfinite(radius))
            throw InvalidArgument("World::discFits: radius must be non-negative and finite, got " +
                                  std::to_string(radius));
        const auto cell = geometry_.worldToCell(center);
        if (!cell || obstacles_[geometry_.linear(*cell)] != 0)
            return false;
        const Position lo = geometry_.origin, hi = geometry_.maxCorner();
        if (center.x() - radius < lo.x() || center.y() - radius < lo.y() || center.x() + radius > hi.x() ||
            center.y() + radius > hi.y())
            return false;

        // The centre lies within res/sqrt(2) of its cell's centre and every cell's square within res/sqrt(2) of
        // the square's centre, so the disc clears every obstacle square when the cell's field value, which is at
        // most the true centre-to-centre distance, exceeds the radius by sqrt(2) res; and the nearest obstacle
        // square is closer than the radius when the exact field value plus res/sqrt(2) is below it.
        const double res = geometry_.resolution;
        const double d = distanceField_.distance(*cell);
        if (d - std::sqrt(2.0) * res >= radius)
            return true;
        if (distanceField_.distanceSquaredCells(*cell) != DistanceField::kBeyond && d + res / std::sqrt(2.0) < radius)
            return false;

        // Undecided: check the squares of the obstacle cells under the disc's bounding box.
        const double r2 = radius * radius;
        const auto c0 = geometry_.worldToCell(center - Position(radius, radius));
        const auto c1 = geometry_.worldToCell(center + Position(radius, radius));
        const Index first = c0 ? *c0 : Index(0, 0);
        const Index last = c1 ? *c1 : Index(geometry_.width - 1, geometry_.height - 1);
        for (int y = first.y(); y <= last.y(); ++y)
            for (int x = first.x(); x <= last.x(); ++x)
            {
                if (obstacles_[geometry_.linear(Index(x, y))] == 0)
                    continue;
                const double x0 = geometry_.origin.x() + x * res, y0 = geometry_.origin.y() + y * res;
                const double dx = std::max({x0 - center.x(), 0.0, center.x() - (x0 + res)});
                const double dy = std::max({y0 - center.y(), 0.0, center.y() - (y0 + res)});
                if (dx * dx + dy * dy < r2)
                    return false;
            }
        return true;
    }

    namespace
    {
        bool endsWith(const std::string &s, const std::string &suffix)
        {
            return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
        }
    }  // namespace

    bool isMapArgument(const std::string &map)
    {
        return isEmbeddedMap(map) || isTiledMapName(map) || endsWith(map, ".yaml") || endsWith(map, ".yml");
    }

    World loadMapArgument(const std::string &map, double resolution, const std::string &labelsYaml)
    {
        if (isEmbeddedMap(map) || isTiledMapName(map))
        {
            if (!labelsYaml.empty())
                throw InvalidArgument("labels '" + labelsYaml + "': the " +
                                      (isEmbeddedMap(map) ? "embedded" : "tiled") + " map '" + map +
                                      "' has its own label layer");
            const RenderedMap r = isEmbeddedMap(map) ? renderEmbeddedMap(map, resolution) : renderTiledMap(map, resolution);
            return World(r.map, r.labels, map, r.start);
        }
        if (!isMapArgument(map))
            throw InvalidArgument("map '" + map + "' is neither an embedded map (" +
                                  detail::joinNames(embeddedMapNames()) +
                                  "), a tiling of one (tiled:MAP:CxR) nor a map_server .yaml file");
        return World::load(map, labelsYaml);
    }
}  // namespace srm::evaluation
