/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_RENDER_H
#define SRM_EVALUATION_RENDER_H

#include <cstdint>
#include <string>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/Image.h"
#include "srm/LabelMap.h"
#include "srm/MapIO.h"
#include "srm/Types.h"
#include "srm/evaluation/MapSpec.h"

namespace srm::evaluation
{
    /** \brief An RGB colour. */
    struct Rgb
    {
        std::uint8_t r{0};
        std::uint8_t g{0};
        std::uint8_t b{0};

        bool operator==(const Rgb &o) const
        {
            return r == o.r && g == o.g && b == o.b;
        }
        bool operator!=(const Rgb &o) const
        {
            return !(*this == o);
        }
    };

    /** \brief Colours of map previews. */
    namespace colors
    {
        constexpr Rgb WALL{0, 0, 0};
        constexpr Rgb UNKNOWN{150, 150, 150};
        constexpr Rgb FREE{255, 255, 255};
        constexpr Rgb START{220, 20, 20};
        constexpr Rgb DOOR{90, 170, 90};
    }  // namespace colors

    /** \brief Pastel colour of a region: warm for rooms, blue-ish for connections; \a ordinal (the region's rank among
        the regions of its type) picks the shade, so neighbouring ordinals differ. */
    Rgb regionColor(PlaceType type, std::size_t ordinal);

    /** \brief A small drawing toolkit: an RGB image over a map's grid, \a scale pixels per cell, row 0 at the top.

        Cell-level calls colour whole cells; world-level calls (discs, lines) draw at pixel precision, so with a scale
        above 1 they are finer than the cells. Everything outside the image is clipped. Later overlays (road-map
        graphs, frontiers, trajectories) draw on the same canvas. */
    class MapCanvas
    {
    public:
        /** \brief A canvas over \a geometry filled with \a background.
            \throw InvalidArgument when \a scale < 1 or the geometry is empty. */
        explicit MapCanvas(const GridGeometry &geometry, int scale = 1, Rgb background = colors::UNKNOWN);

        /** \brief The grid the canvas covers. */
        const GridGeometry &geometry() const
        {
            return geometry_;
        }
        /** \brief Pixels per cell side. */
        int scale() const
        {
            return scale_;
        }
        /** \brief The image (3 channels). */
        const Image8 &image() const
        {
            return image_;
        }

        /** \brief Colour a whole cell (no-op outside the grid). */
        void setCell(const Index &cell, const Rgb &color);
        /** \brief Blend \a color over a cell with opacity \a alpha in [0, 1]. */
        void blendCell(const Index &cell, const Rgb &color, double alpha);
        /** \brief Colour one pixel (no-op outside the image). */
        void setPixel(int px, int py, const Rgb &color);
        /** \brief Colour of a pixel; the pixel must lie inside the image. */
        Rgb pixel(int px, int py) const;

        /** \brief Continuous pixel coordinates of a world position [m]: x to the right, y down, (0, 0) the top-left
            corner of the image. */
        Eigen::Vector2d worldToPixel(const Position &p) const;

        /** \brief Filled disc of \a radius [m] around \a center [m]; at least one pixel is drawn when the centre lies
           in the image. */
        void drawDisc(const Position &center, double radius, const Rgb &color);
        /** \brief Segment from \a a to \a b [m], \a thickness pixels wide. */
        void drawLine(const Position &a, const Position &b, const Rgb &color, double thickness = 1.0);
        /** \brief Open polyline through \a points [m]. */
        void drawPolyline(const std::vector<Position> &points, const Rgb &color, double thickness = 1.0);
        /** \brief Outline of a world rectangle [m]. */
        void drawRect(const Rect &rect, const Rgb &color, double thickness = 1.0);

        /** \brief Write the image as PNG. \throw FileError when the file cannot be written. */
        void save(const std::string &path) const;

    private:
        GridGeometry geometry_;
        int scale_;
        Image8 image_;
    };

    /** \brief What a preview shows. */
    struct PreviewOptions
    {
        /** \brief Pixels per cell side (>= 1). */
        int scale{1};
        /** \brief Colour the free cells by region (else white). */
        bool regions{true};
        /** \brief Mark door cells (RenderedMap only). */
        bool doors{true};
        /** \brief Draw the start pose (RenderedMap only). */
        bool start{true};
    };

    /** \brief Canvas of an occupancy map: walls black, unknown grey, free white or, with \a labels, the colour of its
        region (regionColor). \a labels may be nullptr; it must share the map's geometry. Draw overlays on the result.
        \throw InvalidArgument when \a labels does not match the map or options.scale < 1. */
    MapCanvas previewCanvas(const MapFile &map, const LabelMap *labels,
                            const PreviewOptions &options = PreviewOptions());

    /** \brief Canvas of a rendered map spec: as above, plus door cells and the start pose (a red disc of 0.25 m with a
        heading tick). \throw InvalidArgument when options.scale < 1. */
    MapCanvas previewCanvas(const RenderedMap &rendered, const PreviewOptions &options = PreviewOptions());

    /** \brief Preview image of an occupancy map (see previewCanvas). \throw InvalidArgument */
    Image8 renderPreview(const MapFile &map, const LabelMap *labels, const PreviewOptions &options = PreviewOptions());

    /** \brief Preview image of a rendered map spec (see previewCanvas); write it with writePng.
        \throw InvalidArgument when options.scale < 1. */
    Image8 renderPreview(const RenderedMap &rendered, const PreviewOptions &options = PreviewOptions());
}  // namespace srm::evaluation

#endif
