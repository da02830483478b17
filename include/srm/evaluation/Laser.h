/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_LASER_H
#define SRM_EVALUATION_LASER_H

#include <cstdint>

#include <ompl/util/RandomNumbers.h>

#include "srm/LaserScan.h"
#include "srm/Types.h"
#include "srm/evaluation/World.h"

namespace srm::evaluation
{
    /** \brief Parameters of the simulated planar laser.

        The defaults describe a common indoor 2D lidar, the class of the RPLIDAR A1/A2 and of Hokuyo's URG/UST
        scanners found on TurtleBot-size research robots: a full 360 degree scan of 720 beams (0.5 degree,
        close to the RPLIDAR A2's 0.45 degree at 10 Hz), a usable range of 8 m (these sensors are rated 6 to
        12 m; 8 m is what they deliver reliably on dark or glancing indoor surfaces, and it matches LaserScan's
        default), a minimum range of 0.15 m (the RPLIDAR's rated minimum) and a Gaussian range noise of
        0.01 m (their rated accuracy is 1 % of the range or 1 to 3 cm). The paper does not give its
        sensor's parameters. */
    struct LaserConfig
    {
        /** \brief Field of view [rad], in (0, 2 pi]. Centred on the heading. */
        double fov{2.0 * 3.14159265358979323846};
        /** \brief Number of beams, >= 1. */
        int beams{720};
        /** \brief Maximum range [m], > 0 and finite: obstacles at or beyond it give no return. */
        double maxRange{8.0};
        /** \brief Minimum range [m], in [0, maxRange): shorter (noisy) ranges are reported as minRange. */
        double minRange{0.15};
        /** \brief Standard deviation of the Gaussian range noise [m], >= 0 and finite. */
        double rangeNoiseStdDev{0.01};

        /** \brief Check every field.
            @throw InvalidArgument naming the first invalid field and its value. */
        void validate() const;
    };

    /** \brief A simulated 2D laser scanner in a World.

        @par Short description
        Each beam is cast exactly through the world's grid (Amanatides-Woo traversal, srm::traverseSegment):
        the true range is the distance from the sensor to the boundary of the first obstacle cell it enters,
        with sub-cell precision. The measured range adds zero-mean Gaussian noise drawn from an ompl::RNG with
        the given seed (one draw per beam with a return, in beam order), so equal seeds give equal scans.
        A beam reports +infinity when it has no return: no obstacle cell within maxRange, or the beam leaves
        the grid first (the space outside the grid reflects nothing; maps normally have walls or unknown
        cells along their border, which do reflect). A return's noisy range is clamped to
        [minRange, maxRange), so it stays a return.

        When the sensor origin is inside an obstacle cell (or outside the grid, which is an obstacle for the
        robot, see World), every beam reports range 0: a blinded sensor, not a measurement; the scan is still
        well formed. */
    class Laser
    {
    public:
        /** \brief A laser with configuration \a config and noise seed \a seed.
            @throw InvalidArgument when \a config is invalid (LaserConfig::validate()). */
        Laser(const LaserConfig &config, std::uint_fast32_t seed);

        /** \brief The configuration. */
        const LaserConfig &config() const
        {
            return config_;
        }

        /** \brief Angle of the first beam relative to the heading [rad]: -fov/2 (0 for a single beam). */
        double angleMin() const;

        /** \brief Angle between consecutive beams [rad]: fov/beams for a full circle (no beam is repeated),
            fov/(beams - 1) otherwise, so that the beams span [-fov/2, fov/2]; 0 for a single beam. */
        double angleIncrement() const;

        /** \brief Take a noisy scan of \a world from sensor pose \a pose [m, rad]. Advances the noise generator.
            \return a scan with config().beams ranges [m], maxRange = config().maxRange. */
        LaserScan scan(const World &world, const Pose2D &pose);

        /** \brief Exact noise-free range of one ray [m].
            \param world the world to cast in
            \param origin the ray's origin [m]
            \param angle the ray's direction in the world frame [rad]
            \return the distance from \a origin to the boundary of the first obstacle cell the ray enters, when
            that is below maxRange; +infinity when there is none within maxRange or the ray leaves the grid
            first; 0 when \a origin is inside an obstacle cell or outside the grid (or not finite). */
        double castRay(const World &world, const Position &origin, double angle) const;

    private:
        LaserConfig config_;
        ompl::RNG rng_;
    };
}  // namespace srm::evaluation

#endif
