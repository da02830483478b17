/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_EXPLORATION_MAPS_H
#define SRM_EVALUATION_EXPLORATION_MAPS_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <vector>

#include "srm/DistanceField.h"
#include "srm/LaserScan.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/SemanticMap.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief The hybrid map an exploration builds (paper Sec. III): the occupancy grid M_o with its distance
            field, the road map G (Alg. 1 on every scan) and the semantic map M_s, and the coverage of the
            ground truth's reachable free cells.

            integrate() is the loop's "update" step: one scan into M_o, the distance field where obstacles changed,
            the coverage count, G's growth and M_s's labels. */
        class ExplorationMaps
        {
        public:
            /** \param grid an empty M_o on the world's geometry; \param fieldRange how far the distance field
                measures [m]; \param growthRadius clearance of G's edges [m]; \param growth Alg. 1's parameters;
                \param labeller M_s's labeller; \param reachable the ground truth's reachable free cells (1 per cell),
                the coverage's denominator; \param uniform G's random source (seeded). */
            ExplorationMaps(OccupancyGrid grid, double fieldRange, double growthRadius, const RoadMapParams &growth,
                            std::unique_ptr<SemanticLabeller> labeller, std::vector<std::uint8_t> reachable,
                            UniformSource uniform);
            ExplorationMaps(const ExplorationMaps &) = delete;
            ExplorationMaps &operator=(const ExplorationMaps &) = delete;

            /** \brief Integrate one scan into every layer. \return true when a room appeared in G that no vertex
                was labelled with before. */
            bool integrate(const LaserScan &scan);

            const OccupancyGrid &grid() const
            {
                return grid_;
            }
            const DistanceField &field() const
            {
                return field_;
            }
            RoadMap &roadMap()
            {
                return roadMap_;
            }
            const RoadMap &roadMap() const
            {
                return roadMap_;
            }
            const SemanticMap &semantic() const
            {
                return semantic_;
            }
            /** \brief Cells known (Free or Occupied) in M_o. */
            std::size_t knownCells() const;
            /** \brief Known reachable free cells / reachable free cells of the ground truth, in [0, 1]. */
            double coverage() const;
            /** \brief The coverage's denominator (1 per reachable free cell of the ground truth). */
            const std::vector<std::uint8_t> &reachable() const
            {
                return reachable_;
            }
            std::size_t reachableCount() const
            {
                return reachableCount_;
            }

        private:
            OccupancyGrid grid_;
            DistanceField field_;
            SegmentChecker growCheck_;
            RoadMapParams growth_;
            RoadMap roadMap_;
            SemanticMap semantic_;
            UniformSource uniform_;
            std::vector<std::uint8_t> reachable_;
            std::size_t reachableCount_{0};
            std::size_t reachableSeen_{0};
            std::vector<std::uint8_t> states_;  // last known state per cell (Unknown / Free / Occupied)
            std::vector<Index> flips_;          // scratch: cells whose obstacle flag the last scan flipped
            std::set<int> rooms_;
        };
    }  // namespace evaluation
}  // namespace srm

#endif
