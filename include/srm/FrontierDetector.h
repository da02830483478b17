/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_FRONTIER_DETECTOR_H
#define SRM_FRONTIER_DETECTOR_H

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/Types.h"

namespace srm
{
    class OccupancyGrid;
    class RoadMap;

    /** \brief The frontier detectors behind the FrontierDetector interface (createFrontierDetector()). */
    enum class FrontierMethod : std::uint8_t
    {
        Srm = 0,          ///< SrmFrontierDetector with pruning (Alg. 2)
        SrmUnpruned = 1,  ///< SrmFrontierDetector checking every vertex at every call
        Wavefront = 2,    ///< WavefrontFrontierDetector (WFD, Keidar & Kaminka 2014)
        Naive = 3         ///< NaiveFrontierDetector (every cell of the grid)
    };

    /** \brief How the pruned SRM detector learns that the map changed (to update the views it keeps and re-open
        closed vertices, see SrmFrontierDetector). */
    enum class ReopenPolicy : std::uint8_t
    {
        /** detect() compares the grid's cell states with its own copy from the previous call (one byte per cell,
            64 cells at a time: O(cells) with a small constant); nothing is asked of the caller. */
        TrackGrid = 0,
        /** Only the boxes passed to notifyChanged() since the previous call count as changed: O(changes). Report
            every cell whose state changed, those that turned Occupied included (OccupancyGrid::integrateScan()'s
            ScanUpdate::changedCells are exactly these): a change that is not reported is not seen, neither by the
            views of the open vertices (their gains) nor by the closed ones (re-opening). */
        Notified = 1,
        /** A closed vertex stays closed for good, as Alg. 2 is written, and no views are kept: every open vertex
            casts all its rays at every call. A frontier that later appears in the scope of a closed vertex is found
            only if an open vertex sees it. */
        Never = 2
    };

    /** \brief Settings of the frontier detectors (the SRM-only ones are marked). */
    struct FrontierOptions
    {
        /** \brief Clusters with fewer cells are not reported and give no information gain [cells], >= 1. */
        std::size_t minClusterSize{10};
        /** \brief Which neighbours of a Free cell make it a frontier cell when Unknown
            (OccupancyGrid::isFrontier(); Four by default: diagonal neighbours alone make no frontier). */
        Connectivity frontierConnectivity{Connectivity::Four};
        /** \brief Neighbourhood over which a cluster grows from frontier cell to frontier cell (Eight by default,
            so that a frontier running diagonally, a staircase of cells, is one cluster). */
        Connectivity clusterConnectivity{Connectivity::Eight};
        /** \brief SRM: radius of the ray casting around a vertex [m], > 0 and finite (default: the sensor range
            of LaserScan / GainRays, 8 m). */
        double scopeRadius{8.0};
        /** \brief SRM: number of rays around a vertex, >= 0; 0 = automatic, ceil(2 pi scopeRadius / resolution),
            which spaces neighbouring rays at most one cell apart at the scope's rim, so that every cell inside
            the scope with a free line of sight is crossed by a ray (see SrmFrontierDetector). */
        int rays{0};
        /** \brief SRM: close the vertices that see no cell of a reported cluster and, with TrackGrid or Notified,
            keep what each vertex sees between calls, casting again only the rays a change may affect (Alg. 2, see
            SrmFrontierDetector). false: every ray of every vertex is cast at every call and the open flags are
            neither read nor written. */
        bool pruning{true};
        /** \brief SRM with pruning: how map changes re-open closed vertices. */
        ReopenPolicy reopen{ReopenPolicy::TrackGrid};

        /** \brief Check the ranges above. \throw InvalidArgument naming the field and its value. */
        void validate() const;
    };

    /** \brief One frontier cluster: a connected set (FrontierOptions::clusterConnectivity) of frontier cells,
        always whole (every frontier cell connected to one of its cells belongs to it). */
    struct FrontierCluster
    {
        /** \brief Its cells, in the order the flood fill reached them. */
        std::vector<Index> cells;
        /** \brief Mean of the cell centres [m] (it may lie in a non-frontier cell). */
        Position centroid{0.0, 0.0};
        /** \brief SRM: ids of the vertices whose rays reach one of its cells, ascending. Empty for the baselines,
            which do not use the road map. */
        std::vector<std::size_t> vertices;

