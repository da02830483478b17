/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm_ompl_benchmark --static: the summary per problem and planner (success rate, planner time, solution length, the
// wall time of Benchmark per run and its breakdown, SRM's ratios to other planners), on stdout and as CSV.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "srm/Image.h"

#include "OmplBenchmark.h"

namespace srm::benchmarks::omplbench
{
    std::string columnName(const std::string &s)
    {
        std::string out = s;
        for (char &c : out)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return out;
    }

    namespace
    {
        /** \brief The numbers of one summary row. */
        struct SummaryRow
        {
            double success{std::numeric_limits<double>::quiet_NaN()};
            double median{std::numeric_limits<double>::quiet_NaN()};  // [s]
            double q1{std::numeric_limits<double>::quiet_NaN()};
            double q3{std::numeric_limits<double>::quiet_NaN()};
            double length{std::numeric_limits<double>::quiet_NaN()};
            double wallPerRun{std::numeric_limits<double>::quiet_NaN()};  // [s]
            double wallRatioMedian{std::numeric_limits<double>::quiet_NaN()};
            double wallRatioMax{std::numeric_limits<double>::quiet_NaN()};
            // SRM and SRM-standalone only: median time and length relative to the reference planners'.
            double timeVsLazyPRMstar{std::numeric_limits<double>::quiet_NaN()};
            double timeVsRRTConnect{std::numeric_limits<double>::quiet_NaN()};
            double timeVsRRTstar{std::numeric_limits<double>::quiet_NaN()};
            double lengthVsLazyPRMstar{std::numeric_limits<double>::quiet_NaN()};
        };

        SummaryRow summaryRow(const ProblemSummary &summary, const std::string &planner)
        {
            SummaryRow row;
            const auto it = summary.planners.find(planner);
            if (it == summary.planners.end())
                return row;
            const PlannerStats &st = it->second;
            if (st.runs > 0)
            {
                row.success = static_cast<double>(st.solved) / static_cast<double>(st.runs);
                row.wallPerRun = st.wallSum / static_cast<double>(st.runs);
            }
            row.median = median(st.times);
            row.q1 = quantile(st.times, 0.25);
            row.q3 = quantile(st.times, 0.75);
            row.length = median(st.lengths);
            if (!st.wallRatios.empty())
            {
                row.wallRatioMedian = median(st.wallRatios);
                row.wallRatioMax = *std::max_element(st.wallRatios.begin(), st.wallRatios.end());
            }
            if (planner == "SRM" || planner == "SRM-standalone")
            {
                // Per query, this planner's median over the other's (queries where both succeeded at least once), then
                // the median over the queries: pooled medians of queries of very different lengths would compare
                // different queries when the success rates differ.
                auto ratio = [&](const std::string &other, bool length)
                {
                    const auto o = summary.planners.find(other);
                    if (o == summary.planners.end())
                        return std::numeric_limits<double>::quiet_NaN();
                    const std::vector<double> &mine = length ? st.queryLengths : st.queryTimes;
                    const std::vector<double> &theirs = length ? o->second.queryLengths : o->second.queryTimes;
                    std::vector<double> ratios;
                    for (std::size_t q = 0; q < mine.size() && q < theirs.size(); ++q)
                        if (std::isfinite(mine[q]) && std::isfinite(theirs[q]) && theirs[q] > 0.0)
                            ratios.push_back(mine[q] / theirs[q]);
                    return median(ratios);
                };
                row.timeVsLazyPRMstar = ratio("LazyPRMstar", false);
                row.timeVsRRTConnect = ratio("RRTConnect", false);
                row.timeVsRRTstar = ratio("RRTstar", false);
                row.lengthVsLazyPRMstar = ratio("LazyPRMstar", true);
            }
            return row;
        }

    }  // namespace

    std::string cell(const char *format, double v)
    {
        if (std::isnan(v))
            return "-";
        char buf[64];
        std::snprintf(buf, sizeof buf, format, v);
        return buf;
    }

    void printSummary(const ProblemSummary &summary, const Options &opt, bool simplify)
    {
        std::printf("\n== %s: %s\n", summary.name.c_str(), summary.description.c_str());
        std::printf("   %zu quer%s x %u runs per planner, time limit %.3g s", summary.queries,
                    summary.queries == 1 ? "y" : "ies", summary.runs, opt.time);
        if (summary.warmedUp)
            std::printf("; SRM's road map: %zu warm-up queries (%zu solved) in %.3g s, |V| = %zu, |E| = %zu",
                        summary.warmUpQueries, summary.warmUpSolved, summary.warmUpSeconds, summary.roadMapVertices,
                        summary.roadMapEdges);
        std::printf("\n");
        std::printf("   %-15s %8s %10s %21s %9s %10s %13s %10s %10s %8s %10s\n", "planner", "success", "t med[ms]",
                    "t IQR [ms]", simplify ? "slen[m]" : "len[m]", "wall/run", "wall/t (max)", "t/LazyPRM*",
                    "t/RRTConn", "t/RRT*", "len/LazyP*");
        for (const auto &planner : opt.planners)
        {
            const SummaryRow r = summaryRow(summary, planner);
            const std::string iqr = cell("%.3g", r.q1 * 1e3) + " .. " + cell("%.3g", r.q3 * 1e3);
            const std::string wall = cell("%.3g", r.wallRatioMedian) + " (" + cell("%.3g", r.wallRatioMax) + ")";
            std::printf("   %-15s %7s%% %10s %21s %9s %8sms %13s %10s %10s %8s %10s\n", planner.c_str(),
                        cell("%.1f", r.success * 100.0).c_str(), cell("%.3g", r.median * 1e3).c_str(), iqr.c_str(),
                        cell("%.2f", r.length).c_str(), cell("%.3g", r.wallPerRun * 1e3).c_str(), wall.c_str(),
                        cell("%.3g", r.timeVsLazyPRMstar).c_str(), cell("%.3g", r.timeVsRRTConnect).c_str(),
                        cell("%.3g", r.timeVsRRTstar).c_str(), cell("%.3g", r.lengthVsLazyPRMstar).c_str());
        }
        std::printf("   Benchmark's wall time per run [ms], means: planner time (inside solve()), solve() overhead "
                    "(Benchmark's \"time\" - planner time), simplification, clear(), getPlannerData(), rest; invalid "
                    "= solved runs whose solution fails the independent check; late = runs solved only after the time "
                    "limit (+0.1 s), not counted as successes\n");
        std::printf("   %-15s %10s %10s %10s %10s %10s %10s %10s %8s %6s\n", "planner", "wall/run", "planner",
                    "solve ovh", "simplify", "clear", "plan.data", "rest", "invalid", "late");
        for (const auto &planner : opt.planners)
        {
            const auto it = summary.planners.find(planner);
            if (it == summary.planners.end() || it->second.runs == 0)
                continue;
            const PlannerStats &st = it->second;
            const double n = static_cast<double>(st.runs);
            const double rest = st.wallSum - st.benchTimeSum - st.simplifySum - st.clearSum - st.plannerDataSum;
            std::printf("   %-15s %10s %10s %10s %10s %10s %10s %10s %8zu %6zu\n", planner.c_str(),
                        cell("%.3g", st.wallSum / n * 1e3).c_str(), cell("%.3g", st.plannerSum / n * 1e3).c_str(),
                        cell("%.3g", (st.benchTimeSum - st.plannerSum) / n * 1e3).c_str(),
                        cell("%.3g", st.simplifySum / n * 1e3).c_str(), cell("%.3g", st.clearSum / n * 1e3).c_str(),
                        cell("%.3g", st.plannerDataSum / n * 1e3).c_str(), cell("%.3g", rest / n * 1e3).c_str(),
                        st.invalidSolutions, st.late);
        }
    }

    bool writeCsv(const std::string &path, const std::vector<ProblemSummary> &summaries, const Options &opt)
    {
        {
            std::ostringstream f;
            auto num = [](double v) { return std::isnan(v) ? std::string() : fmt(v); };
            f << "problem,planner,queries,runs_per_query,runs,solved,success_rate,median_time_ms,q1_time_ms,"
                 "q3_time_ms,median_simplified_length_m,wall_time_per_run_ms,wall_ratio_median,wall_ratio_max,"
                 "time_ratio_lazyprmstar,time_ratio_rrtconnect,time_ratio_rrtstar,length_ratio_lazyprmstar,"
                 "warmup_queries,warmup_solved,warmup_time_s,roadmap_vertices,roadmap_edges,time_limit_s,"
                 "mean_planner_time_ms,mean_benchmark_time_ms,mean_simplification_time_ms,mean_clear_time_ms,"
                 "mean_planner_data_time_ms,invalid_solutions,late_solutions\n";
            for (const auto &s : summaries)
                for (const auto &planner : opt.planners)
                {
                    const SummaryRow r = summaryRow(s, planner);
                    const auto it = s.planners.find(planner);
                    const std::size_t runs = it == s.planners.end() ? 0 : it->second.runs;
                    const std::size_t solved = it == s.planners.end() ? 0 : it->second.solved;
                    f << s.name << ',' << planner << ',' << s.queries << ',' << s.runs << ',' << runs << ','
                      << solved << ',' << num(r.success) << ',' << num(r.median * 1e3) << ',' << num(r.q1 * 1e3)
                      << ',' << num(r.q3 * 1e3) << ',' << num(r.length) << ',' << num(r.wallPerRun * 1e3) << ','
                      << num(r.wallRatioMedian) << ',' << num(r.wallRatioMax) << ',' << num(r.timeVsLazyPRMstar)
                      << ',' << num(r.timeVsRRTConnect) << ',' << num(r.timeVsRRTstar) << ','
                      << num(r.lengthVsLazyPRMstar) << ',';
                    if (s.warmedUp)
                        f << s.warmUpQueries << ',' << s.warmUpSolved << ',' << fmt(s.warmUpSeconds) << ','
                          << s.roadMapVertices << ',' << s.roadMapEdges;
                    else
                        f << ",,,,";
                    f << ',' << fmt(opt.time);
                    if (it != s.planners.end() && it->second.runs > 0)
                    {
                        const PlannerStats &st = it->second;
                        const double n = static_cast<double>(st.runs) / 1e3;  // means in ms
                        f << ',' << fmt(st.plannerSum / n) << ',' << fmt(st.benchTimeSum / n) << ','
                          << fmt(st.simplifySum / n) << ',' << fmt(st.clearSum / n) << ',' << fmt(st.plannerDataSum / n)
                          << ',' << st.invalidSolutions << ',' << st.late;
                    }
                    else
                        f << ",,,,,,,";
                    f << '\n';
                }
            try
            {
                srm::writeFileAtomically(path, f.str());
            }
            catch (const std::exception &)
            {
                return false;
            }
        }
        return true;
    }

}  // namespace srm::benchmarks::omplbench
