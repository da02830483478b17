/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap's change journal (revision(), changesSince()): every structural change is recorded (writes through
// edge() pointers included, reads not), copies and wholesale changes start a new history, old revisions fall out of
// the journal, growth and lazy validation are journaled.

#include "RoadMapTestFixtures.h"

namespace
{
    using srm::RoadMapChange;
    using srm::RoadMapRevision;
    using Kind = srm::RoadMapChange::Kind;

    std::vector<RoadMapChange> changes(const RoadMap &map, const RoadMapRevision &since)
    {
        const auto c = map.changesSince(since);
        EXPECT_TRUE(c.has_value());
        return c ? *c : std::vector<RoadMapChange>();
    }

    void expectChange(const RoadMapChange &c, Kind kind, std::size_t u, std::size_t v)
    {
        EXPECT_EQ(c.kind, kind);
        EXPECT_EQ(std::minmax(c.u, c.v), std::minmax(u, v)) << c.u << "-" << c.v;
    }

    /** \brief A square lattice of n x n vertices (spacing 1 m), 4-connected. */
    RoadMap grid(int n)
    {
        RoadMap map;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                map.addVertex(Position(i, j));
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
            {
                const auto v = static_cast<std::size_t>(n * j + i);
                if (i + 1 < n)
                    map.addEdge(v, v + 1);
                if (j + 1 < n)
                    map.addEdge(v, v + static_cast<std::size_t>(n));
            }
        return map;
    }

    std::size_t count(const std::vector<RoadMapChange> &c, Kind kind)
    {
        return static_cast<std::size_t>(
            std::count_if(c.begin(), c.end(), [kind](const RoadMapChange &x) { return x.kind == kind; }));
    }
}  // namespace

TEST(RoadMapJournal, RecordsEveryStructuralChange)
{
    RoadMap map;
    const RoadMapRevision r0 = map.revision();
    EXPECT_NE(r0.history, 0u);
    EXPECT_EQ(r0.changes, 0u);
    for (int i = 0; i < 3; ++i)
        map.addVertex(Position(i, 0.0));
    map.addEdge(0, 1);
    map.addEdge(1, 2);
    std::vector<RoadMapChange> c = changes(map, r0);
    ASSERT_EQ(c.size(), 5u);
    expectChange(c[0], Kind::VertexAdded, 0, 0);
    expectChange(c[2], Kind::VertexAdded, 2, 2);
    expectChange(c[3], Kind::EdgeAdded, 0, 1);
    expectChange(c[4], Kind::EdgeAdded, 1, 2);
    EXPECT_EQ(map.revision().changes, 5u);
    EXPECT_EQ(map.revision().history, r0.history);

    const RoadMapRevision r1 = map.revision();
    EXPECT_TRUE(changes(map, r1).empty());
    map.addEdge(0, 1, EdgeValidity::Valid);          // an update
    map.setEdgeValidity(0, 1, EdgeValidity::Valid);  // no change: nothing recorded
    map.setEdgeValidity(1, 2, EdgeValidity::Invalid);
    EXPECT_EQ(map.component(2), 2u) << "setEdgeValidity() keeps the components";
    map.removeEdge(0, 1);
    map.removeEdge(0, 1);  // none: nothing recorded
    map.removeEdge(0, 2);
    c = changes(map, r1);
    ASSERT_EQ(c.size(), 3u);
    expectChange(c[0], Kind::EdgeChanged, 0, 1);
    expectChange(c[1], Kind::EdgeChanged, 1, 2);
    expectChange(c[2], Kind::EdgeRemoved, 0, 1);
    EXPECT_THROW(map.setEdgeValidity(0, 1, EdgeValidity::Valid), srm::InvalidArgument);

    // Writes through edge() pointers are journaled when the journal is read; reads are not.
    map.addEdge(0, 2);
    const RoadMapRevision r2 = map.revision();
    EXPECT_EQ(map.edge(0, 2)->validity, EdgeValidity::Unchecked);  // a read through the non-const edge()
    map.edge(1, 2)->cost = 7.0;
    map.edge(2, 1)->validity = EdgeValidity::Valid;
    c = changes(map, r2);
    ASSERT_EQ(c.size(), 2u);
    expectChange(c[0], Kind::EdgeChanged, 1, 2);
    expectChange(c[1], Kind::EdgeChanged, 1, 2);
    // Many pointers out (memory stays bounded: the older ones are compared while the newer stay watched): reads
    // leave no trace, every write is found.
    const RoadMapRevision r3 = map.revision();
    for (int i = 0; i < 500; ++i)
        EXPECT_EQ(map.edge(0, 2)->validity, EdgeValidity::Unchecked);
    EXPECT_TRUE(changes(map, r3).empty());
    const RoadMapRevision r4 = map.revision();
    for (int i = 0; i < 500; ++i)
        map.edge(0, 2)->cost = 10.0 + i;
    EXPECT_EQ(changes(map, r4).size(), 500u);

    // Revisions of the future or of another history give nothing.
    EXPECT_FALSE(map.changesSince(RoadMapRevision{r0.history, map.revision().changes + 1}).has_value());
    EXPECT_FALSE(map.changesSince(RoadMapRevision{}).has_value());
}

