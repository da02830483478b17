/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_WORLD_H
#define SRM_EVALUATION_WORLD_H

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "srm/DistanceField.h"
#include "srm/GridGeometry.h"
#include "srm/LabelMap.h"
#include "srm/MapIO.h"
#include "srm/Types.h"

namespace srm::evaluation
{
    /** \brief The simulated ground-truth world an exploration run takes place in.

        @par Short description
        A map_server map read as solid / free space: a cell is an obstacle when the map marks it occupied
        *or unknown* (by MapFile::state()), so that the unknown outside of a real map stops the laser and
        the robot just as walls do. Everything outside the grid counts as obstacle for the robot (isObstacle(),
        discFits()). Optionally a ground-truth label layer (room / connection per cell, the stand-in for the
        paper's semantic pipeline), a name and a start pose.

        A distance field of the obstacle cells (truncated at 3 m) answers robot-radius queries: clearance()
        and discFits(). */
    class World
    {
    public:
        /** \brief A world from a map in memory.
            \param map the ground truth; data must have one value per cell of map.geometry
            \param labels an optional label layer; its geometry must equal the map's
            \param name a name for reports (load() uses the YAML's file name without extension)
            \param start an optional start pose [m, rad]
            @throw InvalidArgument when the geometry is invalid (resolution <= 0 or not finite, width or height
            < 1), map.data or labels->cells has the wrong size, the label geometry differs from the map's, or
            the start pose is not finite; the message names the values. */
        explicit World(const MapFile &map, std::optional<LabelMap> labels = {}, std::string name = {},
                       std::optional<Pose2D> start = {});

        /** \brief Load a world from a map_server YAML and, when \a labelsYaml is not empty, a label layer
            (srm::loadMap, srm::loadLabelMap). The name is the map YAML's file name without extension.
            @throw FileError when a file cannot be read (see loadMap, loadLabelMap)
            @throw InvalidArgument as the constructor (e.g. the label layer's geometry differs). */
        static World load(const std::string &mapYaml, const std::string &labelsYaml = "");

        /** \brief Name of the world (may be empty). */
        const std::string &name() const
        {
            return name_;
        }

        /** \brief Start pose, when the world defines one. */
        const std::optional<Pose2D> &start() const
        {
            return start_;
        }

        /** \brief Placement of the grid [m]. */
        const GridGeometry &geometry() const
        {
            return geometry_;
        }

        /** \brief The label layer, when the world has one. */
        const std::optional<LabelMap> &labels() const
        {
            return labels_;
        }

        /** \brief State of a cell as the map gives it; Unknown outside the grid. */
        CellState state(const Index &cell) const
        {
            return geometry_.contains(cell) ? states_[geometry_.linear(cell)] : CellState::Unknown;
        }

        /** \brief True when the cell is occupied or unknown in the map, or outside the grid. */
        bool isObstacle(const Index &cell) const
        {
            return !geometry_.contains(cell) || obstacles_[geometry_.linear(cell)] != 0;
        }

        /** \brief True when the cell containing \a position [m] is an obstacle, or \a position is outside the
            grid or not finite. */
        bool isObstacle(const Position &position) const;

        /** \brief True when the cell is inside the grid and free in the map. */
        bool isFree(const Index &cell) const
        {
            return !isObstacle(cell);
        }

        /** \brief True when the cell containing \a position [m] is inside the grid and free in the map. */
        bool isFree(const Position &position) const
        {
            return !isObstacle(position);
        }

        /** \brief Per-cell obstacle flags (1 obstacle, 0 free), row-major as GridGeometry. */
        const std::vector<std::uint8_t> &obstacleMask() const
        {
            return obstacles_;
        }

        /** \brief Region id of the label layer at \a position [m]: 0 when there is no label layer, no region
            there, or \a position is outside the grid. */
        int regionAt(const Position &position) const;

        /** \brief Place type (room / connection) of the region at \a position, or nothing when regionAt() is 0
            or the id is not in the label layer's region table. */
        std::optional<PlaceType> placeTypeAt(const Position &position) const;

        /** \brief Number of free cells. */
        std::size_t freeCellCount() const
        {
            return freeCells_;
        }

        /** \brief Area of the free cells [m^2]. */
        double freeArea() const
        {
            return static_cast<double>(freeCells_) * geometry_.cellArea();
        }

        /** \brief Area of the known (free or occupied, not unknown) cells [m^2]. */
        double knownArea() const
        {
            return static_cast<double>(knownCells_) * geometry_.cellArea();
        }

        /** \brief The distance field of the obstacle cells (truncated at 3 m; outside the grid is not a source). */
        const DistanceField &distanceField() const
        {
            return distanceField_;
        }

        /** \brief Distance from the centre of the cell containing \a position to the centre of the nearest
            obstacle cell [m], at most 3 m (the truncation of distanceField()); 0 in an obstacle cell and outside
            the grid. The grid border itself does not count (see discFits()). */
        double clearance(const Position &position) const;

        /** \brief True when a disc robot of radius \a radius [m] centred at \a center [m] fits: the disc lies
            inside the grid's rectangle and overlaps no obstacle cell (touching an obstacle cell's boundary is
            allowed). Exact for the cells' squares; the distance field settles most queries, the others check the
            cells under the disc.
            @throw InvalidArgument when \a radius is negative or not finite. */
        bool discFits(const Position &center, double radius) const;

    private:
        GridGeometry geometry_;
        std::vector<CellState> states_;
        std::vector<std::uint8_t> obstacles_;
        std::size_t freeCells_{0};
        std::size_t knownCells_{0};
        std::optional<LabelMap> labels_;
        std::string name_;
        std::optional<Pose2D> start_;
        DistanceField distanceField_;
    };

    /** \brief Whether \a map names a world loadMapArgument() can load: an embedded test map (map1..map4), a tiling
        "tiled:MAP:CxR" or a file name ending in .yaml / .yml (the file itself is read only by loadMapArgument()). */
    bool isMapArgument(const std::string &map);

    /** \brief The world a map argument names, as `srm explore`, bench_exploration and bench_frontiers take it: an
        embedded test map (renderEmbeddedMap() at \a resolution, with its label layer and start), a tiling
        (renderTiledMap()), or a ROS map_server YAML (World::load(), with \a labelsYaml as its label layer; the
        resolution is the file's). The world's name is \a map for the embedded and tiled maps.
        @throw InvalidArgument for a name that is none of these, or \a labelsYaml given with an embedded or tiled
        map (they have their own label layer); FileError as World::load(). */
    World loadMapArgument(const std::string &map, double resolution = 0.05, const std::string &labelsYaml = "");
}  // namespace srm::evaluation

#endif
