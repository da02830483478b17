/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Larger maps with the structure of the test maps: tilings joined by corridors (TiledMaps.h).

#include "srm/evaluation/TiledMaps.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/evaluation/EmbeddedMaps.h"

namespace srm::evaluation
{
    namespace
    {
        constexpr std::int8_t freeValue = 0;
        constexpr std::int8_t wallValue = 100;
        constexpr std::int8_t unknownValue = -1;

        int cellsOf(double metres, double resolution)
        {
            return static_cast<int>(std::ceil(metres / resolution - 1e-9));
        }

        /** Per row (or column) of the tile: the first and last Free cell along it (-1 when none). */
        struct Extent
        {
            std::vector<int> first, last;
        };

        Extent extents(const MapFile &map, bool alongX)
        {
            const GridGeometry &g = map.geometry;
            const int lines = alongX ? g.height : g.width, length = alongX ? g.width : g.height;
            Extent e{std::vector<int>(static_cast<std::size_t>(lines), -1),
                     std::vector<int>(static_cast<std::size_t>(lines), -1)};
            for (int l = 0; l < lines; ++l)
                for (int s = 0; s < length; ++s)
                {
                    const Index c = alongX ? Index(s, l) : Index(l, s);
                    if (map.data[g.linear(c)] != freeValue)
                        continue;
                    auto &f = e.first[static_cast<std::size_t>(l)];
                    f = f < 0 ? s : f;
                    e.last[static_cast<std::size_t>(l)] = s;
                }
            return e;
        }

        /** The band of \a width lines whose cells between the tiles are fewest: its first line, or -1. */
        int bestBand(const Extent &e, int length, int stride, int width)
        {
            const int lines = static_cast<int>(e.first.size());
            long best = std::numeric_limits<long>::max();
            int at = -1;
            for (int l0 = 0; l0 + width <= lines; ++l0)
            {
                long cost = 0;
                for (int l = l0; l < l0 + width && cost >= 0; ++l)
                {
                    const auto k = static_cast<std::size_t>(l);
                    if (e.first[k] < 0)
                        cost = -1;
                    else
                        cost += (length - 1 - e.last[k]) + e.first[k] + (stride - length);
                }
                if (cost >= 0 && cost < best)
                {
                    best = cost;
                    at = l0;
                }
            }
            return at;
        }
    }  // namespace

    void TilingOptions::validate() const
    {
        auto fail = [](const char *field, double value, const char *expected)
        {
            std::ostringstream s;
            s << "TilingOptions: " << field << " = " << value << ", expected " << expected;
            throw InvalidArgument(s.str());
        };
        if (columns < 1)
            fail("columns", columns, ">= 1");
        if (rows < 1)
            fail("rows", rows, ">= 1");
        if (!(corridorWidth > 0.0) || !std::isfinite(corridorWidth))
            fail("corridorWidth", corridorWidth, "> 0 and finite [m]");
        if (!(gap >= 0.0) || !std::isfinite(gap))
            fail("gap", gap, ">= 0 and finite [m]");
    }

