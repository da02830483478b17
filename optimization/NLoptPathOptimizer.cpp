/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/optimization/NLoptPathOptimizer.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlopt.hpp>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/Time.h>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

namespace srm
{
    namespace optimization
    {
        namespace magic
        {
            /** \brief Default clearance sample spacing, in cells of the reward's map. */
            constexpr double kClearanceStepCells = 0.5;
            /** \brief Constraint value of a sample when the checker computes no clearance [m]. */
            constexpr double kBinaryClearance = 1.0;
            /** \brief Segments shorter than this have no direction [m]. */
            constexpr double kDegenerateLength = 1e-9;
        }  // namespace magic

        namespace
        {


            /** \brief Everything the NLopt callbacks need. */
            struct Problem
            {
                ompl::base::SpaceInformationPtr si;
                const PathReward *reward{nullptr};
                const PathConstraints *constraints{nullptr};
                const ompl::base::PlannerTerminationCondition *ptc{nullptr};
                nlopt::opt *opt{nullptr};
                PathOptimizationResult *result{nullptr};
                Evaluation evaluation{Evaluation::Fast};
                const CandidateObserver *observer{nullptr};
                double clearanceStep{0.0};
                bool hasClearance{true};
                ompl::base::State *scratch{nullptr};
                std::vector<Position> z;

                double bestObjective{std::numeric_limits<double>::infinity()};
                double bestReward{0.0};
                std::vector<Position> best;
                bool better{false};

                void setPositions(const double *x)
                {
                    for (std::size_t i = 1; i + 1 < z.size(); ++i)
                        z[i] = Position(x[2 * (i - 1)], x[2 * (i - 1) + 1]);
                }

                /** \brief Smallest clearance along the segment a -> b [m] (see NLoptPathOptimizer). */
                double segmentClearance(const Position &a, const Position &b)
                {
                    const ompl::base::StateValidityChecker &checker = *si->getStateValidityChecker();
                    const ompl::base::StateSpace &space = *si->getStateSpace();
                    const double len = (b - a).norm();
                    const double n = std::max(1.0, std::ceil(len / clearanceStep));
                    const Position d = b - a;
                    const double yaw = len > magic::kDegenerateLength ? std::atan2(d.y(), d.x()) : 0.0;
                    double lowest = std::numeric_limits<double>::infinity();
                    for (double k = 0.0; k <= n; k += 1.0)
                    {
                        planners::toState(space, a + (k / n) * d, yaw, scratch);
                        const double c = hasClearance ? checker.clearance(scratch)
                                                      : (checker.isValid(scratch) ? magic::kBinaryClearance
                                                                                  : -magic::kBinaryClearance);
                        lowest = std::min(lowest, c);
                    }
                    return lowest;
                }
            };

            double objective(unsigned int n, const double *x, double *grad, void *data)
            {
                (void)n;
                (void)grad;  // derivative-free: NLopt never asks for it
                auto &p = *static_cast<Problem *>(data);
                if ((*p.ptc)())
                {
                    p.result->terminated = true;
                    p.opt->force_stop();
                    return 0.0;
                }
                ++p.result->iterations;
                p.setPositions(x);
                const double f = p.reward->evaluate(p.z, p.evaluation).reward;
                const PathViolation v = p.constraints->check(p.z);
                if (v == PathViolation::None)
                {
                    ++p.result->samplesAccepted;
                    if (p.observer)
                        (*p.observer)(p.z, f);
                    if (f < p.bestObjective)
                    {
                        p.bestObjective = f;
                        const double exact =
                            p.evaluation == Evaluation::Exact ? f : p.reward->evaluate(p.z, Evaluation::Exact).reward;
                        if (exact < p.bestReward)
                        {
                            p.bestReward = exact;
                            p.best = p.z;
                            p.better = true;
                        }
                    }
                }
                else
                {
                    ++p.result->samplesRejected;
                    switch (v)
                    {
                        case PathViolation::Length:
                            ++p.result->rejectedLength;
                            break;
                        case PathViolation::Turning:
                            ++p.result->rejectedTurning;
                            break;
                        case PathViolation::State:
                            ++p.result->rejectedState;
                            break;
                        case PathViolation::Motion:
                            ++p.result->rejectedMotion;
                            break;
                        case PathViolation::None:
                            break;
                    }
                }
                p.result->bestRewardPerIteration.push_back(p.bestReward);
                return f;
            }

            /** \brief All inequality constraints, result[k] <= 0: length, turning at every interior via-point,
                clearance of every segment. */
            void constraintValues(unsigned int m, double *result, unsigned int n, const double *x, double *grad,
                                  void *data)
            {
                (void)m;
                (void)n;
                (void)grad;
                auto &p = *static_cast<Problem *>(data);
                p.setPositions(x);
                const std::vector<Position> &z = p.z;
                std::size_t k = 0;
                result[k++] = PathReward::pathLength(z) - p.constraints->lengthBound();
                for (std::size_t i = 1; i + 1 < z.size(); ++i)
                {
                    const Position a = z[i] - z[i - 1], b = z[i + 1] - z[i];
                    double turn = 0.0;
                    if (a.norm() >= magic::kDegenerateLength && b.norm() >= magic::kDegenerateLength)
                        turn = std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
                    result[k++] = turn - p.constraints->turningLimit();
                }
                for (std::size_t i = 1; i < z.size(); ++i)
                    result[k++] = -p.segmentClearance(z[i - 1], z[i]);
            }

