// Accuracy of the GeometricLabeller against ground truth: the four embedded test maps (their label layers give room
// ids and room / connection types) and, as an optional check skipped when SRM_SHARED_MAPS_DIR is absent, the real
// maps with ground-truth rooms (see ../shared/maps/real/SOURCES.md).
//
// Scores, on the fully known map (OccupancyGrid::fromMap):
//   - type accuracy: fraction of the ground-truth labelled free cells whose predicted place type (room / connection)
//     is the true one (a cell without a predicted label counts as wrong);
//   - region score: for each ground-truth region, the IoU (over free cells) of the predicted region that overlaps
//     it most, averaged over the ground-truth regions.
// The real maps' ground truth has rooms but no types: their true type is what classifyRegions() gives the
// ground-truth regions, so their type accuracy measures how the segmentation alone changes the types.
//
// Set SRM_SEMANTIC_FIGURES=<dir> to write the segmentations as PNG (semantic_<map>.png) into <dir>.
// Print the numbers with: build/bin/test_GeometricLabellerAccuracy (or ctest -R GeometricLabellerAccuracy -V).

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "srm/Image.h"
#include "srm/MapIO.h"
#include "srm/OccupancyGrid.h"
#include "srm/SemanticMap.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Render.h"

namespace fs = std::filesystem;
using srm::CellState;
using srm::LabelMap;
using srm::PlaceType;

namespace
{
    struct Scores
    {
        double typeAccuracy{0.0};
        double regionScore{0.0};
        std::size_t truthRegions{0};
        std::size_t predictedRegions{0};
    };

    PlaceType typeOf(const LabelMap &labels, int id)
    {
        const srm::RegionInfo *r = labels.region(id);
        return r != nullptr ? r->type : PlaceType::Room;
    }

    /// Scores of \a predicted against \a truth over the cells that are Free in \a grid and labelled in \a truth.
    Scores score(const srm::OccupancyGrid &grid, const LabelMap &truth, const LabelMap &predicted)
    {
        Scores s;
        std::size_t cells = 0, correct = 0;
        std::map<int, std::size_t> truthArea, predictedArea;
        std::map<std::pair<int, int>, std::size_t> overlap;
        for (std::size_t i = 0; i < truth.cells.size(); ++i)
        {
            if (grid.state(i) != CellState::Free)
                continue;
            const int t = truth.cells[i];
            const int p = predicted.cells[i];
            if (p != 0)
                ++predictedArea[p];
            if (t == 0)
                continue;
            ++cells;
            ++truthArea[t];
            if (p != 0)
            {
                ++overlap[{t, p}];
                if (typeOf(truth, t) == typeOf(predicted, p))
                    ++correct;
            }
        }
        s.typeAccuracy = cells > 0 ? static_cast<double>(correct) / static_cast<double>(cells) : 0.0;
        std::map<int, double> best;
        for (const auto &[key, n] : overlap)
        {
            const double iou = static_cast<double>(n) /
                               static_cast<double>(truthArea[key.first] + predictedArea[key.second] - n);
            best[key.first] = std::max(best[key.first], iou);
        }
        double sum = 0.0;
        for (const auto &[t, area] : truthArea)
            sum += best[t];
        s.truthRegions = truthArea.size();
        s.predictedRegions = predictedArea.size();
        s.regionScore = truthArea.empty() ? 0.0 : sum / static_cast<double>(truthArea.size());
        return s;
    }

    /// Segment \a grid; returns the smallest CPU time of a few runs [ms] (CPU time: these machines are shared, and
    /// wall time under load says little; this is a report, not an assertion).
    double segmentTimed(srm::GeometricLabeller &labeller, const srm::OccupancyGrid &grid)
    {
        double bestMs = 1e300;
        for (int run = 0; run < 5; ++run)
        {
            const std::clock_t t0 = std::clock();
            labeller.segment(grid);
            const std::clock_t t1 = std::clock();
            bestMs = std::min(bestMs, 1000.0 * static_cast<double>(t1 - t0) / CLOCKS_PER_SEC);
        }
        return bestMs;
    }

