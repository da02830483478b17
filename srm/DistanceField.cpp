/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/DistanceField.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "srm/Exceptions.h"

namespace srm
{
    namespace
    {
        constexpr std::int64_t kNone = DistanceField::kBeyond;

        std::string indexString(const Index &i)
        {
            std::ostringstream s;
            s << "(" << i.x() << ", " << i.y() << ")";
            return s.str();
        }

        /** \brief Work arrays of the 1D transform, reused across the lines of one pass. */
        struct Envelope
        {
            /** \brief Locations of the parabolas of the lower envelope. */
            std::vector<int> &v;
            /** \brief Left boundary of parabola k's interval, as the fraction zNum[k] / zDen[k] (zDen > 0);
                entry 0 stands for -infinity and is never read. */
            std::vector<std::int64_t> &zNum;
            std::vector<std::int64_t> &zDen;

            /** Over the caller's buffers (kept between calls), sized for lines of up to \a n cells. */
            Envelope(std::size_t n, std::vector<int> &v_, std::vector<std::int64_t> &num, std::vector<std::int64_t> &den)
              : v(v_), zNum(num), zDen(den)
            {
                v.resize(std::max(n, v.size()));
                zNum.resize(v.size());
                zDen.resize(v.size());
            }

            /** \brief out[q] = min_p f[p] + (q - p)^2 over p with f[p] != kNone, for q in [0, n); kNone everywhere
                when every f[p] is kNone. Felzenszwalb & Huttenlocher's lower envelope of parabolas, with the
                intersections kept as exact fractions so that no rounding can pick a wrong parabola. */
            void transform(const std::int64_t *f, int n, std::int64_t *out)
            {
                int k = -1;
                for (int q = 0; q < n; ++q)
                {
                    if (f[q] == kNone)
                        continue;
                    const std::int64_t fq = f[q] + static_cast<std::int64_t>(q) * q;
                    if (k < 0)
                    {
                        k = 0;
                        v[0] = q;
                        continue;
                    }
                    std::int64_t num = 0, den = 1;
                    while (true)
                    {
                        // Intersection of the parabolas rooted at q and at v[k] (< q).
                        const int p = v[static_cast<std::size_t>(k)];
                        num = fq - (f[p] + static_cast<std::int64_t>(p) * p);
                        den = 2 * static_cast<std::int64_t>(q - p);
                        // Pop v[k] while the new parabola is below it from before v[k]'s interval starts.
                        if (k > 0 && num * zDen[static_cast<std::size_t>(k)] <= zNum[static_cast<std::size_t>(k)] * den)
                            --k;
                        else
                            break;
                    }
                    ++k;
                    const auto uk = static_cast<std::size_t>(k);
                    v[uk] = q;
                    zNum[uk] = num;
                    zDen[uk] = den;
                }
                if (k < 0)
                {
                    std::fill(out, out + n, kNone);
                    return;
                }
                const int count = k + 1;
                k = 0;
                for (int q = 0; q < n; ++q)
                {
                    // Advance while the next parabola's interval starts strictly before q.
                    while (k + 1 < count && zNum[static_cast<std::size_t>(k + 1)] <
                                                static_cast<std::int64_t>(q) * zDen[static_cast<std::size_t>(k + 1)])
                        ++k;
                    const int p = v[static_cast<std::size_t>(k)];
                    const auto dq = static_cast<std::int64_t>(q - p);
                    out[q] = f[p] + dq * dq;
                }
            }
        };
    }  // namespace

