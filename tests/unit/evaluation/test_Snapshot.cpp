/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <ompl/util/Console.h>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"

namespace fs = std::filesystem;

using srm::CellState;
using srm::EdgeValidity;
using srm::GridGeometry;
using srm::Index;
using srm::MapFile;
using srm::OccupancyGrid;
using srm::Pose2D;
using srm::Position;
using srm::RoadMap;
using srm::evaluation::ExplorationSnapshot;
using srm::evaluation::loadSnapshot;
using srm::evaluation::saveSnapshot;
using srm::evaluation::ScriptedTour;
using srm::evaluation::toMapFile;
using srm::evaluation::TourRecorder;
using srm::evaluation::TourRecorderOptions;
using srm::evaluation::World;

namespace
{
    template <typename E, typename F>
    void expectThrowContaining(F &&f, const std::vector<std::string> &parts)
    {
        try
        {
            f();
            ADD_FAILURE() << "no exception thrown";
        }
        catch (const E &e)
        {
            const std::string message = e.what();
            for (const auto &p : parts)
                EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
        }
    }

    /** A scratch folder, removed with its content at the end of the scope. */
    class TempDir
    {
    public:
        explicit TempDir(const std::string &name)
          : path_(fs::temp_directory_path() / ("srm_test_Snapshot_" + std::to_string(::getpid()) + "_" + name))
        {
            fs::remove_all(path_);
            fs::create_directories(path_);
        }
        ~TempDir()
        {
            std::error_code ec;
            fs::remove_all(path_, ec);
        }
        const fs::path &path() const
        {
            return path_;
        }

    private:
        fs::path path_;
    };

    /** map1 at 0.1 m, its tour, shared by the tests (built once). */
    struct Scene
    {
        std::unique_ptr<World> world;
        std::unique_ptr<ScriptedTour> tour;
    };