    void maybeWriteFigure(const std::string &name, const srm::MapFile &map, const LabelMap &labels)
    {
        const char *dir = std::getenv("SRM_SEMANTIC_FIGURES");
        if (dir == nullptr || *dir == '\0')
            return;
        srm::evaluation::PreviewOptions options;
        options.scale = map.geometry.width < 500 ? 2 : 1;
        const srm::evaluation::MapCanvas canvas = srm::evaluation::previewCanvas(map, &labels, options);
        canvas.save(std::string(dir) + "/semantic_" + name + ".png");
    }

    void report(const std::string &name, const Scores &s, double ms, const srm::GridGeometry &g)
    {
        std::printf("%-18s %4d x %-4d  type accuracy %.3f  region score %.3f  (%zu true regions, %zu predicted)  "
                    "segment %.1f ms CPU\n",
                    name.c_str(), g.width, g.height, s.typeAccuracy, s.regionScore, s.truthRegions,
                    s.predictedRegions, ms);
        std::fflush(stdout);
    }

    struct Bounds
    {
        const char *map;
        double typeAccuracy;
        double regionScore;
    };
}  // namespace

class EmbeddedMapAccuracy : public ::testing::TestWithParam<Bounds>
{
};

TEST_P(EmbeddedMapAccuracy, FullyKnownMapMatchesGroundTruth)
{
    const Bounds &b = GetParam();
    const srm::evaluation::RenderedMap rendered = srm::evaluation::renderEmbeddedMap(b.map, 0.05);
    const srm::OccupancyGrid grid = srm::OccupancyGrid::fromMap(rendered.map);
    srm::GeometricLabeller labeller;
    const double ms = segmentTimed(labeller, grid);
    const Scores s = score(grid, rendered.labels, labeller.labels());
    report(b.map, s, ms, grid.geometry());
    RecordProperty("type_accuracy", std::to_string(s.typeAccuracy));
    RecordProperty("region_score", std::to_string(s.regionScore));
    RecordProperty("segment_ms", std::to_string(ms));
    maybeWriteFigure(b.map, rendered.map, labeller.labels());
    EXPECT_GE(s.typeAccuracy, b.typeAccuracy);
    EXPECT_GE(s.regionScore, b.regionScore);
}

// Lower bounds with a margin below the measured values (see the printed numbers).
const Bounds embeddedBounds[] = {
    {"map1", 0.90, 0.90},  // measured 0.955, 0.992
    {"map2", 0.90, 0.85},  // measured 0.997, 0.912
    {"map3", 0.90, 0.85},  // measured 0.993, 0.907
    {"map4", 0.80, 0.65},  // measured 0.879, 0.747: the office corridor and the lobby are one region
};

namespace
{
    std::string embeddedName(const ::testing::TestParamInfo<Bounds> &param)
    {
        return param.param.map;
    }
}  // namespace

INSTANTIATE_TEST_SUITE_P(EmbeddedMaps, EmbeddedMapAccuracy, ::testing::ValuesIn(embeddedBounds), embeddedName);

// ------------------------------------------------------------------------------------------------------------------
// Optional: real maps with ground-truth rooms.

namespace
{
    std::string mapsDir()
    {
        return SRM_SHARED_MAPS_DIR;
    }