        /** \brief Number of cells [cells]. */
        std::size_t size() const
        {
            return cells.size();
        }
    };

    /** \brief Counters of one detect() call. */
    struct FrontierStats
    {
        /** \brief Cell visits: ray steps (SRM, re-checks included), grid-scan steps (naive), cells taken from a
            search queue (WFD) and neighbour reads of the flood fills and searches, each counted every time (the
            neighbour reads inside the frontier test itself are not counted); SRM with pruning and TrackGrid or
            Notified also counts the cells of its frontier-cell map tested again and read by the scope test. */
        std::size_t cellsVisited{0};
        /** \brief SRM: vertices with rays cast by this call: all their rays (unpruned, Never, a vertex seen for the
            first time, a closed vertex about to be re-opened) or only those a change may affect (a kept view). With
            pruning, TrackGrid or Notified, the vertices closed by the scope test are not counted: no ray is cast. */
        std::size_t verticesChecked{0};
        /** \brief SRM with pruning: vertices closed by this call (open before, seeing no reported cluster now). */
        std::size_t verticesClosed{0};
        /** \brief SRM with pruning: closed vertices re-opened by this call: they see a reported cluster again (or
            the detector saw this grid for the first time, or a vertex closed by someone else had a change within
            its reach). */
        std::size_t verticesReopened{0};
        /** \brief SRM with pruning: the vertices of verticesChecked that were closed at the start of the call. */
        std::size_t verticesRechecked{0};
        /** \brief SRM with pruning and ReopenPolicy::TrackGrid: cells found to have become Free or Unknown since
            the previous call (those that became Occupied are tracked too, but not counted here). */
        std::size_t changedCells{0};
        /** \brief Frontier cells found, including those of clusters below the minimum size [cells]. SRM: the cells
            of the clusters grown by this call: those its rays reach and, with pruning and TrackGrid or Notified, those
            the scope test and the re-check triggers grew (which are reported only if a vertex sees them). */
        std::size_t frontierCells{0};
        /** \brief Clusters found (as for frontierCells) but not reported, being smaller than the minimum size. */
        std::size_t clustersDiscarded{0};
        /** \brief Wall-clock time of the call [s]. */
        double time{0.0};
    };

    /** \brief Output of one detect() call. */
    struct FrontierResult
    {
        /** \brief Clusters of at least FrontierOptions::minClusterSize cells, in the order they were found. */
        std::vector<FrontierCluster> clusters;
        /** \brief SRM: information gain of each vertex (index = vertex id, size = vertexCount()), also written to
            RoadMapVertex::informationGain; see SrmFrontierDetector for the definition. Empty for the baselines. */
        std::vector<double> vertexGain;
        /** \brief Counters. */
        FrontierStats stats;

        /** \brief Total number of cells in the clusters [cells]. */
        std::size_t cellCount() const;
        /** \brief Linear indices (GridGeometry::linear) of all cluster cells, ascending: the set to compare
            detectors by (recall and precision of cells). */
        std::vector<std::size_t> linearCells(const GridGeometry &geometry) const;
    };

    /** \brief Finds the frontier clusters of an occupancy grid: connected sets of Free cells that have an Unknown
        neighbour (OccupancyGrid::isFrontier()). One interface for the SRM detector and the baselines, so that
        they can be run side by side on the same map (createFrontierDetector()).

        Detectors keep scratch memory (and the SRM one its pruning state) between calls: they are not
        thread-safe, and one detector should follow one grid and one road map. */
    class FrontierDetector
    {
    public:
        virtual ~FrontierDetector();
        FrontierDetector(const FrontierDetector &) = delete;
        FrontierDetector &operator=(const FrontierDetector &) = delete;