TEST(RoadMapJournal, CopiesAndWholesaleChangesStartANewHistory)
{
    RoadMap map = grid(5);
    const RoadMapRevision r = map.revision();
    const RoadMap copy = map;
    EXPECT_NE(copy.revision().history, r.history);
    EXPECT_EQ(copy.revision().changes, 0u);
    EXPECT_FALSE(copy.changesSince(r).has_value());
    RoadMap assigned;
    assigned = map;
    EXPECT_NE(assigned.revision().history, r.history);
    EXPECT_NE(assigned.revision().history, copy.revision().history);

    // A move keeps the history (the same road map, elsewhere); the moved-from map starts a new one.
    RoadMap moved = std::move(map);
    EXPECT_EQ(moved.revision(), r);
    map.addVertex(Position(0.0, 0.0));
    EXPECT_NE(map.revision().history, r.history);

    for (const auto &replace :
         std::vector<std::function<void(RoadMap &)>>{
             [](RoadMap &m) { m.clear(); }, [](RoadMap &m) { m.invalidateChecks(); },
             [](RoadMap &m)
             { m.setEdgeCost([](const Position &a, const Position &b) { return 2.0 * (a - b).norm(); }); }})
    {
        RoadMap m = grid(4);
        const RoadMapRevision before = m.revision();
        replace(m);
        EXPECT_NE(m.revision().history, before.history);
        EXPECT_FALSE(m.changesSince(before).has_value());
        EXPECT_EQ(m.revision().changes, 0u);
    }
    const std::string path = (std::filesystem::path(::testing::TempDir()) / "srm_test_RoadMapJournal.txt").string();
    grid(4).save(path);
    const RoadMap loaded = RoadMap::load(path);
    EXPECT_EQ(loaded.revision().changes, 0u);
    EXPECT_NE(loaded.revision().history, RoadMap::load(path).revision().history);
    std::remove(path.c_str());
}

TEST(RoadMapJournal, OldRevisionsFallOutOfTheJournal)
{
    RoadMap map;
    map.addVertex(Position(0.0, 0.0));
    map.addVertex(Position(1.0, 0.0));
    map.addEdge(0, 1);
    const RoadMapRevision old = map.revision();
    for (int i = 0; i < 5000; ++i)
        map.setEdgeValidity(0, 1, i % 2 == 0 ? EdgeValidity::Valid : EdgeValidity::Unchecked);
    EXPECT_EQ(map.revision().changes, old.changes + 5000);
    EXPECT_FALSE(map.changesSince(old).has_value()) << "more than max(4096, 4 (|V| + |E|)) changes ago: dropped";
    const RoadMapRevision recent = map.revision();
    map.setEdgeValidity(0, 1, EdgeValidity::Invalid);
    EXPECT_EQ(changes(map, recent).size(), 1u);
}

TEST(RoadMapJournal, GrowthAndLazyValidationAreJournaled)
{
    RoadMap map;
    map.addVertex(Position(0.0, 0.0));
    const RoadMapRevision r0 = map.revision();
    RoadMapParams params;
    params.minVertexDistance = 0.3;
    params.neighbourRadius = 1.5;
    std::mt19937 random(3);
    std::uniform_real_distribution<double> coordinate(-5.0, 5.0);
    for (int i = 0; i < 200; ++i)
        map.addCandidate(Position(coordinate(random), coordinate(random)), {}, params);
    std::vector<RoadMapChange> c = changes(map, r0);
    EXPECT_EQ(count(c, Kind::VertexAdded), map.vertexCount() - 1);
    EXPECT_EQ(count(c, Kind::EdgeAdded), map.edgeCount());

    // findPath(): edges found valid are EdgeChanged, blocked ones EdgeRemoved (a wall at x = 0).
    const RoadMapRevision r1 = map.revision();
    const SegmentChecker check = [](const Position &a, const Position &b) { return (a.x() < 0.0) == (b.x() < 0.0); };
    const std::size_t start = *map.nearest(Position(-4.0, 0.0)), goal = *map.nearest(Position(4.0, 0.0));
    const auto path = map.findPath(start, goal, check);
    c = changes(map, r1);
    ASSERT_FALSE(c.empty());
    EXPECT_FALSE(path.has_value()) << "every way east crosses the wall";
    EXPECT_GT(count(c, Kind::EdgeRemoved), 0u);
    EXPECT_GT(count(c, Kind::EdgeChanged), 0u);
    EXPECT_EQ(count(c, Kind::EdgeRemoved) + map.edgeCount(), count(changes(map, r0), Kind::EdgeAdded));
    for (const RoadMapChange &x : c)
        if (x.kind == Kind::EdgeChanged)
            EXPECT_EQ(std::as_const(map).edge(x.u, x.v)->validity, EdgeValidity::Valid);
        else
            EXPECT_EQ(x.kind, Kind::EdgeRemoved);
}
