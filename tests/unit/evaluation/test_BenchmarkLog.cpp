/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// OMPL's benchmark log format for explorations (BenchmarkLog.h): the layout ompl_benchmark_statistics reads, the
// names and values it could not read back refused, the exploration's run properties and progress samples.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/evaluation/BenchmarkLog.h"

using namespace srm;
using namespace srm::evaluation;

namespace
{
    BenchmarkLog smallLog()
    {
        BenchmarkLog log;
        log.name = "map1_exploration";
        log.properties["rooms INTEGER"] = "4";
        log.properties["area REAL"] = "12.5";
        log.host = "host";
        log.startTime = "2026-01-02T03:04:05";
        log.setup = "line one\nline two";
        log.cpuInfo = "cpu\n";
        log.seed = "7";
        log.timeLimit = 60;
        log.runCount = 2;
        log.totalDuration = 1.5;
        log.enums.emplace_back("stop_reason", std::vector<std::string>{"explored", "stuck"});
        BenchmarkLog::Planner p;
        p.name = "srm";
        p.common["strategy"] = "srm";
        p.common["lambda"] = "0.2";
        p.runs.push_back({{"path length REAL", "10.5"}, {"stop reason ENUM", "0"}});
        p.runs.push_back({{"path length REAL", "11"}, {"decisions INTEGER", "3"}});
        p.progressProperties = {"time REAL", "coverage REAL"};
        p.progress = {{{"0", "0.1"}, {"1.5", "0.5"}}, {{"0", "0.2"}}};
        log.planners.push_back(p);
        return log;
    }

    std::vector<std::string> lines(const std::string &text)
    {
        std::vector<std::string> out;
        std::istringstream in(text);
        for (std::string line; std::getline(in, line);)
            out.push_back(line);
        return out;
    }

    std::string write(const BenchmarkLog &log)
    {
        std::ostringstream s;
        writeBenchmarkLog(s, log);
        return s.str();
    }

    ExplorationMetrics metrics(const std::string &stop)
    {
        ExplorationMetrics m;
        m.strategy = "nearest";
        m.planner = "grid";
        m.pathLength = 42.25;
        m.missionTime = 100.5;
        m.coverage = 0.99;
        m.decisions = 17;
        m.seed = 3;
        m.finished = stop == "explored";
        m.stopReason = stop;
        return m;
    }
}  // namespace

TEST(BenchmarkLog, WritesTheLayoutOfOmplsBenchmark)
{
    const std::vector<std::string> expected{"OMPL version 1.5.2",
                                            "Experiment map1_exploration",
                                            "2 experiment properties",
                                            "area REAL = 12.5",
                                            "rooms INTEGER = 4",
                                            "Running on host",
                                            "Starting at 2026-01-02T03:04:05",
                                            "<<<|",
                                            "line one",
                                            "line two",
                                            "|>>>",
                                            "<<<|",
                                            "cpu",
                                            "|>>>",
                                            "7 is the random seed",
                                            "60 seconds per run",
                                            "0 MB per run",
                                            "2 runs per planner",
                                            "1.5 seconds spent to collect the data",
                                            "1 enum type",
                                            "stop_reason|explored|stuck",
                                            "1 planners",
                                            "srm",
                                            "2 common properties",
                                            "lambda = 0.2",
                                            "strategy = srm",
                                            "3 properties for each run",
                                            "decisions INTEGER",
                                            "path length REAL",
                                            "stop reason ENUM",
                                            "2 runs",
                                            "; 10.5; 0; ",
                                            "3; 11; ; ",
                                            "2 progress properties for each run",
                                            "time REAL",
                                            "coverage REAL",
                                            "2 runs",
                                            "0,0.1,;1.5,0.5,;",
                                            "0,0.2,;",
                                            "."};
    EXPECT_EQ(lines(write(smallLog())), expected);
}

TEST(BenchmarkLog, WithoutProgressAPlannerEndsAfterItsRuns)
{
    BenchmarkLog log = smallLog();
    log.planners[0].progressProperties.clear();
    log.planners[0].progress.clear();
    const auto l = lines(write(log));
    ASSERT_GE(l.size(), 2u);
    EXPECT_EQ(l[l.size() - 2], "3; 11; ; ");
    EXPECT_EQ(l.back(), ".");
}

