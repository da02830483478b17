/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/optimization/CEMPathOptimizer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/planners/GridSetup.h"

namespace srm
{
    namespace optimization
    {
        namespace magic
        {
            /** \brief Factor applied to every covariance after an iteration without an accepted candidate: the mean
                is the last feasible region, so sample closer to it. */
            constexpr double kCovarianceShrink = 0.25;
            /** \brief Smallest |reward| used as the scale of a relative improvement [bits]. */
            constexpr double kRewardScale = 1e-12;
        }  // namespace magic

        namespace
        {


            /** \brief \a c with every eigenvalue raised to at least \a floor. */
            Eigen::Matrix2d floorCovariance(const Eigen::Matrix2d &c, double floor)
            {
                const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (c + c.transpose()));
                const Eigen::Vector2d v = es.eigenvalues().cwiseMax(floor);
                return es.eigenvectors() * v.asDiagonal() * es.eigenvectors().transpose();
            }

            /** \brief Largest standard deviation of a component [m]. */
            double largestStdDev(const Eigen::Matrix2d &c)
            {
                const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c, Eigen::EigenvaluesOnly);
                return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
            }

            /** \brief The relaxed via-points (CEMOptions::relaxationSweeps): every interior point moves halfway to the
                midpoint of its neighbours when the point and its two segments stay valid. */
            std::vector<Position> relax(const ompl::base::SpaceInformationPtr &si, std::vector<Position> p,
                                        unsigned int sweeps, const ompl::base::PlannerTerminationCondition &ptc)
            {
                const ompl::base::StateSpace &space = *si->getStateSpace();
                ompl::base::State *a = si->allocState(), *q = si->allocState(), *b = si->allocState();
                auto yawOf = [](const Position &from, const Position &to) {
                    return std::atan2(to.y() - from.y(), to.x() - from.x());
                };
                for (unsigned int sweep = 0; sweep < sweeps && !ptc(); ++sweep)
                {
                    bool moved = false;
                    for (std::size_t i = 1; i + 1 < p.size(); ++i)
                    {
                        const Position target = 0.5 * p[i] + 0.25 * (p[i - 1] + p[i + 1]);
                        if ((target - p[i]).squaredNorm() < 1e-8)
                            continue;
                        planners::toState(space, p[i - 1], yawOf(p[i - 1], target), a);
                        planners::toState(space, target, yawOf(target, p[i + 1]), q);
                        planners::toState(space, p[i + 1], yawOf(target, p[i + 1]), b);
                        if (si->satisfiesBounds(q) && si->isValid(q) && si->checkMotion(a, q) && si->checkMotion(q, b))
                        {
                            p[i] = target;
                            moved = true;
                        }
                    }
                    if (!moved)
                        break;
                }
                si->freeState(a);
                si->freeState(q);
                si->freeState(b);
                return p;
            }

