/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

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

namespace srm
{
    namespace optimization
    {
        namespace magic
        {
            /** \brief Side of a block of the fast evaluation [cells]: 8 x 8 cells, one 64-bit mask. */
            constexpr int kBlockCells = 8;
            static_assert(kBlockCells * kBlockCells == 64, "a block's mask is one std::uint64_t (see maskGain())");
            /** \brief Segments shorter than this have no direction [m]. */
            constexpr double kDegenerateLength = 1e-9;
            /** \brief Arc-length slack of the scan schedule [m]: a scan this close to the end is the end scan. */
            constexpr double kArcSlack = 1e-9;
            /** \brief Bytes of one cached block entry: block index, mask, summed gain. */
            constexpr std::size_t kEntryBytes = sizeof(std::uint32_t) + sizeof(std::uint64_t) + sizeof(float);
        }  // namespace magic

        namespace
        {
            constexpr double kTwoPi = 2.0 * M_PI;



            /** \brief \a a wrapped to [0, 2 pi). */
            double wrapPositive(double a)
            {
                double w = std::fmod(a, kTwoPi);
                if (w < 0.0)
                    w += kTwoPi;
                return w >= kTwoPi ? 0.0 : w;
            }

            /** \brief Cast the rays of one scan as OccupancyGrid::informationGain() does (same beam angles, same
                traversal): visit(cell, linear index) for every cell a ray reaches, including the occupied cell that
                ends it. Nothing is visited from outside the grid. */
            template <class Visit>
            void castScan(const GridGeometry &g, const std::vector<std::uint8_t> &opaque, const Position &x, double yaw,
                          int beams, double fov, double range, Visit &&visit)
            {
                if (!g.worldToCell(x) || beams <= 0)
                    return;
                const bool fullCircle = fov >= kTwoPi - 1e-12;
                const double step = fullCircle ? fov / beams : (beams > 1 ? fov / (beams - 1) : 0.0);
                const double first = yaw - (fullCircle ? M_PI : 0.5 * fov);
                for (int b = 0; b < beams; ++b)
                {
                    const double a = first + b * step;
                    const Position end = x + range * Position(std::cos(a), std::sin(a));
                    traverseSegment(g, x, end,
                                    [&](const Index &c, double, double)
                                    {
                                        const std::size_t i = g.linear(c);
                                        visit(c, i);
                                        return opaque[i] == 0;
                                    });
                }
            }
        }  // namespace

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

        std::int64_t PathReward::cacheKey(const Position &position, double yaw) const
        {
            const auto cell = geometry_.worldToCell(position);
            if (!cell)
                return -1;
            const int lc = options_.latticeCells;
            const std::int64_t lx = cell->x() / lc, ly = cell->y() / lc;
            std::int64_t bin = 0;
            if (bins_ > 1)
            {
                const double width = kTwoPi / bins_;
                bin = static_cast<std::int64_t>(std::floor(wrapPositive(yaw) / width + 0.5)) % bins_;
            }
            return (ly * latticeX_ + lx) * bins_ + bin;
        }

        Index PathReward::keyCell(std::int64_t key) const
        {
            const std::int64_t lattice = key / bins_;
            const int lc = options_.latticeCells;
            const int x0 = static_cast<int>(lattice % latticeX_) * lc;
            const int y0 = static_cast<int>(lattice / latticeX_) * lc;
            const int x1 = std::min(x0 + lc, geometry_.width), y1 = std::min(y0 + lc, geometry_.height);
            // The free cell nearest the lattice cell's centre (first in row-major order on ties); the centre cell
            // when all are occupied.
            const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
            Index best(std::min(static_cast<int>(cx), x1 - 1), std::min(static_cast<int>(cy), y1 - 1));
            double bestDistance = std::numeric_limits<double>::infinity();
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x)
                {
                    if (opaque_[geometry_.linear(Index(x, y))] != 0)
                        continue;
                    const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
                    const double d = dx * dx + dy * dy;
                    if (d < bestDistance)
                    {
                        bestDistance = d;
                        best = Index(x, y);
                    }
                }
            return best;
        }

