/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_BENCHMARKS_PATH_OPTIMIZATION_BENCH_H
#define SRM_BENCHMARKS_PATH_OPTIMIZATION_BENCH_H

// Private to the bench_path_optimization program (see bench_path_optimization.cpp): its options, the cases it
// measures, and their report (PathOptimizationReport.cpp: the summary table and the figure case).

#include <cstddef>
#include <string>
#include <vector>

#include "srm/OccupancyGrid.h"
#include "srm/evaluation/MapSpec.h"
#include "srm/optimization/PathReward.h"

namespace srm::benchmarks::pathopt
{
    struct Options
    {
        int paths{60};
        std::vector<std::string> maps{"map1", "map2", "map3", "map4"};
        std::vector<double> fractions{0.2, 0.45, 0.7};
        unsigned int seed{1};
        double lambda{0.2};
        double speed{0.5};
        double timeLimit{10.0};
        int cemSamples{-1};
        int cemIterations{-1};
        double cemStdDev{-1.0};
        double cemElite{-1.0};
        double maxSegment{-1.0};
        double maxTurn{-1.0};
        int cemRelax{-1};
        double minDistance{3.0};
        double maxDistance{15.0};
        double robotRadius{0.2};
        double growthMargin{0.1};
        double bridgeRadius{2.0};
        std::string csv;
        std::string figureDir;
        int figureCase{-1};
    };

    constexpr int kMethods = 4;
    /** \brief Least information of the shortest path [bits] for a case to enter the ratios. */
    constexpr double kMinInformation = 1.0;
    inline const char *const kMethodNames[kMethods] = {"input", "shortcut", "nlopt", "cem"};
    enum Method
    {
        Input = 0,
        Shortcut = 1,
        NLopt = 2,
        Cem = 3
    };

    struct MethodResult
    {
        srm::optimization::PathEvaluation eval;
        double timeMs{0.0};
        std::vector<Position> positions;
        std::vector<double> convergence;  // best exact reward after every iteration (optimizers)
        double maxTurn{0.0};
    };

    struct Case
    {
        std::string map;
        double fraction{0.0};
        std::size_t snapshot{0};
        std::string kind;  // "frontier" or "random"
        MethodResult m[kMethods];
        srm::optimization::PathOptimizationResult cem, nlopt;
    };

    struct Stats
    {
        double median, q1, q3;
    };

    /** \brief Median and quartiles of \a v, linear between order statistics (NaN when empty). */
    Stats stats(std::vector<double> v);

    /** \brief What the summary found, for the choice of the figure case. */
    struct Summary
    {
        /** \brief The cases whose shortest path gathers at least kMinInformation, which the ratios use. */
        std::vector<std::size_t> informative;
        /** \brief CEM's information / the shortest path's, over the informative cases. */
        Stats cemRatio;
    };

    /** \brief The table per method (information, length, reward, time, ratios) and the aim's lines on stdout. */
    Summary printSummary(const std::vector<Case> &cases, const Options &opt);

    /** \brief The informative case whose CEM information ratio is nearest the median: a typical one (0 when none). */
    std::size_t typicalCase(const std::vector<Case> &cases, const Summary &summary);

    /** \brief The files of the figure case into \a dir (case_meta.txt, case_grid.txt, case_truth.txt, case_paths.csv,
        case_convergence.csv). \return false when one cannot be written. */
    bool writeFigureCase(const std::string &dir, const Case &c, std::size_t index, const srm::OccupancyGrid &grid,
                         const srm::evaluation::RenderedMap &truth, const Options &opt);
}  // namespace srm::benchmarks::pathopt

#endif