    RenderedMap tileMap(const RenderedMap &tile, const TilingOptions &options)
    {
        options.validate();
        const GridGeometry &tg = tile.map.geometry;
        const double res = tg.resolution;
        const int gapCells = cellsOf(options.gap, res);
        const int corridorCells = std::max(1, cellsOf(options.corridorWidth, res));
        const int sx = tg.width + gapCells, sy = tg.height + gapCells;
        const double cells = (static_cast<double>(options.columns) * sx) * (static_cast<double>(options.rows) * sy);
        if (cells > 1e8)
        {
            std::ostringstream s;
            s << "tileMap: " << options.columns << " x " << options.rows << " tiles of " << tg.width << " x "
              << tg.height << " cells would exceed 1e8 cells";
            throw InvalidArgument(s.str());
        }
        int maxId = 0;
        for (const auto &r : tile.labels.regions)
            maxId = std::max(maxId, r.id);
        const int tiles = options.columns * options.rows;
        const int links = (options.columns - 1) * options.rows + options.columns * (options.rows - 1);
        if (static_cast<long>(tiles) * std::max(maxId, 1) + links > 65535)
            throw InvalidArgument("tileMap: too many regions for 16-bit region ids");

        RenderedMap out;
        GridGeometry g = tg;
        g.width = options.columns * sx - gapCells;
        g.height = options.rows * sy - gapCells;
        out.map.geometry = g;
        out.map.meta = tile.map.meta;
        out.map.data.assign(g.cellCount(), unknownValue);
        out.labels.geometry = g;
        out.labels.cells.assign(g.cellCount(), 0);
        out.start = tile.start;
        out.name = tile.name + " tiled " + std::to_string(options.columns) + "x" + std::to_string(options.rows);
        out.description = "tiling of " + tile.name + " joined by corridors";

        for (int j = 0; j < options.rows; ++j)
            for (int i = 0; i < options.columns; ++i)
            {
                const int t = j * options.columns + i;
                for (int y = 0; y < tg.height; ++y)
                    for (int x = 0; x < tg.width; ++x)
                    {
                        const std::size_t from = tg.linear(Index(x, y));
                        const std::size_t to = g.linear(Index(i * sx + x, j * sy + y));
                        out.map.data[to] = tile.map.data[from];
                        const int r = tile.labels.cells[from];
                        out.labels.cells[to] = static_cast<std::uint16_t>(r == 0 ? 0 : t * maxId + r);
                    }
                for (const auto &r : tile.labels.regions)
                    out.labels.regions.push_back(
                        {t * maxId + r.id, "t" + std::to_string(i) + "," + std::to_string(j) + "/" + r.name, r.type});
                for (const std::size_t d : tile.doorCells)
                {
                    const Index c = tg.fromLinear(d);
                    out.doorCells.push_back(g.linear(Index(i * sx + c.x(), j * sy + c.y())));
                }
            }

        const Extent rowsX = extents(tile.map, true), colsY = extents(tile.map, false);
        const int bandX = options.columns > 1 ? bestBand(rowsX, tg.width, sx, corridorCells) : 0;
        const int bandY = options.rows > 1 ? bestBand(colsY, tg.height, sy, corridorCells) : 0;
        if (bandX < 0 || bandY < 0)
            throw InvalidArgument("tileMap: the tile '" + tile.name + "' has no band of Free cells for a corridor");
        int nextId = tiles * maxId + 1;
        std::size_t carved = 0;
        auto carve = [&](const Index &c, int id)
        {
            const std::size_t k = g.linear(c);
            if (out.map.data[k] != freeValue)
                ++carved;
            out.map.data[k] = freeValue;
            out.labels.cells[k] = static_cast<std::uint16_t>(id);
        };
        std::vector<Index> corridor;
        auto wallIn = [&]
        {
            for (const Index &c : corridor)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                    {
                        const Index nb(c.x() + dx, c.y() + dy);
                        if (g.contains(nb) && out.map.data[g.linear(nb)] == unknownValue)
                            out.map.data[g.linear(nb)] = wallValue;
                    }
        };
        for (int j = 0; j < options.rows; ++j)
            for (int i = 0; i + 1 < options.columns; ++i)
            {
                const int id = nextId++;
                out.labels.regions.push_back({id, "corridor x " + std::to_string(i) + "," + std::to_string(j),
                                              PlaceType::Connection});
                corridor.clear();
                for (int y = bandX; y < bandX + corridorCells; ++y)
                {
                    const auto k = static_cast<std::size_t>(y);
                    for (int x = i * sx + rowsX.last[k] + 1; x < (i + 1) * sx + rowsX.first[k]; ++x)
                    {
                        carve(Index(x, j * sy + y), id);
                        corridor.emplace_back(x, j * sy + y);
                    }
                }
                wallIn();
            }
        for (int j = 0; j + 1 < options.rows; ++j)
            for (int i = 0; i < options.columns; ++i)
            {
                const int id = nextId++;
                out.labels.regions.push_back({id, "corridor y " + std::to_string(i) + "," + std::to_string(j),
                                              PlaceType::Connection});
                corridor.clear();
                for (int x = bandY; x < bandY + corridorCells; ++x)
                {
                    const auto k = static_cast<std::size_t>(x);
                    for (int y = j * sy + colsY.last[k] + 1; y < (j + 1) * sy + colsY.first[k]; ++y)
                    {
                        carve(Index(i * sx + x, y), id);
                        corridor.emplace_back(i * sx + x, y);
                    }
                }
                wallIn();
            }
        std::sort(out.labels.regions.begin(), out.labels.regions.end(),
                  [](const RegionInfo &a, const RegionInfo &b) { return a.id < b.id; });
        out.footprintArea = tile.footprintArea * tiles + static_cast<double>(carved) * res * res;
        return out;
    }

    namespace
    {
        /** Parse "tiled:<map>:<C>x<R>"; false when it is not such a name. */
        bool parseTiled(const std::string &name, std::string &map, int &columns, int &rows)
        {
            const std::string prefix = "tiled:";
            if (name.compare(0, prefix.size(), prefix) != 0)
                return false;
            const std::size_t colon = name.find(':', prefix.size());
            if (colon == std::string::npos)
                return false;
            map = name.substr(prefix.size(), colon - prefix.size());
            const std::string dims = name.substr(colon + 1);
            const std::size_t x = dims.find('x');
            if (x == std::string::npos || x == 0 || x + 1 >= dims.size() || dims.size() > 5)
                return false;
            for (std::size_t k = 0; k < dims.size(); ++k)
                if (k != x && (dims[k] < '0' || dims[k] > '9'))
                    return false;
            columns = std::stoi(dims.substr(0, x));
            rows = std::stoi(dims.substr(x + 1));
            return columns >= 1 && rows >= 1 && columns <= 64 && rows <= 64 && isEmbeddedMap(map);
        }
    }  // namespace

    bool isTiledMapName(const std::string &name)
    {
        std::string map;
        int c = 0, r = 0;
        return parseTiled(name, map, c, r);
    }

    RenderedMap renderTiledMap(const std::string &name, double resolution)
    {
        std::string map;
        int c = 0, r = 0;
        if (!parseTiled(name, map, c, r))
            throw InvalidArgument("renderTiledMap: '" + name +
                                  "' is not of the form tiled:<embedded map>:<columns>x<rows> (1..64 each)");
        TilingOptions options;
        options.columns = c;
        options.rows = r;
        RenderedMap out = tileMap(renderEmbeddedMap(map, resolution), options);
        out.name = name;
        return out;
    }
}  // namespace srm::evaluation
