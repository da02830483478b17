// Unit tests of srm::planners::SrmStrategy (ExplorationStrategy.h): Case 1 (rooms in TSP order, kept between
// decisions, solved again when the current room is done, new rooms inserted), the switch to Case 2 and its
// optimized-path reward.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "srm/planners/ExplorationStrategy.h"
#include "unit/planners/StrategyTestCandidates.h"

namespace
{
    int regionOf(const DecisionContext &context, const sp::Decision &d)
    {
        const auto &label = context.candidates.at(d.index).label;
        return label ? label->regionId : -1;
    }
}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// SrmStrategy, Case 1

namespace
{
    // Rooms 1 (A), 2 (B), 3 (C). Robot distances A 1, B 1.1, C 2; room-to-room A-B 0.2, A-C 1, B-C 1.2. Open paths
    // from the robot: B,A,C = 2.3 (the optimum), A,B,C = 2.4 (nearest neighbour), A,C,B = 3.2, B,C,A = 3.3, C,.. >= 3.2.
    // So the first room of the TSP order (B) is not the nearest room (A). Straight-line distances between the
    // candidates' positions would order A first: the positions are all nearly equal.
    struct Rooms
    {
        std::map<std::pair<int, int>, double> between{{{1, 2}, 0.2}, {{1, 3}, 1.0}, {{2, 3}, 1.2},
                                                      {{1, 4}, 10.0}, {{2, 4}, 10.0}, {{3, 4}, 10.0}};
        int calls{0};

        double operator()(const TargetCandidate &a, const TargetCandidate &b)
        {
            ++calls;
            const int x = a.label->regionId, y = b.label->regionId;
            if (x == y)
                return 0.0;
            return between.at({std::min(x, y), std::max(x, y)});
        }
    };

    // Candidates: several per room (the room's target is its nearest one), plus a connection that is nearer than
    // everything and must be ignored in Case 1.
    std::vector<TargetCandidate> roomCandidates(double dA, double dB, double dC)
    {
        return {candidate(0, 0.5, 500.0, 40, connection(9), Position(0.0, 0.0)),
                candidate(1, dA + 0.7, 50.0, 10, room(1), Position(0.02, 0.0)),
                candidate(2, dA, 5.0, 10, room(1), Position(0.01, 0.0)),
                candidate(3, dB, 5.0, 10, room(2), Position(0.0, 0.01)),
                candidate(4, dB + 0.3, 90.0, 90, room(2), Position(0.0, 0.02)),
                candidate(5, dC, 5.0, 10, room(3), Position(0.01, 0.01))};
    }
}  // namespace

TEST(ExplorationStrategySrm, Case1ChoosesFirstRoomOfTspOrderNotTheNearestRoom)
{
    sp::SrmStrategy s;
    Rooms rooms;
    DecisionContext ctx = contextOf(roomCandidates(1.0, 1.1, 2.0));
    ctx.distanceBetween = std::ref(rooms);
    const auto d = s.decide(ctx);
    EXPECT_TRUE(s.lastWasRoomCase());
    EXPECT_EQ(d.index, 3u) << d.reason;  // room B's nearest candidate
    EXPECT_EQ(s.roomOrder(), (std::vector<int>{2, 1, 3}));
    EXPECT_GT(rooms.calls, 0) << "room-to-room distances must come from DecisionContext::distanceBetween";
    EXPECT_FALSE(d.reason.empty());

    // The order agrees with tspOrder() over the same distances (node 0 the robot, rooms 1..3 as nodes 1..3).
    const std::vector<double> robot{0.0, 1.0, 1.1, 2.0};
    Rooms table;
    auto dist = [&](std::size_t a, std::size_t b) -> double
    {
        if (a == b)
            return 0.0;
        if (a == 0 || b == 0)
            return robot[std::max(a, b)];
        return table.between.at({static_cast<int>(std::min(a, b)), static_cast<int>(std::max(a, b))});
    };
    const auto order = sp::tspOrder(4, dist);
    ASSERT_EQ(order.size(), 4u);
    EXPECT_EQ(std::vector<int>({static_cast<int>(order[1]), static_cast<int>(order[2]), static_cast<int>(order[3])}),
              s.roomOrder());

    // The nearest-frontier baseline picks the connection; nearest room would be A.
    EXPECT_EQ(sp::NearestFrontierStrategy().decide(ctx).index, 0u);
}

