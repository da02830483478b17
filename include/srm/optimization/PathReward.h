/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_OPTIMIZATION_PATH_REWARD_H
#define SRM_OPTIMIZATION_PATH_REWARD_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/ClassForward.h>

#include "srm/GridGeometry.h"
#include "srm/OccupancyGrid.h"
#include "srm/Types.h"

namespace srm
{
    namespace optimization
    {
        /** \brief How PathReward computes the information of a path. */
        enum class Evaluation : std::uint8_t
        {
            /** Every scan is ray cast from its own position on the fine grid: the definition of I(P, t). */
            Exact,
            /** Scans come from a visibility cache on a lattice of sensor positions (see PathReward); a few percent
                from Exact and tens of times faster. What the optimizers rank candidates by. */
            Fast
        };

        /** \brief Parameters of the path reward C(P) = -I(P, t) exp(-lambda l(P)). */
        struct PathRewardOptions
        {
            /** \brief lambda of the reward [1/m], >= 0 and finite. Default 0.2 /m.

                For a path through space of uniform information density, I grows linearly with l and
                I exp(-lambda l) is largest at l = 1/lambda: lambda sets the path length the reward deems worth
                travelling for information (0.2 /m: 5 m, a room-to-room move indoors). Locally, one more metre
                must bring lambda (here 20 %) more information to leave C unchanged. The paper (after
                Gonzalez-Banos and Latombe 2002) gives no value. */
            double lambda{0.2};
            /** \brief Delta s: the robot scans every scanSpacing metres of arc length along the path [m], > 0. The
                last scan is at the path's end whatever its distance to the previous one. */
            double scanSpacing{0.5};
            /** \brief Whether the robot also scans at the path's first state. Off by default: the robot is there and
                the map already holds that scan. */
            bool scanAtStart{false};
            /** \brief The sensor: beams, field of view [rad], range [m]. rays.yaw is the sensor's mounting yaw relative
                to the direction of travel [rad]; a full-circle sensor keeps its beam pattern fixed in the world frame
                (at yaw rays.yaw), since turning it only moves the discretised beams. */
            GainRays rays;
            /** \brief Count a cell whose expected entropy reduction is negative as 0 (default). Near the clamping
                bounds of the sensor model (a well-known free or occupied cell), one more observation can raise the
                expected entropy; without the clamp, looking at known space would *lower* I, and a path with I < 0
                would be rewarded for being long. With false, a single scan gives exactly
                OccupancyGrid::informationGain(). */
            bool clampNegativeGain{true};
            /** \brief Fast evaluation: sensor positions are snapped to a lattice of latticeCells x latticeCells cells
                (at most a lattice cell's half diagonal away), whose scans are cached [cells], >= 1. */
            int latticeCells{2};
            /** \brief Fast evaluation: beams of a cached scan; 0 means rays.beams. */
            int fastBeams{0};
            /** \brief Fast evaluation with a field of view below 2 pi: number of sensor headings cached per lattice
                position (the heading is snapped to the nearest), >= 1. */
            int headingBins{16};
            /** \brief Fast evaluation: memory cap of the visibility cache [bytes]; when a new scan would exceed it, the
                cache is emptied first. */
            std::size_t maxCacheBytes{std::size_t{256} << 20};

            /** \brief Check every field. @throw InvalidArgument naming the field and its value. */
            void validate() const;
        };

        /** \brief The reward of one path and its parts. */
        struct PathEvaluation
        {
            /** \brief I(P, t): information gathered by the scans along the path [bits], >= 0 with clamped gains. */
            double information{0.0};
            /** \brief l(P): length of the path's centre line in the plane [m]. */
            double length{0.0};
            /** \brief C(P) = -I exp(-lambda l) [bits]; lower is better. */
            double reward{0.0};
            /** \brief Number of scans taken along the path. */
            std::size_t scans{0};
        };

