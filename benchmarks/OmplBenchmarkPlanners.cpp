/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm_ompl_benchmark: the planners it benchmarks (each wrapped to measure its solve(), clear() and getPlannerData()),
// the Benchmark that writes OMPL's real version and can time each planner apart, the logs, and small helpers.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <unistd.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/config.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Time.h>

#include "srm/Image.h"
#include "srm/planners/SRM.h"

#include "OmplBenchmark.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;
namespace fs = std::filesystem;

namespace srm::benchmarks::omplbench
{
    std::string fmt(double v)
    {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.6g", v);
        return buf;
    }

    double median(std::vector<double> v)
    {
        if (v.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::sort(v.begin(), v.end());
        const std::size_t m = v.size() / 2;
        return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    }

    double quantile(std::vector<double> v, double q)
    {
        if (v.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::sort(v.begin(), v.end());
        const double pos = q * static_cast<double>(v.size() - 1);
        const auto lo = static_cast<std::size_t>(std::floor(pos));
        const std::size_t hi = std::min(lo + 1, v.size() - 1);
        return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
    }

    [[noreturn]] void fail(const char *argv0, const std::string &message, int code)
    {
        std::fprintf(stderr, "%s: %s\n", argv0, message.c_str());
        if (code == 2)
            std::fprintf(stderr, "(try %s --help)\n", argv0);
        std::exit(code);
    }

    void prepareOutDir(const char *argv0, const std::string &dir)
    {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec || !fs::is_directory(dir))
            fail(argv0, "cannot create output folder '" + dir + "'" + (ec ? ": " + ec.message() : std::string()), 1);
        const fs::path probe = fs::path(dir) / (".write-test-" + std::to_string(::getpid()));
        {
            std::ofstream f(probe);
            if (!(f << "x") || !(f.flush()))
                fail(argv0, "output folder '" + dir + "' is not writable", 1);
        }
        fs::remove(probe, ec);
    }

    namespace
    {
        /** \brief A planner P whose solve() records Measured's fields; otherwise P itself (name, parameters, progress
            properties, planner data). */
        template <class P>
        class MeasuredPlanner final : public P, public Measured
        {
        public:
            template <class... Args>
            explicit MeasuredPlanner(Args &&...args) : P(std::forward<Args>(args)...)
            {
            }

            using P::solve;

            void clear() override
            {
                const auto t0 = ompl::time::now();
                P::clear();
                clearTime = ompl::time::seconds(ompl::time::now() - t0);
            }

            void getPlannerData(ob::PlannerData &data) const override
            {
                const auto t0 = ompl::time::now();
                P::getPlannerData(data);
                plannerDataTime = ompl::time::seconds(ompl::time::now() - t0);
            }

            ob::PlannerStatus solve(const ob::PlannerTerminationCondition &ptc) override
            {
                rawPath.reset();
                firstTime.reset();
                firstCost.reset();
                const ob::ProblemDefinitionPtr pdef = this->getProblemDefinition();
                const auto t0 = ompl::time::now();
                const ob::ReportIntermediateSolutionFn previous = pdef->getIntermediateSolutionCallback();
                pdef->setIntermediateSolutionCallback(
                    [this, t0](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost &cost)
                    {
                        if (!firstTime)
                        {
                            firstTime = ompl::time::seconds(ompl::time::now() - t0);
                            firstCost = cost.value();
                        }
                    });
                ob::PlannerStatus status;
                try
                {
                    status = P::solve(ptc);
                }
                catch (...)
                {
                    pdef->setIntermediateSolutionCallback(previous);
                    solveTime = ompl::time::seconds(ompl::time::now() - t0);
                    throw;
                }
                solveTime = ompl::time::seconds(ompl::time::now() - t0);
                pdef->setIntermediateSolutionCallback(previous);
                if (pdef->hasExactSolution())
                    if (const auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath()))
                        rawPath = *path;
                return status;
            }
        };
    }  // namespace

