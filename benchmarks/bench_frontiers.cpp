/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Frontier detection along the scripted tour of the embedded test maps (the paper's Fig. 6): per-call time and cells
// visited of
//   srm            SRM with pruning, ReopenPolicy::TrackGrid (the default: exact, finds the changes by diffing the grid)
//   srm-notified   SRM with pruning, ReopenPolicy::Notified, told every changed cell of every scan
//                  (TourRecorder::lastUpdate().changedCells, one notifyChanged() per cell): exact as well
//   srm-never      SRM with pruning, ReopenPolicy::Never (the paper's rule: a closed vertex stays closed, the open
//                  ones are cast in full at every call)
//   srm-unpruned   SRM checking every vertex at every call
//   wfd            the wavefront frontier detector (Keidar & Kaminka), from the robot's pose
//   naive          a scan of every cell
// measured in one run, at the same map state: the tour is replayed (TourRecorder, 0.05 m) and at every k-th scan
// (--stride) each detector is called once. Each pruned variant keeps its own copy of the road map: at each sample the
// copy is refreshed from the recorder's road map (vertex ids are stable) and the open flags of the vertices it had are
// carried over, so pruning accumulates along the tour as in an exploration. Timing: wall clock around detect() only.
//
// Maps (--maps): embedded maps, tilings "tiled:<map>:<C>x<R>" (evaluation/TiledMaps.h) or map_server YAMLs (a map
// without a start starts at defaultStart()); --detectors picks the variants (srm-unpruned costs seconds per call on
// large maps). When srm runs with srm-unpruned and naive, the summary checks the output: the same clusters (cells and
// vertices, in any order) and gains as the unpruned detector, and only frontier cells of the full scan. The CSV's last
// column is the explored area (known free cells) [m^2] that scripts/plot_frontier_scaling.py plots against.
//
// Output: a table per map, a summary (median time per call over 5 neighbouring samples at the start, middle and end
// of the tour, and its ratio to the faster baseline, min(wfd, naive)), an optional CSV (--csv, written to FILE.tmp
// and renamed), an optional PNG of a snapshot of map3 at 50 % of its tour (--snapshot-png) and an optional dump of
// every result of the srm* detectors in full (--dump: clusters in order with their cells in order, centroids and
// vertices, gains, open flags, counters; the counters of the work done on "work" lines), to check that a change of
// the implementation leaves the output exactly as it was: `diff <(grep -v ^work OLD) <(grep -v ^work NEW)`.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "CliChecks.h"

#include <ompl/util/Console.h>

#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ExplorationStart.h"
#include "srm/evaluation/Render.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/TiledMaps.h"
#include "srm/evaluation/World.h"

namespace ev = srm::evaluation;

namespace
{
    constexpr double resolution = 0.05;
    constexpr double robotSpeed = 0.5;  // [m/s], turns distance along the tour into tour time

    struct Options
    {
        std::vector<std::string> maps{"map1", "map2", "map3", "map4"};
        long stride{10};
        unsigned long seed{1};
        std::vector<std::string> detectors{"srm", "srm-notified", "srm-never", "srm-unpruned", "wfd", "naive"};
        std::string csv;
        std::string snapshotPng;
        std::string dump;
    };

    /** The world of a map argument (ev::loadMapArgument()). */
    ev::World loadWorld(const std::string &m)
    {
        return ev::loadMapArgument(m, resolution);
    }

    /** The tour of \a world from its start (a YAML map without one: ev::defaultStart()). */
    ev::ScriptedTour makeTour(const ev::World &world)
    {
        const ev::ScriptedTourOptions options;
        return ev::ScriptedTour(world, world.start() ? *world.start() : ev::defaultStart(world, options.robotRadius),
                                options);
    }

    /** The clusters of \a r as sorted (cells, vertices) pairs, to compare results whatever their order. */
    std::vector<std::pair<std::vector<std::size_t>, std::vector<std::size_t>>> canonical(const srm::FrontierResult &r,
                                                                                     const srm::GridGeometry &g)
    {
        std::vector<std::pair<std::vector<std::size_t>, std::vector<std::size_t>>> out;
        for (const auto &c : r.clusters)
        {
            std::vector<std::size_t> cells;
            for (const auto &i : c.cells)
                cells.push_back(g.linear(i));
            std::sort(cells.begin(), cells.end());
            out.emplace_back(std::move(cells), c.vertices);
        }
        std::sort(out.begin(), out.end());
        return out;
    }

    /** Number of Free cells of \a grid times the cell area [m^2]: the explored area. */
    double knownFreeArea(const srm::OccupancyGrid &grid)
    {
        std::size_t n = 0;
        for (std::size_t i = 0; i < grid.geometry().cellCount(); ++i)
            n += grid.state(i) == srm::CellState::Free ? 1 : 0;
        return static_cast<double>(n) * grid.geometry().resolution * grid.geometry().resolution;
    }

    struct Variant
    {
        std::string name;
        std::unique_ptr<srm::FrontierDetector> detector;
        bool ownRoadMap{false};  // pruned: keeps its own copy with its open flags
        srm::RoadMap roadMap;
    };

    std::vector<Variant> makeVariants(const std::vector<std::string> &names)
    {
        std::vector<Variant> v;
        srm::FrontierOptions track;  // defaults: pruning, TrackGrid
        srm::FrontierOptions never;
        never.reopen = srm::ReopenPolicy::Never;
        srm::FrontierOptions notified;
        notified.reopen = srm::ReopenPolicy::Notified;
        v.push_back({"srm", srm::createFrontierDetector(srm::FrontierMethod::Srm, track), true, {}});
        v.push_back({"srm-notified", srm::createFrontierDetector(srm::FrontierMethod::Srm, notified), true, {}});
        v.push_back({"srm-never", srm::createFrontierDetector(srm::FrontierMethod::Srm, never), true, {}});
        v.push_back({"srm-unpruned", srm::createFrontierDetector(srm::FrontierMethod::SrmUnpruned, track), false, {}});
        v.push_back({"wfd", srm::createFrontierDetector(srm::FrontierMethod::Wavefront, track), false, {}});
        v.push_back({"naive", srm::createFrontierDetector(srm::FrontierMethod::Naive, track), false, {}});
        std::vector<Variant> chosen;
        for (auto &var : v)
            if (std::find(names.begin(), names.end(), var.name) != names.end())
                chosen.push_back(std::move(var));
        return chosen;
    }

    /** \a copy becomes \a truth, keeping its own open flags for the vertices it already had. */
    void refresh(srm::RoadMap &copy, const srm::RoadMap &truth)
    {
        std::vector<char> open(copy.vertexCount());
        for (std::size_t v = 0; v < open.size(); ++v)
            open[v] = copy.vertex(v).open ? 1 : 0;
        copy = truth;
        for (std::size_t v = 0; v < open.size() && v < copy.vertexCount(); ++v)
            copy.vertex(v).open = open[v] != 0;
    }

    double median(std::vector<double> x)
    {
        if (x.empty())
            return std::nan("");
        std::sort(x.begin(), x.end());
        const std::size_t n = x.size();
        return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
    }

    /** Distinct colour number \a k (golden-ratio hues, saturated, not too light). */
    ev::Rgb clusterColor(std::size_t k)
    {
        const double h = std::fmod(0.1 + 0.61803398875 * static_cast<double>(k), 1.0) * 6.0;
        const double s = 0.9, v = 0.85;
        const int i = static_cast<int>(h);
        const double f = h - i;
        const double p = v * (1 - s), q = v * (1 - s * f), u = v * (1 - s * (1 - f));
        double r = v, g = u, b = p;
        switch (i % 6)
        {
            case 0: r = v; g = u; b = p; break;
            case 1: r = q; g = v; b = p; break;
            case 2: r = p; g = v; b = u; break;
            case 3: r = p; g = q; b = v; break;
            case 4: r = u; g = p; b = v; break;
            default: r = v; g = p; b = q; break;
        }
        const auto c = [](double x) { return static_cast<std::uint8_t>(std::lround(255.0 * x)); };
        return {c(r), c(g), c(b)};
    }

    /** One result, in full, as text lines (for --dump): the counters that describe the work done (cells visited,
        vertices checked, time) on a line of their own, so that implementations can be compared with and without. */
    void dumpResult(std::ostream &out, const std::string &map, std::size_t step, const std::string &detector,
                    const srm::FrontierResult &r, const srm::RoadMap &rm, bool withOpen)
    {
        out << "# " << map << ' ' << step << ' ' << detector << ' ' << r.clusters.size() << " clusters\n";
        for (const auto &c : r.clusters)
        {
            out << "cluster " << c.size() << " centroid " << c.centroid.x() << ' ' << c.centroid.y() << "\n cells";
            for (const auto &i : c.cells)
                out << ' ' << i.x() << ',' << i.y();
            out << "\n vertices";
            for (const std::size_t v : c.vertices)
                out << ' ' << v;
            out << '\n';
        }
        out << "gains";
        for (const double gain : r.vertexGain)
            out << ' ' << gain;
        out << '\n';
        if (withOpen)
        {
            out << "open ";
            for (std::size_t v = 0; v < rm.vertexCount(); ++v)
                out << (rm.vertex(v).open ? '1' : '0');
            out << '\n';
        }
        const auto &st = r.stats;
        out << "stats closed " << st.verticesClosed << " reopened " << st.verticesReopened << " rechecked "
            << st.verticesRechecked << " changed " << st.changedCells << " frontierCells " << st.frontierCells
            << " discarded " << st.clustersDiscarded << '\n';
        out << "work checked " << st.verticesChecked << " visited " << st.cellsVisited << '\n';
    }

    int writeSnapshotPng(const std::string &path, unsigned long seed)
    {
        const auto rendered = ev::renderEmbeddedMap("map3", resolution);
        const ev::World world(rendered.map, rendered.labels, rendered.name, rendered.start);
        const ev::ScriptedTour tour(world);
        ev::TourRecorderOptions ro;
        ro.seed = static_cast<std::uint_fast32_t>(seed);
        ev::TourRecorder recorder(world, tour, ro);
        recorder.runTo(0.5);
        srm::RoadMap rm = recorder.roadMap();
        auto det = srm::createFrontierDetector(srm::FrontierMethod::Srm);
        // With TrackGrid the open flags after a call are exact whatever came before (a vertex is open exactly when
        // its rays reach a reported cluster), so one call shows what pruning along the tour would have left.
        const srm::FrontierResult res = det->detect(recorder.grid(), rm, recorder.pose().position());

        const auto &grid = recorder.grid();
        const auto &g = grid.geometry();
        ev::MapCanvas canvas(g, 3, ev::colors::UNKNOWN);
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                const srm::Index c(x, y);
                const auto s = grid.state(c);
                if (s == srm::CellState::Free)
                    canvas.setCell(c, ev::colors::FREE);
                else if (s == srm::CellState::Occupied)
                    canvas.setCell(c, ev::colors::WALL);
            }
        for (const auto &[u, v] : rm.edges())
            canvas.drawLine(rm.vertex(u).position, rm.vertex(v).position, {70, 110, 200}, 1.0);
        // Clusters drawn thick (discs of 0.1 m on their cells) so that one-cell-wide frontiers stand out.
        for (std::size_t k = 0; k < res.clusters.size(); ++k)
            for (const auto &c : res.clusters[k].cells)
                canvas.drawDisc(g.cellCenter(c), 0.1, clusterColor(k));
        std::size_t open = 0;
        for (std::size_t v = 0; v < rm.vertexCount(); ++v)
        {
            const bool o = rm.vertex(v).open;
            open += o ? 1 : 0;
            canvas.drawDisc(rm.vertex(v).position, 0.09, o ? ev::Rgb{0, 170, 0} : ev::Rgb{210, 0, 0});
        }
        canvas.drawDisc(recorder.pose().position(), 0.2, {0, 0, 255});
        canvas.save(path);
        std::printf("snapshot: map3 at 50 %% (%zu scans): %zu vertices, %zu open (green), %zu closed (red), %zu "
                    "clusters (%zu cells) -> %s\n",
                    recorder.stepsDone(), rm.vertexCount(), open, rm.vertexCount() - open, res.clusters.size(),
                    res.cellCount(), path.c_str());
        return 0;
    }
}  // namespace

