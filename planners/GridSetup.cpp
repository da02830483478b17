/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/planners/GridSetup.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/MapIO.h"
#include "srm/RayTracing.h"
#include "srm/planners/GridMotionValidator.h"

namespace srm
{
    namespace planners
    {
        namespace magic
        {
            /** \brief Default longest motion step between checked states, in cells. */
            constexpr double kCheckingStepCells = 0.5;
        }  // namespace magic

        namespace
        {

            /** \brief Number of invalid samples of the path's centre line; \a isObstacle(cell) for cells inside. */
            template <class ObstacleTest>
            std::size_t countInvalid(const ompl::geometric::PathGeometric &path, const GridGeometry &g,
                                     ObstacleTest &&isObstacle, double robotRadius, double tolerance, double step)
            {
                if (!(step > 0.0) || !std::isfinite(step))
                    throw InvalidArgument("countInvalidPathSamples: step must be positive and finite, got " +
                                          detail::formatNumber(step));
                if (!(robotRadius >= 0.0) || !(tolerance >= 0.0))
                    throw InvalidArgument("countInvalidPathSamples: robot radius " + detail::formatNumber(robotRadius) +
                                          " and tolerance " + detail::formatNumber(tolerance) + " must be >= 0");
                const double required = robotRadius - tolerance;
                const int window = static_cast<int>(std::ceil(robotRadius / g.resolution)) + 1;
                auto invalid = [&](const Position &p)
                {
                    const auto cell = g.worldToCell(p);
                    if (!cell || isObstacle(*cell))
                        return true;
                    if (required <= 0.0)
                        return false;
                    for (int dy = -window; dy <= window; ++dy)
                        for (int dx = -window; dx <= window; ++dx)
                        {
                            const Index c = *cell + Index(dx, dy);
                            if (g.contains(c) && isObstacle(c) && (g.cellCenter(c) - p).norm() < required)
                                return true;
                        }
                    return false;
                };

                const std::vector<Position> points = pathPositions(path);
                std::size_t bad = 0;
                for (std::size_t i = 0; i + 1 < points.size(); ++i)
                {
                    const Position &a = points[i], &b = points[i + 1];
                    // The rounding slack keeps a length that is a multiple of the step from getting an extra sample.
                    const double n = std::max(1.0, std::ceil((b - a).norm() / step - 1e-9));
                    const auto samples = static_cast<std::size_t>(n);
                    for (std::size_t j = 0; j < samples; ++j)
                        bad += invalid(a + (static_cast<double>(j) / n) * (b - a)) ? 1 : 0;
                }
                if (!points.empty())
                    bad += invalid(points.back()) ? 1 : 0;
                return bad;
            }
        }  // namespace

        ompl::geometric::SimpleSetupPtr makeGridSetup(const GridMap &map, double robotRadius,
                                                      const GridSetupOptions &options)
        {
            if (!(options.checkingStep >= 0.0) || !std::isfinite(options.checkingStep))
                throw InvalidArgument("makeGridSetup: checkingStep must be finite and >= 0, got " +
                                      detail::formatNumber(options.checkingStep));
            const GridGeometry &g = map.geometry();
            ompl::base::RealVectorBounds bounds(2);
            bounds.setLow(0, g.origin.x());
            bounds.setLow(1, g.origin.y());
            bounds.setHigh(0, g.maxCorner().x());
            bounds.setHigh(1, g.maxCorner().y());

            ompl::base::StateSpacePtr space;
            if (options.se2)
            {
                auto se2 = std::make_shared<ompl::base::SE2StateSpace>();
                se2->setBounds(bounds);
                space = se2;
            }
            else
            {
                auto rv = std::make_shared<ompl::base::RealVectorStateSpace>(2);
                rv->setBounds(bounds);
                space = rv;
            }

            auto ss = std::make_shared<ompl::geometric::SimpleSetup>(space);
            const ompl::base::SpaceInformationPtr &si = ss->getSpaceInformation();
            if (options.footprint)
            {
                ss->setStateValidityChecker(std::make_shared<FootprintValidityChecker>(si, map, *options.footprint));
                si->setMotionValidator(std::make_shared<ompl::base::DiscreteMotionValidator>(si));
            }
            else
            {
                auto checker = std::make_shared<GridValidityChecker>(si, map, robotRadius);
                ss->setStateValidityChecker(checker);
                si->setMotionValidator(std::make_shared<GridMotionValidator>(si, checker));
            }
            const double step =
                options.checkingStep > 0.0 ? options.checkingStep : magic::kCheckingStepCells * g.resolution;
            si->setStateValidityCheckingResolution(std::min(1.0, step / space->getMaximumExtent()));
            if (options.planner)
                ss->setPlannerAllocator(options.planner);
            else
                ss->setPlanner(std::make_shared<ompl::geometric::RRTConnect>(si));
            ss->setup();
            return ss;
        }

