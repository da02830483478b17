/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// PathReward: options, the scan schedule along a path, the exact evaluation and the public API.

#include "srm/optimization/PathReward.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/RayTracing.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

#include "PathRewardDetail.h"

namespace srm
{
    namespace optimization
    {
        using internal::castScan;
        using internal::kTwoPi;

        void PathRewardOptions::validate() const
        {
            detail::require(lambda >= 0.0 && std::isfinite(lambda), "PathRewardOptions: lambda [1/m]", lambda, ">= 0, finite");
            detail::require(scanSpacing > 0.0 && std::isfinite(scanSpacing), "PathRewardOptions: scanSpacing [m]", scanSpacing,
                    "> 0, finite");
            detail::require(rays.beams >= 1, "PathRewardOptions: rays.beams", rays.beams, ">= 1");
            detail::require(rays.fov > 0.0 && rays.fov <= kTwoPi + 1e-12, "PathRewardOptions: rays.fov [rad]", rays.fov,
                    "in (0, 2 pi]");
            detail::require(rays.maxRange > 0.0 && std::isfinite(rays.maxRange), "PathRewardOptions: rays.maxRange [m]",
                    rays.maxRange, "> 0, finite");
            detail::require(std::isfinite(rays.yaw), "PathRewardOptions: rays.yaw [rad]", rays.yaw, "finite");
            detail::require(latticeCells >= 1, "PathRewardOptions: latticeCells", latticeCells, ">= 1");
            detail::require(fastBeams >= 0, "PathRewardOptions: fastBeams", fastBeams, ">= 0");
            detail::require(headingBins >= 1, "PathRewardOptions: headingBins", headingBins, ">= 1");
            detail::require(maxCacheBytes > 0, "PathRewardOptions: maxCacheBytes", static_cast<double>(maxCacheBytes), "> 0");
        }

        PathReward::PathReward(const OccupancyGrid &grid, const PathRewardOptions &options)
          : options_(options), geometry_(grid.geometry())
        {
            options_.validate();
            fullCircle_ = options_.rays.fov >= kTwoPi - 1e-12;
            const std::size_t n = geometry_.cellCount();
            gain_.resize(n);
            opaque_.resize(n);
            // The same arithmetic as OccupancyGrid::informationGain() (float log-odds, clamped), so that a single
            // exact scan reproduces it.
            const SensorModel &m = grid.sensorModel();
            const auto hit = static_cast<float>(logOdds(m.probHit));
            const auto miss = static_cast<float>(logOdds(m.probMiss));
            const auto clampMin = static_cast<double>(static_cast<float>(logOdds(m.clampingMin)));
            const auto clampMax = static_cast<double>(static_cast<float>(logOdds(m.clampingMax)));
            for (std::size_t i = 0; i < n; ++i)
            {
                const Index c = geometry_.fromLinear(i);
                const float l = grid.logOddsAt(c);
                const double p = probability(static_cast<double>(l));
                const double lh = std::clamp(static_cast<double>(l + hit), clampMin, clampMax);
                const double lm = std::clamp(static_cast<double>(l + miss), clampMin, clampMax);
                double g =
                    binaryEntropy(p) - p * binaryEntropy(probability(lh)) - (1.0 - p) * binaryEntropy(probability(lm));
                if (options_.clampNegativeGain && g < 0.0)
                    g = 0.0;
                gain_[i] = g;
                opaque_[i] = grid.state(i) == CellState::Occupied ? 1 : 0;
            }
            cellStamp_.assign(n, 0u);

            const int b = magic::kBlockCells;
            blocksX_ = (geometry_.width + b - 1) / b;
            blocksY_ = (geometry_.height + b - 1) / b;
            const auto blocks = static_cast<std::size_t>(blocksX_) * static_cast<std::size_t>(blocksY_);
            blockStamp_.assign(blocks, 0u);
            blockUnion_.assign(blocks, 0u);
            castStamp_.assign(blocks, 0u);
            castMask_.assign(blocks, 0u);
            castSum_.assign(blocks, 0.0);

            const int lc = options_.latticeCells;
            latticeX_ = (geometry_.width + lc - 1) / lc;
            latticeY_ = (geometry_.height + lc - 1) / lc;
            bins_ = fullCircle_ ? 1 : options_.headingBins;
            // slot_ and keyInformation_ are allocated on first use (the objective or a fast evaluation).
        }

        double PathReward::cellGain(const Index &cell) const
        {
            return geometry_.contains(cell) ? gain_[geometry_.linear(cell)] : 0.0;
        }

        bool PathReward::isOpaque(const Index &cell) const
        {
            return geometry_.contains(cell) && opaque_[geometry_.linear(cell)] != 0;
        }

        double PathReward::reward(double information, double length) const
        {
            return -information * std::exp(-options_.lambda * length);
        }

        double PathReward::pathLength(const std::vector<Position> &path)
        {
            double l = 0.0;
            for (std::size_t i = 1; i < path.size(); ++i)
                l += (path[i] - path[i - 1]).norm();
            return l;
        }