int main(int argc, char **argv)
{
    Options opt;
    CLI::App app{"Frontier detection along the scripted tours: SRM with / without pruning vs WFD and naive"};
    app.add_option("--maps", opt.maps, "Embedded maps")
        ->delimiter(',')
        ->check(CLI::Validator([](std::string &m) { return ev::isMapArgument(m) ? std::string() : "unknown map '" + m + "'"; },
                               "MAP"))
        ->capture_default_str();
    app.add_option("--detectors", opt.detectors, "Detectors to run (srm, srm-notified, srm-never, srm-unpruned, wfd, naive)")
        ->delimiter(',')
        ->check(CLI::IsMember({"srm", "srm-notified", "srm-never", "srm-unpruned", "wfd", "naive"}))
        ->capture_default_str();
    app.add_option("--stride", opt.stride, "Detect every K-th pose of the tour")
        ->check(CLI::Range(1L, 1000000L))
        ->capture_default_str();
    app.add_option("--seed", opt.seed, "Seed of the laser noise")
        ->check(srm::benchmarks::nonNegativeInteger)
        ->capture_default_str();
    app.add_option("--csv", opt.csv, "One row per detection (written to FILE.tmp, then renamed)");
    app.add_option("--snapshot-png", opt.snapshotPng, "Picture of the detectors' frontiers at one snapshot");
    app.add_option("--dump", opt.dump,
                   "Write every result of the srm* detectors (clusters in order, cells, centroids, vertices, gains, "
                   "open flags, counters) to FILE, to compare implementations with diff");
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError &e)
    {
        return app.exit(e) == 0 ? 0 : 2;
    }

    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    std::ofstream csv;
    if (!opt.csv.empty())
    {
        csv.open(opt.csv + ".tmp");
        if (!csv)
        {
            std::fprintf(stderr, "%s: cannot write %s.tmp\n", argv[0], opt.csv.c_str());
            return 1;
        }
        csv << "map,step,tour_time_s,vertices,detector,time_ms,cells_visited,frontier_cells,clusters,"
               "vertices_checked,vertices_open,vertices_rechecked,vertices_reopened,vertices_closed,changed_cells,"
               "explored_area_m2\n";
    }

    std::ofstream dump;
    if (!opt.dump.empty())
    {
        dump.open(opt.dump);
        if (!dump)
        {
            std::fprintf(stderr, "%s: cannot write %s\n", argv[0], opt.dump.c_str());
            return 1;
        }
        dump.precision(17);
    }

    std::printf("Frontier detection along the scripted tour (0.05 m, stride %ld scans, seed %lu, default options: "
                "scope 8 m, min cluster 10 cells)\n",
                opt.stride, opt.seed);
    std::vector<std::string> summary;
    for (const auto &name : opt.maps)
    {
        const ev::World world = loadWorld(name);
        const ev::ScriptedTour tour = makeTour(world);
        ev::TourRecorderOptions ro;
        ro.seed = static_cast<std::uint_fast32_t>(opt.seed);
        ev::TourRecorder recorder(world, tour, ro);
        auto variants = makeVariants(opt.detectors);
        const std::size_t nv = variants.size();
        auto index = [&](const std::string &n)
        {
            for (std::size_t k = 0; k < nv; ++k)
                if (variants[k].name == n)
                    return k;
            return nv;
        };
        const std::size_t iSrm = index("srm"), iNotified = index("srm-notified"), iWfd = index("wfd"),
                          iNaive = index("naive"), iUnpruned = index("srm-unpruned");
        // Same output: the pruned detector's clusters (cells and vertices) equal the unpruned one's, and every
        // cell it reports is a frontier cell of the full scan (precision); counted over the samples.
        std::size_t compared = 0, mismatches = 0, notInScan = 0;
        std::vector<double> areas;
        const auto &poses = tour.poses();

        std::vector<std::vector<double>> times(nv);  // per variant, per sample [ms]
        std::vector<double> tourTimes;
        std::vector<std::size_t> vertexCounts;
        std::vector<srm::FrontierStats> last(nv);
        std::vector<std::size_t> lastOpen(nv);
        double distance = 0.0;
        std::printf("\n%s: %zu poses, tour %.1f m\n", name.c_str(), poses.size(), tour.length());
        std::printf("%6s %7s %5s |", "step", "t [s]", "|V|");
        for (const auto &var : variants)
            std::printf(" %-12s", var.name.c_str());
        std::printf(" (time per call [ms]); srm: checked/rechecked/open, cells visited\n");
        while (recorder.step())
        {
            // Notified: every changed cell of every scan is reported.
            for (const std::uint32_t i : recorder.lastUpdate().changedCells)
            {
                if (iNotified == nv)
                    break;
                const srm::Index c = recorder.grid().geometry().fromLinear(i);
                variants[iNotified].detector->notifyChanged(c, c);
            }
            const std::size_t s = recorder.stepsDone() - 1;  // pose index just scanned
            if (s > 0)
                distance += std::hypot(poses[s].x - poses[s - 1].x, poses[s].y - poses[s - 1].y);
            if (s % static_cast<std::size_t>(opt.stride) != 0 && !recorder.done())
                continue;
            const double tourTime = distance / robotSpeed;
            const srm::RoadMap &truth = recorder.roadMap();
            const srm::Position robot = recorder.pose().position();
            tourTimes.push_back(tourTime);
            vertexCounts.push_back(truth.vertexCount());
            areas.push_back(knownFreeArea(recorder.grid()));
            std::vector<srm::FrontierResult> results(nv);
            for (std::size_t k = 0; k < nv; ++k)
            {
                auto &var = variants[k];
                srm::RoadMap scratch;
                if (var.ownRoadMap)
                    refresh(var.roadMap, truth);
                else
                    scratch = truth;
                srm::RoadMap &rm = var.ownRoadMap ? var.roadMap : scratch;
                const auto t0 = std::chrono::steady_clock::now();
                results[k] = var.detector->detect(recorder.grid(), rm, robot);
                const srm::FrontierResult &r = results[k];
                const double ms =
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
                times[k].push_back(ms);
                last[k] = r.stats;
                std::size_t open = 0;
                for (std::size_t v = 0; v < rm.vertexCount(); ++v)
                    open += var.ownRoadMap && rm.vertex(v).open ? 1 : 0;
                lastOpen[k] = open;
                if (dump && var.name.rfind("srm", 0) == 0)
                    dumpResult(dump, name, s, var.name, r, rm, var.ownRoadMap);
                if (csv)
                    csv << name << ',' << s << ',' << tourTime << ',' << truth.vertexCount() << ',' << var.name << ','
                        << ms << ',' << r.stats.cellsVisited << ',' << r.cellCount() << ',' << r.clusters.size() << ','
                        << r.stats.verticesChecked << ',' << open << ',' << r.stats.verticesRechecked << ','
                        << r.stats.verticesReopened << ',' << r.stats.verticesClosed << ',' << r.stats.changedCells
                        << ',' << areas.back() << '\n';
            }
            if (iSrm < nv && iUnpruned < nv)
            {
                ++compared;
                const auto &g = recorder.grid().geometry();
                const bool same = canonical(results[iSrm], g) == canonical(results[iUnpruned], g) &&
                                  results[iSrm].vertexGain == results[iUnpruned].vertexGain;
                mismatches += same ? 0 : 1;
            }
            if (iSrm < nv && iNaive < nv)
            {
                const auto &g = recorder.grid().geometry();
                const auto scan = results[iNaive].linearCells(g);
                for (const std::size_t i : results[iSrm].linearCells(g))
                    notInScan += std::binary_search(scan.begin(), scan.end(), i) ? 0 : 1;
            }
            const std::size_t n = tourTimes.size();
            if (((n - 1) % 10 == 0 || recorder.done()) && iSrm < nv)
            {
                std::printf("%6zu %7.1f %5zu |", s, tourTime, truth.vertexCount());
                for (std::size_t k = 0; k < nv; ++k)
                    std::printf(" %-12.3f", times[k].back());
                std::printf(" %zu/%zu/%zu, %zu\n", last[iSrm].verticesChecked, last[iSrm].verticesRechecked,
                            lastOpen[iSrm], last[iSrm].cellsVisited);
            }
        }

        // Summary: median over 5 neighbouring samples at the start, middle and end.
        const std::size_t n = tourTimes.size();
        const std::size_t w = std::min<std::size_t>(5, n);
        const std::size_t starts[3] = {0, n / 2 >= w / 2 ? std::min(n - w, n / 2 - w / 2) : 0, n - w};
        const char *labels[3] = {"start", "middle", "end"};
        char line[1024];
        std::snprintf(line, sizeof line, "%s (%zu samples, %zu vertices at the end)", name.c_str(), n,
                      vertexCounts.empty() ? 0 : vertexCounts.back());
        summary.emplace_back(line);
        std::string head = "  median ms per call                     |";
        for (const auto &var : variants)
            head += " " + std::string(12 - std::min<std::size_t>(12, var.name.size()), ' ') + var.name;
        head += " | ratio to min(wfd,naive):";
        for (const auto &var : variants)
            if (var.name.rfind("srm", 0) == 0)
                head += " " + var.name;
        head += " | srm/wfd";
        summary.push_back(head);
        for (int p = 0; p < 3; ++p)
        {
            std::vector<std::vector<double>> med(nv), ratio(nv);
            std::vector<double> toWfd;
            for (std::size_t i = starts[p]; i < starts[p] + w; ++i)
            {
                auto at = [&](std::size_t k) { return k < nv ? times[k][i] : std::nan(""); };
                const double base = std::fmin(at(iWfd), at(iNaive));
                for (std::size_t k = 0; k < nv; ++k)
                {
                    med[k].push_back(times[k][i]);
                    ratio[k].push_back(times[k][i] / base);
                }
                toWfd.push_back(at(iSrm) / at(iWfd));
            }
            std::snprintf(line, sizeof line, "  %-6s t=%5.0f s |V|=%4zu A=%6.0f m2 |", labels[p],
                          tourTimes[starts[p] + w / 2], vertexCounts[starts[p] + w / 2], areas[starts[p] + w / 2]);
            std::string l = line;
            for (std::size_t k = 0; k < nv; ++k)
            {
                std::snprintf(line, sizeof line, " %12.3f", median(med[k]));
                l += line;
            }
            l += " |";
            for (std::size_t k = 0; k < nv; ++k)
                if (variants[k].name.rfind("srm", 0) == 0)
                {
                    std::snprintf(line, sizeof line, " %.3f", median(ratio[k]));
                    l += line;
                }
            std::snprintf(line, sizeof line, " | %.3f", median(toWfd));
            l += line;
            summary.push_back(l);
        }
        std::string worst = "  max ms per call:";
        for (std::size_t k = 0; k < nv; ++k)
        {
            std::snprintf(line, sizeof line, " %s %.3f", variants[k].name.c_str(),
                          *std::max_element(times[k].begin(), times[k].end()));
            worst += line;
        }
        summary.push_back(worst);
        if (compared > 0 || iNaive < nv)
        {
            std::snprintf(line, sizeof line,
                          "  same output: srm = srm-unpruned (clusters, vertices, gains) at %zu of %zu samples; srm cells "
                          "not frontier cells of the full scan: %zu",
                          compared - mismatches, compared, notInScan);
            summary.emplace_back(line);
        }
    }

    std::printf("\nSummary (median ms per call over 5 neighbouring samples; ratio = detector time / min(wfd, naive) "
                "time, < 1: SRM faster)\n");
    for (const auto &l : summary)
        std::printf("%s\n", l.c_str());

    if (csv)
    {
        csv.close();
        if (!csv || std::rename((opt.csv + ".tmp").c_str(), opt.csv.c_str()) != 0)
        {
            std::fprintf(stderr, "%s: cannot write %s\n", argv[0], opt.csv.c_str());
            return 1;
        }
        std::printf("CSV: %s\n", opt.csv.c_str());
    }
    if (!opt.snapshotPng.empty())
        return writeSnapshotPng(opt.snapshotPng, opt.seed);
    return 0;
}