        /** \brief Detect the frontier clusters of \a grid.
            \param grid the occupancy grid M_o
            \param roadMap the road map G: the SRM detector casts rays around its vertices and writes their open
                   flags (with pruning) and information gains; the baselines neither read nor write it
            \param robot the robot's position [m]: the start of the WFD search; the other detectors ignore it
            \throw InvalidArgument when the detector cannot run on these inputs (see each detector). */
        virtual FrontierResult detect(const OccupancyGrid &grid, RoadMap &roadMap, const Position &robot) = 0;

        /** \brief Report that cells in the box [\a min, \a max] (cell indices, inclusive, clipped to the grid) may
            have changed state since the previous detect() call. Used by the SRM detector with
            ReopenPolicy::Notified; the other detectors ignore it. */
        virtual void notifyChanged(const Index &min, const Index &max);

        /** \brief Forget everything learned from previous calls (the SRM detector then re-opens every closed
            vertex at its next call). */
        virtual void reset();

        /** \brief Short name for tables and plots: "srm", "srm-unpruned", "wfd" or "naive". */
        virtual std::string name() const = 0;

        /** \brief The options the detector was made with. */
        const FrontierOptions &options() const
        {
            return options_;
        }

    protected:
        /** \brief \throw InvalidArgument when \a options are invalid (FrontierOptions::validate()). */
        explicit FrontierDetector(const FrontierOptions &options);

        FrontierOptions options_;
    };

