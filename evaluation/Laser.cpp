/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/Laser.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "srm/Exceptions.h"
#include "srm/RayTracing.h"

namespace srm::evaluation
{
    namespace
    {
        constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

        std::string number(double v)
        {
            std::ostringstream s;
            s.precision(17);
            s << v;
            return s.str();
        }

        [[noreturn]] void invalid(const std::string &field, const std::string &value, const std::string &rule)
        {
            throw InvalidArgument("LaserConfig: " + field + " = " + value + " is invalid: " + rule);
        }

        bool isFullCircle(double fov)
        {
            return std::abs(fov - kTwoPi) <= 1e-9;
        }
    }  // namespace

    void LaserConfig::validate() const
    {
        if (!(fov > 0.0) || fov > kTwoPi + 1e-9)
            invalid("fov", number(fov), "must be in (0, 2 pi] rad");
        if (beams <= 0)
            invalid("beams", std::to_string(beams), "must be at least 1");
        if (!(maxRange > 0.0) || !std::isfinite(maxRange))
            invalid("maxRange", number(maxRange), "must be positive and finite [m]");
        if (!(minRange >= 0.0) || !(minRange < maxRange))
            invalid("minRange", number(minRange), "must be in [0, maxRange = " + number(maxRange) + ") [m]");
        if (!(rangeNoiseStdDev >= 0.0) || !std::isfinite(rangeNoiseStdDev))
            invalid("rangeNoiseStdDev", number(rangeNoiseStdDev), "must be non-negative and finite [m]");
    }

    Laser::Laser(const LaserConfig &config, std::uint_fast32_t seed) : config_(config), rng_(seed)
    {
        config_.validate();
    }

    double Laser::angleMin() const
    {
        return config_.beams == 1 ? 0.0 : -0.5 * config_.fov;
    }

    double Laser::angleIncrement() const
    {
        if (config_.beams == 1)
            return 0.0;
        const double n = static_cast<double>(config_.beams);
        return isFullCircle(config_.fov) ? config_.fov / n : config_.fov / (n - 1.0);
    }

    LaserScan Laser::scan(const World &world, const Pose2D &pose)
    {
        LaserScan s;
        s.pose = pose;
        s.angleMin = angleMin();
        s.angleIncrement = angleIncrement();
        s.maxRange = config_.maxRange;
        const auto n = static_cast<std::size_t>(config_.beams);
        s.ranges.resize(n);

        const Position origin = pose.position();
        if (world.isObstacle(origin))
        {
            std::fill(s.ranges.begin(), s.ranges.end(), 0.0);
            return s;
        }
        const double sigma = config_.rangeNoiseStdDev;
        const double below = std::nextafter(config_.maxRange, 0.0);  // largest range that is still a return
        for (std::size_t i = 0; i < n; ++i)
        {
            double r = castRay(world, origin, s.beamAngle(i));
            if (std::isfinite(r))
            {
                if (sigma > 0.0)
                    r += rng_.gaussian(0.0, sigma);
                r = std::clamp(r, config_.minRange, below);
            }
            s.ranges[i] = r;
        }
        return s;
    }

    double Laser::castRay(const World &world, const Position &origin, double angle) const
    {
        constexpr double inf = std::numeric_limits<double>::infinity();
        if (world.isObstacle(origin))
            return 0.0;
        if (!std::isfinite(angle))
            return inf;
        const double length = config_.maxRange;
        const Position end = origin + length * Position(std::cos(angle), std::sin(angle));
        double range = inf;
        traverseSegment(world.geometry(), origin, end,
                        [&](const Index &cell, double tEnter, double)
                        {
                            if (!world.isObstacle(cell))
                                return true;
                            range = tEnter * length;
                            return false;
                        });
        return range < length ? range : inf;
    }
}  // namespace srm::evaluation