    const Scene &scene()
    {
        static const Scene s = []
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            Scene sc;
            const auto r = srm::evaluation::renderEmbeddedMap("map1", 0.1);
            sc.world = std::make_unique<World>(r.map, r.labels, r.name, r.start);
            sc.tour = std::make_unique<ScriptedTour>(*sc.world);
            return sc;
        }();
        return s;
    }

    TourRecorderOptions fastOptions(std::uint_fast32_t seed = 7)
    {
        TourRecorderOptions o;
        o.seed = seed;
        o.laser.beams = 360;
        return o;
    }

    void expectSameStates(const OccupancyGrid &a, const OccupancyGrid &b)
    {
        ASSERT_EQ(a.geometry(), b.geometry());
        std::size_t differ = 0;
        for (std::size_t i = 0; i < a.geometry().cellCount(); ++i)
            differ += a.state(i) != b.state(i) ? 1 : 0;
        EXPECT_EQ(differ, 0u);
        for (const CellState s : {CellState::Free, CellState::Occupied, CellState::Unknown})
            EXPECT_EQ(a.count(s), b.count(s));
    }

    void expectSameRoadMap(const RoadMap &a, const RoadMap &b)
    {
        ASSERT_EQ(a.vertexCount(), b.vertexCount());
        ASSERT_EQ(a.edges(), b.edges());
        for (std::size_t v = 0; v < a.vertexCount(); ++v)
        {
            const auto &x = a.vertex(v), &y = b.vertex(v);
            EXPECT_EQ(x.position, y.position) << "vertex " << v;
            EXPECT_EQ(x.label, y.label);
            EXPECT_EQ(x.roomId, y.roomId);
            EXPECT_EQ(x.informationGain, y.informationGain);
            EXPECT_EQ(x.open, y.open);
        }
        for (const auto &[u, v] : a.edges())
        {
            const auto *e = a.edge(u, v), *f = b.edge(u, v);
            ASSERT_TRUE(e && f);
            EXPECT_EQ(e->length, f->length);
            EXPECT_EQ(e->cost, f->cost);
            EXPECT_EQ(e->validity, f->validity);
        }
    }

    void expectSamePoses(const std::vector<Pose2D> &a, const std::vector<Pose2D> &b)
    {
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i)
        {
            EXPECT_EQ(a[i].x, b[i].x);
            EXPECT_EQ(a[i].y, b[i].y);
            EXPECT_EQ(a[i].yaw, b[i].yaw);
        }
    }

    std::string readText(const fs::path &p)
    {
        std::ifstream in(p);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }

    void writeText(const fs::path &p, const std::string &text)
    {
        std::ofstream out(p, std::ios::trunc);
        out << text;
    }

    /** A snapshot of a short replay, with some edges checked and some vertex attributes set. */
    ExplorationSnapshot sampleSnapshot()
    {
        TourRecorder rec(*scene().world, *scene().tour, fastOptions());
        rec.runTo(0.15);
        RoadMap &rm = rec.roadMap();
        if (rm.vertexCount() > 3)
        {
            rm.findPath(0, rm.vertexCount() - 1, rec.segmentChecker());
            rm.vertex(1).label = srm::PlaceType::Connection;
            rm.vertex(1).roomId = 4;
            rm.vertex(2).informationGain = 1.0 / 3.0;
            rm.vertex(2).open = false;
        }
        ExplorationSnapshot s = rec.snapshot();
        s.mapName = "map1 \"quoted\": \xc3\xbc";
        return s;
    }

    /** Save \a s into a fresh folder \a dir. */
    fs::path saved(const fs::path &dir, const ExplorationSnapshot &s)
    {
        saveSnapshot(dir.string(), s);
        return dir;
    }

    /** Replace the first line of snapshot.yaml matching \a pattern (a regex on one line) with \a replacement
        (empty: delete it). */
    void editMeta(const fs::path &dir, const std::string &pattern, const std::string &replacement)
    {
        const fs::path meta = dir / "snapshot.yaml";
        const std::string text = readText(meta);
        std::istringstream in(text);
        std::string out, line;
        bool done = false;
        while (std::getline(in, line))
        {
            if (!done && std::regex_search(line, std::regex(pattern)))
            {
                done = true;
                if (!replacement.empty())
                    out += replacement + "\n";
                continue;
            }
            out += line + "\n";
        }
        ASSERT_TRUE(done) << "no line matches " << pattern;
        writeText(meta, out);
    }

    std::vector<std::string> hiddenEntries(const fs::path &dir)
    {
        std::vector<std::string> names;
        for (const auto &e : fs::directory_iterator(dir))
            if (e.path().filename().string().front() == '.')
                names.push_back(e.path().filename().string());
        return names;
    }
}  // namespace

// ---------------------------------------------------------------------------------------------- TourRecorder

TEST(TourRecorder, InitialState)
{
    const TourRecorder rec(*scene().world, *scene().tour, fastOptions());
    EXPECT_EQ(rec.stepsDone(), 0u);
    EXPECT_EQ(rec.fraction(), 0.0);
    EXPECT_FALSE(rec.done());
    EXPECT_EQ(rec.pose().x, scene().tour->poses().front().x);
    EXPECT_TRUE(rec.lastScan().ranges.empty());
    EXPECT_EQ(rec.roadMap().vertexCount(), 0u);
    EXPECT_EQ(rec.grid().count(CellState::Unknown), rec.grid().geometry().cellCount());
    EXPECT_EQ(rec.grid().geometry(), scene().world->geometry());
    EXPECT_EQ(rec.field().maxDistance(), 1.0);
}