            void countRejection(PathOptimizationResult &r, PathViolation v)
            {
                ++r.samplesRejected;
                switch (v)
                {
                    case PathViolation::Length:
                        ++r.rejectedLength;
                        break;
                    case PathViolation::Turning:
                        ++r.rejectedTurning;
                        break;
                    case PathViolation::State:
                        ++r.rejectedState;
                        break;
                    case PathViolation::Motion:
                        ++r.rejectedMotion;
                        break;
                    case PathViolation::None:
                        break;
                }
            }
        }  // namespace

        void CEMOptions::validate() const
        {
            detail::require(samplesPerIteration >= 2, "CEMOptions: samplesPerIteration", samplesPerIteration, ">= 2");
            detail::require(maxDrawsFactor >= 1, "CEMOptions: maxDrawsFactor", maxDrawsFactor, ">= 1");
            detail::require(eliteFraction > 0.0 && eliteFraction <= 1.0, "CEMOptions: eliteFraction", eliteFraction,
                    "in (0, 1]");
            detail::require(smoothing > 0.0 && smoothing <= 1.0, "CEMOptions: smoothing", smoothing, "in (0, 1]");
            detail::require(iterations >= 1, "CEMOptions: iterations", iterations, ">= 1");
            detail::require(varianceFloor > 0.0 && std::isfinite(varianceFloor), "CEMOptions: varianceFloor [m^2]",
                    varianceFloor, "> 0, finite");
            detail::require(initialStdDev > 0.0 && std::isfinite(initialStdDev), "CEMOptions: initialStdDev [m]", initialStdDev,
                    "> 0, finite");
            detail::require(convergenceStdDev >= 0.0 && std::isfinite(convergenceStdDev), "CEMOptions: convergenceStdDev [m]",
                    convergenceStdDev, ">= 0, finite");
            detail::require(stallIterations >= 1, "CEMOptions: stallIterations", stallIterations, ">= 1");
            detail::require(convergenceTolerance >= 0.0 && std::isfinite(convergenceTolerance),
                    "CEMOptions: convergenceTolerance", convergenceTolerance, ">= 0, finite");
            detail::require(maxTurningAngle >= 0.0 && maxTurningAngle <= M_PI, "CEMOptions: maxTurningAngle [rad]",
                    maxTurningAngle, "in [0, pi]");
            detail::require(maxSegmentLength >= 0.0 && std::isfinite(maxSegmentLength), "CEMOptions: maxSegmentLength [m]",
                    maxSegmentLength, ">= 0, finite");
        }

        CEMPathOptimizer::CEMPathOptimizer(ompl::base::SpaceInformationPtr si, PathRewardConstPtr reward,
                                           const CEMOptions &options)
          : PathOptimizer("CEMPathOptimizer", std::move(si), std::move(reward)), options_(options)
        {
            options_.validate();
        }

        void CEMPathOptimizer::setOptions(const CEMOptions &options)
        {
            options.validate();
            options_ = options;
        }

        bool CEMPathOptimizer::search(const PathConstraints &constraints,
                                      const ompl::base::PlannerTerminationCondition &ptc, PathOptimizationResult &r,
                                      std::vector<Position> &best)
        {
            const std::vector<Position> &base = constraints.inputPositions();
            const std::size_t n = base.size();
            const std::size_t m = n - 2;

            ompl::RNG rng(options_.seed);
            best = base;
            double bestReward = r.input.reward;
            bool better = false;
            const std::vector<Position> start0 =
                options_.relaxationSweeps > 0 ? relax(si_, base, options_.relaxationSweeps, ptc) : base;
            if (options_.relaxationSweeps > 0 && constraints.check(start0) == PathViolation::None)
            {
                const double relaxed = reward_->evaluate(start0, Evaluation::Exact).reward;
                if (relaxed < bestReward)
                {
                    bestReward = relaxed;
                    best = start0;
                    better = true;
                }
            }
            std::vector<Position> mean(start0.begin() + 1, start0.end() - 1);
            const double v0 = options_.initialStdDev * options_.initialStdDev;
            std::vector<Eigen::Matrix2d> cov(m,
                                             floorCovariance(v0 * Eigen::Matrix2d::Identity(), options_.varianceFloor));
            std::vector<Eigen::Matrix2d> chol(m);

            unsigned int stall = 0;

            const unsigned int samples = options_.samplesPerIteration;
            const std::size_t maxDraws = static_cast<std::size_t>(samples) * options_.maxDrawsFactor;
            std::vector<std::vector<Position>> candidates(samples, base);
            std::vector<double> rewards(samples, 0.0);
            std::vector<std::size_t> order;
            std::vector<Position> z = base;

            for (unsigned int it = 0; it < options_.iterations; ++it)
            {
                if (ptc())
                {
                    r.terminated = true;
                    break;
                }
                for (std::size_t i = 0; i < m; ++i)
                    chol[i] = Eigen::LLT<Eigen::Matrix2d>(cov[i]).matrixL();

                std::size_t accepted = 0, draws = 0;
                while (accepted < samples && draws < maxDraws)
                {
                    if (ptc())
                    {
                        r.terminated = true;
                        break;
                    }
                    ++draws;
                    for (std::size_t i = 0; i < m; ++i)
                    {
                        const double u0 = rng.gaussian01();
                        const double u1 = rng.gaussian01();
                        z[i + 1] = mean[i] + chol[i] * Eigen::Vector2d(u0, u1);
                    }
                    const PathViolation v = constraints.check(z);
                    if (v != PathViolation::None)
                    {
                        countRejection(r, v);
                        continue;
                    }
                    ++r.samplesAccepted;
                    candidates[accepted] = z;
                    rewards[accepted] = reward_->evaluate(z, options_.evaluation).reward;
                    if (options_.observer)
                        options_.observer(z, rewards[accepted]);
                    ++accepted;
                }
                if (r.terminated && accepted == 0)
                    break;
                ++r.iterations;

                if (accepted == 0)
                {
                    for (std::size_t i = 0; i < m; ++i)
                        cov[i] = floorCovariance(magic::kCovarianceShrink * cov[i], options_.varianceFloor);
                    r.bestRewardPerIteration.push_back(bestReward);
                    continue;
                }

                order.resize(accepted);
                std::iota(order.begin(), order.end(), std::size_t{0});
                std::stable_sort(order.begin(), order.end(),
                                 [&](std::size_t a, std::size_t b) { return rewards[a] < rewards[b]; });
                const auto quantile =
                    static_cast<std::size_t>(std::ceil(options_.eliteFraction * static_cast<double>(accepted) - 1e-9));
                const std::size_t elites = std::min(accepted, std::max<std::size_t>(quantile, 2));

                // Refit every component to the elites (maximum likelihood), then smooth and floor.
                const double alpha = options_.smoothing;
                for (std::size_t i = 0; i < m; ++i)
                {
                    Position mu = Position::Zero();
                    for (std::size_t e = 0; e < elites; ++e)
                        mu += candidates[order[e]][i + 1];
                    mu /= static_cast<double>(elites);
                    Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
                    for (std::size_t e = 0; e < elites; ++e)
                    {
                        const Position d = candidates[order[e]][i + 1] - mu;
                        s += d * d.transpose();
                    }
                    s /= static_cast<double>(elites);
                    mean[i] = alpha * mu + (1.0 - alpha) * mean[i];
                    cov[i] = floorCovariance(alpha * s + (1.0 - alpha) * cov[i], options_.varianceFloor);
                }

                // The iteration's best, judged exactly.
                const std::vector<Position> &top = candidates[order.front()];
                const double exact = options_.evaluation == Evaluation::Exact
                                         ? rewards[order.front()]
                                         : reward_->evaluate(top, Evaluation::Exact).reward;
                double improvement = 0.0;
                if (exact < bestReward)
                {
                    improvement = (bestReward - exact) / std::max(std::abs(bestReward), magic::kRewardScale);
                    bestReward = exact;
                    best = top;
                    better = true;
                }
                r.bestRewardPerIteration.push_back(bestReward);

                double spread = 0.0;
                for (std::size_t i = 0; i < m; ++i)
                    spread = std::max(spread, largestStdDev(cov[i]));
                stall = improvement > options_.convergenceTolerance ? 0 : stall + 1;
                if (spread < options_.convergenceStdDev || stall >= options_.stallIterations)
                {
                    r.converged = true;
                    break;
                }
                if (r.terminated)
                    break;
            }

            return better;
        }
    }  // namespace optimization
}  // namespace srm