        /** \brief Counters of the fast evaluation's visibility cache. */
        struct VisibilityCacheStatistics
        {
            /** \brief Scans in the cache now. */
            std::size_t cachedScans{0};
            /** \brief Memory of the cached scans [bytes]. */
            std::size_t bytes{0};
            /** \brief Look-ups answered from the cache. */
            std::size_t hits{0};
            /** \brief Look-ups that cast a new scan. */
            std::size_t misses{0};
            /** \brief Times the cache was emptied because of maxCacheBytes. */
            std::size_t evictions{0};
        };

        OMPL_CLASS_FORWARD(PathReward);
        /** \brief A shared pointer to a PathReward that is not modified (its evaluations are const). */
        using PathRewardConstPtr = std::shared_ptr<const PathReward>;

        /** \brief The path reward of the paper's Sec. IV-C: C(P) = -I(P, t) exp(-lambda l(P)), on a snapshot of an
            occupancy grid.

            @par Short description
            The robot scans every Delta s metres along P (scanPoses()). Each scan casts the sensor's rays on the
            map as OccupancyGrid::informationGain() does: a ray passes Free and Unknown cells and ends at the first
            Occupied cell, which it still observes; the information of a cell is its expected entropy reduction
            under one observation, H(p) - p H(p_hit) - (1 - p) H(p_miss) [bits] (cellGain()). I is
            time-dependent: a cell revealed by an earlier scan of the same path is not counted again, so I(P) is
            the summed gain of the union of the cells the scans reach. The map is not updated between scans
            (unknown cells stay transparent).

            The constructor computes the per-cell gain table and the opacity of every cell once, O(cells): build
            one PathReward per optimisation call, on the map of that moment.

            @par Exact and fast evaluation
            Evaluation::Exact casts every scan from its position: O(scans x beams x range / resolution).
            Evaluation::Fast snaps each sensor position to a lattice of latticeCells x latticeCells cells (and the
            heading to headingBins bins when the field of view is not a full circle) and caches, per lattice
            position, the cells its scan reaches, as 8 x 8-cell blocks with a 64-bit mask of the reached cells and
            the mask's summed gain. A path's union is then a mask union per block: once the lattice positions near
            the path are cached, no ray is cast, and the union is exact at the cell level. A cached scan is cast
            from a cell centre, so its rays are precomputed once per heading as the cell offsets each beam crosses
            (the same cells as traverseSegment() from that centre) and replayed until the first occupied cell.
            The differences from Exact are the snapped sensor position (at most about a lattice cell's half
            diagonal, 0.07 m with the defaults at 0.05 m/cell: the free cell of the lattice cell nearest its
            centre) and fastBeams. Measured on map1 after three scans (unit test FastAgreesWithExact, 60 random
            paths): |I_fast - I_exact| / I_exact has median 0.6 %, 90th percentile 2 %, maximum 3.5 %, Kendall's
            tau between the two rankings by C 0.993; about 100 us per path with a warm cache against 2.5-3 ms
            exact (a cache fill costs about 0.2 ms, 8 m range, 360 beams).

            Not thread-safe: evaluations share scratch memory and the cache (const methods included). */
        class PathReward
        {
        public:
            /** \brief A reward on a snapshot of \a grid (its gains and occupied cells; the grid is not referenced
                afterwards). @throw InvalidArgument when \a options is invalid (PathRewardOptions::validate()). */
            explicit PathReward(const OccupancyGrid &grid, const PathRewardOptions &options = PathRewardOptions());

            /** \brief The options. */
            const PathRewardOptions &options() const
            {
                return options_;
            }

            /** \brief Placement of the map. */
            const GridGeometry &geometry() const
            {
                return geometry_;
            }

            /** \brief Expected entropy reduction of one observation of \a cell [bits] (0 when negative with
                clampNegativeGain); 0 outside the grid. */
            double cellGain(const Index &cell) const;

            /** \brief True when \a cell stops rays (Occupied in the snapshot); false outside the grid. */
            bool isOpaque(const Index &cell) const;