TEST(TourRecorder, StepsAndFractions)
{
    const ScriptedTour &tour = *scene().tour;
    TourRecorder rec(*scene().world, tour, fastOptions());
    EXPECT_TRUE(rec.step());
    EXPECT_EQ(rec.stepsDone(), 1u);
    EXPECT_EQ(rec.lastScan().ranges.size(), 360u);
    EXPECT_EQ(rec.lastScan().pose.x, tour.poses()[0].x);
    EXPECT_TRUE(rec.growthTotals().rootAdded);

    EXPECT_EQ(rec.runTo(0.25), tour.poseCountAt(0.25) - 1);
    EXPECT_EQ(rec.stepsDone(), tour.poseCountAt(0.25));
    const Pose2D &p = tour.poses()[rec.stepsDone() - 1];
    EXPECT_EQ(rec.pose().x, p.x);
    EXPECT_EQ(rec.pose().y, p.y);
    EXPECT_EQ(rec.runTo(0.1), 0u);  // never backwards
    EXPECT_EQ(rec.stepsDone(), tour.poseCountAt(0.25));

    const auto &t = rec.growthTotals();
    EXPECT_EQ(t.candidates, 360u * rec.stepsDone());
    EXPECT_EQ(t.candidates, t.added + t.droppedTooClose + t.droppedNoConnection);
    EXPECT_EQ(rec.roadMap().vertexCount(), t.added + 1);  // plus the root
    EXPECT_EQ(rec.roadMap().edgeCount(), t.added);        // a tree before any repair

    rec.runTo(1.0);
    EXPECT_TRUE(rec.done());
    EXPECT_EQ(rec.fraction(), 1.0);
    EXPECT_EQ(rec.stepsDone(), tour.poses().size());
    EXPECT_FALSE(rec.step());
    EXPECT_EQ(rec.stepsDone(), tour.poses().size());
    EXPECT_EQ(rec.pose().x, tour.poses().back().x);

    expectThrowContaining<srm::InvalidArgument>([&] { rec.runTo(2.0); }, {"fraction", "2"});
}

TEST(TourRecorder, SameSeedSameResult)
{
    TourRecorder a(*scene().world, *scene().tour, fastOptions(3));
    TourRecorder b(*scene().world, *scene().tour, fastOptions(3));
    a.runTo(0.3);
    b.runTo(0.3);
    expectSameStates(a.grid(), b.grid());
    for (std::size_t i = 0; i < a.grid().geometry().cellCount(); ++i)
        ASSERT_EQ(a.grid().logOddsAt(a.grid().geometry().fromLinear(i)),
                  b.grid().logOddsAt(b.grid().geometry().fromLinear(i)));
    expectSameRoadMap(a.roadMap(), b.roadMap());

    TourRecorder c(*scene().world, *scene().tour, fastOptions(4));
    c.runTo(0.3);
    bool differs = c.roadMap().vertexCount() != a.roadMap().vertexCount();
    for (std::size_t v = 1; !differs && v < a.roadMap().vertexCount(); ++v)
        differs = a.roadMap().vertex(v).position != c.roadMap().vertex(v).position;
    EXPECT_TRUE(differs) << "another seed should give another road map";
}

TEST(TourRecorder, FieldMatchesFullRecompute)
{
    TourRecorder rec(*scene().world, *scene().tour, fastOptions());
    for (const double f : {0.1, 0.4})
    {
        rec.runTo(f);
        srm::DistanceField fresh(rec.grid().geometry(), rec.field().maxDistance());
        fresh.compute([&](const Index &c) { return rec.grid().state(c) == CellState::Occupied; });
        std::size_t differ = 0;
        for (std::size_t i = 0; i < rec.grid().geometry().cellCount(); ++i)
        {
            const Index c = rec.grid().geometry().fromLinear(i);
            differ += fresh.distanceSquaredCells(c) != rec.field().distanceSquaredCells(c) ? 1 : 0;
        }
        EXPECT_EQ(differ, 0u) << "at fraction " << f;
    }
}