        const PathReward::ScanTemplate &PathReward::scanTemplate(int bin) const
        {
            if (templates_.empty())
                templates_.resize(static_cast<std::size_t>(bins_));
            ScanTemplate &t = templates_[static_cast<std::size_t>(bin)];
            if (!t.beamStart.empty())
                return t;
            // Cast from the centre of the middle cell of a grid that holds the whole range, with nothing opaque, and
            // keep the offsets of the cells each beam crosses, in order.
            const int half = static_cast<int>(std::ceil(options_.rays.maxRange / geometry_.resolution)) + 2;
            GridGeometry g;
            g.resolution = geometry_.resolution;
            g.width = g.height = 2 * half + 1;
            g.origin = Position(-(half + 0.5) * g.resolution, -(half + 0.5) * g.resolution);
            const std::vector<std::uint8_t> clear(g.cellCount(), 0);
            const double yaw = bins_ > 1 ? static_cast<double>(bin) * kTwoPi / bins_ : options_.rays.yaw;
            const int beams = options_.fastBeams > 0 ? options_.fastBeams : options_.rays.beams;
            // One beam at a time (castScan() with a single beam would change the angles): replicate its loop.
            const bool fullCircle = fullCircle_;
            const double fov = options_.rays.fov;
            const double step = fullCircle ? fov / beams : (beams > 1 ? fov / (beams - 1) : 0.0);
            const double first = yaw - (fullCircle ? M_PI : 0.5 * fov);
            const Position centre = Position::Zero();
            for (int b = 0; b < beams; ++b)
            {
                t.beamStart.push_back(static_cast<std::uint32_t>(t.dx.size()));
                const double angle = first + b * step;
                const Position end = centre + options_.rays.maxRange * Position(std::cos(angle), std::sin(angle));
                traverseSegment(g, centre, end,
                                [&](const Index &c, double, double)
                                {
                                    t.dx.push_back(static_cast<std::int16_t>(c.x() - half));
                                    t.dy.push_back(static_cast<std::int16_t>(c.y() - half));
                                    return true;
                                });
            }
            t.beamStart.push_back(static_cast<std::uint32_t>(t.dx.size()));
            return t;
        }

        double PathReward::castBlocks(std::int64_t key) const
        {
            const ScanTemplate &t = scanTemplate(static_cast<int>(key % bins_));
            const Index origin = keyCell(key);
            const std::uint32_t cs = nextStamp(castStamp_, castStampValue_);
            castTouched_.clear();
            double total = 0.0;
            const int bc = magic::kBlockCells;
            const int w = geometry_.width, h = geometry_.height;
            const int ox = origin.x(), oy = origin.y();
            for (std::size_t beam = 0; beam + 1 < t.beamStart.size(); ++beam)
                for (std::uint32_t k = t.beamStart[beam]; k < t.beamStart[beam + 1]; ++k)
                {
                    const int x = ox + t.dx[k], y = oy + t.dy[k];
                    if (x < 0 || y < 0 || x >= w || y >= h)
                        break;
                    const std::size_t i =
                        static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
                    const auto b = static_cast<std::uint32_t>((y / bc) * blocksX_ + x / bc);
                    const std::uint64_t bit = std::uint64_t{1} << ((y % bc) * bc + x % bc);
                    if (castStamp_[b] != cs)
                    {
                        castStamp_[b] = cs;
                        castMask_[b] = 0;
                        castSum_[b] = 0.0;
                        castTouched_.push_back(b);
                    }
                    if ((castMask_[b] & bit) == 0)
                    {
                        castMask_[b] |= bit;
                        castSum_[b] += gain_[i];
                        total += gain_[i];
                    }
                    if (opaque_[i] != 0)
                        break;
                }
            return total;
        }

        PathReward::CachedScan PathReward::cachedScan(std::int64_t key) const
        {
            if (slot_.empty())
            {
                const std::size_t keys = static_cast<std::size_t>(latticeX_) * static_cast<std::size_t>(latticeY_) *
                                         static_cast<std::size_t>(bins_);
                slot_.assign(keys, -1);
                if (keyInformation_.empty())
                    keyInformation_.assign(keys, std::numeric_limits<float>::quiet_NaN());
            }
            const auto k = static_cast<std::size_t>(key);
            if (slot_[k] >= 0)
            {
                ++stats_.hits;
                return scans_[static_cast<std::size_t>(slot_[k])];
            }
            ++stats_.misses;
            const double information = castBlocks(key);
            keyInformation_[k] = static_cast<float>(information);
            const std::size_t needed = castTouched_.size() * magic::kEntryBytes + sizeof(CachedScan);
            if (stats_.bytes + needed > options_.maxCacheBytes && !scans_.empty())
            {
                clearCache();
                ++stats_.evictions;
            }
            CachedScan scan{entryBlock_.size(), castTouched_.size()};
            for (const std::uint32_t b : castTouched_)
            {
                entryBlock_.push_back(b);
                entryMask_.push_back(castMask_[b]);
                entrySum_.push_back(static_cast<float>(castSum_[b]));
            }
            scans_.push_back(scan);
            slot_[k] = static_cast<std::int32_t>(scans_.size() - 1);
            stats_.bytes += needed;
            stats_.cachedScans = scans_.size();
            return scan;
        }

