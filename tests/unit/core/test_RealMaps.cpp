// Optional checks on the six public real-world maps in SRM_SHARED_MAPS_DIR (../shared/maps/real, see its
// SOURCES.md). Every test is skipped when that folder is absent, as in a user's fresh clone.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <string>

#include "srm/Image.h"
#include "srm/MapIO.h"

namespace fs = std::filesystem;
using srm::CellState;

namespace
{
    struct RealMap
    {
        const char *name;  ///< YAML stem
        int width;         ///< [pixels], from SOURCES.md
        int height;
        double documentedFreeArea;  ///< [m^2], from SOURCES.md (rounded to 1 m^2)
        std::size_t freeCells;      ///< measured with map_server semantics (regression pin)
    };

    // Free cells as measured with this loader; the areas in the comments are freeCells * 0.05^2.
    const RealMap realMaps[] = {
        {"aws_small_house", 500, 500, 158.0, 63021},      // 157.55 m^2
        {"willow-full-0.05", 1165, 945, 1214.0, 549308},  // 1373.27 m^2, see RealMapsWillow below
        {"Freiburg79_scan", 800, 544, 321.0, 128193},     // 320.48 m^2
        {"lab_intel", 763, 708, 772.0, 308928},           // 772.32 m^2
        {"lab_a_scan", 824, 708, 902.0, 360596},          // 901.49 m^2
        {"office_d", 1122, 661, 882.0, 352761},           // 881.90 m^2
    };

    /// Relative tolerance on the free area against SOURCES.md: the measured values are within 0.3 %.
    constexpr double freeAreaTolerance = 0.01;

    std::string mapsDir()
    {
        return SRM_SHARED_MAPS_DIR;
    }

    bool haveMaps()
    {
        std::error_code ec;
        return fs::is_directory(mapsDir(), ec);
    }

    const RealMap segmentedMaps[] = {realMaps[2], realMaps[3], realMaps[4], realMaps[5]};

    void PrintTo(const RealMap &m, std::ostream *os)
    {
        *os << m.name;
    }

    class RealMaps : public ::testing::TestWithParam<RealMap>
    {
    };

    class RealMapsSegmentation : public ::testing::TestWithParam<RealMap>
    {
    };

    std::string paramName(const ::testing::TestParamInfo<RealMap> &info)
    {
        std::string s = info.param.name;
        for (char &c : s)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return s;
    }
}  // namespace

TEST_P(RealMaps, SizeAndFreeAreaMatchSources)
{
    if (!haveMaps())
        GTEST_SKIP() << mapsDir() << " is absent";
    const RealMap &m = GetParam();
    const srm::MapFile map = srm::loadMap(mapsDir() + "/" + m.name + ".yaml");
    EXPECT_EQ(map.geometry.width, m.width);
    EXPECT_EQ(map.geometry.height, m.height);
    EXPECT_DOUBLE_EQ(map.geometry.resolution, 0.05);
    ASSERT_EQ(map.data.size(), map.geometry.cellCount());

    const std::size_t freeCells = map.count(CellState::Free);
    const double freeArea = static_cast<double>(freeCells) * map.geometry.cellArea();
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", freeArea);
    RecordProperty("free_area_m2", text);
    EXPECT_EQ(freeCells, m.freeCells) << "free area " << text << " m^2";
    if (std::string(m.name) != "willow-full-0.05")
    {
        EXPECT_NEAR(freeArea, m.documentedFreeArea, freeAreaTolerance * m.documentedFreeArea);
    }
    EXPECT_EQ(map.count(CellState::Free) + map.count(CellState::Occupied) + map.count(CellState::Unknown),
              map.geometry.cellCount());
}

TEST_P(RealMapsSegmentation, SizeMatchesMap)
{
    if (!haveMaps())
        GTEST_SKIP() << mapsDir() << " is absent";
    const RealMap &m = GetParam();
    const srm::Image8 seg = srm::readGreyImage(mapsDir() + "/" + m.name + "_gt_segmentation.png");
    EXPECT_EQ(seg.width, m.width);
    EXPECT_EQ(seg.height, m.height);
    EXPECT_EQ(seg.channels, 1);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, RealMaps, ::testing::ValuesIn(realMaps), paramName);
INSTANTIATE_TEST_SUITE_P(SharedMaps, RealMapsSegmentation, ::testing::ValuesIn(segmentedMaps), paramName);

// willow-full-0.05 is a noisy SLAM map using every grey level. With map_server's thresholds (0.65 / 0.196, as its
// YAML says) 1373.27 m^2 are free; the 1214 m^2 of SOURCES.md is the area of pixels brighter than 250.
TEST(RealMapsWillow, DocumentedFreeAreaCountsPixelsAbove250)
{
    if (!haveMaps())
        GTEST_SKIP() << mapsDir() << " is absent";
    const srm::Image8 img = srm::readGreyImage(mapsDir() + "/willow-full-0.05.pgm");
    std::size_t bright = 0;
    for (const std::uint8_t v : img.pixels)
        bright += v > 250 ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(bright) * 0.05 * 0.05, 1214.0, freeAreaTolerance * 1214.0);
}