TEST(ExplorationStrategySrm, Case1WithoutDistanceBetweenUsesStraightLines)
{
    sp::SrmStrategy s;
    // Rooms far apart on a line: A at x = -1 (robot distance 1), B at x = +1.1, C at x = +2 (robot distances as the
    // candidates say). Straight lines: A,B,C = 1 + 2.1 + 0.9 = 4; B,C,A = 1.1 + 0.9 + 3 = 5: A first.
    std::vector<TargetCandidate> c{candidate(0, 1.0, 5.0, 10, room(1), Position(-1.0, 0.0)),
                                   candidate(1, 1.1, 5.0, 10, room(2), Position(1.1, 0.0)),
                                   candidate(2, 2.0, 5.0, 10, room(3), Position(2.0, 0.0))};
    const auto d = s.decide(contextOf(c));
    EXPECT_TRUE(s.lastWasRoomCase());
    EXPECT_EQ(d.index, 0u) << d.reason;
    EXPECT_EQ(s.roomOrder(), (std::vector<int>{1, 2, 3}));
}

TEST(ExplorationStrategySrm, Case1KeepsOrderWhileRoomsUnchangedEvenWhenDistancesChange)
{
    sp::SrmStrategy s;
    Rooms rooms;
    DecisionContext ctx = contextOf(roomCandidates(1.0, 1.1, 2.0));
    ctx.distanceBetween = std::ref(rooms);
    ASSERT_EQ(s.decide(ctx).index, 3u);
    ASSERT_EQ(s.roomOrder(), (std::vector<int>{2, 1, 3}));

    // The robot moved a little: B is now 1.3 away, so a fresh TSP would start with A (A,B,C = 2.4 < B,A,C = 2.5);
    // the rooms are the same, so the order is kept and B stays the target.
    ctx.candidates = roomCandidates(0.98, 1.3, 2.1);
    {
        sp::SrmStrategy fresh;
        EXPECT_EQ(regionOf(ctx, fresh.decide(ctx)), 1) << "precondition: a fresh decision would choose room A";
    }
    const auto d = s.decide(ctx);
    EXPECT_EQ(regionOf(ctx, d), 2) << d.reason;
    EXPECT_EQ(d.index, 3u);
    EXPECT_EQ(s.roomOrder(), (std::vector<int>{2, 1, 3}));

    // Candidates of the rooms change (one of B's clusters is gone, new cluster ids), rooms are the same: kept.
    ctx.candidates.erase(ctx.candidates.begin() + 4);
    for (auto &c : ctx.candidates)
        c.cluster += 100;
    EXPECT_EQ(regionOf(ctx, s.decide(ctx)), 2);
    EXPECT_EQ(s.roomOrder(), (std::vector<int>{2, 1, 3}));

    // reset() forgets the order: the fresh decision is A.
    s.reset();
    EXPECT_TRUE(s.roomOrder().empty());
    EXPECT_FALSE(s.lastWasRoomCase());
    EXPECT_EQ(regionOf(ctx, s.decide(ctx)), 1);
}

TEST(ExplorationStrategySrm, Case1RecomputesWhenCurrentRoomHasNoCandidateLeft)
{
    sp::SrmStrategy s;
    Rooms rooms;
    DecisionContext ctx = contextOf(roomCandidates(1.0, 1.1, 2.0));
    ctx.distanceBetween = std::ref(rooms);
    ASSERT_EQ(s.roomOrder(), std::vector<int>{});
    s.decide(ctx);
    ASSERT_EQ(s.roomOrder(), (std::vector<int>{2, 1, 3}));

    // Room B finished (no candidate left); the robot is now nearer to C than to A. The kept order would continue
    // with A; the recomputed one over {A, C} starts with C (C,A = 0.8 + 1 < A,C = 1.5 + 1).
    auto c = roomCandidates(1.5, 1.1, 0.8);
    c.erase(std::remove_if(c.begin(), c.end(), [](const TargetCandidate &t) { return t.label->regionId == 2; }),
            c.end());
    ctx.candidates = c;
    const auto d = s.decide(ctx);
    EXPECT_TRUE(s.lastWasRoomCase());
    EXPECT_EQ(regionOf(ctx, d), 3) << d.reason;
    EXPECT_EQ(s.roomOrder(), (std::vector<int>{3, 1}));
}