TEST(BenchmarkLog, RefusesWhatTheReaderWouldMisread)
{
    auto refuses = [](BenchmarkLog log, const std::string &needle)
    {
        try
        {
            write(log);
            ADD_FAILURE() << "accepted a log that should name '" << needle << "'";
        }
        catch (const InvalidArgument &e)
        {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    BenchmarkLog a = smallLog();
    a.name = "two words";
    refuses(a, "two words");
    BenchmarkLog b = smallLog();
    b.planners[0].runs[0]["path length"] = "1";  // no type
    refuses(b, "path length");
    BenchmarkLog c = smallLog();
    c.planners[0].runs[0]["path length REAL"] = "1; 2";
    refuses(c, "1; 2");
    BenchmarkLog d = smallLog();
    d.planners[0].progress[1][0].push_back("3");
    refuses(d, "3 values for 2 properties");
    BenchmarkLog e = smallLog();
    e.planners[0].progressProperties = {"coverage REAL", "time REAL"};
    refuses(e, "time REAL");
    BenchmarkLog f = smallLog();
    f.properties["free area REAL"] = "1";
    refuses(f, "free area REAL");
    BenchmarkLog g = smallLog();
    g.planners[0].common["name"] = "a\nb";
    refuses(g, "line break");
    BenchmarkLog h = smallLog();
    h.planners[0].progress.pop_back();
    refuses(h, "1 progress series for 2 runs");
    BenchmarkLog i = smallLog();
    i.setup = "x\n|>>>\n";
    refuses(i, "|>>>");
}

TEST(BenchmarkLog, WritesAFileWholeOrNotAtAll)
{
    const auto dir = std::filesystem::temp_directory_path() / ("srm_benchmark_log_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "a.log").string();
    writeBenchmarkLog(path, smallLog());
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), write(smallLog()));
    BenchmarkLog bad = smallLog();
    bad.name = "two words";
    EXPECT_THROW(writeBenchmarkLog((dir / "b.log").string(), bad), InvalidArgument);
    EXPECT_FALSE(std::filesystem::exists(dir / "b.log"));
    std::filesystem::remove_all(dir);
}

TEST(BenchmarkLog, ExplorationRunPropertiesNameTheStopReasonByItsEnumIndex)
{
    const auto &reasons = explorationStopReasons();
    for (std::size_t k = 0; k < reasons.size(); ++k)
    {
        const auto p = explorationRunProperties(metrics(reasons[k]));
        EXPECT_EQ(p.at("stop reason ENUM"), std::to_string(k));
        EXPECT_EQ(p.at("solved BOOLEAN"), k == 0 ? "1" : "0");
        EXPECT_EQ(p.at("finished BOOLEAN"), k == 0 ? "1" : "0");
    }
    EXPECT_THROW(explorationRunProperties(metrics("bored")), InvalidArgument);
    const auto p = explorationRunProperties(metrics("explored"), 2, 21.125);
    EXPECT_EQ(p.at("path length REAL"), "42.25");
    EXPECT_EQ(p.at("time REAL"), "100.5");
    EXPECT_EQ(p.at("mission time REAL"), "100.5");
    EXPECT_EQ(p.at("decisions INTEGER"), "17");
    EXPECT_EQ(p.at("seed INTEGER"), "3");
    EXPECT_EQ(p.at("collisions INTEGER"), "2");
    EXPECT_EQ(p.at("path over reference REAL"), "2");
    EXPECT_EQ(explorationRunProperties(metrics("stuck")).count("path over reference REAL"), 0u);
    // Every name is one OMPL accepts: the whole set writes.
    BenchmarkLog log = smallLog();
    log.planners[0].runs = {p};
    log.planners[0].progress = {{}};
    EXPECT_NO_THROW(write(log));
}

TEST(BenchmarkLog, ExplorationProgressKeepsFirstLastAndOneSamplePerInterval)
{
    std::vector<ExplorationSample> samples;
    for (int i = 0; i <= 40; ++i)
    {
        ExplorationSample s;
        s.missionTime = 0.25 * i;  // 0 .. 10 s
        s.coverage = i / 40.0;
        samples.push_back(s);
    }
    samples.push_back(samples.back());  // a repeated time must not repeat the key (runid, time)
    const auto thinned = explorationProgress(samples, 1.0);
    ASSERT_EQ(thinned.size(), 11u);  // 0, 1, ..., 10
    for (std::size_t i = 0; i < thinned.size(); ++i)
    {
        ASSERT_EQ(thinned[i].size(), explorationProgressProperties().size());
        EXPECT_DOUBLE_EQ(std::stod(thinned[i][0]), static_cast<double>(i));
    }
    EXPECT_EQ(thinned.back()[1], "1");
    // Interval 0: every sample with a new time.
    EXPECT_EQ(explorationProgress(samples, 0.0).size(), 41u);
    // The last sample is kept even when it is closer than the interval to the one before.
    samples.pop_back();
    samples.back().missionTime = 9.6;
    const auto last = explorationProgress(samples, 1.0);
    EXPECT_EQ(last.back()[0], "9.6");
    EXPECT_TRUE(explorationProgress({}, 1.0).empty());
    EXPECT_THROW(explorationProgress(samples, -1.0), InvalidArgument);
    EXPECT_THROW(explorationProgress(samples, std::nan("")), InvalidArgument);
}

TEST(BenchmarkLog, ExplorationParametersAreTheResolvedRunAndItsOptions)
{
    ExplorationOptions o;
    o.decisionLambda = 0.75;
    ExplorationMetrics m = metrics("explored");
    m.optimize = true;
    const auto p = explorationParameters(o, m);
    EXPECT_EQ(p.at("strategy"), "nearest");
    EXPECT_EQ(p.at("planner"), "grid");
    EXPECT_EQ(p.at("optimize"), "true");
    EXPECT_EQ(p.at("decision_lambda"), "0.75");
    EXPECT_EQ(p.at("robot_radius"), "0.2");
}
