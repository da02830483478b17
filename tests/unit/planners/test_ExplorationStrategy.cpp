// Unit tests of the next-best-target decision (srm::planners, ExplorationStrategy.h): the baselines' rules on
// crafted candidates, what every strategy does (no candidate, a single one, creation by name) and option
// validation. The TSP ordering is tested in test_ExplorationStrategyTsp.cpp, the SRM strategy in
// test_ExplorationStrategySrm.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/planners/ExplorationStrategy.h"
#include "unit/planners/StrategyTestCandidates.h"

// ---------------------------------------------------------------------------------------------------------------
// Baselines

TEST(ExplorationStrategyNearest, PicksShortestPathDistance)
{
    sp::NearestFrontierStrategy s;
    // Shortest path distance wins even with little information and few cells; straight-line position is ignored.
    auto ctx = contextOf({candidate(0, 5.0, 100.0, 50, {}, Position(0.1, 0.0)), candidate(1, 2.0, 1.0, 2),
                          candidate(2, 3.0, 50.0, 90)});
    EXPECT_EQ(s.decide(ctx).index, 1u);
    EXPECT_FALSE(s.decide(ctx).reason.empty());
}

TEST(ExplorationStrategyNearest, TiesGoToMoreFrontierCells)
{
    sp::NearestFrontierStrategy s;
    auto ctx = contextOf({candidate(0, 2.0, 1.0, 5), candidate(1, 2.0, 1.0, 30), candidate(2, 2.0, 1.0, 10),
                          candidate(3, 4.0, 1.0, 99)});
    EXPECT_EQ(s.decide(ctx).index, 1u);
}

TEST(ExplorationStrategyNearest, RandomCandidatesAgainstTheRule)
{
    sp::NearestFrontierStrategy s;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 30.0);
    for (int trial = 0; trial < 100; ++trial)
    {
        std::vector<TargetCandidate> c;
        for (std::size_t i = 0; i < 7; ++i)
            c.push_back(candidate(i, u(rng), u(rng), static_cast<std::size_t>(u(rng))));
        const auto ctx = contextOf(c);
        const std::size_t chosen = s.decide(ctx).index;
        for (const auto &other : c)
            EXPECT_LE(c[chosen].distance, other.distance);
    }
}

TEST(ExplorationStrategyMaxEntropy, PicksLargestInformationTiesNearer)
{
    sp::MaxEntropyStrategy s;
    auto ctx = contextOf({candidate(0, 1.0, 10.0), candidate(1, 30.0, 80.0), candidate(2, 2.0, 40.0)});
    EXPECT_EQ(s.decide(ctx).index, 1u);
    auto tie = contextOf({candidate(0, 9.0, 80.0), candidate(1, 30.0, 80.0), candidate(2, 4.0, 80.0),
                          candidate(3, 1.0, 79.0)});
    EXPECT_EQ(s.decide(tie).index, 2u);
}

TEST(ExplorationStrategyCombined, MaximisesGamma1InformationMinusGamma2Cost)
{
    sp::CombinedOptions o;
    o.gamma1 = 1.0;
    o.gamma2 = 1.0;
    sp::CombinedStrategy s(o);
    // Scores 10 - 5 = 5, 4 - 0 = 4, 20 - 14 = 6, 100 - 96 = 4.
    auto ctx = contextOf({candidate(0, 5.0, 10.0), candidate(1, 0.0, 4.0), candidate(2, 14.0, 20.0),
                          candidate(3, 96.0, 100.0)});
    EXPECT_EQ(s.decide(ctx).index, 2u);

    // The weights matter: information alone, distance alone.
    o.gamma2 = 0.0;
    EXPECT_EQ(sp::CombinedStrategy(o).decide(ctx).index, 3u);
    o.gamma1 = 0.0;
    o.gamma2 = 1.0;
    EXPECT_EQ(sp::CombinedStrategy(o).decide(ctx).index, 1u);
    // gamma1 = 0.5: 0, 2, -4, -46.
    o.gamma1 = 0.5;
    EXPECT_EQ(sp::CombinedStrategy(o).decide(ctx).index, 1u);
}

TEST(ExplorationStrategyCombined, DefaultWeightsTradeInformationForDistance)
{
    sp::CombinedStrategy s;  // gamma1 = 3/400 per bit, gamma2 = 1 per m
    // 400 bits at 2 m: 3 - 2 = 1; 40 bits at 0.5 m: 0.3 - 0.5 = -0.2; 4000 bits at 35 m: 30 - 35 = -5.
    auto ctx = contextOf({candidate(0, 0.5, 40.0), candidate(1, 2.0, 400.0), candidate(2, 35.0, 4000.0)});
    EXPECT_EQ(s.decide(ctx).index, 1u);
    EXPECT_EQ(s.defaultPlanner(), "rrtstar");
}

