/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_OCCUPANCY_GRID_H
#define SRM_OCCUPANCY_GRID_H

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/LaserScan.h"
#include "srm/Types.h"

namespace srm
{
    struct MapFile;

    /** \brief Inverse sensor model of the occupancy grid, set in probabilities as OctoMap does
        (setProbHit, setProbMiss, setClampingThresMin/Max); the grid stores log-odds.

        The defaults are OctoMap's (hit 0.7, miss 0.4, clamping 0.1192 / 0.971). A cell that was never
        observed has probability 0.5 and is Unknown; one miss takes it to 0.4 (Free), one hit to 0.7
        (Occupied), so a single observation decides a cell's state, and repeated observations lower its
        entropy down to the clamping bounds. */
    struct SensorModel
    {
        /** \brief P(occupied | beam ended in the cell), in (0.5, 1). */
        double probHit{0.7};
        /** \brief P(occupied | beam passed through the cell), in (0, 0.5). */
        double probMiss{0.4};
        /** \brief Lower clamping bound of the cell probability, in (0, probMiss]. */
        double clampingMin{0.1192};
        /** \brief Upper clamping bound of the cell probability, in [probHit, 1). */
        double clampingMax{0.971};
        /** \brief A cell with probability below this is Free, in (0, 0.5). */
        double freeThreshold{0.45};
        /** \brief A cell with probability above this is Occupied, in (0.5, 1). */
        double occupiedThreshold{0.55};
        /** \brief [m], >= 0: a beam that returned does not clear the cells it enters within this distance before
            its return. Range noise pushes some returns past the wall cell that a beam only clips at a grazing
            angle; without the margin that true wall cell would be cleared, and held Free. About three standard
            deviations of the range noise (the simulated laser's is 1 cm); 0 gives the plain model. */
        double missMargin{0.03};

        /** \brief Check the ranges above. \throw InvalidArgument naming the field and its value. */
        void validate() const;
    };

    /** \brief Log-odds of a probability. */
    inline double logOdds(double p)
    {
        return std::log(p / (1.0 - p));
    }
    /** \brief Probability of a log-odds value. */
    inline double probability(double logOddsValue)
    {
        return 1.0 / (1.0 + std::exp(-logOddsValue));
    }
    /** \brief Binary entropy of a cell with occupancy probability \a p [bits]; 0 at p = 0 or 1. */
    inline double binaryEntropy(double p)
    {
        if (p <= 0.0 || p >= 1.0)
            return 0.0;
        return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
    }

    /** \brief What one scan integration did. */
    struct ScanUpdate
    {
        /** \brief Cell updates applied (each cell at most once per scan). */
        std::size_t cellsUpdated{0};
        /** \brief Cells whose discrete state (free / occupied / unknown) changed. */
        std::size_t stateChanges{0};
        /** \brief Linear indices of the cells whose discrete state changed, in update order (for frontier
            detectors that re-check only what changed). */
        std::vector<std::uint32_t> changedCells;
        /** \brief Cells whose obstacle flag (state == Occupied) flipped, for the distance field. */
        std::size_t obstacleChanges{0};
        /** \brief Bounding box of the cells whose obstacle flag flipped (valid when obstacleChanges > 0). */
        Index obstacleMin{0, 0};
        Index obstacleMax{-1, -1};
    };

    /** \brief Rays cast by informationGain(): a sensor footprint at a hypothetical sensing location. */
    struct GainRays
    {
        /** \brief Number of rays, evenly spread over the field of view. */
        int beams{360};
        /** \brief Field of view centred on the heading [rad], in (0, 2 pi]. */
        double fov{2.0 * M_PI};
        /** \brief Heading of the centre of the field of view [rad]. */
        double yaw{0.0};
        /** \brief Length of each ray [m]. */
        double maxRange{8.0};
        /** \brief Count a cell whose expected entropy reduction is negative as 0. Near the clamping bounds of the
            sensor model one more observation of a well-known cell raises its expected entropy a little, so without
            the clamp a place seeing much known space scores below zero whatever unknown space it also sees. The
            exploration loop ranks targets with the clamp (as PathReward does by default). */
        bool clampNegative{false};
    };

    /** \brief The occupancy grid map M_o of the paper: log-odds per cell, updated by laser scans, with its
        entropy H(M_o) kept incrementally.

        Cell states come from SensorModel's thresholds. Every cell update adjusts the map's entropy by the
        difference of the cell's binary entropy before and after (a compensated sum), so entropy() costs
        O(1) and a scan costs O(cells it touches); recomputeEntropy() is the O(cells) check.

        Not thread-safe: informationGain() uses scratch memory of the grid. */
    class OccupancyGrid
    {
    public:
        /** \brief An all-unknown grid. \throw InvalidArgument for an empty grid, a non-positive resolution or an
            invalid sensor model. */
        explicit OccupancyGrid(const GridGeometry &geometry, const SensorModel &model = SensorModel());

