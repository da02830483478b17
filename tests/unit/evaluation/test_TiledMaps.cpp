/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/TiledMaps.h"
#include "srm/evaluation/World.h"

using srm::Index;
using srm::InvalidArgument;
using srm::evaluation::RenderedMap;
using srm::evaluation::TilingOptions;

namespace
{
    std::size_t countValue(const RenderedMap &m, std::int8_t v)
    {
        std::size_t n = 0;
        for (const auto x : m.map.data)
            n += x == v ? 1 : 0;
        return n;
    }

    /** Free cells 4-connected to the start cell. */
    std::size_t reachableFree(const RenderedMap &m)
    {
        const auto &g = m.map.geometry;
        const auto start = g.worldToCell(m.start.position());
        if (!start)
            return 0;
        std::vector<char> seen(g.cellCount(), 0);
        std::vector<Index> queue{*start};
        seen[g.linear(*start)] = 1;
        for (std::size_t h = 0; h < queue.size(); ++h)
        {
            const Index c = queue[h];
            const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
            for (int k = 0; k < 4; ++k)
            {
                const Index nb(c.x() + dx[k], c.y() + dy[k]);
                if (!g.contains(nb) || seen[g.linear(nb)] || m.map.data[g.linear(nb)] != 0)
                    continue;
                seen[g.linear(nb)] = 1;
                queue.push_back(nb);
            }
        }
        return queue.size();
    }
}  // namespace

TEST(TiledMaps, OneTileIsTheTile)
{
    const RenderedMap tile = srm::evaluation::renderEmbeddedMap("map1", 0.1);
    TilingOptions o;
    o.columns = 1;
    o.rows = 1;
    const RenderedMap t = srm::evaluation::tileMap(tile, o);
    EXPECT_EQ(t.map.geometry, tile.map.geometry);
    EXPECT_EQ(t.map.data, tile.map.data);
    EXPECT_EQ(t.labels.cells, tile.labels.cells);
    EXPECT_EQ(t.labels.regions.size(), tile.labels.regions.size());
    EXPECT_DOUBLE_EQ(t.footprintArea, tile.footprintArea);
}

TEST(TiledMaps, TilesAreCopiesJoinedByCorridors)
{
    const RenderedMap tile = srm::evaluation::renderEmbeddedMap("map3", 0.1);
    TilingOptions o;
    o.columns = 3;
    o.rows = 2;
    const RenderedMap t = srm::evaluation::tileMap(tile, o);
    const auto &g = t.map.geometry, &tg = tile.map.geometry;
    const int gap = 10;  // 1 m at 0.1 m
    EXPECT_EQ(g.width, 3 * tg.width + 2 * gap);
    EXPECT_EQ(g.height, 2 * tg.height + gap);
    // At least 6 times the tile's free cells (plus the corridors), all connected to the start.
    const std::size_t tileFree = countValue(tile, 0), free = countValue(t, 0);
    EXPECT_GT(free, 6 * tileFree);
    EXPECT_EQ(reachableFree(t), free);
    EXPECT_EQ(reachableFree(tile), tileFree);
    // 6 tiles x regions + 3 horizontal + 4 vertical corridors, ids ascending and distinct.
    EXPECT_EQ(t.labels.regions.size(), 6 * tile.labels.regions.size() + 7);
    std::set<int> ids;
    for (std::size_t k = 0; k < t.labels.regions.size(); ++k)
    {
        ids.insert(t.labels.regions[k].id);
        if (k > 0)
        {
            EXPECT_LT(t.labels.regions[k - 1].id, t.labels.regions[k].id);
        }
    }
    EXPECT_EQ(ids.size(), t.labels.regions.size());
    // Every free cell has a region; the corner tile's cells away from the corridors are the tile's.
    for (std::size_t i = 0; i < t.map.data.size(); ++i)
        if (t.map.data[i] == 0)
        {
            EXPECT_NE(t.labels.cells[i], 0) << i;
        }
    EXPECT_EQ(t.map.data[g.linear(Index(5, 5))], tile.map.data[tg.linear(Index(5, 5))]);
    EXPECT_GT(t.footprintArea, 6 * tile.footprintArea);
    // Deterministic.
    const RenderedMap again = srm::evaluation::tileMap(tile, o);
    EXPECT_EQ(again.map.data, t.map.data);
    EXPECT_EQ(again.labels.cells, t.labels.cells);
}

TEST(TiledMaps, ScriptedTourVisitsEveryTile)
{
    const RenderedMap t = srm::evaluation::renderTiledMap("tiled:map1:2x1", 0.1);
    EXPECT_EQ(t.name, "tiled:map1:2x1");
    const srm::evaluation::World world(t.map, t.labels, t.name, t.start);
    const srm::evaluation::ScriptedTour tour(world);
    const RenderedMap tile = srm::evaluation::renderEmbeddedMap("map1", 0.1);
    // One viewpoint per region (both tiles' and the corridor), plus the start.
    EXPECT_EQ(tour.waypoints().size(), 2 * tile.labels.regions.size() + 2);
}

TEST(TiledMaps, Names)
{
    EXPECT_TRUE(srm::evaluation::isTiledMapName("tiled:map3:4x4"));
    EXPECT_TRUE(srm::evaluation::isTiledMapName("tiled:map1:1x2"));
    EXPECT_FALSE(srm::evaluation::isTiledMapName("map3"));
    EXPECT_FALSE(srm::evaluation::isTiledMapName("tiled:map9:2x2"));
    EXPECT_FALSE(srm::evaluation::isTiledMapName("tiled:map3:0x2"));
    EXPECT_FALSE(srm::evaluation::isTiledMapName("tiled:map3:2"));
    EXPECT_FALSE(srm::evaluation::isTiledMapName("tiled:map3:65x1"));
    EXPECT_FALSE(srm::evaluation::isTiledMapName("tiled:map3:-1x2"));
    EXPECT_THROW(srm::evaluation::renderTiledMap("tiled:map3:ax2"), InvalidArgument);
    TilingOptions bad;
    bad.columns = 0;
    EXPECT_THROW(bad.validate(), InvalidArgument);
    bad = TilingOptions();
    bad.corridorWidth = 0.0;
    EXPECT_THROW(bad.validate(), InvalidArgument);
    bad = TilingOptions();
    bad.gap = -1.0;
    EXPECT_THROW(bad.validate(), InvalidArgument);
}