TEST(ExplorationStrategyAll, DecideWithoutCandidatesThrows)
{
    const DecisionContext empty;
    for (const auto &name : sp::strategyNames())
    {
        auto s = sp::createStrategy(name);
        EXPECT_THROW(s->decide(empty), srm::InvalidArgument) << name;
    }
}

TEST(ExplorationStrategyAll, SingleCandidateIsChosen)
{
    for (const auto &name : sp::strategyNames())
    {
        auto s = sp::createStrategy(name);
        for (const auto &label : {std::optional<PlaceLabel>{}, std::optional<PlaceLabel>(room(3)),
                                  std::optional<PlaceLabel>(connection(2))})
        {
            s->reset();
            EXPECT_EQ(s->decide(contextOf({candidate(4, 3.0, 7.0, 12, label)})).index, 0u) << name;
        }
    }
}

TEST(ExplorationStrategyAll, CreateStrategyByName)
{
    EXPECT_EQ(sp::strategyNames(), (std::vector<std::string>{"srm", "nearest", "maxent", "combined"}));
    for (const auto &name : sp::strategyNames())
    {
        const auto s = sp::createStrategy(name);
        ASSERT_NE(s, nullptr);
        EXPECT_EQ(s->name(), name);
        EXPECT_FALSE(s->replanOnNewRoom()) << name;  // srm: a new room does not abort a path
        EXPECT_EQ(s->defaultOptimize(), name == "srm") << name;
        if (name == "srm" || name == "combined")
        {
            EXPECT_EQ(s->defaultPlanner(), name == "combined" ? "rrtstar" : "srm") << name;
        }
    }
    EXPECT_NE(dynamic_cast<sp::SrmStrategy *>(sp::createStrategy("srm").get()), nullptr);
    EXPECT_NE(dynamic_cast<sp::NearestFrontierStrategy *>(sp::createStrategy("nearest").get()), nullptr);
    EXPECT_NE(dynamic_cast<sp::MaxEntropyStrategy *>(sp::createStrategy("maxent").get()), nullptr);
    EXPECT_NE(dynamic_cast<sp::CombinedStrategy *>(sp::createStrategy("combined").get()), nullptr);

    for (const std::string bad : {"bogus", "", "SRM", "nearest "})
    {
        try
        {
            sp::createStrategy(bad);
            ADD_FAILURE() << "'" << bad << "' accepted";
        }
        catch (const srm::InvalidArgument &e)
        {
            const std::string what = e.what();
            EXPECT_NE(what.find("'" + bad + "'"), std::string::npos) << what;
            for (const auto &known : sp::strategyNames())
                EXPECT_NE(what.find(known), std::string::npos) << what;
        }
    }
}

namespace
{
    template <class F>
    void expectInvalidNaming(F &&f, const std::string &field)
    {
        try
        {
            f();
            ADD_FAILURE() << "no exception, expected one naming " << field;
        }
        catch (const srm::InvalidArgument &e)
        {
            EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
        }
    }
}  // namespace

TEST(ExplorationStrategyOptions, ValidateNamesTheField)
{
    EXPECT_NO_THROW(sp::CombinedOptions().validate());
    EXPECT_NO_THROW(sp::SrmStrategyOptions().validate());
    {
        sp::CombinedOptions o;
        o.gamma1 = -1.0;
        expectInvalidNaming([&] { o.validate(); }, "gamma1");
        expectInvalidNaming([&] { sp::CombinedStrategy s(o); }, "gamma1");
        o.gamma1 = std::numeric_limits<double>::infinity();
        expectInvalidNaming([&] { o.validate(); }, "gamma1");
    }
    {
        sp::CombinedOptions o;
        o.gamma2 = std::nan("");
        expectInvalidNaming([&] { o.validate(); }, "gamma2");
        o.gamma2 = -0.5;
        expectInvalidNaming([&] { sp::CombinedStrategy s(o); }, "gamma2");
    }
    {
        sp::SrmStrategyOptions o;
        o.lambda = -0.1;
        expectInvalidNaming([&] { o.validate(); }, "lambda");
        expectInvalidNaming([&] { sp::SrmStrategy s(o); }, "lambda");
        o.lambda = std::nan("");
        expectInvalidNaming([&] { o.validate(); }, "lambda");
    }
    {
        sp::SrmStrategyOptions o;
        o.optimizedCandidates = 0;
        expectInvalidNaming([&] { o.validate(); }, "optimizedCandidates");
        expectInvalidNaming([&] { sp::SrmStrategy s(o); }, "optimizedCandidates");
    }
    // Zero weights and lambda are valid.
    sp::CombinedOptions zero;
    zero.gamma1 = zero.gamma2 = 0.0;
    EXPECT_NO_THROW(zero.validate());
    sp::SrmStrategyOptions flat;
    flat.lambda = 0.0;
    EXPECT_NO_THROW(flat.validate());
}