    /// Ground-truth rooms of a *_gt_segmentation.png (SOURCES.md): 4-connected components of pixels >= 250, without
    /// the components under 1 m^2. Region types come from classifyRegions() on \a grid.
    LabelMap groundTruthRooms(const std::string &path, const srm::OccupancyGrid &grid)
    {
        const srm::Image8 img = srm::readGreyImage(path);
        const srm::GridGeometry &g = grid.geometry();
        EXPECT_EQ(img.width, g.width);
        EXPECT_EQ(img.height, g.height);
        LabelMap labels;
        labels.geometry = g;
        labels.cells.assign(g.cellCount(), 0);
        const auto bright = [&](int x, int y) {
            const int row = g.height - 1 - y;
            return img.pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) +
                              static_cast<std::size_t>(x)] >= 250;
        };
        const auto minCells = static_cast<std::size_t>(1.0 / g.cellArea());
        std::vector<int> seen(g.cellCount(), 0);
        std::vector<srm::Index> stack, component;
        int next = 1;
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                const std::size_t i = g.linear(srm::Index(x, y));
                if (seen[i] != 0 || !bright(x, y))
                    continue;
                seen[i] = 1;
                stack.assign(1, srm::Index(x, y));
                component.clear();
                while (!stack.empty())
                {
                    const srm::Index c = stack.back();
                    stack.pop_back();
                    component.push_back(c);
                    const srm::Index nb[4] = {c + srm::Index(1, 0), c - srm::Index(1, 0), c + srm::Index(0, 1),
                                              c - srm::Index(0, 1)};
                    for (const srm::Index &m : nb)
                        if (g.contains(m) && seen[g.linear(m)] == 0 && bright(m.x(), m.y()))
                        {
                            seen[g.linear(m)] = 1;
                            stack.push_back(m);
                        }
                }
                if (component.size() < minCells || next > 65535)
                    continue;
                for (const srm::Index &c : component)
                    labels.cells[g.linear(c)] = static_cast<std::uint16_t>(next);
                ++next;
            }
        labels.regions = srm::classifyRegions(grid, labels);
        return labels;
    }

    struct RealBounds
    {
        const char *map;
        double typeAccuracy;
        double regionScore;
    };

    class RealMapAccuracy : public ::testing::TestWithParam<RealBounds>
    {
    };
}  // namespace

TEST_P(RealMapAccuracy, FullyKnownMapMatchesGroundTruthRooms)
{
    std::error_code ec;
    if (!fs::is_directory(mapsDir(), ec))
        GTEST_SKIP() << mapsDir() << " is absent";
    const RealBounds &b = GetParam();
    const srm::MapFile map = srm::loadMap(mapsDir() + "/" + b.map + ".yaml");
    const srm::OccupancyGrid grid = srm::OccupancyGrid::fromMap(map);
    const LabelMap truth = groundTruthRooms(mapsDir() + "/" + b.map + "_gt_segmentation.png", grid);
    srm::GeometricLabeller labeller;
    const double ms = segmentTimed(labeller, grid);
    const Scores s = score(grid, truth, labeller.labels());
    report(b.map, s, ms, grid.geometry());
    RecordProperty("type_accuracy", std::to_string(s.typeAccuracy));
    RecordProperty("region_score", std::to_string(s.regionScore));
    maybeWriteFigure(b.map, map, labeller.labels());
    EXPECT_GE(s.typeAccuracy, b.typeAccuracy);
    EXPECT_GE(s.regionScore, b.regionScore);
}

const RealBounds realBounds[] = {
    {"Freiburg79_scan", 0.90, 0.90},  // measured 1.000, 0.996 (its rooms meet through narrow openings only)
    {"lab_intel", 0.70, 0.45},        // measured 0.800, 0.535: rooms with openings wider than a door merge
    {"lab_a_scan", 0.90, 0.50},       // measured 0.999, 0.574
    {"office_d", 0.90, 0.90},         // measured 1.000, 0.989
};

namespace
{
    std::string realName(const ::testing::TestParamInfo<RealBounds> &param)
    {
        std::string s = param.param.map;
        for (char &c : s)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return s;
    }
}  // namespace

INSTANTIATE_TEST_SUITE_P(SharedMaps, RealMapAccuracy, ::testing::ValuesIn(realBounds), realName);
