/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// GoalBook: goal entries within the blacklist radius, blacklisting, given-up frontier cells.

#include <gtest/gtest.h>

#include "srm/Exceptions.h"
#include "srm/evaluation/GoalBook.h"

using namespace srm;
using srm::evaluation::GoalBook;

namespace
{
    GridGeometry tenByTen()
    {
        GridGeometry g;
        g.resolution = 0.1;
        g.origin = Position(0.0, 0.0);
        g.width = 10;
        g.height = 10;
        return g;
    }
}  // namespace

TEST(GoalBook, GoalsWithinTheRadiusShareOneEntry)
{
    GoalBook book(tenByTen(), 0.5);
    GoalBook::Entry &a = book.entry(Position(0.2, 0.2));
    ++a.attempts;
    GoalBook::Entry &b = book.entry(Position(0.5, 0.2));  // 0.3 m away: the same goal
    EXPECT_EQ(&a, &b);
    EXPECT_EQ(b.attempts, 1u);
    book.entry(Position(0.9, 0.9));  // 0.99 m away: another
    EXPECT_EQ(book.entries().size(), 2u);
}

TEST(GoalBook, BlacklistingCoversTheRadiusAndCountsOnce)
{
    GoalBook book(tenByTen(), 0.5);
    EXPECT_FALSE(book.isBlacklisted(Position(0.2, 0.2)));
    GoalBook::Entry &e = book.entry(Position(0.2, 0.2));
    book.blacklist(e);
    book.blacklist(e);
    EXPECT_EQ(book.blacklistedCount(), 1u);
    EXPECT_TRUE(book.isBlacklisted(Position(0.2, 0.2)));
    EXPECT_TRUE(book.isBlacklisted(Position(0.6, 0.4)));   // 0.45 m
    EXPECT_FALSE(book.isBlacklisted(Position(0.8, 0.2)));  // 0.6 m

    GoalBook exact(tenByTen(), 0.0);
    GoalBook::Entry &x = exact.entry(Position(0.2, 0.2));
    exact.blacklist(x);
    EXPECT_TRUE(exact.isBlacklisted(Position(0.2, 0.2)));
    EXPECT_FALSE(exact.isBlacklisted(Position(0.2, 0.21)));
}

TEST(GoalBook, AClusterIsGivenUpWhenHalfItsCellsAre)
{
    GoalBook book(tenByTen(), 0.5);
    const std::vector<Index> first{Index(1, 1), Index(2, 1)};
    EXPECT_FALSE(book.mostlyBlocked(first));
    book.block(first);
    EXPECT_EQ(book.blockedClusters(), 1u);
    EXPECT_TRUE(book.mostlyBlocked(first));
    EXPECT_TRUE(book.mostlyBlocked({Index(1, 1), Index(5, 5)}));                // half
    EXPECT_FALSE(book.mostlyBlocked({Index(1, 1), Index(5, 5), Index(6, 6)}));  // a third
}

TEST(GoalBook, RefusesANegativeRadius)
{
    try
    {
        GoalBook book(tenByTen(), -1.0);
        FAIL() << "no exception";
    }
    catch (const InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
    }
}
