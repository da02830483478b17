#include <gtest/gtest.h>

#include "TestUtils.h"

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/Image.h"
#include "srm/MapIO.h"

namespace fs = std::filesystem;
using srm::CellState;
using srm::Image8;
using srm::Index;
using srm::MapFile;
using srm::MapMode;

using srm::test::readBytes;
using srm::test::TempDir;
using srm::test::writeBytes;

namespace
{
    /** A fresh folder under the system's temp directory, removed with everything in it. */



    /** Runs \a f, expects an srm::FileError on \a file and field \a field whose message contains all \a parts. */
    template <class F>
    void expectFileError(F &&f, const std::string &file, const std::string &field,
                         const std::vector<std::string> &parts)
    {
        try
        {
            f();
            ADD_FAILURE() << "no srm::FileError thrown";
        }
        catch (const srm::FileError &e)
        {
            const std::string message = e.what();
            EXPECT_EQ(e.file(), file) << message;
            EXPECT_EQ(e.field(), field) << message;
            EXPECT_NE(message.find(file), std::string::npos) << message;
            if (!field.empty())
            {
                EXPECT_NE(message.find("'" + field + "'"), std::string::npos) << message;
            }
            for (const auto &p : parts)
                EXPECT_NE(message.find(p), std::string::npos) << "message '" << message << "' lacks '" << p << "'";
        }
    }

    /** A 3 x 2 P5 image: top row 0 254 205, bottom row 254 254 0. */
    std::string smallPgm()
    {
        return std::string("P5\n3 2\n255\n") + std::string("\x00\xfe\xcd\xfe\xfe\x00", 6);
    }

    const char *const goodYaml =
        "image: m.pgm\nresolution: 0.1\norigin: [-1.5, 2.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

    /** A folder holding m.pgm (smallPgm) and map.yaml with \a yaml. */
    struct MapFixture
    {
        TempDir dir;
        std::string yaml;

        explicit MapFixture(const std::string &yamlText = goodYaml)
        {
            writeBytes(dir.file("m.pgm"), smallPgm());
            yaml = dir.file("map.yaml");
            writeBytes(yaml, yamlText);
        }
    };

    Image8 grey(int width, int height, const std::vector<std::uint8_t> &pixels, int channels = 1)
    {
        Image8 img;
        img.width = width;
        img.height = height;
        img.channels = channels;
        img.pixels = pixels;
        return img;
    }
}  // namespace

TEST(MapIO, LoadsTrinaryPgmWithRowZeroAtTop)
{
    MapFixture f;
    const MapFile map = srm::loadMap(f.yaml);
    EXPECT_EQ(map.geometry.width, 3);
    EXPECT_EQ(map.geometry.height, 2);
    EXPECT_DOUBLE_EQ(map.geometry.resolution, 0.1);
    EXPECT_EQ(map.geometry.origin, srm::Position(-1.5, 2.0));
    EXPECT_EQ(map.meta.image, "m.pgm");
    EXPECT_EQ(map.meta.mode, MapMode::Trinary);
    EXPECT_FALSE(map.meta.negate);
    EXPECT_DOUBLE_EQ(map.meta.occupiedThresh, 0.65);
    EXPECT_DOUBLE_EQ(map.meta.freeThresh, 0.196);
    // Grid row 0 is the image's last row.
    EXPECT_EQ(map.data, (std::vector<std::int8_t>{0, 0, 100, 100, 0, -1}));
    EXPECT_EQ(map.state(Index(0, 1)), CellState::Occupied);
    EXPECT_EQ(map.state(Index(2, 1)), CellState::Unknown);
    EXPECT_EQ(map.state(Index(2, 0)), CellState::Occupied);
    EXPECT_EQ(map.count(CellState::Free), 3u);
    EXPECT_EQ(map.count(CellState::Occupied), 2u);
    EXPECT_EQ(map.count(CellState::Unknown), 1u);
}

TEST(MapIO, ModeAndNegateAreOptional)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    const MapFile map = srm::loadMap(f.yaml);
    EXPECT_EQ(map.meta.mode, MapMode::Trinary);
    EXPECT_FALSE(map.meta.negate);
}