    /** \brief Fast frontier detection on the road map, the paper's Alg. 2 (Sec. IV-B2).

        @par Short description
        For each open vertex v of G (every vertex when pruning is off), in id order, rays are cast around v:
        ray k (k = 0 .. N-1) runs from v's position p along the angle 2 pi k / N to p + scopeRadius (cos, sin),
        through the cells it crosses (traverseSegment(), Amanatides & Woo), and stops before the first cell that
        is not Free: an Occupied cell blocks the view, and an Unknown cell is where the view ends, since the
        cells past it have not been seen. The cells a ray passes are the cells v "sees"; a vertex outside the grid
        or in a cell that is not Free sees nothing. Every frontier cell seen seeds a flood fill over neighbouring
        frontier cells (clusterConnectivity) that grows its whole cluster, including the cells no ray reaches.
        The rays test each Free cell they pass for being a frontier cell; the classification into clusters runs at
        most once per cell and call (a per-cell stamp), and a cell already in a cluster is never filled again, so
        clusters seen from several vertices are grown once.

        N = FrontierOptions::rays, or ceil(2 pi scopeRadius / resolution) when 0: neighbouring rays are then at
        most one cell apart at the rim of the scope, so every cell within about scopeRadius - resolution of p
        that p can see through Free cells is crossed by a ray (checked by the tests on a free grid).

        @par Pruning, kept views and re-opening
        With pruning and ReopenPolicy::TrackGrid or Notified, the detector keeps, for each vertex it cast, its view: per
        ray the distance at which it leaves the last cell it visited (the stopping cell included, its reach), the
        frontier cells each ray passes (with the distance where it leaves them), their distinct set, and a watch set of
        blocks of 4 x 4 cells (the blocks its rays visited and their eight neighbouring blocks, one bit per block). What
        a ray sees depends only on the states of the cells it passes up to its stopping cell and on their neighbours
        (the frontier test). So at each call, with the changes since the previous call gathered per block (the box of
        the changed cells of each block), a vertex whose watch set meets no changed block keeps its view as it is;
        otherwise, for each changed box grown by one cell that the watch set meets, the rays that enter the box within
        their reach (angular range of the box, then a slab test per ray) are cast again from one cell before the box
        (the cells before it are unchanged and have no changed neighbour; the resumed ray follows the same line from a
        point on it), and their old frontier cells past that point are replaced. For an open vertex (which follows every
        change) such a ray stops again before the first cell past the last changed box it meets within its old reach,
        when its old cast got there: from that cell on nothing it reads changed, so its old frontier cells from there on
        and its reach are kept, and the work is the cells around the changes, not the rest of the ray. A vertex whose
        own position is in such a box, or whose cell was not Free, is cast again in full. Then, at every call, the
        distinct frontier cells of every view are classified again (growing their clusters whole, once per call): the
        gain, the open flag (open exactly when one of them is in a reported cluster, one of at least minClusterSize
        cells) and the clusters' vertices follow, so a cluster that grew elsewhere past the minimum size re-opens the
        vertices that see it. Closed vertices skip the blocks whose changes only turned cells Occupied (such a change
        can only shorten rays and remove frontier cells, never let a vertex see more): their view is then a superset of
        what they see, and when that superset meets a reported cluster, the vertex is cast again in full before being
        re-opened.

        @par Scope test: skipping the vertices far from any frontier
        With pruning and TrackGrid or Notified, the detector also keeps a frontier-cell map: one flag per cell, tested
        again at each call for the cells of the changed boxes grown by one cell (the frontier test reads the four or
        eight neighbours), and the list of the flagged cells of each block of 16 x 16 cells; with TrackGrid, also a code
        per cell kept with it (not Free, frontier cell, other Free cell), which is what the rays read: one byte per cell
        instead of the cell and its neighbours. Before a vertex is cast (in full: seen for the first time, moved,
        re-opened, or its view about to be replaced; or in part: a change meets its watch set), the scope test looks for
        a frontier cell of a reported cluster (classifying it, which grows its cluster; with minClusterSize 1 every
        flagged cell counts) within scopeRadius of its position (the distance to the cell's square, over the blocks that
        meet the scope disc). Every cell a ray passes is within scopeRadius of the vertex, so a vertex for which the
        test fails sees no reported cluster: it is closed without casting (gain 0) and its view is dropped ("skipped").
        A skipped vertex is re-checked (the scope test again, then a full cast if it passes) only at a call where a
        reported cluster with a cell that became a frontier cell since the previous call has a block within scopeRadius
        of it (with minClusterSize 1: where such a new cell has its block within scopeRadius): a reported cluster
        without a new cell is made of cells that were frontier cells at the previous call and so lies within a cluster
        reported then, which the vertex had none of within scope. So skipping is exact, like the rest of the pruning;
        the clusters the scope test and the triggers grow are reported only when a vertex's rays reach them.

        Hence, with TrackGrid, after every call a vertex is open exactly when
        its rays reach a cell of a reported cluster, and pruning changes neither the clusters nor the gains, only the
        work (up to rounding in the resumed rays at exact cell corners). A vertex closed by anyone else (another
        detector, a loaded road map, or the caller) is re-opened on the first call and on a change within
        scopeRadius + sqrt(2) resolution of it; a vertex whose position changed is cast anew. The first call on a
        grid (or on a grid of another geometry, or after reset()) casts every vertex in full and re-opens every
        closed one. With ReopenPolicy::Never no views are kept: the open vertices are cast in full at every call and
        a closed vertex is never re-opened (the paper's rule), and there is no scope test. Use one pruned detector
        per road map: what it keeps is per vertex id (memory per cast vertex: 4 bytes per ray, 12 bytes per frontier
        cell seen per ray, one bit per block; a skipped vertex keeps none of it) and per cell (TrackGrid: one byte of
        the previous states; the frontier-cell map: one byte and four bytes of list position).

        @par Information gain
        The information gain of a vertex is the number of distinct frontier cells its rays reach that belong to
        reported clusters (at least minClusterSize cells): the frontier cells visible from the vertex within the
        scope. It is 0 for a closed vertex (it sees none, or is not looked at: closed by someone else, or Never).

        @par External documentation
        X. Wang, Z. Zhu, Y. Li, M. Q.-H. Meng, C. W. de Silva: SRM: An Efficient Framework for Autonomous
        Robotic Exploration in Indoor Environments, Sec. IV-B2 and Alg. 2. */
    class SrmFrontierDetector final : public FrontierDetector
    {
    public:
        /** \brief \throw InvalidArgument when \a options are invalid. */
        explicit SrmFrontierDetector(const FrontierOptions &options = FrontierOptions());
        ~SrmFrontierDetector() override;

