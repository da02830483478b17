/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// bench_path_optimization: the summary table of the cases and the files of the figure case.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "PathOptimizationBench.h"

namespace srm::benchmarks::pathopt
{
    Stats stats(std::vector<double> v)
    {
        if (v.empty())
            return {std::nan(""), std::nan(""), std::nan("")};
        std::sort(v.begin(), v.end());
        auto at = [&v](double q) {
            const double pos = q * static_cast<double>(v.size() - 1);
            const auto i = static_cast<std::size_t>(pos);
            const double f = pos - static_cast<double>(i);
            return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
        };
        return {at(0.5), at(0.25), at(0.75)};
    }

    namespace
    {
        char cellChar(srm::CellState s)
        {
            switch (s)
            {
                case srm::CellState::Free:
                    return '.';
                case srm::CellState::Occupied:
                    return '#';
                case srm::CellState::Unknown:
                    break;
            }
            return '?';
        }
    }  // namespace

    bool writeFigureCase(const std::string &dir, const Case &c, std::size_t index, const srm::OccupancyGrid &grid,
                         const srm::evaluation::RenderedMap &truth, const Options &opt)
    {
        const srm::GridGeometry &g = grid.geometry();
        std::ofstream meta(dir + "/case_meta.txt");
        meta << "map " << c.map << "\nfraction " << c.fraction << "\ncase " << index << "\nkind " << c.kind
             << "\nresolution " << g.resolution << "\norigin_x " << g.origin.x() << "\norigin_y " << g.origin.y()
             << "\nwidth " << g.width << "\nheight " << g.height << "\nlambda " << opt.lambda << "\n";
        for (int k = 0; k < kMethods; ++k)
            meta << kMethodNames[k] << "_information " << c.m[k].eval.information << '\n'
                 << kMethodNames[k] << "_length " << c.m[k].eval.length << '\n'
                 << kMethodNames[k] << "_reward " << c.m[k].eval.reward << '\n';
        // The partial map, then the ground truth; row 0 of the file is grid row 0 (the bottom, y = origin_y).
        std::ofstream cells(dir + "/case_grid.txt");
        for (int y = 0; y < g.height; ++y)
        {
            std::string row(static_cast<std::size_t>(g.width), '?');
            for (int x = 0; x < g.width; ++x)
                row[static_cast<std::size_t>(x)] = cellChar(grid.state(srm::Index(x, y)));
            cells << row << '\n';
        }
        std::ofstream gt(dir + "/case_truth.txt");
        const srm::GridGeometry &tg = truth.map.geometry;
        gt << tg.width << ' ' << tg.height << ' ' << tg.resolution << ' ' << tg.origin.x() << ' ' << tg.origin.y()
           << '\n';
        for (int y = 0; y < tg.height; ++y)
        {
            std::string row(static_cast<std::size_t>(tg.width), '?');
            for (int x = 0; x < tg.width; ++x)
                row[static_cast<std::size_t>(x)] = cellChar(truth.map.state(srm::Index(x, y)));
            gt << row << '\n';
        }
        std::ofstream paths(dir + "/case_paths.csv");
        paths << "method,index,x,y\n";
        paths.precision(10);
        for (int k = 0; k < kMethods; ++k)
            for (std::size_t i = 0; i < c.m[k].positions.size(); ++i)
                paths << kMethodNames[k] << ',' << i << ',' << c.m[k].positions[i].x() << ','
                      << c.m[k].positions[i].y() << '\n';
        std::ofstream conv(dir + "/case_convergence.csv");
        conv << "method,iteration,best_reward\n";
        conv.precision(10);
        conv << "input,0," << c.m[Input].eval.reward << "\nshortcut,0," << c.m[Shortcut].eval.reward << '\n';
        for (int k : {NLopt, Cem})
            for (std::size_t i = 0; i < c.m[k].convergence.size(); ++i)
                conv << kMethodNames[k] << ',' << i + 1 << ',' << c.m[k].convergence[i] << '\n';
        return meta.good() && cells.good() && gt.good() && paths.good() && conv.good();
    }

