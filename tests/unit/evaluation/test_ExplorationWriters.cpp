/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The files of a run: metrics.json (parsed back with nlohmann-json) and the CSV tables.

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "TestUtils.h"
#include "srm/Exceptions.h"
#include "srm/evaluation/ExplorationResult.h"

using namespace srm;
using namespace srm::evaluation;

namespace
{
    ExplorationResult sample()
    {
        ExplorationResult r;
        auto &m = r.metrics;
        m.strategy = "srm";
        m.planner = "srm";
        m.map = "a \"quoted\"\nname";
        m.seed = 3;
        m.pathLength = 12.345678901234567;
        m.missionTime = std::nan("");
        m.decisions = 2;
        m.finished = true;
        m.stopReason = "explored";
        DecisionRecord d;
        d.detectionTime = 0.5;
        d.reason = "room, nearest";
        r.decisions = {d, d};
        r.trajectory = {{0.0, Pose2D{1.0, 2.0, 0.5}}, {1.5, Pose2D{1.25, 2.0, 0.5}}};
        return r;
    }
}  // namespace

TEST(ExplorationWriters, MetricsJsonRoundTripsThroughAJsonParser)
{
    srm::test::TempDir dir;
    writeMetricsJson(dir.file("metrics.json"), sample(), 10.0);
    const auto j = nlohmann::json::parse(srm::test::readBytes(dir.file("metrics.json")));
    EXPECT_EQ(j.at("map"), "a \"quoted\"\nname");
    EXPECT_EQ(j.at("seed"), 3);
    EXPECT_EQ(j.at("path_length_m").get<double>(), 12.345678901234567);  // full precision
    EXPECT_TRUE(j.at("mission_time_s").is_null());                      // NaN has no JSON spelling
    EXPECT_NEAR(j.at("path_length_over_reference").get<double>(), 1.2345678901234567, 1e-15);
    EXPECT_EQ(j.at("decisions"), 2);
    EXPECT_EQ(j.at("clusters_left"), 0);
    EXPECT_EQ(j.at("reachable_clusters_left"), 0);
    EXPECT_EQ(j.at("frontier_detection_time_s").at("median"), 0.5);
    EXPECT_EQ(j.at("frontier_detection_time_s").at("total"), 1.0);
    EXPECT_EQ(j.at("finished"), true);
    EXPECT_EQ(j.at("stop_reason"), "explored");

    writeMetricsJson(dir.file("no_reference.json"), sample());
    EXPECT_FALSE(nlohmann::json::parse(srm::test::readBytes(dir.file("no_reference.json"))).contains("reference_path_length_m"));
}

TEST(ExplorationWriters, CsvTablesHaveAHeaderAndOneRowPerRecord)
{
    srm::test::TempDir dir;
    const ExplorationResult r = sample();
    writeTrajectoryCsv(dir.file("trajectory.csv"), r);
    EXPECT_EQ(srm::test::readBytes(dir.file("trajectory.csv")),
              "travel_time_s,x_m,y_m,yaw_rad\n0,1,2,0.5\n1.5,1.25,2,0.5\n");
    writeDecisionsCsv(dir.file("decisions.csv"), r);
    std::istringstream in(srm::test::readBytes(dir.file("decisions.csv")));
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
    EXPECT_NE(row.find("room; nearest"), std::string::npos);  // the reason's comma cannot split the row
    EXPECT_THROW(writeTrajectoryCsv(dir.file("no/such/folder/t.csv"), r), FileError);
}
