/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap: the text file format (save(), load()).

#include "RoadMapTestFixtures.h"

namespace
{
    std::string tempPath(const std::string &name)
    {
        return (std::filesystem::path(::testing::TempDir()) / ("srm_test_RoadMap_" + name)).string();
    }

    void writeText(const std::string &path, const std::string &text)
    {
        std::ofstream out(path, std::ios::binary);
        out << text;
    }
}  // namespace

TEST(RoadMap, SaveLoadRoundTrip)
{
    std::mt19937 gen(5);
    RoadMap map = randomGeometricGraph(gen, 150, 10.0, 1.5, true);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (std::size_t v = 0; v < map.vertexCount(); ++v)
    {
        auto &a = map.vertex(v);
        a.label = v % 3 == 0 ? PlaceType::Connection : PlaceType::Room;
        a.roomId = static_cast<int>(v % 7) - 1;
        a.informationGain = unit(gen) * 100.0 / 3.0;
        a.open = v % 2 == 0;
    }
    int i = 0;
    for (const auto &[u, v] : map.edges())
        map.edge(u, v)->validity = static_cast<EdgeValidity>(i++ % 3);
    ASSERT_GT(map.edgeCount(), 100u);

    const std::string path = tempPath("roundtrip.txt");
    map.save(path);
    {
        std::ifstream in(path);
        std::string first;
        std::getline(in, first);
        EXPECT_EQ(first, "srm-roadmap 1");
    }
    const RoadMap loaded = RoadMap::load(path);
    expectSameRoadMap(map, loaded);
    EXPECT_EQ(*loaded.nearest(map.vertex(17).position), 17u);  // the R-tree is rebuilt

    // An empty road map round-trips too.
    RoadMap().save(path);
    EXPECT_EQ(RoadMap::load(path).vertexCount(), 0u);
    std::filesystem::remove(path);

    expectThrowContaining<srm::FileError>([&] { map.save(tempPath("no/such/folder/x.txt")); }, {"no/such/folder"});
}

TEST(RoadMap, LoadRejectsMalformedFiles)
{
    const std::string path = tempPath("malformed.txt");
    const std::string good =
        "srm-roadmap 1\n"
        "vertices 2\n"
        "0 0 0 room 1 0 1\n"
        "1 3 4 connection 2 1.5 0\n"
        "edges 1\n"
        "0 1 5 5 valid\n";
    writeText(path, good);
    const RoadMap ok = RoadMap::load(path);
    EXPECT_EQ(ok.vertexCount(), 2u);
    EXPECT_EQ(ok.vertex(1).label, PlaceType::Connection);
    EXPECT_EQ(ok.edge(0, 1)->validity, EdgeValidity::Valid);

    // 1. Unknown version.
    writeText(path, "srm-roadmap 2\nvertices 0\nedges 0\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {path, "version", "line 1", "'2'"});

    // 2. A bad number, on line 4 (comment lines count).
    writeText(path, "srm-roadmap 1\n# comment\nvertices 2\n0 abc 0 room 1 0 1\n1 3 4 room 2 1.5 0\nedges 0\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {path, "'x'", "line 4", "'abc'"});

    // 3. An edge to a vertex that does not exist.
    writeText(path, "srm-roadmap 1\nvertices 2\n0 0 0 room 1 0 1\n1 3 4 room 2 1.5 0\nedges 1\n0 7 5 5 valid\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {path, "line 6", "'7'", "does not exist"});

    // More: truncated file, wrong length, bad keyword, not a road map, missing file.
    writeText(path, "srm-roadmap 1\nvertices 3\n0 0 0 room 1 0 1\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"1 of 3 vertices"});
    writeText(path, "srm-roadmap 1\nvertices 2\n0 0 0 room 1 0 1\n1 3 4 room 2 1.5 0\nedges 1\n0 1 6 5 valid\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"length", "line 6", "'6'"});
    writeText(path, "srm-roadmap 1\nvertices 2\n0 0 0 kitchen 1 0 1\n1 3 4 room 2 1.5 0\nedges 0\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"label", "line 3", "'kitchen'"});
    writeText(path, "P5\n10 10\n255\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"header", "line 1", "'P5'"});
    writeText(path, good + "garbage\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"line 7", "garbage"});
    std::filesystem::remove(path);
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {path, "cannot open"});
}
