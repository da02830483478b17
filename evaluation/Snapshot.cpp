/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/Snapshot.h"

#include "srm/detail/Yaml.h"
#include "srm/detail/YamlText.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <system_error>
#include <utility>

#include <ompl/util/RandomNumbers.h>

#include "srm/Exceptions.h"
#include "srm/Image.h"

namespace fs = std::filesystem;

namespace srm::evaluation
{
    namespace magic
    {
        constexpr const char *formatName = "srm-snapshot";
        constexpr int formatVersion = 1;
        constexpr const char *metaFile = "snapshot.yaml";
        constexpr const char *gridFile = "grid.yaml";
        constexpr const char *roadMapFile = "roadmap.txt";
    }  // namespace magic

    namespace
    {
        [[noreturn]] void fail(const std::string &file, const std::string &field, const std::string &what)
        {
            throw FileError(file, field, what);
        }

        /** Shortest decimal text that reads back as exactly \a v (std::to_chars, locale independent). */
        std::string formatDouble(double v)
        {
            if (std::isnan(v))
                return ".nan";
            if (std::isinf(v))
                return v > 0.0 ? ".inf" : "-.inf";
            char buf[64];
            const auto result = std::to_chars(buf, buf + sizeof buf, v);
            return std::string(buf, result.ptr);
        }

        std::string poseYaml(const Pose2D &p)
        {
            return "[" + formatDouble(p.x) + ", " + formatDouble(p.y) + ", " + formatDouble(p.yaw) + "]";
        }

        bool finitePose(const Pose2D &p)
        {
            return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
        }

        // ------------------------------------------------------------------------------------------ YAML reading

        using srm::detail::YamlReader;

        Pose2D readPose(const YamlReader &yaml, const YAML::Node &node, const std::string &field)
        {
            if (!node.IsSequence() || node.size() != 3)
                yaml.fail(field, "expected [x, y, yaw], got " + YamlReader::describe(node) + YamlReader::where(node));
            return Pose2D{yaml.finiteNumber(node[0], field + "[0]"), yaml.finiteNumber(node[1], field + "[1]"),
                          yaml.finiteNumber(node[2], field + "[2]")};
        }

        /** A file name inside the snapshot folder: plain, without folders. */
        std::string readFileName(const YamlReader &yaml, const YAML::Node &node, const std::string &field)
        {
            const std::string name = yaml.string(node, field, "a file name");
            if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
                name.find('\\') != std::string::npos)
                yaml.fail(field, "'" + name + "' is not a plain file name inside the snapshot folder" +
                                     YamlReader::where(node));
            return name;
        }

        // ------------------------------------------------------------------------------------------ folders

        /** Unique name of a scratch folder next to \a target. */
        fs::path scratchPath(const fs::path &target, const char *kind)
        {
            static std::atomic<unsigned> counter{0};
            const std::string name = "." + target.filename().string() + "." + kind + "-" + std::to_string(::getpid()) +
                                     "-" + std::to_string(counter.fetch_add(1));
            return target.parent_path() / name;
        }

        /** \a target without a trailing separator, with a parent ("." when relative without one). */
        fs::path normalisedTarget(const std::string &dir)
        {
            fs::path p = fs::path(dir).lexically_normal();
            if (p.filename().empty())
                p = p.parent_path();
            if (p.empty() || p.filename() == "." || p.filename() == "..")
                throw FileError(dir, "", "not a usable snapshot folder name");
            if (p.parent_path().empty())
                p = fs::path(".") / p;
            return p;
        }

