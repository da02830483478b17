/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// PathReward's fast evaluation: scans cached per lattice cell and heading bin as 8 x 8-cell block masks.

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
        using internal::wrapPositive;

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
    }  // namespace optimization
}  // namespace srm
