/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM: parameters, specs, and new queries on an embedded map.
// Small problems only (unit square with walls, lattices of a few dozen vertices): the file runs in the sanitizer build.

#include "SRMTestFixtures.h"

// ---- 10. parameters ----------------------------------------------------------------------------------------------

TEST(SRM, ParametersHaveGettersAndRejectBadValues)
{
    quiet(true);
    const Plane plane = wallWithGap();
    auto planner = std::make_shared<SRM>(plane.si);
    const std::map<std::string, std::string> values{{"range", "0.5"},
                                                    {"rays_per_scan", "24"},
                                                    {"min_vertex_distance", "0.05"},
                                                    {"max_connection_attempts", "7"},
                                                    {"query_connections", "3"},
                                                    {"bridge_radius", "0.4"},
                                                    {"reconnect_radius", "0.3"},
                                                    {"grow_given_roadmap", "1"},
                                                    {"heuristic", "0"}};
    const auto &params = planner->params().getParams();
    EXPECT_GE(params.size(), values.size());
    for (const auto &[name, param] : params)
    {
        EXPECT_FALSE(param->getValue().empty()) << name << " has no getter";
        EXPECT_TRUE(param->setValue(param->getValue())) << name;  // its own value is accepted
    }
    for (const auto &[name, value] : values)
    {
        ASSERT_TRUE(planner->params().hasParam(name)) << name;
        EXPECT_TRUE(planner->params().setParam(name, value)) << name;
        std::string got;
        EXPECT_TRUE(planner->params().getParam(name, got)) << name;
        EXPECT_DOUBLE_EQ(std::stod(got), std::stod(value)) << name << ": got " << got;
    }
    EXPECT_DOUBLE_EQ(planner->getRange(), 0.5);
    EXPECT_EQ(planner->getRaysPerScan(), 24u);
    EXPECT_DOUBLE_EQ(planner->getMinVertexDistance(), 0.05);
    EXPECT_EQ(planner->getMaxConnectionAttempts(), 7u);
    EXPECT_EQ(planner->getQueryConnections(), 3u);
    EXPECT_DOUBLE_EQ(planner->getBridgeRadius(), 0.4);
    EXPECT_DOUBLE_EQ(planner->getReconnectRadius(), 0.3);
    EXPECT_TRUE(planner->getGrowGivenRoadMap());
    EXPECT_FALSE(planner->getHeuristic());

    // Bad values: thrown or refused, and the value stays.
    auto rejected = [&](const std::string &name, const std::string &value)
    {
        std::string before, after;
        planner->params().getParam(name, before);
        bool accepted = false;
        try
        {
            accepted = planner->params().setParam(name, value);
        }
        catch (const std::exception &)
        {
            accepted = false;
        }
        planner->params().getParam(name, after);
        return !accepted && before == after;
    };
    for (const std::string name : {"range", "min_vertex_distance", "bridge_radius", "reconnect_radius"})
        for (const std::string value : {"-1", "-0.5", "nan", "inf", "abc"})
            EXPECT_TRUE(rejected(name, value)) << name << " = " << value;
    for (const std::string name : {"rays_per_scan", "max_connection_attempts", "query_connections"})
        for (const std::string value : {"0", "abc"})
            EXPECT_TRUE(rejected(name, value)) << name << " = " << value;
    EXPECT_THROW(planner->setRange(-1.0), ompl::Exception);
    EXPECT_THROW(planner->setRange(std::numeric_limits<double>::infinity()), ompl::Exception);
    EXPECT_THROW(planner->setMinVertexDistance(-0.1), ompl::Exception);
    EXPECT_THROW(planner->setBridgeRadius(-0.1), ompl::Exception);
    EXPECT_THROW(planner->setReconnectRadius(std::nan("")), ompl::Exception);
    EXPECT_THROW(planner->setRaysPerScan(0), ompl::Exception);
    EXPECT_THROW(planner->setMaxConnectionAttempts(0), ompl::Exception);
    EXPECT_THROW(planner->setQueryConnections(0), ompl::Exception);
    EXPECT_DOUBLE_EQ(planner->getRange(), 0.5);

    // The planner still works with the values set.
    planner->setGrowGivenRoadMap(false);
    planner->setHeuristic(true);
    auto pdef = makeQuery(plane, Position(0.15, 0.2), Position(0.85, 0.25));
    planner->setProblemDefinition(pdef);
    quiet();
    expectAnswers(pdef, run(*planner, 10.0), "with parameters");
}

// ---- 11. specs ---------------------------------------------------------------------------------------------------

TEST(SRM, Specs)
{
    const Plane plane = wallWithGap();
    const SRM planner(plane.si);
    const ob::PlannerSpecs &specs = planner.getSpecs();
    EXPECT_TRUE(specs.approximateSolutions);
    EXPECT_EQ(specs.recognizedGoal, ob::GOAL_SAMPLEABLE_REGION);
    EXPECT_FALSE(specs.optimizingPaths);
    EXPECT_FALSE(specs.multithreaded);
    EXPECT_EQ(planner.getName(), "SRM");
}

// ---- an embedded test map ----------------------------------------------------------------------------------------

TEST(SRM, NewQueriesOnAnEmbeddedMap)
{
    quiet();
    const srm::evaluation::RenderedMap rendered = srm::evaluation::renderEmbeddedMap("map1", 0.1);
    const og::SimpleSetupPtr ss =
        srm::planners::makeGridSetup(srm::planners::GridMap::fromMapFile(rendered.map, 2.0), 0.2);
    const ob::SpaceInformationPtr si = ss->getSpaceInformation();
    const auto &geometry = rendered.map.geometry;
    auto planner = std::make_shared<SRM>(si);
    ompl::RNG rng(5);
    auto randomValid = [&]
    {
        for (;;)
        {
            const Position q(rng.uniformReal(geometry.origin.x(), geometry.maxCorner().x()),
                             rng.uniformReal(geometry.origin.y(), geometry.maxCorner().y()));
            if (si->isValid(srm::planners::toState(si->getStateSpace(), q).get()))
                return q;
        }
    };
    for (int q = 0; q < 3; ++q)
    {
        const Position a = randomValid(), b = randomValid();
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        pdef->setStartAndGoalStates(srm::planners::toState(si->getStateSpace(), a),
                                    srm::planners::toState(si->getStateSpace(), b), 1e-6);
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, run(*planner, 20.0), "map1 query " + std::to_string(q) + " " + str(a) + " -> " + str(b));
    }
}