            /** \brief The (x, y) bounds of a planar space. */
            void planarBounds(const ompl::base::StateSpace &space, std::vector<double> &low, std::vector<double> &high)
            {
                const ompl::base::RealVectorBounds *b = nullptr;
                if (planners::planarSpaceType(space) == planners::PlanarSpaceType::SE2)
                    b = &space.as<ompl::base::SE2StateSpace>()->getBounds();
                else
                    b = &space.as<ompl::base::RealVectorStateSpace>()->getBounds();
                low = {b->low[0], b->low[1]};
                high = {b->high[0], b->high[1]};
            }
        }  // namespace

        void NLoptOptions::validate() const
        {
            detail::require(maxEvaluations >= 1, "NLoptOptions: maxEvaluations", maxEvaluations, ">= 1");
            detail::require(maxEvaluations <= static_cast<unsigned int>(std::numeric_limits<int>::max()),
                    "NLoptOptions: maxEvaluations", maxEvaluations, "<= INT_MAX");
            detail::require(initialStep > 0.0 && std::isfinite(initialStep), "NLoptOptions: initialStep [m]", initialStep,
                    "> 0, finite");
            detail::require(xtolAbs >= 0.0 && std::isfinite(xtolAbs), "NLoptOptions: xtolAbs [m]", xtolAbs, ">= 0, finite");
            detail::require(ftolRel >= 0.0 && std::isfinite(ftolRel), "NLoptOptions: ftolRel", ftolRel, ">= 0, finite");
            detail::require(maxTurningAngle >= 0.0 && maxTurningAngle <= M_PI, "NLoptOptions: maxTurningAngle [rad]",
                    maxTurningAngle, "in [0, pi]");
            detail::require(clearanceStep >= 0.0 && std::isfinite(clearanceStep), "NLoptOptions: clearanceStep [m]",
                    clearanceStep, ">= 0, finite");
            detail::require(maxSegmentLength >= 0.0 && std::isfinite(maxSegmentLength), "NLoptOptions: maxSegmentLength [m]",
                    maxSegmentLength, ">= 0, finite");
        }

        NLoptPathOptimizer::NLoptPathOptimizer(ompl::base::SpaceInformationPtr si, PathRewardConstPtr reward,
                                               const NLoptOptions &options)
          : PathOptimizer("NLoptPathOptimizer", std::move(si), std::move(reward)), options_(options)
        {
            options_.validate();
        }

        void NLoptPathOptimizer::setOptions(const NLoptOptions &options)
        {
            options.validate();
            options_ = options;
        }

        bool NLoptPathOptimizer::search(const PathConstraints &constraints,
                                        const ompl::base::PlannerTerminationCondition &ptc, PathOptimizationResult &r,
                                        std::vector<Position> &best)
        {
            if (ptc())
            {
                r.terminated = true;
                return false;
            }
            const std::vector<Position> &base = constraints.inputPositions();
            const std::size_t interior = base.size() - 2;
            const auto dim = static_cast<unsigned int>(2 * interior);

            Problem p;
            p.si = si_;
            p.reward = reward_.get();
            p.constraints = &constraints;
            p.ptc = &ptc;
            p.result = &r;
            p.evaluation = options_.evaluation;
            p.observer = options_.observer ? &options_.observer : nullptr;
            p.clearanceStep = options_.clearanceStep > 0.0
                                  ? options_.clearanceStep
                                  : magic::kClearanceStepCells * reward_->geometry().resolution;
            p.hasClearance = si_->getStateValidityChecker()->getSpecs().clearanceComputationType !=
                             ompl::base::StateValidityCheckerSpecs::NONE;
            p.z = base;
            p.best = base;
            p.bestReward = r.input.reward;
            p.scratch = si_->allocState();

            std::vector<double> low, high;
            planarBounds(*si_->getStateSpace(), low, high);
            std::vector<double> lower(dim), upper(dim), x(dim);
            for (std::size_t i = 0; i < interior; ++i)
                for (std::size_t c = 0; c < 2; ++c)
                {
                    lower[2 * i + c] = low[c];
                    upper[2 * i + c] = high[c];
                    x[2 * i + c] = std::clamp(base[i + 1][static_cast<Eigen::Index>(c)], low[c], high[c]);
                }

            nlopt::opt opt(nlopt::LN_COBYLA, dim);
            p.opt = &opt;
            try
            {
                opt.set_lower_bounds(lower);
                opt.set_upper_bounds(upper);
                opt.set_min_objective(objective, &p);
                const std::size_t constraintCount = 1 + interior + (base.size() - 1);
                opt.add_inequality_mconstraint(constraintValues, &p, std::vector<double>(constraintCount, 0.0));
                opt.set_initial_step(options_.initialStep);
                opt.set_xtol_abs(options_.xtolAbs);
                opt.set_ftol_rel(options_.ftolRel);
                opt.set_maxeval(static_cast<int>(options_.maxEvaluations));
                double f = 0.0;
                const nlopt::result code = opt.optimize(x, f);
                r.converged = code == nlopt::SUCCESS || code == nlopt::FTOL_REACHED || code == nlopt::XTOL_REACHED ||
                              code == nlopt::STOPVAL_REACHED;
            }
            catch (const nlopt::forced_stop &)
            {
                r.terminated = true;
            }
            catch (const nlopt::roundoff_limited &)
            {
                OMPL_DEBUG("NLoptPathOptimizer: COBYLA stopped, limited by round-off");
            }
            catch (const std::runtime_error &e)
            {
                OMPL_WARN("NLoptPathOptimizer: NLopt failed: %s", e.what());
            }
            si_->freeState(p.scratch);

            if (p.better)
                best = p.best;
            return p.better;
        }
    }  // namespace optimization
}  // namespace srm
