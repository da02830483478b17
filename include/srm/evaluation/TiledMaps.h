/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_TILED_MAPS_H
#define SRM_EVALUATION_TILED_MAPS_H

#include <string>

#include "srm/evaluation/MapSpec.h"

namespace srm::evaluation
{
    /** \brief Settings of tileMap(). */
    struct TilingOptions
    {
        /** \brief Tiles along x, >= 1. */
        int columns{2};
        /** \brief Tiles along y, >= 1. */
        int rows{2};
        /** \brief Width of the corridors joining neighbouring tiles [m], > 0 (rounded up to whole cells). */
        double corridorWidth{1.5};
        /** \brief Unknown band between neighbouring tiles [m], >= 0 (rounded up to whole cells); the corridors
            cross it. */
        double gap{1.0};

        /** \brief Check the ranges above. \throw InvalidArgument naming the field and its value. */
        void validate() const;
    };

    /** \brief Larger maps with the structure of a test map: \a tile repeated columns x rows times (copies of its
        cells and labels), every pair of neighbouring tiles joined by a straight corridor.

        @par Short description
        Tile (i, j) is the tile's grid shifted by i (width + gap) cells along x and j (height + gap) along y; the
        cells between tiles are Unknown. The corridor between tiles (i, j) and (i + 1, j) is a band of
        corridorWidth rows: the band (of the rows where the tile has Free cells) for which the cells between the
        last Free cell of a row in the left tile and the first Free cell of the same row in the right tile are
        fewest; those cells become Free (the tile's outer walls get a door there). Vertical corridors likewise
        with columns. The Unknown cells around a corridor (8-neighbours) become walls. Labels: region r of tile t
        (t = j columns + i) becomes region t * maxId + r (maxId: the largest id of the tile), named "t<i>,<j>/"
        plus its name; each corridor is a Connection region with the next id. The start is tile (0, 0)'s.
        The result is deterministic. Its footprintArea is the tiles' plus the corridors' cells.
        \throw InvalidArgument when the options are invalid, the tile has no Free cell, or the result would exceed
        1e8 cells or 65535 region ids. */
    RenderedMap tileMap(const RenderedMap &tile, const TilingOptions &options = TilingOptions());

    /** \brief True when \a name has the form "tiled:<embedded map>:<columns>x<rows>" (e.g. "tiled:map3:4x4"),
        with an embedded map (isEmbeddedMap()) and 1 <= columns, rows <= 64. */
    bool isTiledMapName(const std::string &name);

    /** \brief The tiled map a name as isTiledMapName() describes: the embedded map rendered at \a resolution,
        tiled with the default corridors and gaps; its name is \a name.
        \throw InvalidArgument when \a name is not such a name, or as renderEmbeddedMap() and tileMap(). */
    RenderedMap renderTiledMap(const std::string &name, double resolution = 0.05);
}  // namespace srm::evaluation

#endif
