/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/Render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "srm/Exceptions.h"

namespace srm::evaluation
{
    namespace magic
    {
        /** \brief Radius of the start marker [m]. */
        constexpr double START_RADIUS = 0.25;
        /** \brief Length of the start heading tick [m]. */
        constexpr double START_TICK = 0.5;
        /** \brief Step along a segment when drawing it [pixels]. */
        constexpr double LINE_STEP = 0.4;
    }  // namespace magic

    namespace
    {
        // Warm pastels for rooms, ordered so that consecutive entries contrast.
        constexpr std::array<Rgb, 12> ROOM_COLORS{{{255, 204, 153},
                                                   {250, 200, 225},
                                                   {255, 236, 150},
                                                   {245, 170, 150},
                                                   {235, 215, 175},
                                                   {255, 185, 110},
                                                   {225, 190, 215},
                                                   {250, 225, 120},
                                                   {255, 170, 185},
                                                   {240, 200, 140},
                                                   {255, 215, 200},
                                                   {230, 175, 130}}};
        // Blue-ish pastels for connections.
        constexpr std::array<Rgb, 6> CONNECTION_COLORS{
            {{170, 210, 240}, {190, 235, 225}, {185, 190, 245}, {140, 200, 225}, {205, 225, 250}, {160, 225, 245}}};

        Rgb blend(const Rgb &under, const Rgb &over, double alpha)
        {
            const double a = std::clamp(alpha, 0.0, 1.0);
            auto mix = [a](std::uint8_t u, std::uint8_t o)
            { return static_cast<std::uint8_t>(std::lround((1.0 - a) * u + a * o)); };
            return Rgb{mix(under.r, over.r), mix(under.g, over.g), mix(under.b, over.b)};
        }

        /** \brief Colour of each region id of a label layer (ordinal by ascending id within its type). */
        std::map<int, Rgb> regionColors(const LabelMap &labels)
        {
            std::vector<RegionInfo> sorted = labels.regions;
            std::sort(sorted.begin(), sorted.end(),
                      [](const RegionInfo &a, const RegionInfo &b) { return a.id < b.id; });
            std::map<int, Rgb> colors;
            std::size_t rooms = 0, connections = 0;
            for (const auto &r : sorted)
                colors[r.id] = regionColor(r.type, r.type == PlaceType::Room ? rooms++ : connections++);
            return colors;
        }
    }  // namespace

    Rgb regionColor(PlaceType type, std::size_t ordinal)
    {
        if (type == PlaceType::Room)
            return ROOM_COLORS[ordinal % ROOM_COLORS.size()];
        return CONNECTION_COLORS[ordinal % CONNECTION_COLORS.size()];
    }

    // -------------------------------------------------------------------- MapCanvas

    MapCanvas::MapCanvas(const GridGeometry &geometry, int scale, Rgb background) : geometry_(geometry), scale_(scale)
    {
        if (scale < 1)
            throw InvalidArgument("MapCanvas: scale " + std::to_string(scale) + " must be >= 1");
        if (geometry.width <= 0 || geometry.height <= 0 || !(geometry.resolution > 0.0))
            throw InvalidArgument("MapCanvas: empty grid (" + std::to_string(geometry.width) + " x " +
                                  std::to_string(geometry.height) + " cells)");
        image_.width = geometry.width * scale;
        image_.height = geometry.height * scale;
        image_.channels = 3;
        image_.pixels.resize(static_cast<std::size_t>(image_.width) * static_cast<std::size_t>(image_.height) * 3);
        for (std::size_t i = 0; i < image_.pixels.size(); i += 3)
        {
            image_.pixels[i] = background.r;
            image_.pixels[i + 1] = background.g;
            image_.pixels[i + 2] = background.b;
        }
    }

    void MapCanvas::setPixel(int px, int py, const Rgb &color)
    {
        if (px < 0 || py < 0 || px >= image_.width || py >= image_.height)
            return;
        image_.at(px, py, 0) = color.r;
        image_.at(px, py, 1) = color.g;
        image_.at(px, py, 2) = color.b;
    }

    Rgb MapCanvas::pixel(int px, int py) const
    {
        return Rgb{image_.at(px, py, 0), image_.at(px, py, 1), image_.at(px, py, 2)};
    }

    void MapCanvas::setCell(const Index &cell, const Rgb &color)
    {
        if (!geometry_.contains(cell))
            return;
        const int px0 = cell.x() * scale_;
        const int py0 = (geometry_.height - 1 - cell.y()) * scale_;
        for (int dy = 0; dy < scale_; ++dy)
            for (int dx = 0; dx < scale_; ++dx)
                setPixel(px0 + dx, py0 + dy, color);
    }

    void MapCanvas::blendCell(const Index &cell, const Rgb &color, double alpha)
    {
        if (!geometry_.contains(cell))
            return;
        const int px0 = cell.x() * scale_;
        const int py0 = (geometry_.height - 1 - cell.y()) * scale_;
        for (int dy = 0; dy < scale_; ++dy)
            for (int dx = 0; dx < scale_; ++dx)
                setPixel(px0 + dx, py0 + dy, blend(pixel(px0 + dx, py0 + dy), color, alpha));
    }

    Eigen::Vector2d MapCanvas::worldToPixel(const Position &p) const
    {
        const double cx = (p.x() - geometry_.origin.x()) / geometry_.resolution;
        const double cy = (p.y() - geometry_.origin.y()) / geometry_.resolution;
        return Eigen::Vector2d(cx * scale_, (geometry_.height - cy) * scale_);
    }

