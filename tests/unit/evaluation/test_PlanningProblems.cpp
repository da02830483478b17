// Unit tests of the static planning problems (srm::evaluation::makePlanningProblem and helpers).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>

#include "srm/Exceptions.h"
#include "srm/evaluation/PlanningProblems.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

namespace ev = srm::evaluation;
using srm::Index;
using srm::Position;

namespace
{
    ev::PlanningProblemOptions options(unsigned int seed = 1, std::size_t queries = 5)
    {
        ev::PlanningProblemOptions o;
        o.seed = seed;
        o.queries = queries;
        o.warmUpQueries = 4;
        return o;
    }

    bool isValid(const ev::PlanningProblem &p, const Position &q)
    {
        const auto si = p.ss->getSpaceInformation();
        const auto st = srm::planners::toState(si->getStateSpace(), q);
        return si->isValid(st.get());
    }

    class PlanningProblems : public ::testing::Test
    {
    protected:
        void SetUp() override
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        }
    };
}  // namespace

TEST_F(PlanningProblems, GridWallsHaveExactlyOneOneCellGapEach)
{
    const ev::PlanningProblem p = ev::makePlanningProblem("grid_walls", options());
    ASSERT_TRUE(p.grid.has_value());
    const auto &g = p.grid->geometry();
    EXPECT_EQ(g.width, 200);
    EXPECT_EQ(g.height, 200);
    EXPECT_DOUBLE_EQ(g.resolution, 0.05);
    for (int column : {40, 80, 120, 160})
    {
        int gaps = 0;
        for (int y = 1; y < g.height - 1; ++y)
            gaps += p.grid->isObstacle(Index(column, y)) ? 0 : 1;
        EXPECT_EQ(gaps, 1) << "column " << column;
        EXPECT_TRUE(p.grid->isObstacle(Index(column - 1, 0)));
    }
    for (int i = 0; i < g.width; ++i)
    {
        EXPECT_TRUE(p.grid->isObstacle(Index(i, 0)));
        EXPECT_TRUE(p.grid->isObstacle(Index(0, i)));
        EXPECT_TRUE(p.grid->isObstacle(Index(i, g.height - 1)));
        EXPECT_TRUE(p.grid->isObstacle(Index(g.width - 1, i)));
    }
    ASSERT_EQ(p.queries.size(), 1u);
    EXPECT_LT(p.queries[0].start.x(), 2.0);
    EXPECT_GT(p.queries[0].goal.x(), 8.0);
    EXPECT_TRUE(isValid(p, p.queries[0].start));
    EXPECT_TRUE(isValid(p, p.queries[0].goal));
    EXPECT_GT(p.queries[0].referenceLength, 8.0);
    EXPECT_DOUBLE_EQ(p.robotRadius, 0.0);
    EXPECT_EQ(p.warmUpQueries.size(), 4u);
}

TEST_F(PlanningProblems, SameSeedSameProblemOtherSeedOtherGaps)
{
    const auto a = ev::makePlanningProblem("grid_walls", options(3));
    const auto b = ev::makePlanningProblem("grid_walls", options(3));
    EXPECT_EQ(a.description, b.description);
    const auto c = ev::makePlanningProblem("grid_walls", options(4));
    EXPECT_NE(a.description, c.description);

    const auto m1 = ev::makePlanningProblem("map1", options(3));
    const auto m2 = ev::makePlanningProblem("map1", options(3));
    ASSERT_EQ(m1.queries.size(), m2.queries.size());
    for (std::size_t i = 0; i < m1.queries.size(); ++i)
    {
        EXPECT_EQ(m1.queries[i].start, m2.queries[i].start);
        EXPECT_EQ(m1.queries[i].goal, m2.queries[i].goal);
    }
    EXPECT_NE(m1.queries[0].start, m1.warmUpQueries[0].start);
}