TEST(ExplorationStrategySrm, Case1KeepsTheCurrentRoomWhenANewRoomAppears)
{
    // The paper re-orders when a room is finished: a new room is inserted where it lengthens the tour least,
    // behind the room being visited (before the fix, the whole order was solved again and the robot left B for A).
    sp::SrmStrategy s;
    Rooms rooms;
    DecisionContext ctx = contextOf(roomCandidates(1.0, 1.1, 2.0));
    ctx.distanceBetween = std::ref(rooms);
    s.decide(ctx);
    ASSERT_EQ(s.roomOrder(), (std::vector<int>{2, 1, 3}));
    // The distances changed (solved again, the order would start with A: A,B,C = 0.98 + 0.2 + 1 < B,A,C = 1.3 +
    // 0.2 + 1), and room 4 appears, 10 from every room: cheapest at the end (10, against 19.8 after B and 19 after A).
    ctx.candidates = roomCandidates(0.98, 1.3, 2.1);
    ctx.candidates.push_back(candidate(6, 10.0, 5.0, 10, room(4), Position(5.0, 5.0)));
    const auto d = s.decide(ctx);
    EXPECT_EQ(regionOf(ctx, d), 2) << d.reason;
    EXPECT_EQ(s.roomOrder(), (std::vector<int>{2, 1, 3, 4}));

    // Another new room, 5, between B and A (0.1 from A, 0.15 from B): inserted there (0.15 + 0.1 - 0.2 = 0.05).
    rooms.between[{1, 5}] = 0.1;
    rooms.between[{2, 5}] = 0.15;
    rooms.between[{3, 5}] = 10.0;
    rooms.between[{4, 5}] = 10.0;
    ctx.candidates.push_back(candidate(7, 1.2, 5.0, 10, room(5), Position(0.0, 0.03)));
    EXPECT_EQ(regionOf(ctx, s.decide(ctx)), 2);
    EXPECT_EQ(s.roomOrder(), (std::vector<int>{2, 5, 1, 3, 4}));
}

TEST(ExplorationStrategySrm, Case1DropsARoomFinishedElsewhereWithoutReordering)
{
    sp::SrmStrategy s;
    Rooms rooms;
    DecisionContext ctx = contextOf(roomCandidates(1.0, 1.1, 2.0));
    ctx.distanceBetween = std::ref(rooms);
    s.decide(ctx);
    ASSERT_EQ(s.roomOrder(), (std::vector<int>{2, 1, 3}));
    // Room C (not the current one) lost its frontiers while the distances changed: it leaves the order, B stays
    // first (solved again over {A, B}, A would be: A,B = 0.98 + 0.2 < B,A = 1.3 + 0.2).
    auto c = roomCandidates(0.98, 1.3, 2.1);
    c.pop_back();
    ctx.candidates = c;
    const auto d = s.decide(ctx);
    EXPECT_EQ(regionOf(ctx, d), 2) << d.reason;
    EXPECT_EQ(s.roomOrder(), (std::vector<int>{2, 1}));
}

// ---------------------------------------------------------------------------------------------------------------
// SrmStrategy, Case 2

