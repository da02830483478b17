/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_SEMANTIC_MAP_H
#define SRM_SEMANTIC_MAP_H

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/LabelMap.h"
#include "srm/Types.h"

namespace srm
{
    class OccupancyGrid;
    class RoadMap;
    struct FrontierCluster;

    /** \brief The semantic label of a place: its type and the id of the region (room or connection) it lies in. */
    struct PlaceLabel
    {
        /** \brief Room or connection (corridor, hall). */
        PlaceType type{PlaceType::Room};
        /** \brief Region id, >= 1. Ids are stable while the map grows as far as the labeller can make them (see
            each labeller). */
        int regionId{0};
    };

    /** \brief Source of the semantic map M_s (paper Sec. IV-A): labels places of the partially mapped world.
        One interface, two implementations: GroundTruthLabeller (the simulated world's label layer, standing in for
        the paper's RGB-D pipeline) and GeometricLabeller (from the occupancy grid alone). */
    class SemanticLabeller
    {
    public:
        virtual ~SemanticLabeller();
        SemanticLabeller(const SemanticLabeller &) = delete;
        SemanticLabeller &operator=(const SemanticLabeller &) = delete;

        /** \brief Bring the labels up to date with the partial map \a grid (called after scans; a labeller may do
            its work only every few calls, see each one). */
        virtual void update(const OccupancyGrid &grid) = 0;
        /** \brief Label of the place at \a position [m], or nothing when it has none yet (not observed free,
            a wall, outside the grid, or not segmented yet). */
        virtual std::optional<PlaceLabel> labelAt(const Position &position) const = 0;
        /** \brief Short name for reports: "ground-truth" or "geometric". */
        virtual std::string name() const = 0;

    protected:
        SemanticLabeller() = default;
    };

    /** \brief Labels from a ground-truth label layer, for places the robot has observed.
        A position gets the label of its cell in the layer when the cell is Free in the last grid passed to update()
        and the layer gives it a region (id >= 1, listed in the region table). With a misclassification rate r > 0,
        each region's type is flipped (room <-> connection) with probability r, drawn once per region from the seed
        at construction: a classifier that gets whole places wrong, as the paper's RGB-D pipeline would. */
    class GroundTruthLabeller final : public SemanticLabeller
    {
    public:
        /** \throw InvalidArgument when \a misclassificationRate is not in [0, 1] or the layer is malformed
            (cells.size() differs from its geometry's cell count). */
        explicit GroundTruthLabeller(LabelMap labels, double misclassificationRate = 0.0, std::uint_fast32_t seed = 1);
        ~GroundTruthLabeller() override;
        void update(const OccupancyGrid &grid) override;
        std::optional<PlaceLabel> labelAt(const Position &position) const override;
        std::string name() const override;

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };

    /** \brief Settings of the GeometricLabeller (the defaults are tuned on the four embedded test maps: doors 0.9 m,
        corridors 1.6 - 2.0 m, the smallest offices 2.6 m x 3.0 m). */
    struct GeometricLabellerOptions
    {
        /** \brief Re-segment at most every this many update() calls (the first call always segments), >= 1. */
        unsigned int updateEvery{5};
        /** \brief Widest opening taken for a door [m], > 0: free cells with a clearance above doorWidth / 2 are
            region seeds, so openings narrower than doorWidth separate regions. */
        double doorWidth{1.2};
        /** \brief Regions smaller than this are merged into the neighbour they share the longest border with
            [m^2], >= 0. */
        double minRegionArea{2.0};
        /** \brief A region whose width (twice the 98th percentile of its cells' clearance) is at most this is a
            connection (corridor) [m], > 0. */
        double corridorWidth{2.2};
        /** \brief A region whose elongation (major / minor extent of its cells' principal axes) is at least this is a
            connection, > 1. */
        double corridorElongation{4.0};
        /** \brief A region with at least this many neighbouring regions (each sharing a border of at least
            doorWidth / 4 with it) is a connection: a corridor or hall that rooms open onto; 0 = rule off, else >= 2. */
        unsigned int connectionDegree{4};
        /** \brief \throw InvalidArgument naming the field and its value. */
        void validate() const;
    };

    /** \brief Room or connection of each region of \a regions (one RegionInfo per id present in \a regions.cells,
        ascending, named "region_<id>"), by GeometricLabeller's shape rule on the Free cells of \a grid (see
        GeometricLabeller); Free cells without a region first join the nearest region (breadth-first growth over
        Free cells), so that regions separated by drawn lines become neighbours. For measuring: it gives a segmentation without types (a ground truth of rooms only) the
        types the labeller would give it. \throw InvalidArgument when \a options are invalid or \a regions does not
        share the grid's geometry. */
    std::vector<RegionInfo> classifyRegions(const OccupancyGrid &grid, const LabelMap &regions,
                                            const GeometricLabellerOptions &options = GeometricLabellerOptions());