            /** \brief Evaluate a path given by its via-points [m] (the centre line is linear between them).
                An empty path has I = 0, l = 0 and C = 0. */
            PathEvaluation evaluate(const std::vector<Position> &path, Evaluation mode = Evaluation::Exact) const;

            /** \brief evaluate() of an OMPL path's positions. @throw InvalidArgument when the path's space is not
                planar (RealVectorStateSpace of dimension >= 2 or SE2StateSpace). */
            PathEvaluation evaluate(const ompl::geometric::PathGeometric &path,
                                    Evaluation mode = Evaluation::Exact) const;

            /** \brief C = -information exp(-lambda length) for I [bits] and l [m]. */
            double reward(double information, double length) const;

            /** \brief Length of the polyline through \a path [m]. */
            static double pathLength(const std::vector<Position> &path);

            /** \brief The sensor poses of the scans along \a path, in order: one every scanSpacing metres of arc
                length (plus the start when scanAtStart), and always one at the end. The yaw is the direction of
                travel plus rays.yaw (a scan at a via-point takes the segment it ends) [m, rad]. */
            std::vector<Pose2D> scanPoses(const std::vector<Position> &path) const;

            /** \brief Information of one scan from \a position [m] with sensor yaw \a yaw [rad] (the world-frame
                direction of the field of view's centre), on its own [bits]; 0 outside the grid. With
                Evaluation::Exact and clampNegativeGain false this equals OccupancyGrid::informationGain() with
                rays.yaw = yaw. With Evaluation::Fast the value of the cached lattice scan, O(1) once cached. */
            double scanInformation(const Position &position, double yaw = 0.0,
                                   Evaluation mode = Evaluation::Exact) const;

            /** \brief Novelty of a step: the information of the fast (cached) scan at \a position that the fast scan at
                \a previous does not reveal [bits], with both sensor yaws \a yaw; 0 when \a position is outside the
                grid or both snap to the same lattice position, the whole scan when \a previous is outside.

                Summed over consecutive scans of a path that does not turn back, it approximates I(P, t) (the
                union), where the sum of the scans' own information counts their overlap several times. Cells that
                one scan's beams pass between and the next one's hit count as new, as in the exact union; so it is
                faithful when the beams of the cached scans are about a cell apart at maximum range
                (beams ~ 2 pi maxRange / resolution) and overestimates with sparser beams (twice, measured with
                120 beams at 3.5 m). */
            double scanNovelty(const Position &position, const Position &previous, double yaw = 0.0) const;

            /** \brief Index of the fast evaluation's lattice cell containing \a position, or -1 outside the grid. */
            std::int64_t latticeIndex(const Position &position) const;

            /** \brief Number of lattice cells (indices of latticeIndex() are below it). */
            std::size_t latticeCellCount() const
            {
                return static_cast<std::size_t>(latticeX_) * static_cast<std::size_t>(latticeY_);
            }

            /** \brief Centre of lattice cell \a index [m] (the geometric centre, not the snapped sensor position). */
            Position latticeCenter(std::int64_t index) const;

            /** \brief Spacing of the fast evaluation's sensor lattice [m]. */
            double latticeSpacing() const
            {
                return static_cast<double>(options_.latticeCells) * geometry_.resolution;
            }

            /** \brief Counters of the visibility cache. */
            VisibilityCacheStatistics cacheStatistics() const;

            /** \brief Empty the visibility cache (the counters stay). */
            void clearCache() const;

        private:
            struct CachedScan
            {
                std::size_t offset{0};
                std::size_t count{0};
            };

