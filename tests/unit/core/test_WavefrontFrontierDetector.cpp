/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::WavefrontFrontierDetector (WFD) on a crafted grid: the search from the robot's cell or, when that is not
// Free, from the Free cells around it; robot positions outside the grid or not finite.

#include <gtest/gtest.h>

#include <cmath>

#include "srm/Exceptions.h"
#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "unit/core/FrontierTestMaps.h"

TEST(WavefrontFrontierDetector, RobotCell)
{
    const Drawn d = draw({"????????",  //
                          "????????",  //
                          "#......#",  //
                          "#......#",  //
                          "###R####"});
    const GridGeometry &g = d.grid.geometry();
    WavefrontFrontierDetector wfd(craftedOptions());
    RoadMap roadMap;
    const ClusterSets expected{cellSet(g, {{1, 2}, {2, 2}, {3, 2}, {4, 2}, {5, 2}, {6, 2}})};
    EXPECT_EQ(clusterSets(wfd.detect(d.grid, roadMap, d.marks.at('R')), g), expected);
    // Robot on a wall cell next to free space: the search starts from the free cells around it.
    EXPECT_EQ(clusterSets(wfd.detect(d.grid, roadMap, g.cellCenter(Index(2, 0))), g), expected);
    // Robot in unknown space with no free cell around: nothing.
    EXPECT_TRUE(wfd.detect(d.grid, roadMap, g.cellCenter(Index(0, 4))).clusters.empty());
    expectThrowContaining<srm::InvalidArgument>([&] { wfd.detect(d.grid, roadMap, Position(-0.5, 0.1)); },
                                                {"robot", "-0.5", "outside the grid"});
    expectThrowContaining<srm::InvalidArgument>([&] { wfd.detect(d.grid, roadMap, Position(std::nan(""), 0.1)); },
                                                {"robot", "nan"});
}