    void MapCanvas::drawDisc(const Position &center, double radius, const Rgb &color)
    {
        const Eigen::Vector2d c = worldToPixel(center);
        if (!std::isfinite(c.x()) || !std::isfinite(c.y()))
            return;
        const double r = std::max(0.0, radius) / geometry_.resolution * scale_;
        const int x0 = static_cast<int>(std::floor(c.x() - r)), x1 = static_cast<int>(std::ceil(c.x() + r));
        const int y0 = static_cast<int>(std::floor(c.y() - r)), y1 = static_cast<int>(std::ceil(c.y() + r));
        for (int py = std::max(0, y0); py <= std::min(image_.height - 1, y1); ++py)
            for (int px = std::max(0, x0); px <= std::min(image_.width - 1, x1); ++px)
            {
                const double dx = px + 0.5 - c.x(), dy = py + 0.5 - c.y();
                if (dx * dx + dy * dy <= r * r)
                    setPixel(px, py, color);
            }
        // Always at least the pixel under the centre.
        setPixel(static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y())), color);
    }

    void MapCanvas::drawLine(const Position &a, const Position &b, const Rgb &color, double thickness)
    {
        const Eigen::Vector2d pa = worldToPixel(a), pb = worldToPixel(b);
        if (!pa.allFinite() || !pb.allFinite())
            return;
        const double length = (pb - pa).norm();
        const int steps = static_cast<int>(std::ceil(length / magic::LINE_STEP)) + 1;
        const double half = 0.5 * thickness;
        const int reach = static_cast<int>(std::ceil(half));
        for (int i = 0; i <= steps; ++i)
        {
            const Eigen::Vector2d p = pa + (pb - pa) * (static_cast<double>(i) / steps);
            if (thickness <= 1.5)
            {
                setPixel(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())), color);
                continue;
            }
            const int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx)
                {
                    const double ox = cx + dx + 0.5 - p.x(), oy = cy + dy + 0.5 - p.y();
                    if (ox * ox + oy * oy <= half * half)
                        setPixel(cx + dx, cy + dy, color);
                }
        }
    }

    void MapCanvas::drawPolyline(const std::vector<Position> &points, const Rgb &color, double thickness)
    {
        for (std::size_t i = 1; i < points.size(); ++i)
            drawLine(points[i - 1], points[i], color, thickness);
        if (points.size() == 1)
            drawLine(points[0], points[0], color, thickness);
    }

    void MapCanvas::drawRect(const Rect &rect, const Rgb &color, double thickness)
    {
        drawPolyline({Position(rect.x0, rect.y0), Position(rect.x1, rect.y0), Position(rect.x1, rect.y1),
                      Position(rect.x0, rect.y1), Position(rect.x0, rect.y0)},
                     color, thickness);
    }

    void MapCanvas::save(const std::string &path) const
    {
        writePng(path, image_);
    }

    // -------------------------------------------------------------------- previews

    MapCanvas previewCanvas(const MapFile &map, const LabelMap *labels, const PreviewOptions &options)
    {
        const GridGeometry &g = map.geometry;
        if (map.data.size() != g.cellCount())
            throw InvalidArgument("previewCanvas: map has " + std::to_string(map.data.size()) +
                                  " cells, its geometry " + std::to_string(g.cellCount()));
        if (labels && (labels->geometry != g || labels->cells.size() != g.cellCount()))
            throw InvalidArgument("previewCanvas: the label layer's grid (" + std::to_string(labels->geometry.width) +
                                  " x " + std::to_string(labels->geometry.height) + ") differs from the map's (" +
                                  std::to_string(g.width) + " x " + std::to_string(g.height) + ")");
        MapCanvas canvas(g, options.scale, colors::UNKNOWN);
        const std::map<int, Rgb> regionColorOf =
            labels && options.regions ? regionColors(*labels) : std::map<int, Rgb>();
        for (std::size_t i = 0; i < g.cellCount(); ++i)
        {
            const Index c = g.fromLinear(i);
            switch (map.state(c))
            {
                case CellState::Unknown:
                    break;
                case CellState::Occupied:
                    canvas.setCell(c, colors::WALL);
                    break;
                case CellState::Free:
                {
                    Rgb color = colors::FREE;
                    if (!regionColorOf.empty())
                        if (auto it = regionColorOf.find(labels->cells[i]); it != regionColorOf.end())
                            color = it->second;
                    canvas.setCell(c, color);
                    break;
                }
            }
        }
        return canvas;
    }

    MapCanvas previewCanvas(const RenderedMap &rendered, const PreviewOptions &options)
    {
        MapCanvas canvas = previewCanvas(rendered.map, &rendered.labels, options);
        const GridGeometry &g = rendered.map.geometry;
        if (options.doors)
            for (const std::size_t i : rendered.doorCells)
                canvas.setCell(g.fromLinear(i), colors::DOOR);
        if (options.start)
        {
            const Position s = rendered.start.position();
            const Position tip =
                s + magic::START_TICK * Position(std::cos(rendered.start.yaw), std::sin(rendered.start.yaw));
            canvas.drawLine(s, tip, colors::START, std::max(1.0, 0.08 / g.resolution * options.scale));
            canvas.drawDisc(s, magic::START_RADIUS, colors::START);
        }
        return canvas;
    }

    Image8 renderPreview(const MapFile &map, const LabelMap *labels, const PreviewOptions &options)
    {
        return previewCanvas(map, labels, options).image();
    }

    Image8 renderPreview(const RenderedMap &rendered, const PreviewOptions &options)
    {
        return previewCanvas(rendered, options).image();
    }
}  // namespace srm::evaluation