    bool VersionedBenchmark::saveResultsToStream(std::ostream &out) const
    {
        std::ostringstream text;
        if (!ot::Benchmark::saveResultsToStream(text))
            return false;
        std::string s = text.str();
        const std::string first = s.substr(0, s.find('\n'));
        if (first == "OMPL version " || first == "OMPL version")
            s.replace(0, first.size(), "OMPL version " + versionString());
        out << s;
        return static_cast<bool>(out);
    }

    std::vector<double> VersionedBenchmark::benchmarkEachPlanner(const Request &req)
    {
        static const std::string MARK = "Properties of benchmarked planners:\n";
        const std::vector<ob::PlannerPtr> all = planners_;
        std::vector<PlannerExperiment> merged;
        std::vector<double> wall;
        std::string setupInfo;
        double total = 0.0;
        ompl::time::point start = ompl::time::now();
        for (std::size_t i = 0; i < all.size(); ++i)
        {
            planners_.assign(1, all[i]);
            const auto t0 = ompl::time::now();
            benchmark(req);
            wall.push_back(ompl::time::seconds(ompl::time::now() - t0));
            if (exp_.planners.size() != 1)
            {
                planners_ = all;
                throw std::runtime_error("Benchmark::benchmark() recorded no runs of planner " + all[i]->getName());
            }
            if (i == 0)
            {
                start = exp_.startTime;
                setupInfo = exp_.setupInfo;
            }
            else
            {
                const std::size_t k = exp_.setupInfo.find(MARK);
                if (k != std::string::npos)
                    setupInfo += exp_.setupInfo.substr(k + MARK.size());
            }
            total += exp_.totalDuration;
            merged.push_back(exp_.planners.front());
        }
        planners_ = all;
        exp_.planners = merged;
        exp_.startTime = start;
        exp_.totalDuration = total;
        exp_.setupInfo = setupInfo;
        return wall;
    }

    std::string VersionedBenchmark::versionString()
    {
        const std::string v = OMPL_VERSION;
        if (!v.empty())
            return v;
        return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
               std::to_string(OMPL_PATCH_VERSION);
    }

    ob::PlannerPtr makePlanner(const std::string &name, const ob::SpaceInformationPtr &si, const srm::RoadMap &rm,
                               bool growGiven)
    {
        if (name == "SRM")
        {
            auto p = std::make_shared<MeasuredPlanner<srm::planners::SRM>>(si);
            p->setName("SRM");
            p->setReconnectRadius(2.0);  // as the exploration uses it
            p->setRoadMap(rm);
            p->setGrowGivenRoadMap(growGiven);
            return p;
        }
        if (name == "SRM-standalone")
        {
            auto p = std::make_shared<MeasuredPlanner<srm::planners::SRM>>(si);
            p->setName("SRM-standalone");
            return p;
        }
        if (name == "RRTstar")
            return std::make_shared<MeasuredPlanner<og::RRTstar>>(si);
        if (name == "RRTConnect")
            return std::make_shared<MeasuredPlanner<og::RRTConnect>>(si);
        if (name == "PRMstar")
            return std::make_shared<MeasuredPlanner<og::PRMstar>>(si);
        if (name == "LazyPRMstar")
            return std::make_shared<MeasuredPlanner<og::LazyPRMstar>>(si);
        if (name == "BITstar")
            return std::make_shared<MeasuredPlanner<og::BITstar>>(si, "kBITstar");  // OMPL's default, k-nearest BIT*
        return nullptr;
    }

    bool writeLogAtomically(const VersionedBenchmark &bench, const fs::path &path)
    {
        // Benchmark::saveResultsToFile() would, on failure, write a log with a generated name into the current
        // folder instead: write the stream ourselves, through a temporary name that DIR/*.log does not match.
        std::ostringstream log;
        if (!bench.saveResultsToStream(log))
            return false;
        try
        {
            srm::writeFileAtomically(path.string(), log.str());
        }
        catch (const std::exception &)
        {
            return false;
        }
        return true;
    }
}  // namespace srm::benchmarks::omplbench