        ompl::geometric::SimpleSetupPtr makeGridSetup(const OccupancyGrid &grid, const DistanceField &distances,
                                                      double robotRadius, const GridSetupOptions &options)
        {
            return makeGridSetup(GridMap::view(grid, distances), robotRadius, options);
        }

        void toState(const ompl::base::StateSpace &space, const Position &position, double yaw,
                     ompl::base::State *state)
        {
            if (planarSpaceType(space) == PlanarSpaceType::SE2)
            {
                auto *s = state->as<ompl::base::SE2StateSpace::StateType>();
                s->setXY(position.x(), position.y());
                s->setYaw(yaw);
                return;
            }
            auto *s = state->as<ompl::base::RealVectorStateSpace::StateType>();
            s->values[0] = position.x();
            s->values[1] = position.y();
            for (unsigned int i = 2; i < space.getDimension(); ++i)
                s->values[i] = 0.0;
        }

        ompl::base::ScopedState<> toState(const ompl::base::StateSpacePtr &space, const Position &position, double yaw)
        {
            ompl::base::ScopedState<> s(space);
            toState(*space, position, yaw, s.get());
            return s;
        }

        Position fromState(const ompl::base::StateSpace &space, const ompl::base::State *state)
        {
            return planarPosition(state, planarSpaceType(space));
        }

        Pose2D poseFromState(const ompl::base::StateSpace &space, const ompl::base::State *state)
        {
            const PlanarSpaceType type = planarSpaceType(space);
            const Position p = planarPosition(state, type);
            Pose2D pose;
            pose.x = p.x();
            pose.y = p.y();
            if (type == PlanarSpaceType::SE2)
                pose.yaw = state->as<ompl::base::SE2StateSpace::StateType>()->getYaw();
            return pose;
        }

        std::vector<Position> pathPositions(const ompl::geometric::PathGeometric &path)
        {
            const PlanarSpaceType type = planarSpaceType(*path.getSpaceInformation()->getStateSpace());
            std::vector<Position> points;
            points.reserve(path.getStateCount());
            for (std::size_t i = 0; i < path.getStateCount(); ++i)
                points.push_back(planarPosition(path.getState(static_cast<unsigned int>(i)), type));
            return points;
        }

        std::size_t countInvalidPathSamples(const ompl::geometric::PathGeometric &path, const MapFile &truth,
                                            double robotRadius, double tolerance, double step)
        {
            const GridGeometry &g = truth.geometry;
            if (g.width <= 0 || g.height <= 0 || truth.data.size() != g.cellCount())
                throw InvalidArgument("countInvalidPathSamples: " + std::to_string(truth.data.size()) +
                                      " data values for a " + std::to_string(g.width) + " x " +
                                      std::to_string(g.height) + " map");
            return countInvalid(
                path, g, [&truth](const Index &c) { return truth.state(c) != CellState::Free; }, robotRadius, tolerance,
                step);
        }

        std::size_t countInvalidPathSamples(const ompl::geometric::PathGeometric &path, const GridMap &map,
                                            double robotRadius, double tolerance, double step)
        {
            return countInvalid(
                path, map.geometry(), [&map](const Index &c) { return map.isObstacle(c); }, robotRadius, tolerance,
                step);
        }

        SettledEdges settleKnownEdges(RoadMap &roadMap, const OccupancyGrid &grid, const ompl::base::SpaceInformation &si,
                                      bool recheckValid)
        {
            SettledEdges out;
            const GridGeometry &g = grid.geometry();
            const auto &space = *si.getStateSpace();
            ompl::base::ScopedState<> a(si.getStateSpace()), b(si.getStateSpace());
            const RoadMap &readOnly = roadMap;  // reads through the const edge(): no journal comparison later
            for (const auto &[u, v] : roadMap.edges())
            {
                const RoadMapEdge *e = readOnly.edge(u, v);
                if (e->validity == EdgeValidity::Invalid || (e->validity == EdgeValidity::Valid && !recheckValid))
                    continue;
                const bool wasValid = e->validity == EdgeValidity::Valid;
                const Position pu = roadMap.vertex(u).position, pv = roadMap.vertex(v).position;
                toState(space, pu, 0.0, a.get());
                toState(space, pv, 0.0, b.get());
                if (wasValid)
                {
                    if (!si.checkMotion(a.get(), b.get()))
                    {
                        roadMap.addEdge(u, v, EdgeValidity::Invalid);
                        ++out.revoked;
                    }
                    continue;
                }
                if (!si.checkMotion(a.get(), b.get()))
                {
                    roadMap.addEdge(u, v, EdgeValidity::Invalid);  // through addEdge(): components change
                    ++out.invalid;
                    continue;
                }
                bool known = true;
                traverseSegment(g, pu, pv,
                                [&](const Index &c, double, double)
                                {
                                    known = grid.state(c) != CellState::Unknown;
                                    return known;
                                });
                if (known)
                {
                    roadMap.setEdgeValidity(u, v, EdgeValidity::Valid);
                    ++out.valid;
                }
                else
                    ++out.unchecked;
            }
            return out;
        }
    }  // namespace planners
}  // namespace srm
