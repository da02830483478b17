#include <gtest/gtest.h>

#include "TestUtils.h"

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/Image.h"
#include "srm/LabelMap.h"
#include "srm/MapIO.h"

namespace fs = std::filesystem;
using srm::Index;
using srm::LabelMap;
using srm::PlaceType;
using srm::RegionInfo;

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
            for (const auto &p : parts)
                EXPECT_NE(message.find(p), std::string::npos) << "message '" << message << "' lacks '" << p << "'";
        }
    }

    const char *const header = "image: l.pgm\nresolution: 0.05\norigin: [1.0, -2.0, 0.0]\n";

    /** A folder with l.pgm (3 x 2 ids: top row 1 1 0, bottom row 2 0 7) and labels.yaml holding \a yaml. */
    struct LabelFixture
    {
        TempDir dir;
        std::string yaml;

        explicit LabelFixture(const std::string &yamlText)
        {
            srm::writePgm16(dir.file("l.pgm"), {1, 1, 0, 2, 0, 7}, 3, 2);
            yaml = dir.file("labels.yaml");
            writeBytes(yaml, yamlText);
        }
    };

    const std::string goodRegions =
        "regions:\n"
        "  - {id: 7, name: hall, type: connection}\n"
        "  - {id: 1, name: kitchen, type: room}\n"
        "  - id: 2\n"
        "    name: \"living room\"\n"
        "    type: Room\n";

    LabelMap makeLabels()
    {
        LabelMap labels;
        labels.geometry.resolution = 0.05;
        labels.geometry.origin = srm::Position(-3.25, 0.7);
        labels.geometry.width = 11;
        labels.geometry.height = 6;
        labels.regions = {{3, "corridor \"A\"\\east", PlaceType::Connection},
                          {1, "room: one", PlaceType::Room},
                          {300, "", PlaceType::Room}};
        const std::uint16_t ids[4] = {0, 1, 3, 300};
        for (std::size_t i = 0; i < labels.geometry.cellCount(); ++i)
            labels.cells.push_back(ids[(i * 7) % 4]);
        return labels;
    }
}  // namespace

TEST(LabelMap, PlaceTypeNames)
{
    EXPECT_STREQ(srm::toString(PlaceType::Room), "room");
    EXPECT_STREQ(srm::toString(PlaceType::Connection), "connection");
    EXPECT_EQ(srm::placeTypeFromString("room"), PlaceType::Room);
    EXPECT_EQ(srm::placeTypeFromString("connection"), PlaceType::Connection);
    EXPECT_EQ(srm::placeTypeFromString("corridor"), PlaceType::Connection);
    EXPECT_EQ(srm::placeTypeFromString("hall"), PlaceType::Connection);
    EXPECT_EQ(srm::placeTypeFromString("Room"), PlaceType::Room);
    EXPECT_EQ(srm::placeTypeFromString("CORRIDOR"), PlaceType::Connection);
    EXPECT_FALSE(srm::placeTypeFromString("kitchen").has_value());
    EXPECT_FALSE(srm::placeTypeFromString("").has_value());
    EXPECT_FALSE(srm::placeTypeFromString(" room").has_value());
}

TEST(LabelMap, RegionLookup)
{
    const LabelMap labels = makeLabels();
    ASSERT_NE(labels.region(3), nullptr);
    EXPECT_EQ(labels.region(3)->type, PlaceType::Connection);
    EXPECT_EQ(labels.region(2), nullptr);
    EXPECT_EQ(labels.regionAt(Index(-1, 0)), 0);
    EXPECT_EQ(labels.regionAt(Index(1, 0)), labels.cells[1]);
}