    Summary printSummary(const std::vector<Case> &cases, const Options &opt)
    {
        Summary summary;
        std::vector<std::size_t> &informative = summary.informative;
        // Ratios to the shortest path, on queries where the shortest path gathers any information.
        for (std::size_t i = 0; i < cases.size(); ++i)
            if (cases[i].m[Shortcut].eval.information >= kMinInformation)
                informative.push_back(i);

        std::printf("\n%zu paths (%zu with at least %.0f bit along the shortest path, used for the ratios); median "
                    "[first quartile, third quartile]\n\n",
                    cases.size(), informative.size(), kMinInformation);
        std::printf("%-9s | %-24s | %-22s | %-24s | %-24s | %-22s | %-22s\n", "method", "information I [bits]",
                    "length l [m]", "reward C [bits]", "time [ms]", "I / I(shortcut)", "l / l(input)");
        auto fmt = [](const Stats &s, const char *f) {
            char buf[96];
            std::snprintf(buf, sizeof buf, f, s.median, s.q1, s.q3);
            return std::string(buf);
        };
        std::vector<Stats> ratioStats(kMethods);
        for (int k = 0; k < kMethods; ++k)
        {
            std::vector<double> info, len, rew, time, ratio, lratio;
            for (const auto &c : cases)
            {
                info.push_back(c.m[k].eval.information);
                len.push_back(c.m[k].eval.length);
                rew.push_back(c.m[k].eval.reward);
                time.push_back(c.m[k].timeMs);
                lratio.push_back(c.m[k].eval.length / c.m[Input].eval.length);
            }
            for (const std::size_t i : informative)
                ratio.push_back(cases[i].m[k].eval.information / cases[i].m[Shortcut].eval.information);
            ratioStats[static_cast<std::size_t>(k)] = stats(ratio);
            std::printf("%-9s | %-24s | %-22s | %-24s | %-24s | %-22s | %-22s\n", kMethodNames[k],
                        fmt(stats(info), "%6.0f [%5.0f, %5.0f]").c_str(),
                        fmt(stats(len), "%5.2f [%5.2f, %5.2f]").c_str(),
                        fmt(stats(rew), "%6.1f [%6.1f, %6.1f]").c_str(),
                        k == Input ? "-" : fmt(stats(time), "%7.1f [%6.1f, %6.1f]").c_str(),
                        fmt(stats(ratio), "%5.3f [%5.3f, %5.3f]").c_str(),
                        fmt(stats(lratio), "%5.3f [%5.3f, %5.3f]").c_str());
        }

        // The aim and per-method summaries.
        std::vector<double> cemTravel, nloptTravel;
        std::size_t cemAbove20 = 0, cemBetterC = 0, cemImproved = 0, nloptImproved = 0, cemBeatsNlopt = 0;
        double worstLengthExcess = -std::numeric_limits<double>::infinity();
        for (const auto &c : cases)
        {
            cemTravel.push_back(c.m[Cem].timeMs * 1e-3 / (c.m[Cem].eval.length / opt.speed));
            nloptTravel.push_back(c.m[NLopt].timeMs * 1e-3 / (c.m[NLopt].eval.length / opt.speed));
            cemBetterC += c.m[Cem].eval.reward < c.m[Shortcut].eval.reward ? 1 : 0;
            cemImproved += c.cem.improved ? 1 : 0;
            nloptImproved += c.nlopt.improved ? 1 : 0;
            cemBeatsNlopt += c.m[Cem].eval.reward < c.m[NLopt].eval.reward ? 1 : 0;
            worstLengthExcess = std::max(worstLengthExcess, c.m[Cem].eval.length - c.m[Input].eval.length);
        }
        for (const std::size_t i : informative)
            cemAbove20 +=
                cases[i].m[Cem].eval.information >= 1.2 * cases[i].m[Shortcut].eval.information ? 1 : 0;
        const Stats ct = stats(cemTravel), nt = stats(nloptTravel);
        std::printf("\ncomputation time / travel time of the optimized path at %.2g m/s: CEM %.4f [%.4f, %.4f], NLopt "
                    "%.4f [%.4f, %.4f]\n",
                    opt.speed, ct.median, ct.q1, ct.q3, nt.median, nt.q1, nt.q3);
        std::printf("CEM improved the input on %zu/%zu paths (NLopt %zu/%zu); CEM's reward beats the shortest path's "
                    "on %zu/%zu and NLopt's on %zu/%zu; CEM >= 1.2 x the shortest path's information on %zu/%zu; "
                    "max l(CEM) - l(input) = %.2g m\n",
                    cemImproved, cases.size(), nloptImproved, cases.size(), cemBetterC, cases.size(), cemBeatsNlopt,
                    cases.size(), cemAbove20, informative.size(), worstLengthExcess);
        const Stats &cr = ratioStats[Cem];
        std::printf("aim (median CEM information >= 1.2 x shortest path, at <= l(P_hat), in a time small next to the "
                    "travel time): %s (median ratio %.3f)\n",
                    cr.median >= 1.2 && worstLengthExcess <= 1e-9 && ct.median < 0.1 ? "met" : "NOT met", cr.median);
        summary.cemRatio = cr;
        return summary;
    }

    std::size_t typicalCase(const std::vector<Case> &cases, const Summary &summary)
    {
        std::size_t pick = 0;
        double bestGap = std::numeric_limits<double>::infinity();
        for (const std::size_t i : summary.informative)
        {
            const double gap = std::abs(cases[i].m[Cem].eval.information / cases[i].m[Shortcut].eval.information -
                                        summary.cemRatio.median);
            if (gap < bestGap)
            {
                bestGap = gap;
                pick = i;
            }
        }
        return pick;
    }
}  // namespace srm::benchmarks::pathopt