TEST_F(PlanningProblems, CirclesAreApartAndQueriesValid)
{
    const ev::PlanningProblem p = ev::makePlanningProblem("circles", options(1, 0));
    ASSERT_EQ(p.circles.size(), 30u);
    for (std::size_t i = 0; i < p.circles.size(); ++i)
    {
        const auto &c = p.circles[i];
        EXPECT_GE(c.radius, 0.3);
        EXPECT_LE(c.radius, 0.9);
        EXPECT_GE(c.center.x() - c.radius, 0.1 - 1e-12);
        EXPECT_LE(c.center.x() + c.radius, 9.9 + 1e-12);
        for (std::size_t j = i + 1; j < p.circles.size(); ++j)
            EXPECT_GE((c.center - p.circles[j].center).norm(), c.radius + p.circles[j].radius + 0.1 - 1e-12);
    }
    EXPECT_EQ(p.queries.size(), 50u);  // the default
    for (const auto &q : p.queries)
    {
        EXPECT_TRUE(isValid(p, q.start));
        EXPECT_TRUE(isValid(p, q.goal));
        EXPECT_GE((q.start - q.goal).norm(), 3.0);
        EXPECT_TRUE(std::isnan(q.referenceLength));
    }
    EXPECT_NEAR(p.checkingStep, 0.002 * std::sqrt(200.0), 1e-12);
}

TEST_F(PlanningProblems, CirclesClearanceIsExact)
{
    const ev::PlanningProblem p = ev::makePlanningProblem("circles", options(1, 1));
    const auto checker =
        std::dynamic_pointer_cast<ev::CirclesValidityChecker>(p.ss->getSpaceInformation()->getStateValidityChecker());
    ASSERT_TRUE(checker);
    const auto &c = p.circles.front();
    // Just outside and just inside the first circle, along +x.
    const Position out = c.center + Position(c.radius + 0.01, 0.0);
    const Position in = c.center + Position(c.radius - 0.01, 0.0);
    EXPECT_TRUE(checker->isValidPosition(out));
    EXPECT_FALSE(checker->isValidPosition(in));
    EXPECT_LE(checker->clearanceAt(out), 0.01 + 1e-12);
    EXPECT_NEAR(checker->clearanceAt(in), -0.01, 1e-12);
    // Brute force: the clearance is the distance to the nearest circle or to the border.
    for (const auto &q : p.warmUpQueries)
    {
        double d = std::min({q.start.x(), q.start.y(), 10.0 - q.start.x(), 10.0 - q.start.y()});
        for (const auto &o : p.circles)
            d = std::min(d, (q.start - o.center).norm() - o.radius);
        EXPECT_NEAR(checker->clearanceAt(q.start), d, 1e-12);
        const auto st = srm::planners::toState(p.ss->getStateSpace(), q.start);
        double dist = -1.0;
        EXPECT_TRUE(checker->isValid(st.get(), dist));
        EXPECT_NEAR(dist, d, 1e-12);
    }
    EXPECT_LT(checker->clearanceAt(Position(-1.0, 5.0)), 0.0);
}

TEST_F(PlanningProblems, MapQueriesAreValidConnectedAndFarApart)
{
    auto o = options(2, 6);
    o.minDistance = 4.0;
    const ev::PlanningProblem p = ev::makePlanningProblem("map2", o);
    EXPECT_DOUBLE_EQ(p.robotRadius, 0.2);
    ASSERT_EQ(p.queries.size(), 6u);
    const auto checker = std::dynamic_pointer_cast<srm::planners::GridValidityChecker>(
        p.ss->getSpaceInformation()->getStateValidityChecker());
    ASSERT_TRUE(checker);
    const auto labels = ev::gridComponents(*checker);
    const auto &g = checker->map().geometry();
    for (const auto &q : p.queries)
    {
        EXPECT_TRUE(isValid(p, q.start));
        EXPECT_TRUE(isValid(p, q.goal));
        EXPECT_GE((q.start - q.goal).norm(), 4.0);
        EXPECT_GE(q.referenceLength, (q.start - q.goal).norm() - 1e-9);
        EXPECT_EQ(labels[g.linear(*g.worldToCell(q.start))], labels[g.linear(*g.worldToCell(q.goal))]);
        ASSERT_TRUE(p.countInvalidSamples);
    }
}

