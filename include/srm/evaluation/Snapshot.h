/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_SNAPSHOT_H
#define SRM_EVALUATION_SNAPSHOT_H

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "srm/DistanceField.h"
#include "srm/LaserScan.h"
#include "srm/MapIO.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/Types.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/World.h"

namespace srm::evaluation
{
    /** \brief The state of an exploration at one moment, as saveSnapshot() writes it: what the robot has mapped, its
        road map and where it stands. */
    struct ExplorationSnapshot
    {
        /** \brief The partial occupancy grid M_o. */
        OccupancyGrid grid;
        /** \brief The road map G. */
        RoadMap roadMap;
        /** \brief The robot's pose [m, rad]. */
        Pose2D pose;
        /** \brief Name of the ground-truth map (World::name()); may be empty. */
        std::string mapName;
        /** \brief Fraction of the tour's poses scanned, in [0, 1]. */
        double tourFraction{0.0};
        /** \brief Number of scans integrated. */
        std::size_t stepsDone{0};
        /** \brief The poses scanned so far, in order [m, rad] (may be empty). */
        std::vector<Pose2D> trajectory;
    };

    /** \brief The partial map as a map_server map: trinary data by the grid's cell states (0 Free, 100 Occupied,
        -1 Unknown), the grid's geometry, default metadata (trinary mode, thresholds 0.65 / 0.196, no image name).
        OccupancyGrid::fromMap() turns it back into a grid with the same states. */
    MapFile toMapFile(const OccupancyGrid &grid);

    /** \brief Write a snapshot into the folder \a dir:
        - `grid.yaml` + `grid.pgm`: toMapFile() of the grid (saveMap());
        - `roadmap.txt`: RoadMap::save();
        - `snapshot.yaml`: format (`srm-snapshot`), version (1), map_name, tour_fraction, steps_done, pose [x, y, yaw],
          the two file names (`files: {grid, road_map}`), the grid's sensor_model and the trajectory
          ([[x, y, yaw], ...]), numbers with 17 significant digits.

        Everything is written into a fresh hidden temporary folder next to \a dir (snapshot.yaml last), which then
        takes the place of \a dir in one rename, or in one atomic exchange (renameat2(RENAME_EXCHANGE)) when \a dir
        holds an older snapshot, which is then removed; so \a dir never holds a half-written snapshot. (On a file
        system without the exchange, the old snapshot is moved aside first: \a dir is briefly missing, never
        partial.) On failure the temporary folder is removed. The parent folder is created when missing. An existing
        \a dir is replaced only when it is an empty folder or holds a snapshot.yaml.
        @throw InvalidArgument when the pose or the fraction is not finite or the fraction is outside [0, 1].
        @throw FileError naming the file when something cannot be written, or \a dir exists and is not a snapshot
        folder. */
    void saveSnapshot(const std::string &dir, const ExplorationSnapshot &snapshot);

    /** \brief Read a snapshot written by saveSnapshot().

        The grid comes back through OccupancyGrid::fromMap() with the saved sensor model: cell states and geometry
        are those saved, but the exact log-odds are lost (a map_server image holds states only): Free cells get the
        lower clamping bound, Occupied ones the upper, Unknown ones 0.5, so entropy and probabilities differ from the
        saved grid's. The road map, pose, name, fraction and trajectory come back exactly.
        @throw FileError naming the file, the field and the offending value: missing folder or file, malformed YAML,
        a missing or ill-typed field, an unknown format or version, a fraction outside [0, 1], a non-finite number,
        a file name that is not a plain name inside the folder, an invalid sensor model, and the errors of loadMap()
        and RoadMap::load() for the two data files. */
    ExplorationSnapshot loadSnapshot(const std::string &dir);

    /** \brief Settings of a TourRecorder. */
    struct TourRecorderOptions
    {
        /** \brief The simulated laser. */
        LaserConfig laser;
        /** \brief Seed of the laser noise; the road map's sampler uses a seed derived from it. */
        std::uint_fast32_t seed{1};
        /** \brief Sensor model of the occupancy grid. */
        SensorModel sensorModel;
        /** \brief Truncation of the distance field of the partial map's Occupied cells [m], >= robotRadius. */
        double fieldTruncation{1.0};
        /** \brief Robot radius of the road map's segment checker [m] (makeGridSegmentChecker()). */
        double robotRadius{0.2};
        /** \brief Safety margin added to robotRadius when the road map grows [m], >= 0. Range noise later thickens
            walls by about a cell, which invalidates vertices placed at the ends of beams that were exactly
            robotRadius clear when they were added; a margin of 0.1 m keeps most of them valid. */
        double growthMargin{0.0};
        /** \brief Parameters of the road-map growth (Alg. 1). */
        RoadMapParams roadMap;
    };