        void removeQuietly(const fs::path &p)
        {
            std::error_code ec;
            fs::remove_all(p, ec);
        }
    }  // namespace

    MapFile toMapFile(const OccupancyGrid &grid)
    {
        MapFile map;
        map.geometry = grid.geometry();
        map.data.resize(map.geometry.cellCount());
        for (std::size_t i = 0; i < map.data.size(); ++i)
        {
            const CellState s = grid.state(i);
            map.data[i] = s == CellState::Free       ? std::int8_t{0}
                          : s == CellState::Occupied ? std::int8_t{100}
                                                     : std::int8_t{-1};
        }
        map.meta.resolution = map.geometry.resolution;
        map.meta.originX = map.geometry.origin.x();
        map.meta.originY = map.geometry.origin.y();
        return map;
    }

    void saveSnapshot(const std::string &dir, const ExplorationSnapshot &snapshot)
    {
        if (!finitePose(snapshot.pose))
            throw InvalidArgument("saveSnapshot: pose must be finite, got " + poseYaml(snapshot.pose));
        if (!(snapshot.tourFraction >= 0.0 && snapshot.tourFraction <= 1.0))
            throw InvalidArgument("saveSnapshot: tourFraction must be in [0, 1], got " +
                                  formatDouble(snapshot.tourFraction));
        for (std::size_t i = 0; i < snapshot.trajectory.size(); ++i)
            if (!finitePose(snapshot.trajectory[i]))
                throw InvalidArgument("saveSnapshot: trajectory[" + std::to_string(i) + "] must be finite, got " +
                                      poseYaml(snapshot.trajectory[i]));

        const fs::path target = normalisedTarget(dir);
        std::error_code ec;
        fs::create_directories(target.parent_path(), ec);
        if (ec)
            fail(target.parent_path().string(), "", "cannot create the parent folder: " + ec.message());
        const auto status = fs::status(target, ec);
        if (fs::exists(status))
        {
            if (!fs::is_directory(status))
                fail(target.string(), "", "exists and is not a folder; not replaced");
            if (!fs::exists(target / magic::metaFile) && !fs::is_empty(target, ec))
                fail(target.string(), "",
                     "exists and is not a snapshot folder (no " + std::string(magic::metaFile) + "); not replaced");
        }

        fs::path scratch;
        for (int attempt = 0;; ++attempt)
        {
            scratch = scratchPath(target, "tmp");
            if (fs::create_directory(scratch, ec))
                break;
            if (ec || attempt > 100)
                fail(scratch.string(), "", "cannot create the temporary folder: " + ec.message());
        }

        try
        {
            saveMap((scratch / magic::gridFile).string(), toMapFile(snapshot.grid));
            snapshot.roadMap.save((scratch / magic::roadMapFile).string());

            const SensorModel &m = snapshot.grid.sensorModel();
            std::string yaml;
            yaml += "# SRM exploration snapshot: the partial map, the road map and the robot's pose.\n";
            yaml += "format: " + std::string(magic::formatName) + "\n";
            yaml += "version: " + std::to_string(magic::formatVersion) + "\n";
            yaml += "map_name: " + srm::detail::quoteYaml(snapshot.mapName) + "\n";
            yaml += "tour_fraction: " + formatDouble(snapshot.tourFraction) + "\n";
            yaml += "steps_done: " + std::to_string(snapshot.stepsDone) + "\n";
            yaml += "pose: " + poseYaml(snapshot.pose) + "\n";
            yaml += "files:\n  grid: " + std::string(magic::gridFile) + "\n  road_map: " + magic::roadMapFile + "\n";
            yaml += "sensor_model:\n";
            yaml += "  prob_hit: " + formatDouble(m.probHit) + "\n";
            yaml += "  prob_miss: " + formatDouble(m.probMiss) + "\n";
            yaml += "  clamping_min: " + formatDouble(m.clampingMin) + "\n";
            yaml += "  clamping_max: " + formatDouble(m.clampingMax) + "\n";
            yaml += "  free_threshold: " + formatDouble(m.freeThreshold) + "\n";
            yaml += "  occupied_threshold: " + formatDouble(m.occupiedThreshold) + "\n";
            yaml += "trajectory:";
            if (snapshot.trajectory.empty())
                yaml += " []\n";
            else
            {
                yaml += "\n";
                for (const Pose2D &p : snapshot.trajectory)
                    yaml += "  - " + poseYaml(p) + "\n";
            }
            // Written last: a folder with a snapshot.yaml is complete.
            writeFileAtomically((scratch / magic::metaFile).string(), yaml);
        }
        catch (...)
        {
            removeQuietly(scratch);
            throw;
        }

        // Into place: a plain rename replaces a missing target or an empty folder atomically.
        if (::rename(scratch.c_str(), target.c_str()) == 0)
            return;
        const int renameError = errno;
        if (renameError != ENOTEMPTY && renameError != EEXIST)
        {
            removeQuietly(scratch);
            fail(target.string(), "",
                 std::string("cannot rename the temporary folder into place: ") + std::strerror(renameError));
        }
#ifdef RENAME_EXCHANGE
        // An existing snapshot: swap the two folders in one step, then remove the old one.
        if (::renameat2(AT_FDCWD, scratch.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0)
        {
            removeQuietly(scratch);
            return;
        }
#endif
        // No atomic exchange on this file system: move the old snapshot aside, then the new one in.
        const fs::path old = scratchPath(target, "old");
        if (::rename(target.c_str(), old.c_str()) != 0)
        {
            const std::string why = std::strerror(errno);
            removeQuietly(scratch);
            fail(target.string(), "", "cannot move the old snapshot aside: " + why);
        }
        if (::rename(scratch.c_str(), target.c_str()) != 0)
        {
            const std::string why = std::strerror(errno);
            (void)::rename(old.c_str(), target.c_str());
            removeQuietly(scratch);
            fail(target.string(), "", "cannot rename the temporary folder into place: " + why);
        }
        removeQuietly(old);
    }

    ExplorationSnapshot loadSnapshot(const std::string &dir)
    {
        std::error_code ec;
        if (!fs::is_directory(dir, ec))
            fail(dir, "", fs::exists(dir, ec) ? "is not a folder" : "snapshot folder does not exist");
        const YamlReader yaml((fs::path(dir) / magic::metaFile).string());
        const YAML::Node root = yaml.load();
        yaml.requireMapping(root, "", "a YAML mapping of fields");

        const std::string format = yaml.string(yaml.required(root, "format", "format"), "format");
        if (format != magic::formatName)
            yaml.fail("format", "expected '" + std::string(magic::formatName) + "', got '" + format + "'");
        const long long version = yaml.integer(yaml.required(root, "version", "version"), "version");
        if (version != magic::formatVersion)
            yaml.fail("version", "unsupported version " + std::to_string(version) + " (this build reads version " +
                                     std::to_string(magic::formatVersion) + ")");

        const YAML::Node nameNode = root["map_name"];
        const std::string mapName =
            YamlReader::given(nameNode) ? yaml.string(nameNode, "map_name", "a map name") : std::string();
        const double fraction =
            yaml.finiteNumber(yaml.required(root, "tour_fraction", "tour_fraction"), "tour_fraction");
        if (!(fraction >= 0.0 && fraction <= 1.0))
            yaml.fail("tour_fraction", "must be in [0, 1], got " + formatDouble(fraction));
        const long long steps = yaml.integer(yaml.required(root, "steps_done", "steps_done"), "steps_done");
        if (steps < 0)
            yaml.fail("steps_done", "must be >= 0, got " + std::to_string(steps));
        const Pose2D pose = readPose(yaml, yaml.required(root, "pose", "pose"), "pose");

        const YAML::Node files = yaml.required(root, "files", "files");
        yaml.requireMapping(files, "files", "a mapping {grid, road_map}");
        const std::string gridName = readFileName(yaml, yaml.required(files, "grid", "files.grid"), "files.grid");
        const std::string roadName =
            readFileName(yaml, yaml.required(files, "road_map", "files.road_map"), "files.road_map");

        const YAML::Node sm = yaml.required(root, "sensor_model", "sensor_model");
        yaml.requireMapping(sm, "sensor_model");
        SensorModel model;
        const auto readModel = [&](const char *key, double &value)
        {
            const std::string field = std::string("sensor_model.") + key;
            value = yaml.finiteNumber(yaml.required(sm, key, field), field);
        };
        readModel("prob_hit", model.probHit);
        readModel("prob_miss", model.probMiss);
        readModel("clamping_min", model.clampingMin);
        readModel("clamping_max", model.clampingMax);
        readModel("free_threshold", model.freeThreshold);
        readModel("occupied_threshold", model.occupiedThreshold);
        try
        {
            model.validate();
        }
        catch (const InvalidArgument &e)
        {
            yaml.fail("sensor_model", e.what());
        }

        std::vector<Pose2D> trajectory;
        const YAML::Node traj = root["trajectory"];
        if (YamlReader::given(traj))
        {
            yaml.requireSequence(traj, "trajectory", "a list of [x, y, yaw]");
            trajectory.reserve(traj.size());
            for (std::size_t i = 0; i < traj.size(); ++i)
                trajectory.push_back(readPose(yaml, traj[i], "trajectory[" + std::to_string(i) + "]"));
        }

        const MapFile map = loadMap((fs::path(dir) / gridName).string());
        OccupancyGrid grid = [&]
        {
            try
            {
                return OccupancyGrid::fromMap(map, model);
            }
            catch (const InvalidArgument &e)
            {
                fail((fs::path(dir) / gridName).string(), "", e.what());
            }
        }();
        RoadMap roadMap = RoadMap::load((fs::path(dir) / roadName).string());

        return ExplorationSnapshot{
            std::move(grid),      std::move(roadMap), pose, mapName, fraction, static_cast<std::size_t>(steps),
            std::move(trajectory)};
    }

    // ---------------------------------------------------------------------------------------------- TourRecorder

    namespace
    {
        /** A second seed from the first (splitmix64 finaliser), for the road map's sampler. */
        std::uint_fast32_t derivedSeed(std::uint_fast32_t seed)
        {
            std::uint64_t z = static_cast<std::uint64_t>(seed) + 0x9e3779b97f4a7c15ULL;
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
            z ^= z >> 31;
            return static_cast<std::uint_fast32_t>(z & 0xffffffffULL);
        }

        const ScriptedTour &checkedTour(const ScriptedTour &tour, const World &world)
        {
            if (tour.poses().empty())
                throw InvalidArgument("TourRecorder: the tour has no pose");
            for (std::size_t i = 0; i < tour.poses().size(); ++i)
                if (!world.geometry().worldToCell(tour.poses()[i].position()))
                    throw InvalidArgument("TourRecorder: pose " + std::to_string(i) + " (" +
                                          formatDouble(tour.poses()[i].x) + ", " + formatDouble(tour.poses()[i].y) +
                                          ") of the tour of '" + tour.worldName() +
                                          "' lies outside the grid of world '" + world.name() + "'");
            return tour;
        }
    }  // namespace

    struct TourRecorder::Impl
    {
        Impl(const World &w, const ScriptedTour &t, const TourRecorderOptions &o)
          : world(&w)
          , tour(checkedTour(t, w))
          , options(o)
          , laser(o.laser, o.seed)
          , rng(derivedSeed(o.seed))
          , grid(w.geometry(), o.sensorModel)
          , field(w.geometry(), o.fieldTruncation)
          , check(makeGridSegmentChecker(grid, field, o.robotRadius + o.growthMargin))
        {
            options.roadMap.validate();
        }

        const World *world;
        ScriptedTour tour;
        TourRecorderOptions options;
        Laser laser;
        ompl::RNG rng;
        OccupancyGrid grid;
        DistanceField field;
        RoadMap roadMap;
        SegmentChecker check;
        LaserScan lastScan;
        ScanUpdate lastUpdate;
        GrowthStats totals;
        std::size_t steps{0};
    };

    TourRecorder::TourRecorder(const World &world, const ScriptedTour &tour, const TourRecorderOptions &options)
      : impl_(std::make_unique<Impl>(world, tour, options))
    {
    }

    TourRecorder::~TourRecorder() = default;
    TourRecorder::TourRecorder(TourRecorder &&) noexcept = default;

    bool TourRecorder::step()
    {
        Impl &m = *impl_;
        if (m.steps >= m.tour.poses().size())
            return false;
        m.lastScan = m.laser.scan(*m.world, m.tour.poses()[m.steps]);
        m.lastUpdate = m.grid.integrateScan(m.lastScan);
        const ScanUpdate &update = m.lastUpdate;
        if (update.obstacleChanges > 0)
            m.field.update([&m](const Index &c) { return m.grid.state(c) == CellState::Occupied; }, update.obstacleMin,
                           update.obstacleMax);
        const GrowthStats s = m.roadMap.grow(
            m.lastScan, m.check, [&m] { return m.rng.uniform01(); }, m.options.roadMap, EdgeValidity::Unchecked);
        m.totals.candidates += s.candidates;
        m.totals.added += s.added;
        m.totals.droppedTooClose += s.droppedTooClose;
        m.totals.droppedNoConnection += s.droppedNoConnection;
        m.totals.segmentChecks += s.segmentChecks;
        m.totals.rootAdded = m.totals.rootAdded || s.rootAdded;
        ++m.steps;
        return true;
    }

    std::size_t TourRecorder::runTo(double fraction)
    {
        const std::size_t target = impl_->tour.poseCountAt(fraction);
        std::size_t taken = 0;
        while (impl_->steps < target && step())
            ++taken;
        return taken;
    }

    bool TourRecorder::done() const
    {
        return impl_->steps >= impl_->tour.poses().size();
    }

    std::size_t TourRecorder::stepsDone() const
    {
        return impl_->steps;
    }

    double TourRecorder::fraction() const
    {
        return static_cast<double>(impl_->steps) / static_cast<double>(impl_->tour.poses().size());
    }

    const Pose2D &TourRecorder::pose() const
    {
        return impl_->tour.poses()[impl_->steps == 0 ? 0 : impl_->steps - 1];
    }

    const OccupancyGrid &TourRecorder::grid() const
    {
        return impl_->grid;
    }

    const DistanceField &TourRecorder::field() const
    {
        return impl_->field;
    }

    const RoadMap &TourRecorder::roadMap() const
    {
        return impl_->roadMap;
    }

    RoadMap &TourRecorder::roadMap()
    {
        return impl_->roadMap;
    }

    const SegmentChecker &TourRecorder::segmentChecker() const
    {
        return impl_->check;
    }

    const ScriptedTour &TourRecorder::tour() const
    {
        return impl_->tour;
    }

    const LaserScan &TourRecorder::lastScan() const
    {
        return impl_->lastScan;
    }

    const ScanUpdate &TourRecorder::lastUpdate() const
    {
        return impl_->lastUpdate;
    }

    const GrowthStats &TourRecorder::growthTotals() const
    {
        return impl_->totals;
    }

    ExplorationSnapshot TourRecorder::snapshot() const
    {
        const Impl &m = *impl_;
        const auto &poses = m.tour.poses();
        return ExplorationSnapshot{
            m.grid,
            m.roadMap,
            pose(),
            m.world->name(),
            fraction(),
            m.steps,
            std::vector<Pose2D>(poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(m.steps))};
    }
}  // namespace srm::evaluation