            /** \brief Cache key of a sensor pose, or -1 outside the grid. */
            std::int64_t cacheKey(const Position &position, double yaw) const;
            /** \brief The cell a cached scan of \a key is cast from. */
            Index keyCell(std::int64_t key) const;
            /** \brief Offsets of the cells each beam of a scan from a cell centre crosses, per heading bin. */
            struct ScanTemplate
            {
                std::vector<std::int16_t> dx, dy;
                std::vector<std::uint32_t> beamStart;
            };
            const ScanTemplate &scanTemplate(int bin) const;
            /** \brief The cached scan of a key, cast when missing (by value: a later fill may move the pools). */
            CachedScan cachedScan(std::int64_t key) const;
            /** \brief Cast the scan of a cache key into block masks (fills castTouched_ / castMask_ / castSum_) and
                return its gain. */
            double castBlocks(std::int64_t key) const;
            /** \brief Summed gain of the cells of block \a block whose bits are set in \a bits. */
            double maskGain(std::size_t block, std::uint64_t bits) const;
            double exactInformation(const std::vector<Pose2D> &poses) const;
            double fastInformation(const std::vector<Pose2D> &poses) const;
            std::uint32_t nextStamp(std::vector<std::uint32_t> &stamps, std::uint32_t &value) const;

            PathRewardOptions options_;
            GridGeometry geometry_;
            bool fullCircle_{true};
            std::vector<double> gain_;
            std::vector<std::uint8_t> opaque_;

            // Exact evaluation: per-cell stamp of the last evaluation that counted the cell.
            mutable std::vector<std::uint32_t> cellStamp_;
            mutable std::uint32_t cellStampValue_{0};

            // Blocks of 8 x 8 cells.
            int blocksX_{0}, blocksY_{0};
            // Fast evaluation: union of the masks per block, valid where blockStamp_ holds the evaluation's stamp.
            mutable std::vector<std::uint32_t> blockStamp_;
            mutable std::uint32_t blockStampValue_{0};
            mutable std::vector<std::uint64_t> blockUnion_;
            // Scratch of castBlocks().
            mutable std::vector<std::uint32_t> castStamp_;
            mutable std::uint32_t castStampValue_{0};
            mutable std::vector<std::uint64_t> castMask_;
            mutable std::vector<double> castSum_;
            mutable std::vector<std::uint32_t> castTouched_;

            // The cache: slot per key (index into scans_ or -1), scans as ranges of the entry pools.
            int latticeX_{0}, latticeY_{0}, bins_{1};
            mutable std::vector<std::int32_t> slot_;
            mutable std::vector<CachedScan> scans_;
            mutable std::vector<std::uint32_t> entryBlock_;
            mutable std::vector<std::uint64_t> entryMask_;
            mutable std::vector<float> entrySum_;
            // Single-scan information per key (NaN: not computed), kept across cache evictions.
            mutable std::vector<float> keyInformation_;
            mutable std::vector<ScanTemplate> templates_;
            mutable VisibilityCacheStatistics stats_;
        };

        /** \brief Why a candidate path was rejected by PathConstraints::check(). */
        enum class PathViolation : std::uint8_t
        {
            None,     ///< the path satisfies every constraint
            Length,   ///< longer than the length bound
            Turning,  ///< a turning angle at an interior via-point exceeds the limit
            State,    ///< an interior via-point is invalid or outside the space's bounds
            Motion    ///< a segment fails the motion validator
        };

        /** \brief The constraints F(P, l(P_hat)) >= 0 of the paper's Sec. IV-C, for paths with the via-point count,
            start and goal of one input path: collision-free through the SpaceInformation (every interior via-point
            isValid() and inside the bounds, every segment checkMotion()), a turning angle of at most
            maxTurningAngle at every interior via-point (the angle between the incoming and outgoing directions,
            [rad]: 0 straight on, pi a U-turn; the robot's motion limit, e.g. for a car-like base; pi disables it),
            and l(P) <= lengthBound [m]. Cheap checks first. Not thread-safe (scratch states). */
        class PathConstraints
        {
        public:
            /** \brief Constraints for variations of \a input, whose first and last states stay fixed.
                @throw InvalidArgument when the input has fewer than 2 states, its space is not planar,
                maxTurningAngle is not in [0, pi] or lengthBound is negative or not finite. */
            PathConstraints(const ompl::base::SpaceInformationPtr &si, const ompl::geometric::PathGeometric &input,
                            double maxTurningAngle, double lengthBound);
            ~PathConstraints();
            PathConstraints(const PathConstraints &) = delete;
            PathConstraints &operator=(const PathConstraints &) = delete;

