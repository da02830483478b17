/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/planners/FootprintValidityChecker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>

#include <fcl/fcl.h>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"

namespace srm
{
    namespace planners
    {
        namespace magic
        {
            /** \brief Least z extent of the slab the footprint and the obstacle boxes are extruded to [m]. A colliding
                state's penetration depth is capped by the slab's height (FCL may separate along z), so the slab is
                at least this tall and at least four bounding radii of the footprint. */
            constexpr double kMinExtrusionHeight = 1.0;
            /** \brief Contacts collected to estimate a colliding state's penetration depth. */
            constexpr std::size_t kMaxContacts = 64;
        }  // namespace magic

        namespace
        {

            bool finite(const Position &p)
            {
                return std::isfinite(p.x()) && std::isfinite(p.y());
            }

            double cross(const Position &a, const Position &b)
            {
                return a.x() * b.y() - a.y() * b.x();
            }
        }  // namespace

        // ---------------------------------------------------------------- Footprint

        Footprint Footprint::disc(double radius)
        {
            if (!(radius > 0.0) || !std::isfinite(radius))
                throw InvalidArgument("Footprint::disc: radius must be positive and finite, got " + detail::formatNumber(radius));
            Footprint f;
            f.kind_ = Kind::Disc;
            f.radius_ = radius;
            return f;
        }

        Footprint Footprint::rectangle(double length, double width, const Position &center)
        {
            if (!(length > 0.0) || !std::isfinite(length) || !(width > 0.0) || !std::isfinite(width))
                throw InvalidArgument("Footprint::rectangle: length and width must be positive and finite, got " +
                                      detail::formatNumber(length) + " x " + detail::formatNumber(width));
            if (!finite(center))
                throw InvalidArgument("Footprint::rectangle: centre (" + detail::formatNumber(center.x()) + ", " + detail::formatNumber(center.y()) +
                                      ") is not finite");
            Footprint f;
            f.kind_ = Kind::Rectangle;
            const double hl = 0.5 * length, hw = 0.5 * width;
            f.vertices_ = {center + Position(-hl, -hw), center + Position(hl, -hw), center + Position(hl, hw),
                           center + Position(-hl, hw)};
            return f;
        }

        Footprint Footprint::polygon(std::vector<Position> vertices)
        {
            const std::size_t n = vertices.size();
            if (n < 3)
                throw InvalidArgument("Footprint::polygon: need at least 3 vertices, got " + std::to_string(n));
            for (std::size_t i = 0; i < n; ++i)
                if (!finite(vertices[i]))
                    throw InvalidArgument("Footprint::polygon: vertex " + std::to_string(i) + " is not finite");
            double area2 = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                area2 += cross(vertices[i], vertices[(i + 1) % n]);
            if (area2 < 0.0)
                std::reverse(vertices.begin(), vertices.end());
            // Strictly convex and simple: every turn is a left turn and the edges wind around exactly once.
            double turning = 0.0;
            for (std::size_t i = 0; i < n; ++i)
            {
                const Position e0 = vertices[(i + 1) % n] - vertices[i];
                const Position e1 = vertices[(i + 2) % n] - vertices[(i + 1) % n];
                const double c = cross(e0, e1);
                if (!(c > 0.0))
                    throw InvalidArgument("Footprint::polygon: the polygon is not strictly convex at vertex " +
                                          std::to_string((i + 1) % n) + " (" + detail::formatNumber(vertices[(i + 1) % n].x()) + ", " +
                                          detail::formatNumber(vertices[(i + 1) % n].y()) + ")");
                turning += std::atan2(c, e0.dot(e1));
            }
            if (std::abs(turning - 2.0 * M_PI) > 1e-6)
                throw InvalidArgument("Footprint::polygon: the polygon intersects itself (total turning " +
                                      detail::formatNumber(turning) + " rad)");
            Footprint f;
            f.kind_ = Kind::Polygon;
            f.vertices_ = std::move(vertices);
            return f;
        }

        double Footprint::boundingRadius() const
        {
            if (kind_ == Kind::Disc)
                return radius_;
            double r = 0.0;
            for (const Position &v : vertices_)
                r = std::max(r, v.norm());
            return r;
        }

        // ---------------------------------------------------------------- checker