TEST(MapIO, TrinaryThresholdsAreStrict)
{
    // p = (255 - v) / 255: v = 153 gives p = 0.4 exactly at occupied_thresh, v = 204 gives p = 0.2 at free_thresh.
    TempDir dir;
    srm::writePgm(dir.file("t.pgm"), grey(4, 1, {152, 153, 204, 205}));
    writeBytes(dir.file("t.yaml"),
               "image: t.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.4\nfree_thresh: 0.2\n");
    const MapFile map = srm::loadMap(dir.file("t.yaml"));
    EXPECT_EQ(map.data, (std::vector<std::int8_t>{100, -1, -1, 0}));
}

TEST(MapIO, NegateInvertsPixels)
{
    TempDir dir;
    srm::writePgm(dir.file("n.pgm"), grey(3, 1, {0, 255, 128}));
    writeBytes(dir.file("n.yaml"),
               "image: n.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    EXPECT_EQ(srm::loadMap(dir.file("n.yaml")).data, (std::vector<std::int8_t>{0, 100, -1}));
    writeBytes(dir.file("n.yaml"),
               "image: n.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: true\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    EXPECT_TRUE(srm::loadMap(dir.file("n.yaml")).meta.negate);
}

TEST(MapIO, ScaleModeScalesBetweenThresholds)
{
    // Thresholds 0.2 / 0.6; p = (255 - v) / 255.
    TempDir dir;
    srm::writePgm(dir.file("s.pgm"), grey(5, 1, {0, 255, 204, 102, 153}));  // p = 1, 0, 0.2, 0.6, 0.4
    writeBytes(dir.file("s.yaml"),
               "image: s.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n"
               "occupied_thresh: 0.6\nfree_thresh: 0.2\n");
    const MapFile map = srm::loadMap(dir.file("s.yaml"));
    EXPECT_EQ(map.meta.mode, MapMode::Scale);
    ASSERT_EQ(map.data.size(), 5u);
    EXPECT_EQ(map.data[0], 100);
    EXPECT_EQ(map.data[1], 0);
    EXPECT_EQ(map.data[2], 1);   // at free_thresh: 1 + 98 * 0
    EXPECT_EQ(map.data[3], 99);  // at occupied_thresh: 1 + 98 * 1
    EXPECT_EQ(map.data[4], 50);  // 1 + 98 * 0.5
    // In-between values are read back against the thresholds as p = value / 100.
    EXPECT_EQ(map.state(Index(2, 0)), CellState::Free);
    EXPECT_EQ(map.state(Index(3, 0)), CellState::Occupied);
    EXPECT_EQ(map.state(Index(4, 0)), CellState::Unknown);
}

TEST(MapIO, ScaleModeTransparentPixelsAreUnknown)
{
    TempDir dir;
    // RGBA: an in-between grey, transparent; the same grey, opaque; black transparent (stays occupied, as ROS).
    srm::writePng(dir.file("a.png"), grey(3, 1, {153, 153, 153, 0, 153, 153, 153, 255, 0, 0, 0, 0}, 4));
    writeBytes(dir.file("a.yaml"),
               "image: a.png\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n"
               "occupied_thresh: 0.6\nfree_thresh: 0.2\n");
    EXPECT_EQ(srm::loadMap(dir.file("a.yaml")).data, (std::vector<std::int8_t>{-1, 50, 100}));
}

TEST(MapIO, RawModeUsesPixelValues)
{
    TempDir dir;
    srm::writePgm(dir.file("r.pgm"), grey(4, 1, {0, 42, 100, 101}));
    writeBytes(dir.file("r.yaml"),
               "image: r.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\nnegate: 1\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    const MapFile map = srm::loadMap(dir.file("r.yaml"));
    EXPECT_EQ(map.data, (std::vector<std::int8_t>{0, 42, 100, -1}));  // negate is ignored in raw mode
    EXPECT_EQ(map.state(Index(1, 0)), CellState::Unknown);            // 0.42 is between the thresholds
    EXPECT_EQ(map.state(Index(3, 0)), CellState::Unknown);
}

TEST(MapIO, ColourPngAveragesRgb)
{
    TempDir dir;
    // Means: 255 (free), 0 (occupied), (255 + 0 + 0) / 3 = 85, p = 0.67 (occupied), 205 (unknown).
    srm::writePng(dir.file("c.png"), grey(4, 1, {255, 255, 255, 0, 0, 0, 255, 0, 0, 205, 205, 205}, 3));
    writeBytes(dir.file("c.yaml"),
               "image: c.png\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    EXPECT_EQ(srm::loadMap(dir.file("c.yaml")).data, (std::vector<std::int8_t>{0, 100, 100, -1}));
}

TEST(MapIO, GreyAlphaPngIgnoresAlphaInTrinaryMode)
{
    TempDir dir;
    srm::writePng(dir.file("ga.png"), grey(3, 1, {254, 255, 0, 0, 249, 255}, 2));
    writeBytes(dir.file("ga.yaml"),
               "image: ga.png\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.0215\nfree_thresh: 0.0205\n");
    EXPECT_EQ(srm::loadMap(dir.file("ga.yaml")).data, (std::vector<std::int8_t>{0, 100, 100}));
}

TEST(MapIO, PlainPgmMap)
{
    TempDir dir;
    writeBytes(dir.file("p.pgm"), "P2\n2 2\n255\n0 254\n205 254\n");
    writeBytes(dir.file("p.yaml"),
               "image: p.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    EXPECT_EQ(srm::loadMap(dir.file("p.yaml")).data, (std::vector<std::int8_t>{-1, 0, 100, 0}));
}

TEST(MapIO, ImagePathIsRelativeToYamlFolder)
{
    TempDir dir;
    fs::create_directories(dir.path() / "maps" / "img");
    writeBytes(dir.file("maps/img/m.pgm"), smallPgm());
    writeBytes(dir.file("maps/map.yaml"),
               "image: img/m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    EXPECT_EQ(srm::loadMap(dir.file("maps/map.yaml")).geometry.width, 3);
}

TEST(MapIO, AbsoluteImagePath)
{
    TempDir dir;
    fs::create_directories(dir.path() / "a");
    writeBytes(dir.file("m.pgm"), smallPgm());
    writeBytes(dir.file("a/map.yaml"), "image: " + dir.file("m.pgm") +
                                           "\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    EXPECT_EQ(srm::loadMap(dir.file("a/map.yaml")).geometry.height, 2);
}

TEST(MapIO, StateTreatsEndpointsAsDefinitive)
{
    MapFile map;
    map.geometry.width = 6;
    map.geometry.height = 1;
    map.data = {0, 100, -1, 10, 90, 50};
    map.meta.occupiedThresh = 0.65;
    map.meta.freeThresh = 0.196;
    EXPECT_EQ(map.state(Index(0, 0)), CellState::Free);
    EXPECT_EQ(map.state(Index(1, 0)), CellState::Occupied);
    EXPECT_EQ(map.state(Index(2, 0)), CellState::Unknown);
    EXPECT_EQ(map.state(Index(3, 0)), CellState::Free);
    EXPECT_EQ(map.state(Index(4, 0)), CellState::Occupied);
    EXPECT_EQ(map.state(Index(5, 0)), CellState::Unknown);
    EXPECT_EQ(map.state(Index(6, 0)), CellState::Unknown);  // outside the grid
    // With extreme thresholds, 0 and 100 keep their meaning.
    map.meta.freeThresh = 0.0;
    map.meta.occupiedThresh = 1.0;
    EXPECT_EQ(map.state(Index(0, 0)), CellState::Free);
    EXPECT_EQ(map.state(Index(1, 0)), CellState::Occupied);
    EXPECT_EQ(map.count(CellState::Unknown), 4u);
}

TEST(MapIO, SaveLoadRoundTrip)
{
    TempDir dir;
    MapFile map;
    map.geometry.resolution = 0.025;
    map.geometry.origin = srm::Position(-12.345678901234, 0.1 + 0.2);
    map.geometry.width = 37;
    map.geometry.height = 23;
    std::mt19937 rng(7);
    const std::int8_t values[3] = {-1, 0, 100};
    for (std::size_t i = 0; i < map.geometry.cellCount(); ++i)
        map.data.push_back(values[rng() % 3]);
    srm::saveMap(dir.file("saved.yaml"), map);

    const MapFile back = srm::loadMap(dir.file("saved.yaml"));
    EXPECT_EQ(back.geometry, map.geometry);  // bit-identical resolution and origin
    EXPECT_EQ(back.data, map.data);
    EXPECT_EQ(back.meta.image, "saved.pgm");
    EXPECT_EQ(back.meta.mode, MapMode::Trinary);
    EXPECT_TRUE(fs::exists(dir.file("saved.pgm")));
    std::size_t files = 0;
    for (const auto &entry : fs::directory_iterator(dir.path()))
    {
        (void)entry;
        ++files;
    }
    EXPECT_EQ(files, 2u);  // no temporary files left behind

    // The image uses map_saver's values, row 0 at the top.
    const Image8 img = srm::readGreyImage(dir.file("saved.pgm"));
    for (int y = 0; y < map.geometry.height; ++y)
        for (int x = 0; x < map.geometry.width; ++x)
        {
            const std::int8_t v = map.data[map.geometry.linear(Index(x, y))];
            const int expected = v == 0 ? 254 : (v == 100 ? 0 : 205);
            ASSERT_EQ(img.at(x, map.geometry.height - 1 - y), expected);
        }
}

TEST(MapIO, SaveWritesStatesOfScaleData)
{
    TempDir dir;
    MapFile map;
    map.geometry.width = 4;
    map.geometry.height = 1;
    map.meta.mode = MapMode::Scale;
    map.data = {10, 90, 50, -1};
    srm::saveMap(dir.file("s.yaml"), map);
    EXPECT_EQ(srm::loadMap(dir.file("s.yaml")).data, (std::vector<std::int8_t>{0, 100, -1, -1}));
}

TEST(MapIO, SaveDoesNotReuseSourceImageName)
{
    MapFixture f;
    MapFile map = srm::loadMap(f.yaml);
    const std::string original = readBytes(f.dir.file("m.pgm"));
    map.data.assign(map.data.size(), 0);
    srm::saveMap(f.dir.file("copy.yaml"), map);
    EXPECT_EQ(readBytes(f.dir.file("m.pgm")), original);
    EXPECT_EQ(srm::loadMap(f.dir.file("copy.yaml")).meta.image, "copy.pgm");
}

TEST(MapIO, SaveRejectsInconsistentMap)
{
    TempDir dir;
    MapFile map;
    map.geometry.width = 3;
    map.geometry.height = 2;
    map.data.assign(5, 0);
    EXPECT_THROW(srm::saveMap(dir.file("a.yaml"), map), srm::InvalidArgument);
    map.data.assign(6, 0);
    map.geometry.resolution = 0.0;
    EXPECT_THROW(srm::saveMap(dir.file("a.yaml"), map), srm::InvalidArgument);
    map.geometry.resolution = 0.05;
    EXPECT_THROW(srm::saveMap(dir.file("a.pgm"), map), srm::InvalidArgument);
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(MapIO, SaveIntoMissingFolderThrowsFileError)
{
    TempDir dir;
    MapFile map;
    map.geometry.width = 1;
    map.geometry.height = 1;
    map.data = {0};
    EXPECT_THROW(srm::saveMap(dir.file("none/a.yaml"), map), srm::FileError);
}

// ------------------------------------------------------------------ bad input: one test per case

TEST(MapIO, MissingYamlFile)
{
    TempDir dir;
    expectFileError([&] { srm::loadMap(dir.file("none.yaml")); }, dir.file("none.yaml"), "", {"does not exist"});
}

TEST(MapIO, MalformedYaml)
{
    MapFixture f("image: m.pgm\nresolution: [0.1\norigin: [0, 0, 0]\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "", {"malformed YAML", "line"});
}

TEST(MapIO, YamlIsNotAMapping)
{
    MapFixture f("- just\n- a list\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "", {"expected a YAML mapping", "a list"});
}

TEST(MapIO, EmptyYaml)
{
    MapFixture f("");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "", {"expected a YAML mapping", "no value"});
}

TEST(MapIO, MissingImageField)
{
    MapFixture f("resolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "image", {"missing"});
}

TEST(MapIO, MissingResolutionField)
{
    MapFixture f("image: m.pgm\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "resolution", {"missing"});
}

TEST(MapIO, MissingOriginField)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "origin", {"missing"});
}

TEST(MapIO, MissingOccupiedThreshField)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "occupied_thresh", {"missing"});
}

TEST(MapIO, MissingFreeThreshField)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "free_thresh", {"missing"});
}

TEST(MapIO, ImageFieldNotAString)
{
    MapFixture f("image: [a, b]\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "image", {"a list", "line 1"});
}

TEST(MapIO, ResolutionNotANumber)
{
    MapFixture f("image: m.pgm\nresolution: abc\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "resolution", {"expected a number", "'abc'", "line 2"});
}

TEST(MapIO, ResolutionEmpty)
{
    MapFixture f("image: m.pgm\nresolution:\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "resolution", {"expected a number", "no value"});
}

TEST(MapIO, NegativeResolution)
{
    MapFixture f("image: m.pgm\nresolution: -0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "resolution", {"'-0.05'", "positive"});
}

TEST(MapIO, ZeroResolution)
{
    MapFixture f("image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "resolution", {"'0'", "positive"});
}

TEST(MapIO, InfiniteResolution)
{
    MapFixture f("image: m.pgm\nresolution: .inf\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "resolution", {"'.inf'", "finite"});
}

TEST(MapIO, NanOrigin)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [.nan, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "origin", {"'.nan'", "not a finite number"});
}

TEST(MapIO, OriginNotANumber)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, y, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "origin", {"expected a number", "'y'"});
}

TEST(MapIO, OriginWrongLength)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "origin", {"3 numbers", "list of 2"});
}

TEST(MapIO, OriginNotAList)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: 5\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "origin", {"expected [x, y, yaw]", "'5'"});
}

TEST(MapIO, NonZeroYaw)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "origin", {"yaw '0.5'", "not supported"});
}

TEST(MapIO, OccupiedThreshAboveOne)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 1.5\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "occupied_thresh", {"'1.5'", "[0, 1]"});
}