            /** \brief Check a candidate: \a positions has one position per state of the input [m]; the first and the
                last are replaced by the input's. */
            PathViolation check(const std::vector<Position> &positions) const;

            /** \brief The candidate as an OMPL path: the input's start and goal states, interior states at
                \a positions (SE2: yaw along the outgoing segment). */
            ompl::geometric::PathGeometric toPath(const std::vector<Position> &positions) const;

            /** \brief Largest turning angle at the interior via-points of \a positions [rad] (0 for fewer than 3
                points; zero-length segments are skipped). */
            static double maxTurningAngle(const std::vector<Position> &positions);

            /** \brief The positions of the input path [m]. */
            const std::vector<Position> &inputPositions() const
            {
                return input_;
            }
            /** \brief The length bound [m]. */
            double lengthBound() const
            {
                return lengthBound_;
            }
            /** \brief The turning limit [rad]. */
            double turningLimit() const
            {
                return maxTurn_;
            }

        private:
            void writeStates(const std::vector<Position> &positions) const;

            ompl::base::SpaceInformationPtr si_;
            std::vector<Position> input_;
            double maxTurn_;
            double lengthBound_;
            // Scratch states: the input's start and goal, interior states written per check.
            std::vector<ompl::base::State *> states_;
        };

        /** \brief Called by the optimizers for every accepted candidate (one that satisfies PathConstraints), with its
            via-points [m] and its reward in the optimizer's evaluation mode [bits]: for tests, logging and figures. */
        using CandidateObserver = std::function<void(const std::vector<Position> &positions, double reward)>;

        /** \brief What one run of a path optimizer (CEMPathOptimizer, NLoptPathOptimizer) did. Rewards are exact
            (Evaluation::Exact) values of C [bits]; lower is better. */
        struct PathOptimizationResult
        {
            /** \brief Iterations run (CEM: sampling rounds; NLopt: objective evaluations). */
            unsigned int iterations{0};
            /** \brief Exact reward of the best path so far after each iteration, non-increasing; starts at or below
                input.reward. */
            std::vector<double> bestRewardPerIteration;
            /** \brief Wall-clock time of the call [s]. */
            double time{0.0};
            /** \brief Candidates that satisfied every constraint (and were evaluated). */
            std::size_t samplesAccepted{0};
            /** \brief Candidates rejected by a constraint. */
            std::size_t samplesRejected{0};
            /** \brief Rejections by kind: length bound, turning limit, invalid via-point, invalid motion. */
            std::size_t rejectedLength{0}, rejectedTurning{0}, rejectedState{0}, rejectedMotion{0};
            /** \brief The optimizer's own convergence test was met (not the iteration limit or the termination
                condition). */
            bool converged{false};
            /** \brief The termination condition stopped the run. */
            bool terminated{false};
            /** \brief The path was replaced by a better one (otherwise it is returned unchanged). */
            bool improved{false};
            /** \brief The length bound l(P_hat) [m]. */
            double lengthBound{0.0};
            /** \brief Exact evaluation of the input path. */
            PathEvaluation input;
            /** \brief Exact evaluation of the returned path (== input when not improved). */
            PathEvaluation output;
        };

        /** \brief A copy of \a path with states interpolated (by the state space) so that no segment is longer than
            \a maxSegmentLength in the plane [m], evenly within each segment; 0 copies it unchanged. The optimizers'
            maxSegmentLength option: more via-points, more freedom. @throw InvalidArgument when maxSegmentLength is
            negative or not finite, or the path's space is not planar. */
        ompl::geometric::PathGeometric subdividePath(const ompl::geometric::PathGeometric &path,
                                                     double maxSegmentLength);
    }  // namespace optimization
}  // namespace srm

#endif