TEST_F(PlanningProblems, GridReferenceLengthIsOctileOnAnEmptyGrid)
{
    srm::GridGeometry g;
    g.resolution = 0.1;
    g.width = 30;
    g.height = 20;
    const srm::planners::GridMap map(g, std::vector<std::uint8_t>(g.cellCount(), 0));
    const auto ss = srm::planners::makeGridSetup(map, 0.0);
    const auto checker = std::dynamic_pointer_cast<srm::planners::GridValidityChecker>(
        ss->getSpaceInformation()->getStateValidityChecker());
    ASSERT_TRUE(checker);
    const Position a = g.cellCenter(Index(2, 3)), b = g.cellCenter(Index(22, 8));
    const auto length = ev::gridReferenceLength(*checker, a, b);
    ASSERT_TRUE(length.has_value());
    EXPECT_NEAR(*length, 15 * 0.1 + 5 * std::sqrt(2.0) * 0.1, 1e-9);
    EXPECT_FALSE(ev::gridReferenceLength(*checker, a, Position(-1.0, 0.5)).has_value());
    const auto labels = ev::gridComponents(*checker);
    for (const auto l : labels)
        EXPECT_EQ(l, 0);
}

TEST_F(PlanningProblems, WarmUpBuildsARoadMap)
{
    const ev::PlanningProblem p = ev::makePlanningProblem("circles", options(1, 1));
    const ev::RoadMapWarmUp warm = ev::warmUpRoadMap(p, 1.0);
    EXPECT_EQ(warm.queries, p.warmUpQueries.size());
    EXPECT_EQ(warm.solved, warm.queries);
    EXPECT_GT(warm.roadMap.vertexCount(), 2u);
    EXPECT_GE(warm.seconds, 0.0);
    EXPECT_THROW(ev::warmUpRoadMap(p, 0.0), srm::InvalidArgument);
}

TEST_F(PlanningProblems, BadInputThrowsNamingTheValue)
{
    try
    {
        ev::makePlanningProblem("no_such_problem", options());
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("no_such_problem"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("grid_walls"), std::string::npos);
    }
    auto o = options();
    o.minDistance = -1.0;
    EXPECT_THROW(ev::makePlanningProblem("circles", o), srm::InvalidArgument);
    o = options();
    o.minDistance = 100.0;  // no two positions that far apart
    EXPECT_THROW(ev::makePlanningProblem("circles", o), srm::InvalidArgument);
    o = options();
    o.seed = 0;
    EXPECT_THROW(ev::makePlanningProblem("grid_walls", o), srm::InvalidArgument);
    o = options();
    EXPECT_THROW(ev::makePlanningProblem("lab_intel", o), srm::InvalidArgument);  // realMapsDir empty
    EXPECT_TRUE(ev::isPlanningProblemName("office_d"));
    EXPECT_FALSE(ev::isPlanningProblemName("office_e"));
}

TEST_F(PlanningProblems, RealMapWhenPresent)
{
    std::error_code ec;
    if (!std::filesystem::is_directory(SRM_SHARED_MAPS_DIR, ec))
        GTEST_SKIP() << SRM_SHARED_MAPS_DIR << " is absent";
    auto o = options(1, 3);
    o.realMapsDir = SRM_SHARED_MAPS_DIR;
    const ev::PlanningProblem p = ev::makePlanningProblem("aws_small_house", o);
    ASSERT_EQ(p.queries.size(), 3u);
    for (const auto &q : p.queries)
    {
        EXPECT_TRUE(isValid(p, q.start));
        EXPECT_TRUE(isValid(p, q.goal));
        EXPECT_TRUE(std::isfinite(q.referenceLength));
    }
}
