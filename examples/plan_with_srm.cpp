// The shortest complete program that plans with the SRM planner in an OMPL SimpleSetup on a map file.
//   plan_with_srm MAP.yaml [x0 y0 x1 y1]
// MAP.yaml is a ROS map_server map (occupied and unknown cells are obstacles). Without coordinates, a start and a
// goal are drawn at random (seeded) from the valid states.
#include <cstdio>
#include <cstdlib>

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <srm/MapIO.h>
#include <srm/planners/GridSetup.h>
#include <srm/planners/GridValidityChecker.h>
#include <srm/planners/SRM.h>

int main(int argc, char **argv)
{
    if (argc != 2 && argc != 6)
    {
        std::fprintf(stderr, "usage: %s MAP.yaml [x0 y0 x1 y1]\n", argv[0]);
        return 2;
    }
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(1);
    const srm::MapFile map = srm::loadMap(argv[1]);
    const double robotRadius = 0.2;  // [m]
    auto ss = srm::planners::makeGridSetup(srm::planners::GridMap::fromMapFile(map), robotRadius);
    ss->setPlanner(std::make_shared<srm::planners::SRM>(ss->getSpaceInformation()));

    const auto space = ss->getStateSpace();
    ompl::base::ScopedState<> start(space), goal(space);
    if (argc == 6)
    {
        start = srm::planners::toState(space, {std::atof(argv[2]), std::atof(argv[3])});
        goal = srm::planners::toState(space, {std::atof(argv[4]), std::atof(argv[5])});
    }
    else
    {
        auto sampler = ss->getSpaceInformation()->allocStateSampler();
        do
            sampler->sampleUniform(start.get());
        while (!ss->getSpaceInformation()->isValid(start.get()));
        do
            sampler->sampleUniform(goal.get());
        while (!ss->getSpaceInformation()->isValid(goal.get()));
    }
    ss->setStartAndGoalStates(start, goal);

    const auto status = ss->solve(1.0);
    if (status != ompl::base::PlannerStatus::EXACT_SOLUTION)
    {
        std::printf("no path: %s\n", status.asString().c_str());
        return 1;
    }
    const double raw = ss->getSolutionPath().length();
    ss->simplifySolution();
    std::printf("SRM path: %zu states, length %.2f m (%.2f m before shortcutting)\n",
                ss->getSolutionPath().getStateCount(), ss->getSolutionPath().length(), raw);
    return 0;
}
