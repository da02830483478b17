/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The start pose of an exploration (ExplorationStart.h).

#include "srm/evaluation/ExplorationStart.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"

namespace srm
{
    namespace evaluation
    {
        using detail::formatNumber;

        Pose2D defaultStart(const World &world, double robotRadius)
        {
            const GridGeometry &g = world.geometry();
            const std::size_t n = g.cellCount();
            std::vector<std::uint8_t> fits(n, 0);
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                    fits[g.linear(Index(x, y))] = world.discFits(g.cellCenter(Index(x, y)), robotRadius) ? 1 : 0;
            // Largest 8-connected component of the cells where the robot fits.
            std::vector<int> component(n, -1);
            int best = -1;
            std::size_t bestSize = 0;
            std::vector<std::vector<std::size_t>> members;
            for (std::size_t s = 0; s < n; ++s)
            {
                if (!fits[s] || component[s] >= 0)
                    continue;
                const int id = static_cast<int>(members.size());
                members.emplace_back();
                std::queue<std::size_t> queue;
                queue.push(s);
                component[s] = id;
                while (!queue.empty())
                {
                    const std::size_t c = queue.front();
                    queue.pop();
                    members.back().push_back(c);
                    const Index ci = g.fromLinear(c);
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                        {
                            const Index m(ci.x() + dx, ci.y() + dy);
                            if (!g.contains(m))
                                continue;
                            const std::size_t l = g.linear(m);
                            if (fits[l] && component[l] < 0)
                            {
                                component[l] = id;
                                queue.push(l);
                            }
                        }
                }
                if (members.back().size() > bestSize)
                {
                    bestSize = members.back().size();
                    best = id;
                }
            }
            if (best < 0)
                throw InvalidArgument("defaultStart: a robot of radius " + formatNumber(robotRadius) +
                                      " m fits nowhere in world '" + world.name() + "'");
            Position centre(0.0, 0.0);
            for (const std::size_t c : members[static_cast<std::size_t>(best)])
                centre += g.cellCenter(g.fromLinear(c));
            centre /= static_cast<double>(bestSize);
            std::size_t chosen = members[static_cast<std::size_t>(best)].front();
            double bestDistance = std::numeric_limits<double>::infinity();
            for (const std::size_t c : members[static_cast<std::size_t>(best)])
            {
                const double d = (g.cellCenter(g.fromLinear(c)) - centre).squaredNorm();
                if (d < bestDistance - 1e-12 || (std::abs(d - bestDistance) <= 1e-12 && c < chosen))
                {
                    bestDistance = d;
                    chosen = c;
                }
            }
            const Position p = g.cellCenter(g.fromLinear(chosen));
            return Pose2D{p.x(), p.y(), 0.0};
        }

        Pose2D explorationStart(const World &world, const ExplorationOptions &options)
        {
            if (options.start)
                return *options.start;
            if (world.start())
                return *world.start();
            const double res = world.geometry().resolution;
            const double growth = options.robot.radius + 0.5 * std::sqrt(2.0) * res + options.planningMargin +
                                  options.growthMargin + res;
            try
            {
                return defaultStart(world, growth);
            }
            catch (const InvalidArgument &)
            {
                return defaultStart(world, options.robot.radius);
            }
        }
    }  // namespace evaluation
}  // namespace srm