        double PathReward::maskGain(std::size_t block, std::uint64_t bits) const
        {
            const int bc = magic::kBlockCells;
            const int bx = static_cast<int>(block % static_cast<std::size_t>(blocksX_)) * bc;
            const int by = static_cast<int>(block / static_cast<std::size_t>(blocksX_)) * bc;
            double sum = 0.0;
            while (bits != 0)
            {
                const int bit = __builtin_ctzll(bits);
                sum += gain_[geometry_.linear(Index(bx + (bit & 7), by + (bit >> 3)))];
                bits &= bits - 1;
            }
            return sum;
        }

        double PathReward::fastInformation(const std::vector<Pose2D> &poses) const
        {
            const std::uint32_t s = nextStamp(blockStamp_, blockStampValue_);
            double total = 0.0;
            for (const Pose2D &pose : poses)
            {
                const std::int64_t key = cacheKey(pose.position(), pose.yaw);
                if (key < 0)
                    continue;
                // By value: a later cache fill may reallocate (or evict) the pools, but not during this loop.
                const CachedScan scan = cachedScan(key);
                for (std::size_t e = scan.offset; e < scan.offset + scan.count; ++e)
                {
                    const std::uint32_t b = entryBlock_[e];
                    const std::uint64_t m = entryMask_[e];
                    if (blockStamp_[b] != s)
                    {
                        blockStamp_[b] = s;
                        blockUnion_[b] = m;
                        total += static_cast<double>(entrySum_[e]);
                    }
                    else
                    {
                        const std::uint64_t fresh = m & ~blockUnion_[b];
                        if (fresh != 0)
                        {
                            blockUnion_[b] |= fresh;
                            total += maskGain(b, fresh);
                        }
                    }
                }
            }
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

        // ---- PathConstraints ----

        PathConstraints::PathConstraints(const ompl::base::SpaceInformationPtr &si,
                                         const ompl::geometric::PathGeometric &input, double maxTurningAngle,
                                         double lengthBound)
          : si_(si), maxTurn_(maxTurningAngle), lengthBound_(lengthBound)
        {
            if (!si_)
                throw InvalidArgument("PathConstraints: the space information is null");
            if (input.getStateCount() < 2)
                throw InvalidArgument("PathConstraints: the input path has " + std::to_string(input.getStateCount()) +
                                      " states, at least 2 are needed");
            detail::require(maxTurningAngle >= 0.0 && maxTurningAngle <= M_PI, "PathConstraints: maxTurningAngle [rad]",
                    maxTurningAngle, "in [0, pi]");
            detail::require(lengthBound >= 0.0 && std::isfinite(lengthBound), "PathConstraints: lengthBound [m]", lengthBound,
                    ">= 0, finite");
            planners::planarSpaceType(*si_->getStateSpace());
            input_ = planners::pathPositions(input);
            states_.resize(input_.size(), nullptr);
            for (std::size_t i = 0; i < states_.size(); ++i)
                states_[i] = si_->allocState();
            si_->copyState(states_.front(), input.getState(0));
            si_->copyState(states_.back(), input.getState(static_cast<unsigned int>(input.getStateCount() - 1)));
        }

        PathConstraints::~PathConstraints()
        {
            for (ompl::base::State *s : states_)
                si_->freeState(s);
        }

        double PathConstraints::maxTurningAngle(const std::vector<Position> &positions)
        {
            double worst = 0.0;
            for (std::size_t i = 1; i + 1 < positions.size(); ++i)
            {
                const Position a = positions[i] - positions[i - 1];
                const Position b = positions[i + 1] - positions[i];
                if (a.norm() < magic::kDegenerateLength || b.norm() < magic::kDegenerateLength)
                    continue;
                const double cross = a.x() * b.y() - a.y() * b.x();
                worst = std::max(worst, std::atan2(std::abs(cross), a.dot(b)));
            }
            return worst;
        }

        void PathConstraints::writeStates(const std::vector<Position> &positions) const
        {
            const ompl::base::StateSpace &space = *si_->getStateSpace();
            const std::size_t n = input_.size();
            for (std::size_t i = 1; i + 1 < n; ++i)
            {
                const Position next = i + 2 == n ? input_.back() : positions[i + 1];
                const Position d = next - positions[i];
                planners::toState(space, positions[i], std::atan2(d.y(), d.x()), states_[i]);
            }
        }

        PathViolation PathConstraints::check(const std::vector<Position> &positions) const
        {
            const std::size_t n = input_.size();
            if (positions.size() != n)
                throw InvalidArgument("PathConstraints::check: " + std::to_string(positions.size()) +
                                      " positions for a path of " + std::to_string(n) + " states");
            auto at = [&](std::size_t i) -> const Position &
            { return i == 0 ? input_.front() : (i + 1 == n ? input_.back() : positions[i]); };
            double length = 0.0;
            for (std::size_t i = 1; i < n; ++i)
                length += (at(i) - at(i - 1)).norm();
            if (length > lengthBound_ * (1.0 + 1e-12))
                return PathViolation::Length;
            for (std::size_t i = 1; i + 1 < n; ++i)
            {
                const Position a = at(i) - at(i - 1), b = at(i + 1) - at(i);
                if (a.norm() < magic::kDegenerateLength || b.norm() < magic::kDegenerateLength)
                    continue;
                const double cross = a.x() * b.y() - a.y() * b.x();
                if (std::atan2(std::abs(cross), a.dot(b)) > maxTurn_ + 1e-12)
                    return PathViolation::Turning;
            }
            writeStates(positions);
            for (std::size_t i = 1; i + 1 < n; ++i)
                if (!si_->satisfiesBounds(states_[i]) || !si_->isValid(states_[i]))
                    return PathViolation::State;
            for (std::size_t i = 1; i < n; ++i)
                if (!si_->checkMotion(states_[i - 1], states_[i]))
                    return PathViolation::Motion;
            return PathViolation::None;
        }

        ompl::geometric::PathGeometric PathConstraints::toPath(const std::vector<Position> &positions) const
        {
            if (positions.size() != input_.size())
                throw InvalidArgument("PathConstraints::toPath: " + std::to_string(positions.size()) +
                                      " positions for a path of " + std::to_string(input_.size()) + " states");
            writeStates(positions);
            ompl::geometric::PathGeometric path(si_);
            for (const ompl::base::State *s : states_)
                path.append(s);
            return path;
        }

        ompl::geometric::PathGeometric subdividePath(const ompl::geometric::PathGeometric &path,
                                                     double maxSegmentLength)
        {
            detail::require(maxSegmentLength >= 0.0 && std::isfinite(maxSegmentLength), "subdividePath: maxSegmentLength [m]",
                    maxSegmentLength, ">= 0, finite");
            if (maxSegmentLength == 0.0 || path.getStateCount() < 2)
                return path;
            const std::vector<Position> p = planners::pathPositions(path);
            const ompl::base::SpaceInformationPtr &si = path.getSpaceInformation();
            ompl::geometric::PathGeometric out(si);
            out.append(path.getState(0));
            ompl::base::State *tmp = si->allocState();
            for (std::size_t i = 1; i < p.size(); ++i)
            {
                const double len = (p[i] - p[i - 1]).norm();
                const auto pieces = static_cast<unsigned int>(std::max(1.0, std::ceil(len / maxSegmentLength - 1e-9)));
                for (unsigned int j = 1; j < pieces; ++j)
                {
                    si->getStateSpace()->interpolate(path.getState(static_cast<unsigned int>(i - 1)),
                                                     path.getState(static_cast<unsigned int>(i)),
                                                     static_cast<double>(j) / pieces, tmp);
                    out.append(tmp);
                }
                out.append(path.getState(static_cast<unsigned int>(i)));
            }
            si->freeState(tmp);
            return out;
        }
    }  // namespace optimization
}  // namespace srm