    /** \brief Labels from the partial occupancy grid alone (for robots without a semantic camera): room
        segmentation at narrow openings of the known free space and room / connection classification by shape.

        @par Short description
        segment() works on the Free cells of the grid (Occupied and Unknown cells are both obstacles):
        1. clearance: the exact Euclidean distance transform (DistanceField) of the non-Free cells, cell centre to
           cell centre, truncated at max(corridorWidth, doorWidth);
        2. seeds: the 4-connected components of Free cells with clearance > doorWidth / 2 (an erosion of the free
           space by a disc of half a door: every opening narrower than doorWidth cuts it);
        3. growth: every Free cell reachable from a seed joins the seed it is nearest to along 4-connected free
           paths (a multi-source breadth-first wavefront, ties to the seed that reached it first in scan order);
           a 4-connected Free component without a seed is a region of its own when its area reaches minRegionArea
           and is left unlabelled otherwise;
        4. merging: while a region smaller than minRegionArea has a neighbour (4-connected cell pairs across the
           boundary), the smallest such region joins the neighbour it shares the most cell pairs with (ties: the
           lower index);
        5. classification (classifyRegions()): a region is a connection when its width, twice the 98th percentile
           of its cells' clearance (the diameter of the widest disc it holds, robust to the few wider cells where
           corridors meet), is at most corridorWidth, or when its elongation sqrt(l1 / l2) (l1 >= l2 the
           eigenvalues of the covariance of its cell centres: major over minor extent of a rectangle) is at least
           corridorElongation, or when it has at least connectionDegree neighbouring regions (4-connected cell pairs
           across the boundary, at least doorWidth / 4 of them per neighbour); otherwise it is a room;
        6. ids: the new regions are matched to the previous segmentation's ids by cell overlap, greedily, the
           largest overlap first (each old id used once); unmatched regions get fresh ids (the next unused id,
           wrapping below 65536).
        Cost: O(cells) plus O(regions^2) for merging; about a few ms for a 400 x 400 grid (see the accuracy test).
        Known limits: a corridor narrower than doorWidth has no seed and is shared out between the regions it
        connects; corridors and halls joined without a narrowing are one region (map4's office corridor and lobby);
        a hall that few regions open onto is a room by shape (map4's stair halls). */
    class GeometricLabeller final : public SemanticLabeller
    {
    public:
        /** \throw InvalidArgument when \a options are invalid. */
        explicit GeometricLabeller(const GeometricLabellerOptions &options = GeometricLabellerOptions());
        ~GeometricLabeller() override;
        void update(const OccupancyGrid &grid) override;
        std::optional<PlaceLabel> labelAt(const Position &position) const override;
        std::string name() const override;
        /** \brief Segment \a grid now, whatever updateEvery says. */
        void segment(const OccupancyGrid &grid);
        /** \brief The current segmentation: region id per cell (0 = none), with its region table. */
        const LabelMap &labels() const;

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };

    /** \brief The semantic map M_s: a labeller, and the labels it gives the road map's vertices and the frontier
        clusters. */
    class SemanticMap
    {
    public:
        /** \throw InvalidArgument when \a labeller is null. */
        explicit SemanticMap(std::unique_ptr<SemanticLabeller> labeller);
        ~SemanticMap();
        SemanticMap(SemanticMap &&) noexcept;
        SemanticMap &operator=(SemanticMap &&) noexcept;

        /** \brief Update the labeller from \a grid, then set every vertex's label and roomId (RoadMapVertex) from
            labelAt() of its position; vertices without a label keep theirs. */
        void update(const OccupancyGrid &grid, RoadMap &roadMap);
        /** \brief Label of a position (SemanticLabeller::labelAt()). */
        std::optional<PlaceLabel> labelAt(const Position &position) const;
        /** \brief Label of a frontier cluster: the most common label among its cells' labels (ties: the smaller
            region id), or nothing when none of its cells has one. */
        std::optional<PlaceLabel> labelOf(const FrontierCluster &cluster, const GridGeometry &geometry) const;
        /** \brief The labeller. */
        const SemanticLabeller &labeller() const;

    private:
        std::unique_ptr<SemanticLabeller> labeller_;
    };
}  // namespace srm

#endif