        std::vector<Pose2D> PathReward::scanPoses(const std::vector<Position> &path) const
        {
            std::vector<Pose2D> poses;
            if (path.empty())
                return poses;
            auto sensorYaw = [&](const Position &direction)
            { return fullCircle_ ? options_.rays.yaw : std::atan2(direction.y(), direction.x()) + options_.rays.yaw; };
            auto push = [&](const Position &p, const Position &direction) {
                poses.push_back(Pose2D{p.x(), p.y(), sensorYaw(direction)});
            };
            // Directions of the first and last segments with a length.
            Position firstDir(1.0, 0.0), lastDir(1.0, 0.0);
            bool anyDir = false;
            for (std::size_t i = 1; i < path.size(); ++i)
            {
                const Position d = path[i] - path[i - 1];
                if (d.norm() < magic::kDegenerateLength)
                    continue;
                if (!anyDir)
                    firstDir = d;
                lastDir = d;
                anyDir = true;
            }
            const double total = pathLength(path);
            if (options_.scanAtStart && total >= magic::kArcSlack)
                push(path.front(), firstDir);

            const double ds = options_.scanSpacing;
            std::size_t k = 1;
            double segmentStart = 0.0;
            bool done = false;
            for (std::size_t i = 1; i < path.size() && !done; ++i)
            {
                const Position &a = path[i - 1], &b = path[i];
                const double len = (b - a).norm();
                if (len < magic::kDegenerateLength)
                    continue;
                while (true)
                {
                    const double s = static_cast<double>(k) * ds;
                    if (s >= total - magic::kArcSlack)
                    {
                        done = true;
                        break;
                    }
                    if (s > segmentStart + len)
                        break;
                    push(a + ((s - segmentStart) / len) * (b - a), b - a);
                    ++k;
                }
                segmentStart += len;
            }
            push(path.back(), lastDir);
            return poses;
        }

        std::uint32_t PathReward::nextStamp(std::vector<std::uint32_t> &stamps, std::uint32_t &value) const
        {
            if (value == std::numeric_limits<std::uint32_t>::max())
            {
                std::fill(stamps.begin(), stamps.end(), 0u);
                value = 0;
            }
            return ++value;
        }

        double PathReward::exactInformation(const std::vector<Pose2D> &poses) const
        {
            const std::uint32_t s = nextStamp(cellStamp_, cellStampValue_);
            double total = 0.0;
            for (const Pose2D &pose : poses)
                castScan(geometry_, opaque_, pose.position(), pose.yaw, options_.rays.beams, options_.rays.fov,
                         options_.rays.maxRange,
                         [&](const Index &, std::size_t i)
                         {
                             if (cellStamp_[i] != s)
                             {
                                 cellStamp_[i] = s;
                                 total += gain_[i];
                             }
                         });
            return total;
        }

        PathEvaluation PathReward::evaluate(const std::vector<Position> &path, Evaluation mode) const
        {
            PathEvaluation e;
            if (path.empty())
                return e;
            const std::vector<Pose2D> poses = scanPoses(path);
            e.scans = poses.size();
            e.length = pathLength(path);
            e.information = mode == Evaluation::Exact ? exactInformation(poses) : fastInformation(poses);
            e.reward = reward(e.information, e.length);
            return e;
        }

        PathEvaluation PathReward::evaluate(const ompl::geometric::PathGeometric &path, Evaluation mode) const
        {
            return evaluate(planners::pathPositions(path), mode);
        }

        double PathReward::scanInformation(const Position &position, double yaw, Evaluation mode) const
        {
            if (mode == Evaluation::Exact)
                return exactInformation({Pose2D{position.x(), position.y(), yaw}});
            const std::int64_t key = cacheKey(position, yaw);
            if (key < 0)
                return 0.0;
            if (keyInformation_.empty())
            {
                const std::size_t keys = static_cast<std::size_t>(latticeX_) * static_cast<std::size_t>(latticeY_) *
                                         static_cast<std::size_t>(bins_);
                keyInformation_.assign(keys, std::numeric_limits<float>::quiet_NaN());
            }
            float &value = keyInformation_[static_cast<std::size_t>(key)];
            if (std::isnan(value))
                value = static_cast<float>(castBlocks(key));
            return static_cast<double>(value);
        }

        double PathReward::scanNovelty(const Position &position, const Position &previous, double yaw) const
        {
            const std::int64_t key = cacheKey(position, yaw);
            if (key < 0)
                return 0.0;
            const std::int64_t previousKey = cacheKey(previous, yaw);
            if (previousKey < 0)
                return scanInformation(position, yaw, Evaluation::Fast);
            if (previousKey == key)
                return 0.0;
            // |V(x) \ V(previous)| = |V(previous) u V(x)| - |V(previous)|, both by the fast union.
            const Pose2D p{previous.x(), previous.y(), yaw}, x{position.x(), position.y(), yaw};
            return std::max(0.0, fastInformation({p, x}) - fastInformation({p}));
        }

        std::int64_t PathReward::latticeIndex(const Position &position) const
        {
            const auto cell = geometry_.worldToCell(position);
            if (!cell)
                return -1;
            const int lc = options_.latticeCells;
            return static_cast<std::int64_t>(cell->y() / lc) * latticeX_ + cell->x() / lc;
        }

        Position PathReward::latticeCenter(std::int64_t index) const
        {
            const double side = latticeSpacing();
            const auto lx = static_cast<double>(index % latticeX_), ly = static_cast<double>(index / latticeX_);
            return geometry_.origin + Position((lx + 0.5) * side, (ly + 0.5) * side);
        }

        VisibilityCacheStatistics PathReward::cacheStatistics() const
        {
            return stats_;
        }

        void PathReward::clearCache() const
        {
            std::fill(slot_.begin(), slot_.end(), -1);
            scans_.clear();
            entryBlock_.clear();
            entryMask_.clear();
            entrySum_.clear();
            stats_.bytes = 0;
            stats_.cachedScans = 0;
        }
    }  // namespace optimization
}  // namespace srm