    /** \brief Replays a ScriptedTour as an exploration would see it, step by step.

        @par Short description
        Step k takes the k-th pose of the tour and
        1. scans the ground truth with a Laser (noise seeded by TourRecorderOptions::seed);
        2. integrates the scan into the partial OccupancyGrid (OccupancyGrid::integrateScan());
        3. brings the DistanceField of the grid's Occupied cells (truncated at fieldTruncation) up to date on the
           ScanUpdate's obstacle box (DistanceField::update());
        4. grows the RoadMap by Alg. 1 (RoadMap::grow()) with makeGridSegmentChecker() on the partial map, which
           treats Unknown cells as free, and EdgeValidity::Unchecked for the new edges (queries validate them
           lazily); the uniform numbers come from an ompl::RNG seeded from the same seed.

        Equal tours, worlds, options and seeds give identical grids, fields and road maps.

        The recorder keeps a reference to the world (which must outlive it) and a copy of the tour. Move-only: the
        segment checker refers to the grid and field, which live on the heap and keep their addresses. */
    class TourRecorder
    {
    public:
        /** \brief A recorder at the start of \a tour in \a world (no scan taken yet).
            @throw InvalidArgument when the tour has no pose or one outside the world's grid, the laser config or sensor
           model is invalid, the road map parameters are invalid, or fieldTruncation is below robotRadius or robotRadius
           is negative. */
        TourRecorder(const World &world, const ScriptedTour &tour,
                     const TourRecorderOptions &options = TourRecorderOptions());
        ~TourRecorder();
        TourRecorder(TourRecorder &&) noexcept;
        TourRecorder &operator=(TourRecorder &&) = delete;
        TourRecorder(const TourRecorder &) = delete;
        TourRecorder &operator=(const TourRecorder &) = delete;

        /** \brief Scan from the next pose and update grid, field and road map.
            \return false (and nothing happens) when the whole tour has been replayed. */
        bool step();

        /** \brief Step until ScriptedTour::poseCountAt(\a fraction) poses have been scanned (never backwards).
            \return the number of steps taken by this call. @throw InvalidArgument when \a fraction is not in
            [0, 1]. */
        std::size_t runTo(double fraction);

        /** \brief True when every pose of the tour has been scanned. */
        bool done() const;

        /** \brief Number of poses scanned so far. */
        std::size_t stepsDone() const;

        /** \brief stepsDone() / number of poses of the tour. */
        double fraction() const;

        /** \brief Pose of the last scan; the tour's first pose before any step [m, rad]. */
        const Pose2D &pose() const;

        /** \brief The partial occupancy grid. */
        const OccupancyGrid &grid() const;

        /** \brief The distance field of the grid's Occupied cells. */
        const DistanceField &field() const;

        /** \brief The road map. */
        const RoadMap &roadMap() const;

        /** \brief The road map, e.g. for queries that repair it; growth continues on it. */
        RoadMap &roadMap();

        /** \brief The segment checker the growth uses (partial map, Unknown free); valid while the recorder lives. */
        const SegmentChecker &segmentChecker() const;

        /** \brief The tour replayed. */
        const ScriptedTour &tour() const;

        /** \brief The last scan taken (empty ranges before the first step). */
        const LaserScan &lastScan() const;

        /** \brief What integrating the last scan changed (OccupancyGrid::integrateScan()'s ScanUpdate: its changed
            cells can be passed to a frontier detector's notifyChanged()); empty before the first step. */
        const ScanUpdate &lastUpdate() const;

        /** \brief Counters of every growth step so far, summed (rootAdded: the root has been added). */
        const GrowthStats &growthTotals() const;

        /** \brief The current state as a snapshot: copies of grid and road map, pose(), the world's name,
            fraction(), stepsDone() and the poses scanned so far. */
        ExplorationSnapshot snapshot() const;

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };
}  // namespace srm::evaluation

#endif
