/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/OccupancyGrid.h"

#include <algorithm>
#include <limits>
#include <sstream>

#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/RayTracing.h"

namespace srm
{
    namespace
    {
        void require(bool ok, const char *field, double value, const char *range)
        {
            if (!ok)
            {
                std::ostringstream os;
                os << "SensorModel: " << field << " = " << value << " must be in " << range;
                throw InvalidArgument(os.str());
            }
        }

        // Nudge a beam's end point into the cell behind an exactly computed boundary hit [m].
        constexpr double hitNudge = 1e-9;
    }  // namespace

    void SensorModel::validate() const
    {
        require(probHit > 0.5 && probHit < 1.0, "probHit", probHit, "(0.5, 1)");
        require(probMiss > 0.0 && probMiss < 0.5, "probMiss", probMiss, "(0, 0.5)");
        require(clampingMin > 0.0 && clampingMin <= probMiss, "clampingMin", clampingMin, "(0, probMiss]");
        require(clampingMax >= probHit && clampingMax < 1.0, "clampingMax", clampingMax, "[probHit, 1)");
        require(freeThreshold > 0.0 && freeThreshold < 0.5, "freeThreshold", freeThreshold, "(0, 0.5)");
        require(occupiedThreshold > 0.5 && occupiedThreshold < 1.0, "occupiedThreshold", occupiedThreshold,
                "(0.5, 1)");
        require(missMargin >= 0.0 && std::isfinite(missMargin), "missMargin", missMargin, "finite and >= 0 [m]");
    }

    OccupancyGrid::OccupancyGrid(const GridGeometry &geometry, const SensorModel &model)
      : geometry_(geometry), model_(model)
    {
        if (!(geometry.resolution > 0.0) || !std::isfinite(geometry.resolution))
            throw InvalidArgument("OccupancyGrid: resolution = " + std::to_string(geometry.resolution) +
                                  " [m/cell] must be positive");
        if (geometry.width <= 0 || geometry.height <= 0)
            throw InvalidArgument("OccupancyGrid: size " + std::to_string(geometry.width) + " x " +
                                  std::to_string(geometry.height) + " cells must be positive");
        if (!std::isfinite(geometry.origin.x()) || !std::isfinite(geometry.origin.y()))
            throw InvalidArgument("OccupancyGrid: origin must be finite");
        model_.validate();
        hit_ = static_cast<float>(logOdds(model_.probHit));
        miss_ = static_cast<float>(logOdds(model_.probMiss));
        clampMin_ = static_cast<float>(logOdds(model_.clampingMin));
        clampMax_ = static_cast<float>(logOdds(model_.clampingMax));
        freeThreshold_ = static_cast<float>(logOdds(model_.freeThreshold));
        occupiedThreshold_ = static_cast<float>(logOdds(model_.occupiedThreshold));

        const std::size_t n = geometry_.cellCount();
        logOdds_.assign(n, 0.0f);
        state_.assign(n, static_cast<std::uint8_t>(CellState::Unknown));
        stamp_.assign(n, 0u);
        counts_[static_cast<std::size_t>(CellState::Unknown)] = n;
        // Every cell starts at p = 0.5: one bit each (exact in double for any realistic n).
        entropySum_ = static_cast<double>(n);
    }

    OccupancyGrid OccupancyGrid::fromMap(const MapFile &map, const SensorModel &model)
    {
        OccupancyGrid grid(map.geometry, model);
        for (std::size_t i = 0; i < grid.geometry_.cellCount(); ++i)
        {
            const CellState s = map.state(grid.geometry_.fromLinear(i));
            if (s == CellState::Free)
                grid.applyLogOdds(i, grid.clampMin_, nullptr);
            else if (s == CellState::Occupied)
                grid.applyLogOdds(i, grid.clampMax_, nullptr);
        }
        return grid;
    }

    CellState OccupancyGrid::classify(float value) const
    {
        if (value < freeThreshold_)
            return CellState::Free;
        if (value > occupiedThreshold_)
            return CellState::Occupied;
        return CellState::Unknown;
    }

