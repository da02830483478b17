/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/ExplorationMaps.h"

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            constexpr std::uint8_t kUnknown = 0, kFree = 1, kOccupied = 2;

            std::uint8_t code(CellState s)
            {
                return s == CellState::Free ? kFree : (s == CellState::Occupied ? kOccupied : kUnknown);
            }
        }  // namespace

        ExplorationMaps::ExplorationMaps(OccupancyGrid grid, double fieldRange, double growthRadius,
                                         const RoadMapParams &growth, std::unique_ptr<SemanticLabeller> labeller,
                                         std::vector<std::uint8_t> reachable, UniformSource uniform)
          : grid_(std::move(grid))
          , field_(grid_.geometry(), fieldRange)
          , growth_(growth)
          , semantic_(std::move(labeller))
          , uniform_(std::move(uniform))
          , reachable_(std::move(reachable))
          , states_(grid_.geometry().cellCount(), kUnknown)
        {
            // The codes follow the grid from here on (integrate()); the distance field reads its obstacles there.
            for (std::size_t c = 0; c < states_.size(); ++c)
                states_[c] = code(grid_.state(grid_.geometry().fromLinear(c)));
            growCheck_ = makeGridSegmentChecker(grid_, field_, growthRadius);
            for (const std::uint8_t r : reachable_)
                reachableCount_ += r;
        }

        bool ExplorationMaps::integrate(const LaserScan &scan)
        {
            const ScanUpdate update = grid_.integrateScan(scan);
            flips_.clear();
            for (const std::uint32_t c : update.changedCells)
            {
                const Index cell = grid_.geometry().fromLinear(c);
                const std::uint8_t now = code(grid_.state(cell));
                const std::uint8_t before = states_[c];
                if (before == now)
                    continue;
                if ((before == kOccupied) != (now == kOccupied))
                    flips_.push_back(cell);
                if (reachable_[c])
                {
                    if (before == kUnknown)
                        ++reachableSeen_;
                    if (now == kUnknown)
                        --reachableSeen_;
                }
                states_[c] = now;
            }
            // The distance field where obstacles appeared or went (a window per group of changed cells).
            if (!flips_.empty())
                field_.update(DistanceField::ObstacleMask{&states_, kOccupied}, flips_);
            roadMap_.grow(scan, growCheck_, uniform_, growth_, EdgeValidity::Unchecked);
            semantic_.update(grid_, roadMap_);
            bool newRoom = false;
            for (std::size_t v = 0; v < roadMap_.vertexCount(); ++v)
            {
                const RoadMapVertex &vx = roadMap_.vertex(v);
                if (vx.roomId > 0 && vx.label == PlaceType::Room && rooms_.insert(vx.roomId).second)
                    newRoom = true;
            }
            return newRoom;
        }

        std::size_t ExplorationMaps::knownCells() const
        {
            return grid_.geometry().cellCount() - grid_.count(CellState::Unknown);
        }

        double ExplorationMaps::coverage() const
        {
            return reachableCount_ == 0 ? 0.0 :
                                          static_cast<double>(reachableSeen_) / static_cast<double>(reachableCount_);
        }
    }  // namespace evaluation
}  // namespace srm