TEST(TourRecorder, NewVerticesInKnownClearSpace)
{
    // A vertex is added when its edge passes the checker on the map of its step: its cell is not Occupied and at
    // least the robot radius from every Occupied cell of that map (later scans may reveal walls nearer to it).
    TourRecorder rec(*scene().world, *scene().tour, fastOptions());
    const auto &g = rec.grid().geometry();
    const std::size_t steps = scene().tour->poseCountAt(0.5);
    std::size_t before = 0, checked = 0;
    while (rec.stepsDone() < steps && rec.step())
    {
        for (std::size_t v = std::max<std::size_t>(before, 1); v < rec.roadMap().vertexCount(); ++v)
        {
            const auto cell = g.worldToCell(rec.roadMap().vertex(v).position);
            ASSERT_TRUE(cell);
            EXPECT_NE(rec.grid().state(*cell), CellState::Occupied) << "vertex " << v;
            EXPECT_GE(rec.field().distance(*cell), 0.2) << "vertex " << v;
            ++checked;
        }
        before = rec.roadMap().vertexCount();
    }
    EXPECT_GT(checked, 50u);
    for (const auto &[u, v] : rec.roadMap().edges())
        EXPECT_EQ(rec.roadMap().edge(u, v)->validity, EdgeValidity::Unchecked);
}

TEST(TourRecorder, MoveKeepsWorking)
{
    TourRecorder a(*scene().world, *scene().tour, fastOptions());
    a.runTo(0.1);
    TourRecorder moved(std::move(a));
    moved.runTo(0.2);
    TourRecorder reference(*scene().world, *scene().tour, fastOptions());
    reference.runTo(0.2);
    expectSameRoadMap(moved.roadMap(), reference.roadMap());
}

TEST(TourRecorder, InvalidOptions)
{
    const World &w = *scene().world;
    const ScriptedTour &t = *scene().tour;
    TourRecorderOptions o;
    o.fieldTruncation = 0.1;  // below the robot radius
    expectThrowContaining<srm::InvalidArgument>([&] { (void)TourRecorder(w, t, o); }, {"truncated", "0.1"});
    o = TourRecorderOptions();
    o.roadMap.minVertexDistance = -1.0;
    expectThrowContaining<srm::InvalidArgument>([&] { (void)TourRecorder(w, t, o); }, {"minVertexDistance"});
    o = TourRecorderOptions();
    o.laser.beams = 0;
    expectThrowContaining<srm::InvalidArgument>([&] { (void)TourRecorder(w, t, o); }, {"beams"});
    // A tour of another, larger world.
    srm::MapFile small;
    small.geometry.resolution = 0.1;
    small.geometry.width = 20;
    small.geometry.height = 20;
    small.data.assign(small.geometry.cellCount(), 0);
    const World tiny(small, std::nullopt, "tiny");
    expectThrowContaining<srm::InvalidArgument>([&] { (void)TourRecorder(tiny, t); }, {"outside the grid", "tiny"});
    o = TourRecorderOptions();
    o.sensorModel.probHit = 0.2;
    expectThrowContaining<srm::InvalidArgument>([&] { (void)TourRecorder(w, t, o); }, {"probHit"});
}

// ---------------------------------------------------------------------------------------------- Snapshot

TEST(Snapshot, ToMapFileStates)
{
    GridGeometry g;
    g.resolution = 0.1;
    g.origin = Position(-1.0, 2.0);
    g.width = 4;
    g.height = 3;
    OccupancyGrid grid(g);
    grid.updateCell(Index(0, 0), false);
    grid.updateCell(Index(3, 2), true);
    grid.updateCell(Index(1, 2), true);
    const MapFile m = toMapFile(grid);
    EXPECT_EQ(m.geometry, g);
    ASSERT_EQ(m.data.size(), 12u);
    EXPECT_EQ(m.data[g.linear(Index(0, 0))], 0);
    EXPECT_EQ(m.data[g.linear(Index(3, 2))], 100);
    EXPECT_EQ(m.data[g.linear(Index(1, 2))], 100);
    EXPECT_EQ(m.data[g.linear(Index(2, 1))], -1);
    EXPECT_EQ(m.count(CellState::Unknown), 9u);
    expectSameStates(OccupancyGrid::fromMap(m), grid);
}

