/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The picture of an exploration's state (renderExploration(), Exploration.h).

#include <cmath>
#include <vector>

#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/Render.h"

namespace srm
{
    namespace evaluation
    {
        MapCanvas renderExploration(const Exploration &exploration, int scale)
        {
            const OccupancyGrid &grid = exploration.grid();
            const GridGeometry &g = grid.geometry();
            MapCanvas canvas(g, scale, colors::UNKNOWN);
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                {
                    const CellState s = grid.state(Index(x, y));
                    if (s == CellState::Free)
                        canvas.setCell(Index(x, y), colors::FREE);
                    else if (s == CellState::Occupied)
                        canvas.setCell(Index(x, y), colors::WALL);
                }
            const Rgb frontier{230, 30, 30}, roomColor{40, 90, 220}, connectionColor{240, 140, 20}, none{120, 120, 120},
                edge{180, 190, 230}, trajectory{20, 160, 60}, pathColor{210, 40, 210};
            for (const auto &cluster : exploration.frontiers().clusters)
                for (const Index &c : cluster.cells)
                    canvas.setCell(c, frontier);
            const RoadMap &rm = exploration.roadMap();
            for (const auto &[u, v] : rm.edges())
                if (rm.edge(u, v)->validity != EdgeValidity::Invalid)
                    canvas.drawLine(rm.vertex(u).position, rm.vertex(v).position, edge, 1.0);
            for (std::size_t v = 0; v < rm.vertexCount(); ++v)
            {
                const RoadMapVertex &vx = rm.vertex(v);
                const Rgb color = vx.roomId == 0 ? none : (vx.label == PlaceType::Room ? roomColor : connectionColor);
                canvas.drawDisc(vx.position, vx.open ? 0.06 : 0.035, color);
            }
            std::vector<Position> traj;
            for (const auto &t : exploration.result().trajectory)
                traj.emplace_back(t.pose.x, t.pose.y);
            canvas.drawPolyline(traj, trajectory, 2.0);
            canvas.drawPolyline(exploration.currentPath(), pathColor, 1.5);
            const Pose2D &p = exploration.pose();
            canvas.drawDisc(Position(p.x, p.y), exploration.options().robot.radius, Rgb{0, 120, 0});
            canvas.drawLine(Position(p.x, p.y),
                            Position(p.x + 0.4 * std::cos(p.yaw), p.y + 0.4 * std::sin(p.yaw)), Rgb{0, 60, 0}, 2.0);
            return canvas;
        }
    }  // namespace evaluation
}  // namespace srm