TEST(ExplorationStrategySrm, SwitchesToCase2WhenOnlyConnectionsOrUnlabelledRemain)
{
    sp::SrmStrategy s;
    Rooms rooms;
    DecisionContext ctx = contextOf(roomCandidates(1.0, 1.1, 2.0));
    ctx.distanceBetween = std::ref(rooms);
    s.decide(ctx);
    ASSERT_TRUE(s.lastWasRoomCase());

    // No room has frontiers: a connection and an unlabelled place. No optimizedPath: I exp(-lambda d) decides,
    // lambda = 0.2: 100 e^-1 = 36.8 (connection at 5 m) vs 60 e^-0.2 = 49.1 (unlabelled at 1 m).
    ctx.candidates = {candidate(0, 5.0, 100.0, 10, connection(9)), candidate(1, 1.0, 60.0, 10, std::nullopt)};
    const auto d = s.decide(ctx);
    EXPECT_FALSE(s.lastWasRoomCase());
    EXPECT_TRUE(s.roomOrder().empty());
    EXPECT_EQ(d.index, 1u) << d.reason;

    // A room reappears: back to Case 1.
    ctx.candidates.push_back(candidate(2, 20.0, 1.0, 10, room(5)));
    EXPECT_EQ(s.decide(ctx).index, 2u);
    EXPECT_TRUE(s.lastWasRoomCase());
    EXPECT_EQ(s.roomOrder(), std::vector<int>{5});
}

namespace
{
    // Case 2 candidates (lambda 0.2), ranked by I exp(-lambda d):
    //   cluster 10: 100 e^-0.2 = 81.9 (1st)   cluster 11: 90 e^-0.4 = 60.3 (2nd)   cluster 12: 120 e^-1 = 44.1 (3rd)
    //   cluster 13: 50 e^-1.2 = 15.1 (4th)    cluster 14: 30 e^-2 = 4.1 (5th)
    std::vector<TargetCandidate> connectionCandidates()
    {
        return {candidate(13, 6.0, 50.0, 10, connection(1)), candidate(11, 2.0, 90.0, 10, connection(1)),
                candidate(14, 10.0, 30.0, 10, std::nullopt), candidate(10, 1.0, 100.0, 10, connection(2)),
                candidate(12, 5.0, 120.0, 10, std::nullopt)};
    }
}  // namespace

TEST(ExplorationStrategySrm, Case2TakesBestOptimizedRewardAmongTopCandidates)
{
    sp::SrmStrategy s;  // lambda 0.2, optimizedCandidates 3
    DecisionContext ctx = contextOf(connectionCandidates());
    // Optimized estimates: rewards 10: 100 e^-2 = 13.5, 11: 80 e^-0.6 = 43.9, 12: 150 e^-1.4 = 37.0,
    // 13 (not among the top 3, never asked): 1000 e^0 = 1000, 14: 500.
    std::map<std::size_t, PathEstimate> estimates{{10, {100.0, 10.0}}, {11, {80.0, 3.0}}, {12, {150.0, 7.0}},
                                                  {13, {1000.0, 0.0}}, {14, {500.0, 0.0}}};
    std::vector<std::size_t> asked;
    ctx.optimizedPath = [&](const TargetCandidate &c) -> std::optional<PathEstimate>
    {
        asked.push_back(c.cluster);
        return estimates.at(c.cluster);
    };
    const auto d = s.decide(ctx);
    EXPECT_FALSE(s.lastWasRoomCase());
    EXPECT_EQ(ctx.candidates[d.index].cluster, 11u) << d.reason;
    EXPECT_LE(asked.size(), 3u);
    std::sort(asked.begin(), asked.end());
    EXPECT_EQ(asked, (std::vector<std::size_t>{10, 11, 12})) << "the top 3 by I exp(-lambda d) are optimized";
}

TEST(ExplorationStrategySrm, Case2SkipsCandidatesWithoutPath)
{
    sp::SrmStrategy s;
    DecisionContext ctx = contextOf(connectionCandidates());
    // 11 would be best but has no path: 12 (37.0) beats 10 (13.5).
    std::map<std::size_t, std::optional<PathEstimate>> estimates{
        {10, PathEstimate{100.0, 10.0}}, {11, std::nullopt}, {12, PathEstimate{150.0, 7.0}}};
    int calls = 0;
    ctx.optimizedPath = [&](const TargetCandidate &c) -> std::optional<PathEstimate>
    {
        ++calls;
        return estimates.at(c.cluster);
    };
    const auto d = s.decide(ctx);
    EXPECT_EQ(ctx.candidates[d.index].cluster, 12u) << d.reason;
    EXPECT_LE(calls, 3);

    // The best quick candidate (10) without a path, the others worse: 11 wins over 12.
    estimates = {{10, std::nullopt}, {11, PathEstimate{80.0, 3.0}}, {12, PathEstimate{150.0, 7.0}}};
    calls = 0;
    EXPECT_EQ(ctx.candidates[s.decide(ctx).index].cluster, 11u);
    EXPECT_LE(calls, 3);
}