TEST(Snapshot, RoundTrip)
{
    TempDir tmp("roundtrip");
    const ExplorationSnapshot s = sampleSnapshot();
    ASSERT_GT(s.roadMap.vertexCount(), 3u);
    const fs::path dir = saved(tmp.path() / "snap", s);
    EXPECT_TRUE(fs::exists(dir / "snapshot.yaml"));
    EXPECT_TRUE(fs::exists(dir / "grid.yaml"));
    EXPECT_TRUE(fs::exists(dir / "grid.pgm"));
    EXPECT_TRUE(fs::exists(dir / "roadmap.txt"));
    EXPECT_TRUE(hiddenEntries(tmp.path()).empty());

    const ExplorationSnapshot back = loadSnapshot(dir.string());
    expectSameStates(back.grid, s.grid);
    expectSameRoadMap(back.roadMap, s.roadMap);
    EXPECT_EQ(back.pose.x, s.pose.x);
    EXPECT_EQ(back.pose.y, s.pose.y);
    EXPECT_EQ(back.pose.yaw, s.pose.yaw);
    EXPECT_EQ(back.mapName, s.mapName);
    EXPECT_EQ(back.tourFraction, s.tourFraction);
    EXPECT_EQ(back.stepsDone, s.stepsDone);
    expectSamePoses(back.trajectory, s.trajectory);
    const auto &m = back.grid.sensorModel(), &n = s.grid.sensorModel();
    EXPECT_EQ(m.probHit, n.probHit);
    EXPECT_EQ(m.clampingMin, n.clampingMin);
    EXPECT_EQ(m.occupiedThreshold, n.occupiedThreshold);

    // The road map had checked edges: both validities survive.
    bool valid = false;
    for (const auto &[u, v] : back.roadMap.edges())
        valid = valid || back.roadMap.edge(u, v)->validity == EdgeValidity::Valid;
    EXPECT_TRUE(valid);

    // Saving the loaded snapshot again gives the same files.
    const fs::path again = saved(tmp.path() / "again", back);
    EXPECT_EQ(readText(again / "roadmap.txt"), readText(dir / "roadmap.txt"));
    EXPECT_EQ(readText(again / "grid.pgm"), readText(dir / "grid.pgm"));
}

TEST(Snapshot, LogOddsBecomeClampingBounds)
{
    TempDir tmp("logodds");
    const ExplorationSnapshot s = sampleSnapshot();
    const ExplorationSnapshot back = loadSnapshot(saved(tmp.path() / "snap", s).string());
    const auto &model = s.grid.sensorModel();
    bool sawFree = false, sawOccupied = false;
    for (std::size_t i = 0; i < s.grid.geometry().cellCount(); ++i)
    {
        const Index c = s.grid.geometry().fromLinear(i);
        switch (back.grid.state(i))
        {
            case CellState::Free:
                sawFree = true;
                EXPECT_NEAR(back.grid.probabilityAt(c), model.clampingMin, 1e-6);
                break;
            case CellState::Occupied:
                sawOccupied = true;
                EXPECT_NEAR(back.grid.probabilityAt(c), model.clampingMax, 1e-6);
                break;
            case CellState::Unknown:
                EXPECT_NEAR(back.grid.probabilityAt(c), 0.5, 1e-12);
                break;
        }
    }
    EXPECT_TRUE(sawFree && sawOccupied);
}

TEST(Snapshot, EmptyTrajectoryAndName)
{
    TempDir tmp("empty");
    ExplorationSnapshot s = sampleSnapshot();
    s.trajectory.clear();
    s.mapName.clear();
    s.tourFraction = 0.0;
    const ExplorationSnapshot back = loadSnapshot(saved(tmp.path() / "snap", s).string());
    EXPECT_TRUE(back.trajectory.empty());
    EXPECT_TRUE(back.mapName.empty());
    EXPECT_EQ(back.tourFraction, 0.0);
}