        struct FootprintValidityChecker::Impl
        {
            /** \brief Height of the z slab both the footprint and the obstacles span, centred on z = 0 [m]. */
            double height{magic::kMinExtrusionHeight};
            /** \brief The footprint's shape and its pose in the robot frame. */
            std::shared_ptr<fcl::CollisionGeometryd> shape;
            fcl::Transform3d shapeOffset{fcl::Transform3d::Identity()};
            /** \brief The robot's collision object, moved to each query pose (under the mutex). */
            std::unique_ptr<fcl::CollisionObjectd> robot;
            std::vector<std::unique_ptr<fcl::CollisionObjectd>> boxes;
            std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager;
            std::mutex mutex;

            /** \brief Place the robot at \a pose. Call with the mutex held. */
            void place(const Pose2D &pose)
            {
                fcl::Transform3d t = fcl::Transform3d::Identity();
                t.translation() = fcl::Vector3d(pose.x, pose.y, 0.0);
                t.linear() = fcl::AngleAxisd(pose.yaw, fcl::Vector3d::UnitZ()).toRotationMatrix();
                robot->setTransform(t * shapeOffset);
                robot->computeAABB();
            }
        };

        namespace
        {
            std::shared_ptr<fcl::CollisionGeometryd> makeShape(const Footprint &f, double h, fcl::Transform3d &offset)
            {
                offset = fcl::Transform3d::Identity();
                switch (f.kind())
                {
                    case Footprint::Kind::Disc:
                        return std::make_shared<fcl::Cylinderd>(f.radius(), h);
                    case Footprint::Kind::Rectangle:
                    {
                        const auto &v = f.vertices();  // counter-clockwise from (-l/2, -w/2) around the centre
                        const Position c = 0.5 * (v[0] + v[2]);
                        offset.translation() = fcl::Vector3d(c.x(), c.y(), 0.0);
                        return std::make_shared<fcl::Boxd>(v[1].x() - v[0].x(), v[3].y() - v[0].y(), h);
                    }
                    case Footprint::Kind::Polygon:
                        break;
                }
                // The polygon extruded to a prism: bottom vertices 0..n-1, top vertices n..2n-1; faces listed as
                // (count, indices...), counter-clockwise seen from outside.
                const auto &v = f.vertices();
                const int n = static_cast<int>(v.size());
                auto points = std::make_shared<std::vector<fcl::Vector3d>>();
                for (const Position &p : v)
                    points->emplace_back(p.x(), p.y(), -0.5 * h);
                for (const Position &p : v)
                    points->emplace_back(p.x(), p.y(), 0.5 * h);
                auto faces = std::make_shared<std::vector<int>>();
                faces->push_back(n);  // top, seen from +z: the polygon's own counter-clockwise order
                for (int i = 0; i < n; ++i)
                    faces->push_back(n + i);
                faces->push_back(n);  // bottom, seen from -z: reversed
                for (int i = n - 1; i >= 0; --i)
                    faces->push_back(i);
                for (int i = 0; i < n; ++i)  // sides
                {
                    const int j = (i + 1) % n;
                    faces->insert(faces->end(), {4, i, j, n + j, n + i});
                }
                return std::make_shared<fcl::Convexd>(points, n + 2, faces);
            }
        }  // namespace

        FootprintValidityChecker::FootprintValidityChecker(const ompl::base::SpaceInformationPtr &si, GridMap map,
                                                           Footprint footprint)
          : ompl::base::StateValidityChecker(si)
          , map_(std::move(map))
          , footprint_(std::move(footprint))
          , type_(planarSpaceType(*si->getStateSpace()))
          , impl_(std::make_unique<Impl>())
        {
            impl_->height = std::max(magic::kMinExtrusionHeight, 4.0 * footprint_.boundingRadius());
            impl_->shape = makeShape(footprint_, impl_->height, impl_->shapeOffset);
            impl_->robot = std::make_unique<fcl::CollisionObjectd>(impl_->shape, impl_->shapeOffset);
            rebuild();
            specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::EXACT;
            specs_.hasValidDirectionComputation = false;
        }

        FootprintValidityChecker::~FootprintValidityChecker() = default;