    void OccupancyGrid::addEntropy(double delta)
    {
        // Neumaier's compensated summation keeps the running total within a few ulps of the exact sum.
        const double t = entropySum_ + delta;
        if (std::abs(entropySum_) >= std::abs(delta))
            entropyCompensation_ += (entropySum_ - t) + delta;
        else
            entropyCompensation_ += (delta - t) + entropySum_;
        entropySum_ = t;
    }

    void OccupancyGrid::applyLogOdds(std::size_t i, float value, ScanUpdate *update)
    {
        value = std::clamp(value, clampMin_, clampMax_);
        const float old = logOdds_[i];
        if (value == old)
            return;
        addEntropy(binaryEntropy(probability(static_cast<double>(value))) -
                   binaryEntropy(probability(static_cast<double>(old))));
        logOdds_[i] = value;
        const auto newState = classify(value);
        const auto oldState = static_cast<CellState>(state_[i]);
        if (newState == oldState)
            return;
        state_[i] = static_cast<std::uint8_t>(newState);
        --counts_[static_cast<std::size_t>(oldState)];
        ++counts_[static_cast<std::size_t>(newState)];
        if (update == nullptr)
            return;
        ++update->stateChanges;
        update->changedCells.push_back(static_cast<std::uint32_t>(i));
        if ((newState == CellState::Occupied) != (oldState == CellState::Occupied))
        {
            const Index c = geometry_.fromLinear(i);
            if (update->obstacleChanges == 0)
            {
                update->obstacleMin = c;
                update->obstacleMax = c;
            }
            else
            {
                update->obstacleMin = update->obstacleMin.min(c);
                update->obstacleMax = update->obstacleMax.max(c);
            }
            ++update->obstacleChanges;
        }
    }

    void OccupancyGrid::setLogOdds(const Index &index, double value)
    {
        applyLogOdds(geometry_.linear(index), static_cast<float>(value), nullptr);
    }

    void OccupancyGrid::updateCell(const Index &index, bool hit)
    {
        const std::size_t i = geometry_.linear(index);
        applyLogOdds(i, logOdds_[i] + (hit ? hit_ : miss_), nullptr);
    }

    std::uint32_t OccupancyGrid::nextStamp() const
    {
        if (stampValue_ == std::numeric_limits<std::uint32_t>::max())
        {
            std::fill(stamp_.begin(), stamp_.end(), 0u);
            stampValue_ = 0;
        }
        return ++stampValue_;
    }

    ScanUpdate OccupancyGrid::integrateScan(const LaserScan &scan)
    {
        ScanUpdate update;
        const std::uint32_t hitStamp = nextStamp();
        const std::uint32_t missStamp = nextStamp();
        hitCells_.clear();
        missCells_.clear();
        const Position origin = scan.pose.position();
        const std::size_t beams = scan.ranges.size();

        // Hits first, so that a cell hit by one beam is not also cleared by another (OctoMap's rule).
        for (std::size_t b = 0; b < beams; ++b)
        {
            if (!scan.isHit(b))
                continue;
            const double a = scan.beamAngle(b);
            const double r = std::max(0.0, scan.ranges[b]) + hitNudge;
            const auto cell = geometry_.worldToCell(origin + r * Position(std::cos(a), std::sin(a)));
            if (!cell)
                continue;
            const std::size_t i = geometry_.linear(*cell);
            if (stamp_[i] != hitStamp)
            {
                stamp_[i] = hitStamp;
                hitCells_.push_back(static_cast<std::uint32_t>(i));
            }
        }
        for (std::size_t b = 0; b < beams; ++b)
        {
            const double a = scan.beamAngle(b);
            const bool hit = scan.isHit(b);
            const double r = scan.freeLength(b) + (hit ? hitNudge : 0.0);
            const Position end = origin + r * Position(std::cos(a), std::sin(a));
            // Cells entered within missMargin before a return are not cleared (SensorModel::missMargin).
            const double clearUntil = hit ? (r - model_.missMargin) / r : 2.0;
            traverseSegment(geometry_, origin, end, [&](const Index &c, double tEnter, double) {
                if (tEnter > clearUntil)
                    return true;
                const std::size_t i = geometry_.linear(c);
                if (stamp_[i] != hitStamp && stamp_[i] != missStamp)
                {
                    stamp_[i] = missStamp;
                    missCells_.push_back(static_cast<std::uint32_t>(i));
                }
                return true;
            });
        }
        for (const auto i : hitCells_)
            applyLogOdds(i, logOdds_[i] + hit_, &update);
        for (const auto i : missCells_)
            applyLogOdds(i, logOdds_[i] + miss_, &update);
        update.cellsUpdated = hitCells_.size() + missCells_.size();
        ++scanCount_;
        return update;
    }