TEST(Snapshot, ReplacesAnOlderSnapshot)
{
    TempDir tmp("replace");
    ExplorationSnapshot s = sampleSnapshot();
    const fs::path dir = tmp.path() / "snap";
    saved(dir, s);
    s.pose.x += 1.0;
    s.stepsDone = 99;
    s.roadMap.addVertex(Position(0.5, 0.5));
    saved(dir, s);
    const ExplorationSnapshot back = loadSnapshot(dir.string());
    EXPECT_EQ(back.stepsDone, 99u);
    EXPECT_EQ(back.pose.x, s.pose.x);
    EXPECT_EQ(back.roadMap.vertexCount(), s.roadMap.vertexCount());
    EXPECT_TRUE(hiddenEntries(tmp.path()).empty()) << "temporary or old folders left behind";

    // An empty folder is fine too; a trailing separator as well.
    fs::create_directories(tmp.path() / "emptydir");
    saveSnapshot((tmp.path() / "emptydir").string() + "/", s);
    EXPECT_EQ(loadSnapshot((tmp.path() / "emptydir").string()).stepsDone, 99u);
    // A missing parent is created.
    saveSnapshot((tmp.path() / "a" / "b" / "snap").string(), s);
    EXPECT_TRUE(fs::exists(tmp.path() / "a" / "b" / "snap" / "snapshot.yaml"));
}

TEST(Snapshot, RefusesToReplaceOtherFolders)
{
    TempDir tmp("refuse");
    const ExplorationSnapshot s = sampleSnapshot();
    const fs::path other = tmp.path() / "notes";
    fs::create_directories(other);
    writeText(other / "important.txt", "keep me");
    expectThrowContaining<srm::FileError>([&] { saveSnapshot(other.string(), s); },
                                          {other.string(), "not a snapshot folder"});
    EXPECT_EQ(readText(other / "important.txt"), "keep me");

    const fs::path file = tmp.path() / "plain.txt";
    writeText(file, "x");
    expectThrowContaining<srm::FileError>([&] { saveSnapshot(file.string(), s); }, {"not a folder"});
    // A parent that is a file cannot be created.
    expectThrowContaining<srm::FileError>([&] { saveSnapshot((file / "snap").string(), s); }, {"plain.txt"});
    EXPECT_TRUE(hiddenEntries(tmp.path()).empty());
}

TEST(Snapshot, RejectsInvalidSnapshots)
{
    TempDir tmp("invalid");
    ExplorationSnapshot s = sampleSnapshot();
    s.tourFraction = 1.5;
    expectThrowContaining<srm::InvalidArgument>([&] { saveSnapshot((tmp.path() / "a").string(), s); },
                                                {"tourFraction", "1.5"});
    s.tourFraction = 0.5;
    s.pose.yaw = std::nan("");
    expectThrowContaining<srm::InvalidArgument>([&] { saveSnapshot((tmp.path() / "a").string(), s); }, {"pose"});
    s.pose.yaw = 0.0;
    s.trajectory.push_back(Pose2D{std::numeric_limits<double>::infinity(), 0.0, 0.0});
    expectThrowContaining<srm::InvalidArgument>([&] { saveSnapshot((tmp.path() / "a").string(), s); }, {"trajectory"});
    EXPECT_FALSE(fs::exists(tmp.path() / "a"));
}