TEST(ExplorationStrategySrm, Case2WithoutAnyOptimizedPathFallsBackToQuickRanking)
{
    sp::SrmStrategy s;
    DecisionContext ctx = contextOf(connectionCandidates());
    int calls = 0;
    ctx.optimizedPath = [&](const TargetCandidate &) -> std::optional<PathEstimate>
    {
        ++calls;
        return std::nullopt;
    };
    const auto d = s.decide(ctx);
    EXPECT_EQ(ctx.candidates[d.index].cluster, 10u) << d.reason;
    EXPECT_EQ(calls, 3);

    // Without the callback at all: the best I exp(-lambda d).
    ctx.optimizedPath = nullptr;
    EXPECT_EQ(ctx.candidates[s.decide(ctx).index].cluster, 10u);
}

TEST(ExplorationStrategySrm, Case2OptionsOptimizedCandidatesAndLambda)
{
    DecisionContext ctx = contextOf(connectionCandidates());
    std::map<std::size_t, PathEstimate> estimates{{10, {100.0, 10.0}}, {11, {80.0, 3.0}}, {12, {150.0, 7.0}},
                                                  {13, {1000.0, 0.0}}, {14, {500.0, 0.0}}};
    std::vector<std::size_t> asked;
    ctx.optimizedPath = [&](const TargetCandidate &c) -> std::optional<PathEstimate>
    {
        asked.push_back(c.cluster);
        return estimates.at(c.cluster);
    };

    // One optimized candidate: the quick best is asked and taken.
    sp::SrmStrategyOptions one;
    one.optimizedCandidates = 1;
    sp::SrmStrategy s1(one);
    EXPECT_EQ(ctx.candidates[s1.decide(ctx).index].cluster, 10u);
    EXPECT_EQ(asked, std::vector<std::size_t>{10});

    // More than there are candidates: each is asked at most once; 13 (reward 1000) wins.
    sp::SrmStrategyOptions all;
    all.optimizedCandidates = 50;
    sp::SrmStrategy s50(all);
    asked.clear();
    EXPECT_EQ(ctx.candidates[s50.decide(ctx).index].cluster, 13u);
    EXPECT_EQ(asked.size(), 5u);

    // lambda = 0: plain information decides both the ranking (12, 10, 11 the top 3) and the reward (12: 150).
    sp::SrmStrategyOptions flat;
    flat.lambda = 0.0;
    sp::SrmStrategy s0(flat);
    asked.clear();
    EXPECT_EQ(ctx.candidates[s0.decide(ctx).index].cluster, 12u);
    std::sort(asked.begin(), asked.end());
    EXPECT_EQ(asked, (std::vector<std::size_t>{10, 11, 12}));
}

TEST(ExplorationStrategySrm, Case1IgnoresOptimizedRewards)
{
    sp::SrmStrategy s;
    Rooms rooms;
    DecisionContext ctx = contextOf(roomCandidates(1.0, 1.1, 2.0));
    ctx.distanceBetween = std::ref(rooms);
    // A huge optimized reward for the connection and for room A's second candidate does not change Case 1.
    ctx.optimizedPath = [](const TargetCandidate &c) -> std::optional<PathEstimate>
    { return PathEstimate{c.cluster == 0 || c.cluster == 1 ? 1e6 : 1.0, 0.0}; };
    EXPECT_EQ(s.decide(ctx).index, 3u);
    EXPECT_TRUE(s.lastWasRoomCase());
}