TEST(MapIO, FreeThreshNegative)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: -0.1\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "free_thresh", {"'-0.1'", "[0, 1]"});
}

TEST(MapIO, FreeThreshNotBelowOccupiedThresh)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.5\nfree_thresh: 0.5\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "free_thresh", {"'0.5'", "smaller than occupied_thresh"});
}

TEST(MapIO, ThresholdNotANumber)
{
    MapFixture f("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: high\nfree_thresh: 0.1\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "occupied_thresh", {"'high'"});
}

TEST(MapIO, UnknownMode)
{
    MapFixture f(
        "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
        "mode: fancy\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "mode", {"'fancy'", "trinary, scale or raw"});
}

TEST(MapIO, BadNegate)
{
    MapFixture f(
        "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
        "negate: 2\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "negate", {"'2'", "0, 1, true or false"});
}

TEST(MapIO, MissingImageFile)
{
    MapFixture f("image: gone.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.yaml, "image",
                    {"'gone.pgm'", "does not exist", f.dir.file("gone.pgm")});
}

TEST(MapIO, WrongImageMagic)
{
    MapFixture f;
    writeBytes(f.dir.file("m.pgm"), "BM6 not an image");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.dir.file("m.pgm"), "magic", {"unknown image format", "'BM6"});
}

TEST(MapIO, TruncatedPgmHeader)
{
    MapFixture f;
    writeBytes(f.dir.file("m.pgm"), "P5\n3");
    expectFileError([&] { srm::loadMap(f.yaml); }, f.dir.file("m.pgm"), "header", {"truncated", "height"});
}

TEST(MapIO, PgmShorterThanHeader)
{
    MapFixture f;
    writeBytes(f.dir.file("m.pgm"), std::string("P5\n3 3\n255\n") + std::string(6, '\xfe'));
    expectFileError([&] { srm::loadMap(f.yaml); }, f.dir.file("m.pgm"), "data", {"3 x 3", "9 bytes", "only 6 bytes"});
}

TEST(MapIO, CorruptPng)
{
    TempDir dir;
    srm::writePng(dir.file("c.png"), grey(8, 8, std::vector<std::uint8_t>(64, 254)));
    std::string bytes = readBytes(dir.file("c.png"));
    writeBytes(dir.file("c.png"), bytes.substr(0, 40));
    writeBytes(dir.file("c.yaml"),
               "image: c.png\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    expectFileError([&] { srm::loadMap(dir.file("c.yaml")); }, dir.file("c.png"), "png", {"corrupt PNG"});
}