TEST(LabelMap, LoadsRegionsAndFlipsRows)
{
    LabelFixture f(header + goodRegions);
    const LabelMap labels = srm::loadLabelMap(f.yaml);
    EXPECT_EQ(labels.geometry.width, 3);
    EXPECT_EQ(labels.geometry.height, 2);
    EXPECT_DOUBLE_EQ(labels.geometry.resolution, 0.05);
    EXPECT_EQ(labels.geometry.origin, srm::Position(1.0, -2.0));
    EXPECT_EQ(labels.cells, (std::vector<std::uint16_t>{2, 0, 7, 1, 1, 0}));
    EXPECT_EQ(labels.regionAt(Index(0, 1)), 1);
    EXPECT_EQ(labels.regionAt(Index(2, 0)), 7);
    ASSERT_EQ(labels.regions.size(), 3u);  // sorted by id
    EXPECT_EQ(labels.regions[0].id, 1);
    EXPECT_EQ(labels.regions[0].name, "kitchen");
    EXPECT_EQ(labels.regions[1].id, 2);
    EXPECT_EQ(labels.regions[1].name, "living room");
    EXPECT_EQ(labels.regions[1].type, PlaceType::Room);
    EXPECT_EQ(labels.regions[2].id, 7);
    EXPECT_EQ(labels.regions[2].type, PlaceType::Connection);
}

TEST(LabelMap, NameIsOptionalAndUnusedRegionsAllowed)
{
    LabelFixture f(std::string(header) +
                   "regions: [{id: 1, type: room}, {id: 2, type: room}, {id: 7, type: hall},"
                   " {id: 9, type: room}]\n");
    const LabelMap labels = srm::loadLabelMap(f.yaml);
    ASSERT_EQ(labels.regions.size(), 4u);
    EXPECT_EQ(labels.regions[0].name, "");
}

TEST(LabelMap, SaveLoadRoundTrip)
{
    TempDir dir;
    const LabelMap labels = makeLabels();
    srm::saveLabelMap(dir.file("labels.yaml"), labels);
    EXPECT_TRUE(fs::exists(dir.file("labels.pgm")));
    const LabelMap back = srm::loadLabelMap(dir.file("labels.yaml"));
    EXPECT_EQ(back.geometry, labels.geometry);
    EXPECT_EQ(back.cells, labels.cells);
    ASSERT_EQ(back.regions.size(), 3u);
    const int ids[3] = {1, 3, 300};
    for (std::size_t i = 0; i < 3; ++i)
    {
        const RegionInfo *original = labels.region(ids[i]);
        ASSERT_NE(original, nullptr);
        EXPECT_EQ(back.regions[i].id, ids[i]);
        EXPECT_EQ(back.regions[i].name, original->name);
        EXPECT_EQ(back.regions[i].type, original->type);
    }
    std::size_t files = 0;
    for (const auto &entry : fs::directory_iterator(dir.path()))
    {
        (void)entry;
        ++files;
    }
    EXPECT_EQ(files, 2u);
}

TEST(LabelMap, SaveLoadWithoutRegions)
{
    TempDir dir;
    LabelMap labels;
    labels.geometry.width = 2;
    labels.geometry.height = 2;
    labels.cells.assign(4, 0);
    srm::saveLabelMap(dir.file("empty.yaml"), labels);
    const LabelMap back = srm::loadLabelMap(dir.file("empty.yaml"));
    EXPECT_TRUE(back.regions.empty());
    EXPECT_EQ(back.cells, labels.cells);
}