    DistanceField::DistanceField(const GridGeometry &geometry, double maxDistance)
      : geometry_(geometry), maxDistance_(maxDistance), limitSq_(0), margin_(0)
    {
        if (!(geometry.resolution > 0.0) || !std::isfinite(geometry.resolution))
            throw InvalidArgument("DistanceField: resolution must be positive and finite, got " +
                                  std::to_string(geometry.resolution));
        if (geometry.width < 0 || geometry.height < 0)
            throw InvalidArgument("DistanceField: grid size must not be negative, got " +
                                  std::to_string(geometry.width) + " x " + std::to_string(geometry.height));
        if (!(maxDistance > 0.0))
            throw InvalidArgument("DistanceField: maxDistance must be positive, got " + std::to_string(maxDistance));

        const int maxSide = std::max(geometry.width, geometry.height);
        const double r = maxDistance / geometry.resolution;
        const double r2 = r * r * (1.0 + 1e-12);  // 0.3 / 0.1 must give 3 cells, not 2.9999...
        if (!std::isfinite(r2) || r2 >= 4e18)
        {
            limitSq_ = kBeyond - 1;
            margin_ = maxSide;
        }
        else
        {
            limitSq_ = static_cast<std::int64_t>(std::floor(r2));
            auto m = static_cast<std::int64_t>(std::sqrt(static_cast<double>(limitSq_)));
            while (m * m > limitSq_)
                --m;
            while ((m + 1) * (m + 1) <= limitSq_)
                ++m;
            margin_ = static_cast<int>(std::min<std::int64_t>(m, maxSide));
        }
        squared_.assign(geometry.cellCount(), kBeyond);
    }

    void DistanceField::compute(const ObstacleTest &isObstacle)
    {
        if (geometry_.width == 0 || geometry_.height == 0)
            return;
        const Index hi(geometry_.width - 1, geometry_.height - 1);
        computeWindow(isObstacle, Index(0, 0), hi, Index(0, 0), hi);
    }

    template <class Read>
    void DistanceField::updateBox(const Read &isObstacle, const Index &changedMin, const Index &changedMax)
    {
        if ((changedMin > changedMax).any())
            throw InvalidArgument("DistanceField::update: changedMin " + indexString(changedMin) +
                                  " exceeds changedMax " + indexString(changedMax));
        if (geometry_.width == 0 || geometry_.height == 0)
            return;
        const Index size(geometry_.width, geometry_.height);
        const Index last = size - 1;
        const Index b0 = changedMin.max(Index(0, 0));
        const Index b1 = changedMax.min(last);
        if ((b0 > b1).any())
            return;  // the box misses the grid: no obstacle that counts has changed
        const Index t0 = (b0 - margin_).max(Index(0, 0));
        const Index t1 = (b1 + margin_).min(last);
        const Index s0 = (b0 - 2 * margin_).max(Index(0, 0));
        const Index s1 = (b1 + 2 * margin_).min(last);
        computeWindow(isObstacle, s0, s1, t0, t1);
    }

    template <class Read>
    void DistanceField::updateCells(const Read &isObstacle, const std::vector<Index> &changed)
    {
        if (changed.empty() || geometry_.width == 0 || geometry_.height == 0)
            return;
        const Index last(geometry_.width - 1, geometry_.height - 1);
        // The cost of a window update, in source cells (the box grown by 2R, clipped to the grid).
        auto cost = [&](const Index &b0, const Index &b1)
        {
            const Index s0 = (b0 - 2 * margin_).max(Index(0, 0));
            const Index s1 = (b1 + 2 * margin_).min(last);
            return static_cast<std::int64_t>(s1.x() - s0.x() + 1) * static_cast<std::int64_t>(s1.y() - s0.y() + 1);
        };
        Index lo = changed.front(), hi = changed.front();
        for (const Index &c : changed)
        {
            lo = lo.min(c);
            hi = hi.max(c);
        }
        lo = lo.max(Index(0, 0));
        hi = hi.min(last);
        if ((lo > hi).any())
            return;
        // The changed cells by tile (side 2R, at least 16 cells), each tile with the box of its changed cells.
        const int side = std::max(16, 2 * margin_);
        const int tilesX = (geometry_.width + side - 1) / side;
        tileBoxes_.clear();
        for (const Index &c : changed)
        {
            if (!geometry_.contains(c))
                continue;
            const std::int64_t t = static_cast<std::int64_t>(c.y() / side) * tilesX + c.x() / side;
            tileBoxes_.push_back({t, c, c});
        }
        std::sort(tileBoxes_.begin(), tileBoxes_.end(),
                  [](const TileBox &a, const TileBox &b) { return a.tile < b.tile; });
        std::size_t boxes = 0;
        for (std::size_t k = 0; k < tileBoxes_.size(); ++k)
        {
            if (boxes > 0 && tileBoxes_[boxes - 1].tile == tileBoxes_[k].tile)
            {
                tileBoxes_[boxes - 1].min = tileBoxes_[boxes - 1].min.min(tileBoxes_[k].min);
                tileBoxes_[boxes - 1].max = tileBoxes_[boxes - 1].max.max(tileBoxes_[k].max);
            }
            else
                tileBoxes_[boxes++] = tileBoxes_[k];
        }
        tileBoxes_.resize(boxes);
        std::int64_t tiled = 0;
        for (const TileBox &b : tileBoxes_)
            tiled += cost(b.min, b.max);
        // One window over the whole box, or one per tile when that is cheaper (sparse changes: a few cells here
        // and there). Each window update is exact on its own (see update()), so any cover of the changed cells
        // gives the field compute() would.
        if (tiled >= cost(lo, hi))
        {
            updateBox(isObstacle, lo, hi);
            return;
        }
        for (const TileBox &b : tileBoxes_)
            updateBox(isObstacle, b.min, b.max);
    }