TEST(Snapshot, LoadErrorsNameFileFieldAndValue)
{
    TempDir tmp("errors");
    const ExplorationSnapshot s = sampleSnapshot();
    const fs::path good = saved(tmp.path() / "good", s);
    int serial = 0;
    // A fresh copy of the good snapshot with one line of snapshot.yaml replaced.
    const auto variant = [&](const std::string &pattern, const std::string &replacement)
    {
        const fs::path dir = tmp.path() / ("v" + std::to_string(serial++));
        fs::copy(good, dir, fs::copy_options::recursive);
        editMeta(dir, pattern, replacement);
        return dir.string();
    };
    const auto expectFileError = [&](const std::string &dir, const std::vector<std::string> &parts)
    { expectThrowContaining<srm::FileError>([&] { (void)loadSnapshot(dir); }, parts); };

    expectFileError((tmp.path() / "missing").string(), {"missing", "does not exist"});
    fs::create_directories(tmp.path() / "bare");
    expectFileError((tmp.path() / "bare").string(), {"snapshot.yaml", "does not exist"});
    writeText(tmp.path() / "file", "x");
    expectFileError((tmp.path() / "file").string(), {"not a folder"});

    expectFileError(variant("^pose:", "pose: [1, 2"), {"snapshot.yaml", "malformed YAML"});
    expectFileError(variant("^format:", "format: other-thing"), {"'format'", "other-thing"});
    expectFileError(variant("^format:", ""), {"'format'", "missing"});
    expectFileError(variant("^version:", "version: 2"), {"'version'", "unsupported version 2"});
    expectFileError(variant("^version:", "version: one"), {"'version'", "'one'"});
    expectFileError(variant("^tour_fraction:", ""), {"'tour_fraction'", "missing"});
    expectFileError(variant("^tour_fraction:", "tour_fraction: 1.25"), {"'tour_fraction'", "1.25"});
    expectFileError(variant("^tour_fraction:", "tour_fraction: half"), {"'tour_fraction'", "'half'"});
    expectFileError(variant("^tour_fraction:", "tour_fraction: .nan"), {"'tour_fraction'", "not a finite"});
    expectFileError(variant("^steps_done:", "steps_done: -3"), {"'steps_done'", "-3"});
    expectFileError(variant("^steps_done:", "steps_done: 2.5"), {"'steps_done'", "'2.5'"});
    expectFileError(variant("^pose:", "pose: [1, 2]"), {"'pose'", "[x, y, yaw]"});
    expectFileError(variant("^pose:", "pose: [1, .inf, 0]"), {"'pose[1]'", ".inf"});
    expectFileError(variant("^pose:", "pose: 3"), {"'pose'", "'3'"});
    expectFileError(variant("^map_name:", "map_name: [a, b]"), {"'map_name'", "a list"});
    expectFileError(variant("^  grid:", "  grid: ../elsewhere.yaml"), {"'files.grid'", "../elsewhere.yaml"});
    expectFileError(variant("^  road_map:", ""), {"'files.road_map'", "missing"});
    expectFileError(variant("^files:", "files: grid.yaml\nold_files:"), {"'files'", "'grid.yaml'"});
    expectFileError(variant("^  prob_hit:", "  prob_hit: 0.3"), {"'sensor_model'", "probHit", "0.3"});
    expectFileError(variant("^  free_threshold:", ""), {"'sensor_model.free_threshold'", "missing"});
    expectFileError(variant("^trajectory:", "trajectory: 5\nold_trajectory:"), {"'trajectory'", "'5'"});
    expectFileError(variant("^  - \\[", "  - [1, 2, x]"), {"'trajectory[0][2]'", "'x'"});

    // Errors in the data files name those files.
    {
        const std::string dir = variant("^format:", "format: srm-snapshot");
        fs::remove(fs::path(dir) / "grid.pgm");
        expectFileError(dir, {"grid.pgm"});
    }
    {
        const std::string dir = variant("^format:", "format: srm-snapshot");
        fs::remove(fs::path(dir) / "grid.yaml");
        expectFileError(dir, {"grid.yaml", "does not exist"});
    }
    {
        const std::string dir = variant("^format:", "format: srm-snapshot");
        writeText(fs::path(dir) / "roadmap.txt", "srm-roadmap 1\nvertices two\n");
        expectFileError(dir, {"roadmap.txt"});
    }
    {
        const std::string dir = variant("^format:", "format: srm-snapshot");
        writeText(fs::path(dir) / "snapshot.yaml", "- just\n- a list\n");
        expectFileError(dir, {"snapshot.yaml", "mapping"});
    }
    // The untouched copy still loads.
    EXPECT_NO_THROW((void)loadSnapshot(variant("^format:", "format: srm-snapshot")));
}