TEST(LabelMap, SaveRejectsInconsistentLayer)
{
    TempDir dir;
    LabelMap labels = makeLabels();
    labels.cells.push_back(0);
    EXPECT_THROW(srm::saveLabelMap(dir.file("a.yaml"), labels), srm::InvalidArgument);
    labels = makeLabels();
    labels.regions.push_back({3, "again", PlaceType::Room});
    EXPECT_THROW(srm::saveLabelMap(dir.file("a.yaml"), labels), srm::InvalidArgument);
    labels = makeLabels();
    labels.regions[0].id = 0;
    EXPECT_THROW(srm::saveLabelMap(dir.file("a.yaml"), labels), srm::InvalidArgument);
    labels = makeLabels();
    labels.regions.pop_back();  // cells still hold id 300
    EXPECT_THROW(srm::saveLabelMap(dir.file("a.yaml"), labels), srm::InvalidArgument);
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

// ------------------------------------------------------------------ bad input: one test per case

TEST(LabelMap, MissingYamlFile)
{
    TempDir dir;
    expectFileError([&] { srm::loadLabelMap(dir.file("none.yaml")); }, dir.file("none.yaml"), "", {"does not exist"});
}

TEST(LabelMap, MalformedYaml)
{
    LabelFixture f(header + std::string("regions: [{id: 1, type: room}\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "", {"malformed YAML", "line"});
}

TEST(LabelMap, MissingRegions)
{
    LabelFixture f(header);
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions", {"missing"});
}

TEST(LabelMap, RegionsNotAList)
{
    LabelFixture f(header + std::string("regions: {id: 1}\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions", {"expected a list", "a mapping"});
}

TEST(LabelMap, RegionEntryNotAMapping)
{
    LabelFixture f(header + std::string("regions: [{id: 1, type: room}, 5]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[1]", {"expected a mapping", "'5'"});
}

TEST(LabelMap, MissingId)
{
    LabelFixture f(header + std::string("regions: [{name: a, type: room}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[0].id", {"missing"});
}

TEST(LabelMap, IdNotAnInteger)
{
    LabelFixture f(header + std::string("regions: [{id: 1.5, type: room}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[0].id", {"expected an integer", "'1.5'"});
}

TEST(LabelMap, IdZero)
{
    LabelFixture f(header + std::string("regions: [{id: 0, type: room}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[0].id", {"0 is not in [1, 65535]"});
}

TEST(LabelMap, IdNegative)
{
    LabelFixture f(header + std::string("regions: [{id: -4, type: room}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[0].id", {"-4 is not in [1, 65535]"});
}

TEST(LabelMap, IdTooLarge)
{
    LabelFixture f(header + std::string("regions: [{id: 65536, type: room}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[0].id", {"65536 is not in [1, 65535]"});
}

TEST(LabelMap, DuplicateId)
{
    LabelFixture f(header + std::string("regions: [{id: 1, type: room}, {id: 2, type: room}, {id: 1, type: hall}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[2].id", {"duplicate id 1", "regions[0]"});
}

TEST(LabelMap, UnknownType)
{
    LabelFixture f(header + std::string("regions: [{id: 1, type: kitchen}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[0].type",
                    {"unknown type 'kitchen'", "room or connection"});
}

TEST(LabelMap, MissingType)
{
    LabelFixture f(header + std::string("regions: [{id: 1, name: a}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[0].type", {"missing"});
}

TEST(LabelMap, NameNotAString)
{
    LabelFixture f(header + std::string("regions: [{id: 1, name: [a, b], type: room}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions[0].name", {"a list"});
}

TEST(LabelMap, ImageIdNotListed)
{
    LabelFixture f(header + std::string("regions: [{id: 1, type: room}, {id: 2, type: room}]\n"));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "regions",
                    {"region id 7", "'l.pgm'", "column 2, row 1", "no region lists it"});
}

TEST(LabelMap, MissingImageField)
{
    LabelFixture f("resolution: 0.05\norigin: [0, 0, 0]\n" + goodRegions);
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "image", {"missing"});
}

TEST(LabelMap, MissingImageFile)
{
    LabelFixture f("image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + goodRegions);
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "image", {"'gone.pgm'", "does not exist"});
}

TEST(LabelMap, ImageIsNotAPgm)
{
    LabelFixture f(header + goodRegions);
    srm::Image8 img;
    img.width = 3;
    img.height = 2;
    img.pixels.assign(6, 1);
    srm::writePng(f.dir.file("l.pgm"), img);  // PNG content under the .pgm name
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.dir.file("l.pgm"), "magic", {"P5 or P2 PGM"});
}

TEST(LabelMap, TruncatedImage)
{
    LabelFixture f(header + goodRegions);
    writeBytes(f.dir.file("l.pgm"), std::string("P5\n3 2\n65535\n\x00\x01\x00", 16));
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.dir.file("l.pgm"), "data", {"12 bytes", "only 3 bytes"});
}

TEST(LabelMap, NegativeResolution)
{
    LabelFixture f("image: l.pgm\nresolution: -1\norigin: [0, 0, 0]\n" + goodRegions);
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "resolution", {"'-1'", "positive"});
}

TEST(LabelMap, NonZeroYaw)
{
    LabelFixture f("image: l.pgm\nresolution: 0.05\norigin: [0, 0, 3.14]\n" + goodRegions);
    expectFileError([&] { srm::loadLabelMap(f.yaml); }, f.yaml, "origin", {"yaw '3.14'"});
}