    void DistanceField::update(const ObstacleTest &isObstacle, const Index &changedMin, const Index &changedMax)
    {
        updateBox(isObstacle, changedMin, changedMax);
    }

    void DistanceField::update(const ObstacleTest &isObstacle, const std::vector<Index> &changed)
    {
        updateCells(isObstacle, changed);
    }

    void DistanceField::update(const ObstacleMask &mask, const std::vector<Index> &changed)
    {
        if (mask.codes == nullptr || mask.codes->size() != geometry_.cellCount())
            throw InvalidArgument("DistanceField::update: the obstacle mask has " +
                                  std::to_string(mask.codes ? mask.codes->size() : 0) + " cells, the grid " +
                                  std::to_string(geometry_.cellCount()));
        const std::uint8_t *codes = mask.codes->data();
        const std::uint8_t obstacle = mask.obstacle;
        const GridGeometry &g = geometry_;
        updateCells([codes, obstacle, &g](const Index &c) { return codes[g.linear(c)] == obstacle; }, changed);
    }

    template <class Read>
    void DistanceField::computeWindow(const Read &isObstacle, const Index &s0, const Index &s1, const Index &t0,
                                      const Index &t1)
    {
        const int sw = s1.x() - s0.x() + 1;
        const int sh = s1.y() - s0.y() + 1;
        const int th = t1.y() - t0.y() + 1;
        const int ty0 = t0.y() - s0.y();  // first target row, in source rows
        const auto usw = static_cast<std::size_t>(sw);

        // Obstacles of the source box, read row by row (the order of the grid's storage).
        std::vector<std::uint8_t> &obstacle = obstacleScratch_;
        obstacle.resize(usw * static_cast<std::size_t>(sh));
        for (int y = 0; y < sh; ++y)
            for (int x = 0; x < sw; ++x)
                obstacle[static_cast<std::size_t>(y) * usw + static_cast<std::size_t>(x)] =
                    isObstacle(Index(s0.x() + x, s0.y() + y)) ? 1 : 0;

        // Pass 1, columns: squared vertical distance to the nearest obstacle of the column, for the target rows.
        // Along a column the sources are points (0 at an obstacle, none elsewhere), so the lower envelope of
        // parabolas is the square of the distance to the nearest obstacle above or below: two sweeps, done row by
        // row for all columns at once. Values past the truncation can only give totals past it too, so they are
        // dropped here already.
        constexpr int kNoRow = std::numeric_limits<int>::min() / 4;
        std::vector<std::int64_t> &column = columnScratch_;
        column.resize(usw * static_cast<std::size_t>(th));
        std::vector<int> &nearest = rowScratch_;
        nearest.assign(usw, kNoRow);  // per column, the last obstacle row seen by the sweep
        auto squaredOrNone = [&](int gap)
        {
            const std::int64_t d = static_cast<std::int64_t>(gap) * gap;
            return d > limitSq_ ? kNone : d;
        };
        for (int y = 0; y < sh; ++y)
        {
            const std::uint8_t *row = obstacle.data() + static_cast<std::size_t>(y) * usw;
            const bool target = y >= ty0 && y < ty0 + th;
            std::int64_t *out = target ? column.data() + static_cast<std::size_t>(y - ty0) * usw : nullptr;
            for (std::size_t x = 0; x < usw; ++x)
            {
                if (row[x] != 0)
                    nearest[x] = y;
                if (out)
                    out[x] = nearest[x] == kNoRow ? kNone : squaredOrNone(y - nearest[x]);
            }
        }
        nearest.assign(usw, kNoRow);
        for (int y = sh - 1; y >= ty0; --y)
        {
            const std::uint8_t *row = obstacle.data() + static_cast<std::size_t>(y) * usw;
            const bool target = y < ty0 + th;
            std::int64_t *out = target ? column.data() + static_cast<std::size_t>(y - ty0) * usw : nullptr;
            for (std::size_t x = 0; x < usw; ++x)
            {
                if (row[x] != 0)
                    nearest[x] = y;
                if (out && nearest[x] != kNoRow)
                    out[x] = std::min(out[x], squaredOrNone(nearest[x] - y));
            }
        }

        // Pass 2, rows of the column result, for the target columns.
        Envelope envelope(usw, envelopeV_, envelopeNum_, envelopeDen_);
        std::vector<std::int64_t> &out = outScratch_;
        out.resize(usw);
        for (int y = 0; y < th; ++y)
        {
            envelope.transform(column.data() + static_cast<std::size_t>(y) * usw, sw, out.data());
            for (int x = t0.x(); x <= t1.x(); ++x)
            {
                const std::int64_t d = out[static_cast<std::size_t>(x - s0.x())];
                squared_[geometry_.linear(Index(x, t0.y() + y))] = d > limitSq_ ? kBeyond : d;
            }
        }
    }