        void FootprintValidityChecker::rebuild()
        {
            const GridGeometry &g = map_.geometry();
            const int w = g.width, h = g.height;
            std::vector<std::uint8_t> covered(g.cellCount(), 0);
            auto isFreeOrCovered = [&](int x, int y)
            {
                const Index c(x, y);
                return covered[g.linear(c)] != 0 || !map_.isObstacle(c);
            };
            std::vector<std::unique_ptr<fcl::CollisionObjectd>> boxes;
            // Greedy partition of the obstacle cells into rectangles: the longest run along x from the first
            // uncovered obstacle cell in row-major order, grown along y while the row above holds the same run.
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                {
                    if (isFreeOrCovered(x, y))
                        continue;
                    int x1 = x;
                    while (x1 + 1 < w && !isFreeOrCovered(x1 + 1, y))
                        ++x1;
                    int y1 = y;
                    while (y1 + 1 < h)
                    {
                        bool full = true;
                        for (int xx = x; xx <= x1 && full; ++xx)
                            full = !isFreeOrCovered(xx, y1 + 1);
                        if (!full)
                            break;
                        ++y1;
                    }
                    for (int yy = y; yy <= y1; ++yy)
                        for (int xx = x; xx <= x1; ++xx)
                            covered[g.linear(Index(xx, yy))] = 1;
                    const double r = g.resolution;
                    auto shape = std::make_shared<fcl::Boxd>((x1 - x + 1) * r, (y1 - y + 1) * r, impl_->height);
                    fcl::Transform3d t = fcl::Transform3d::Identity();
                    t.translation() = fcl::Vector3d(g.origin.x() + 0.5 * (x + x1 + 1) * r,
                                                    g.origin.y() + 0.5 * (y + y1 + 1) * r, 0.0);
                    boxes.push_back(std::make_unique<fcl::CollisionObjectd>(shape, t));
                }
            auto manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
            std::vector<fcl::CollisionObjectd *> objects;
            objects.reserve(boxes.size());
            for (auto &b : boxes)
                objects.push_back(b.get());
            manager->registerObjects(objects);
            manager->setup();

            std::lock_guard<std::mutex> lock(impl_->mutex);
            impl_->manager = std::move(manager);
            impl_->boxes = std::move(boxes);
        }

        std::size_t FootprintValidityChecker::boxCount() const
        {
            std::lock_guard<std::mutex> lock(impl_->mutex);
            return impl_->boxes.size();
        }

        Pose2D FootprintValidityChecker::pose(const ompl::base::State *state) const
        {
            Pose2D p;
            const Position xy = planarPosition(state, type_);
            p.x = xy.x();
            p.y = xy.y();
            if (type_ == PlanarSpaceType::SE2)
                p.yaw = state->as<ompl::base::SE2StateSpace::StateType>()->getYaw();
            return p;
        }

        bool FootprintValidityChecker::evaluate(const Pose2D &pose, double *clearance) const
        {
            if (!map_.geometry().worldToCell(pose.position()))
            {
                if (clearance != nullptr)
                    *clearance = -footprint_.boundingRadius();
                return false;
            }
            std::lock_guard<std::mutex> lock(impl_->mutex);
            impl_->place(pose);
            fcl::DefaultCollisionData<double> contacts;
            if (clearance != nullptr)
            {
                // In collision, the clearance is minus the deepest penetration over the overlapping boxes, from the
                // contacts. FCL 0.7's signed distance (libccd EPA) is not used: it threw "degenerate (zero-area)
                // triangle" for colliding box pairs in our tests.
                contacts.request.enable_contact = true;
                contacts.request.num_max_contacts = magic::kMaxContacts;
            }
            impl_->manager->collide(impl_->robot.get(), &contacts, fcl::DefaultCollisionFunction<double>);
            const bool collision = contacts.result.isCollision();
            if (clearance == nullptr)
                return !collision;
            if (collision)
            {
                double depth = 0.0;
                for (std::size_t i = 0; i < contacts.result.numContacts(); ++i)
                    depth = std::max(depth, contacts.result.getContact(i).penetration_depth);
                *clearance = -depth;
            }
            else if (impl_->boxes.empty())
                *clearance = std::numeric_limits<double>::infinity();
            else
            {
                fcl::DefaultDistanceData<double> data;
                impl_->manager->distance(impl_->robot.get(), &data, fcl::DefaultDistanceFunction<double>);
                *clearance = data.result.min_distance;
            }
            return !collision;
        }

        bool FootprintValidityChecker::isValidPose(const Pose2D &pose) const
        {
            return evaluate(pose, nullptr);
        }

        double FootprintValidityChecker::clearanceAt(const Pose2D &pose) const
        {
            double c = 0.0;
            evaluate(pose, &c);
            return c;
        }

        bool FootprintValidityChecker::isValid(const ompl::base::State *state) const
        {
            return evaluate(pose(state), nullptr);
        }

        bool FootprintValidityChecker::isValid(const ompl::base::State *state, double &dist) const
        {
            return evaluate(pose(state), &dist);
        }

        double FootprintValidityChecker::clearance(const ompl::base::State *state) const
        {
            return clearanceAt(pose(state));
        }
    }  // namespace planners
}  // namespace srm