        /** \brief Alg. 2 on the open vertices of \a roadMap; \a robot is not used.
            \throw InvalidArgument when the number of rays would exceed 10^7 (scope far larger than a cell). */
        FrontierResult detect(const OccupancyGrid &grid, RoadMap &roadMap, const Position &robot) override;
        void notifyChanged(const Index &min, const Index &max) override;
        void reset() override;
        std::string name() const override;

        /** \brief Number of rays N cast around a vertex on a grid of \a resolution [m/cell].
            \throw InvalidArgument when resolution is not positive and finite or N would exceed 10^7. */
        static int rayCount(const FrontierOptions &options, double resolution);

        /** \brief The cells the rays from \a position reach (the vertex's view, as detect() casts it), each once,
            in the order first reached. \throw InvalidArgument as rayCount(). */
        static std::vector<Index> scopeCells(const OccupancyGrid &grid, const Position &position,
                                             const FrontierOptions &options);

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };

    /** \brief Baseline: every cell of the grid is tested, and every frontier cell not yet in a cluster seeds a
        flood fill. Finds every cluster of the map, reachable or not. O(cells) per call. */
    class NaiveFrontierDetector final : public FrontierDetector
    {
    public:
        /** \brief \throw InvalidArgument when \a options are invalid. */
        explicit NaiveFrontierDetector(const FrontierOptions &options = FrontierOptions());
        ~NaiveFrontierDetector() override;

        /** \brief Scan the whole grid; \a roadMap and \a robot are not used. */
        FrontierResult detect(const OccupancyGrid &grid, RoadMap &roadMap, const Position &robot) override;
        std::string name() const override;

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };

    /** \brief Baseline: the Wavefront Frontier Detector (WFD) of Keidar & Kaminka.

        @par Short description
        A breadth-first search over known free space from the robot's cell (the outer BFS, marking cells
        Map-Open when queued and Map-Close when expanded); each frontier cell it takes from its queue that is
        not yet in a frontier starts an inner BFS over neighbouring frontier cells (marking Frontier-Open and
        Frontier-Close), which extracts that whole cluster. The marks are stamps, so a call costs only the cells
        it reaches: the known free space connected to the robot and the frontier cells next to it.

        Two choices where the paper leaves room: the outer BFS moves only to Free cells, 4-connected (the paper
        also enters any cell that touches free space, which lets the search leak through one-cell walls and
        diagonal gaps), and, since it then cannot go around a frontier, it expands frontier cells like other
        Free cells (the paper marks a found frontier's cells Map-Close, which ends its search there). So WFD
        reports exactly the clusters with a cell in the 4-connected Free component of the robot's cell. When
        that cell is not Free, the search starts from the Free cells of its 3 x 3 neighbourhood (none: no
        cluster).

        @par External documentation
        M. Keidar, G. A. Kaminka: Efficient frontier detection for robot exploration. The International Journal
        of Robotics Research 33(2), 215-236, 2014. DOI: 10.1177/0278364913494911 */
    class WavefrontFrontierDetector final : public FrontierDetector
    {
    public:
        /** \brief \throw InvalidArgument when \a options are invalid. */
        explicit WavefrontFrontierDetector(const FrontierOptions &options = FrontierOptions());
        ~WavefrontFrontierDetector() override;

        /** \brief WFD from \a robot; \a roadMap is not used.
            \throw InvalidArgument when \a robot is outside the grid or not finite. */
        FrontierResult detect(const OccupancyGrid &grid, RoadMap &roadMap, const Position &robot) override;
        std::string name() const override;

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };

    /** \brief Short name of a method (as FrontierDetector::name()). */
    std::string toString(FrontierMethod method);

    /** \brief A detector of \a method with \a options; Srm and SrmUnpruned override options.pruning.
        \throw InvalidArgument when \a options are invalid or \a method is unknown. */
    std::unique_ptr<FrontierDetector> createFrontierDetector(FrontierMethod method,
                                                             const FrontierOptions &options = FrontierOptions());
}  // namespace srm

#endif