    void DistanceField::checkInside(const Index &cell) const
    {
        if (!geometry_.contains(cell))
            throw InvalidArgument("DistanceField: cell " + indexString(cell) + " is outside the " +
                                  std::to_string(geometry_.width) + " x " + std::to_string(geometry_.height) + " grid");
    }

    double DistanceField::distance(const Index &cell) const
    {
        checkInside(cell);
        const std::int64_t d = squared_[geometry_.linear(cell)];
        if (d == kBeyond)
            return maxDistance_;
        return std::min(std::sqrt(static_cast<double>(d)) * geometry_.resolution, maxDistance_);
    }

    DistanceField::ClearanceTest DistanceField::clearanceTest(double radius, bool positive) const
    {
        if (std::isnan(radius))
            throw InvalidArgument("DistanceField::clearanceTest: radius is NaN");
        // distance() of a stored squared distance d, as distance() computes it; non-decreasing in d.
        const auto value = [this](std::int64_t d)
        { return std::min(std::sqrt(static_cast<double>(d)) * geometry_.resolution, maxDistance_); };
        const auto passes = [&](double v) { return v >= radius && (!positive || v > 0.0); };
        ClearanceTest t;
        t.beyondPasses = passes(maxDistance_);
        std::int64_t lo = 0, hi = limitSq_;  // stored squared distances lie in [0, limitSq_]
        if (!passes(value(hi)))
        {
            t.minSquared = std::numeric_limits<std::int64_t>::max();
            return t;
        }
        while (lo < hi)  // the least d in [lo, hi] that passes
        {
            const std::int64_t mid = lo + (hi - lo) / 2;
            if (passes(value(mid)))
                hi = mid;
            else
                lo = mid + 1;
        }
        t.minSquared = lo;
        return t;
    }

    std::optional<double> DistanceField::distanceAt(const Position &position) const
    {
        const auto cell = geometry_.worldToCell(position);
        if (!cell)
            return std::nullopt;
        return distance(*cell);
    }

    std::int64_t DistanceField::distanceSquaredCells(const Index &cell) const
    {
        checkInside(cell);
        return squared_[geometry_.linear(cell)];
    }
}  // namespace srm