        /** \brief A grid initialised from a map file: its free cells at clampingMin, occupied cells at
            clampingMax, unknown cells at 0.5. \throw InvalidArgument as the constructor. */
        static OccupancyGrid fromMap(const MapFile &map, const SensorModel &model = SensorModel());

        /** \brief Placement of the grid. */
        const GridGeometry &geometry() const
        {
            return geometry_;
        }
        /** \brief The sensor model. */
        const SensorModel &sensorModel() const
        {
            return model_;
        }

        /** \brief Log-odds of a cell; \a index must be inside the grid. */
        float logOddsAt(const Index &index) const
        {
            return logOdds_[geometry_.linear(index)];
        }
        /** \brief Occupancy probability of a cell; \a index must be inside the grid. */
        double probabilityAt(const Index &index) const
        {
            return probability(static_cast<double>(logOddsAt(index)));
        }
        /** \brief State of a cell; \a index must be inside the grid. */
        CellState state(const Index &index) const
        {
            return static_cast<CellState>(state_[geometry_.linear(index)]);
        }
        /** \brief State of a cell by linear index. */
        CellState state(std::size_t linearIndex) const
        {
            return static_cast<CellState>(state_[linearIndex]);
        }
        /** \brief State of a cell, Unknown outside the grid. */
        CellState stateOrUnknown(const Index &index) const
        {
            return geometry_.contains(index) ? state(index) : CellState::Unknown;
        }

        /** \brief Set a cell's log-odds (clamped to the model's bounds), keeping entropy and counts.
            \a index must be inside the grid. */
        void setLogOdds(const Index &index, double value);

        /** \brief Apply one observation to a cell: hit (beam ended there) or miss (beam passed through). */
        void updateCell(const Index &index, bool hit);

        /** \brief Integrate a laser scan by ray casting with traverseSegment() (Amanatides & Woo), which visits
            every cell a beam crosses. Cells along each beam get a miss, the end cell a hit unless the beam
            reached maxRange without a return. As in OctoMap, each cell is updated once per scan, and a cell
            that is hit by one beam is not also cleared by another. Parts of beams outside the grid are
            ignored. */
        ScanUpdate integrateScan(const LaserScan &scan);

        /** \brief H(M_o) = sum over cells of the binary entropy [bits], maintained incrementally. */
        double entropy() const
        {
            return entropySum_ + entropyCompensation_;
        }

        /** \brief H(M_o) computed from scratch over all cells [bits] (for checks). */
        double recomputeEntropy() const;

        /** \brief Number of cells in a state, maintained incrementally. */
        std::size_t count(CellState s) const
        {
            return counts_[static_cast<std::size_t>(s)];
        }

        /** \brief Expected information gain I(M_o; x) = H(M_o) - E[H(M_o | x)] of a sensing location x [bits].

            Each ray of \a rays is cast from \a x with traverseSegment(). It passes through Free and Unknown cells
            (optimistic about unknown space, as frontier-based exploration is) and ends at the first Occupied
            cell, which it still observes. Every cell it reaches is observed once: a hit with probability p (the
            cell's occupancy probability) and a miss with probability 1 - p, so the cell's expected entropy
            reduction is H(p) - p H(p_hit) - (1 - p) H(p_miss), with p_hit and p_miss the sensor model's
            posteriors. The gain is the sum over the distinct cells reached (a cell crossed by several rays
            counts once). Cost: O(beams * maxRange / resolution). \a x outside the grid gives 0. */
        double informationGain(const Position &x, const GainRays &rays = GainRays()) const;

        /** \brief True when \a index is a Free cell with at least one Unknown neighbour (4- or 8-connected,
            default 4: diagonal neighbours alone do not make a frontier, so frontiers do not leak through
            wall corners). Cells outside the grid are not Unknown neighbours: the map border is no frontier. */
        bool isFrontier(const Index &index, Connectivity connectivity = Connectivity::Four) const;

        /** \brief Number of scans integrated so far. */
        std::uint64_t scanCount() const
        {
            return scanCount_;
        }

    private:
        void applyLogOdds(std::size_t i, float value, ScanUpdate *update);
        CellState classify(float value) const;
        void addEntropy(double delta);

        GridGeometry geometry_;
        SensorModel model_;
        float hit_, miss_, clampMin_, clampMax_, freeThreshold_, occupiedThreshold_;
        std::vector<float> logOdds_;
        std::vector<std::uint8_t> state_;
        std::array<std::size_t, 3> counts_{};
        // Neumaier-compensated running sum of the per-cell entropies.
        double entropySum_{0.0};
        double entropyCompensation_{0.0};
        std::uint64_t scanCount_{0};
        // Scratch: per-cell stamp of the last scan / gain query that touched the cell.
        mutable std::vector<std::uint32_t> stamp_;
        mutable std::uint32_t stampValue_{0};
        std::vector<std::uint32_t> hitCells_;
        std::vector<std::uint32_t> missCells_;
        std::uint32_t nextStamp() const;
    };
}  // namespace srm

#endif