    double OccupancyGrid::recomputeEntropy() const
    {
        double sum = 0.0, c = 0.0;
        for (const float l : logOdds_)
        {
            const double h = binaryEntropy(probability(static_cast<double>(l)));
            const double t = sum + h;
            c += std::abs(sum) >= h ? (sum - t) + h : (h - t) + sum;
            sum = t;
        }
        return sum + c;
    }

    double OccupancyGrid::informationGain(const Position &x, const GainRays &rays) const
    {
        if (!geometry_.worldToCell(x) || rays.beams <= 0)
            return 0.0;
        auto expectedReduction = [&](float l) {
            const double p = probability(static_cast<double>(l));
            const double lh = std::clamp(static_cast<double>(l + hit_), static_cast<double>(clampMin_),
                                         static_cast<double>(clampMax_));
            const double lm = std::clamp(static_cast<double>(l + miss_), static_cast<double>(clampMin_),
                                         static_cast<double>(clampMax_));
            return binaryEntropy(p) - p * binaryEntropy(probability(lh)) - (1.0 - p) * binaryEntropy(probability(lm));
        };
        // Most cells a ray crosses are unknown (log-odds exactly 0) or clamped at a bound: their reductions are
        // computed once per call (the same arithmetic, so the same result to the bit).
        const double reductionUnknown = expectedReduction(0.0F), reductionMin = expectedReduction(clampMin_),
                     reductionMax = expectedReduction(clampMax_);
        const auto reduction = [&](float l)
        {
            if (l == 0.0F)
                return reductionUnknown;
            if (l == clampMin_)
                return reductionMin;
            if (l == clampMax_)
                return reductionMax;
            return expectedReduction(l);
        };
        const std::uint32_t s = nextStamp();
        const bool fullCircle = rays.fov >= 2.0 * M_PI - 1e-12;
        const double step = fullCircle ? rays.fov / rays.beams : (rays.beams > 1 ? rays.fov / (rays.beams - 1) : 0.0);
        const double first = rays.yaw - (fullCircle ? M_PI : 0.5 * rays.fov);
        double gain = 0.0;
        for (int b = 0; b < rays.beams; ++b)
        {
            const double a = first + b * step;
            const Position end = x + rays.maxRange * Position(std::cos(a), std::sin(a));
            traverseSegment(geometry_, x, end, [&](const Index &c, double, double) {
                const std::size_t i = geometry_.linear(c);
                if (stamp_[i] != s)
                {
                    stamp_[i] = s;
                    const double r = reduction(logOdds_[i]);
                    gain += rays.clampNegative ? std::max(0.0, r) : r;
                }
                return state_[i] != static_cast<std::uint8_t>(CellState::Occupied);
            });
        }
        return gain;
    }

    bool OccupancyGrid::isFrontier(const Index &index, Connectivity connectivity) const
    {
        if (!geometry_.contains(index) || state(index) != CellState::Free)
            return false;
        static constexpr int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
        static constexpr int dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
        const int n = connectivity == Connectivity::Four ? 4 : 8;
        for (int k = 0; k < n; ++k)
        {
            const Index nb(index.x() + dx[k], index.y() + dy[k]);
            if (geometry_.contains(nb) && state(nb) == CellState::Unknown)
                return true;
        }
        return false;
    }
}  // namespace srm
