/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The frontier detectors' common part: options, result, the FrontierDetector interface and the factory. The
// detectors are in SrmFrontierDetector.cpp (with SrmFrontierViews.cpp, SrmFrontierTracking.cpp),
// NaiveFrontierDetector.cpp and WavefrontFrontierDetector.cpp, their shared helpers in FrontierClusters.cpp.

#include "srm/FrontierDetector.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "srm/Exceptions.h"

namespace srm
{
    namespace
    {
        bool validConnectivity(Connectivity c)
        {
            return c == Connectivity::Four || c == Connectivity::Eight;
        }
    }  // namespace

    // ---------------------------------------------------------------------------------------------------------
    // Options, result, interface

    void FrontierOptions::validate() const
    {
        auto fail = [](const std::string &field, const auto &value, const std::string &expected)
        {
            std::ostringstream s;
            s << "FrontierOptions: " << field << " = " << value << ", expected " << expected;
            throw InvalidArgument(s.str());
        };
        if (minClusterSize < 1)
            fail("minClusterSize", minClusterSize, ">= 1");
        if (!validConnectivity(frontierConnectivity))
            fail("frontierConnectivity", static_cast<int>(frontierConnectivity), "4 or 8");
        if (!validConnectivity(clusterConnectivity))
            fail("clusterConnectivity", static_cast<int>(clusterConnectivity), "4 or 8");
        if (!(scopeRadius > 0.0) || !std::isfinite(scopeRadius))
            fail("scopeRadius", scopeRadius, "> 0 and finite [m]");
        if (rays < 0)
            fail("rays", rays, ">= 0 (0 = automatic)");
        if (reopen != ReopenPolicy::TrackGrid && reopen != ReopenPolicy::Notified && reopen != ReopenPolicy::Never)
            fail("reopen", static_cast<int>(reopen), "TrackGrid, Notified or Never");
    }

    std::size_t FrontierResult::cellCount() const
    {
        std::size_t n = 0;
        for (const auto &c : clusters)
            n += c.cells.size();
        return n;
    }

    std::vector<std::size_t> FrontierResult::linearCells(const GridGeometry &geometry) const
    {
        std::vector<std::size_t> cells;
        cells.reserve(cellCount());
        for (const auto &c : clusters)
            for (const Index &i : c.cells)
                cells.push_back(geometry.linear(i));
        std::sort(cells.begin(), cells.end());
        return cells;
    }

    FrontierDetector::FrontierDetector(const FrontierOptions &options) : options_(options)
    {
        options_.validate();
    }

    FrontierDetector::~FrontierDetector() = default;

    void FrontierDetector::notifyChanged(const Index & /*min*/, const Index & /*max*/)
    {
    }

    void FrontierDetector::reset()
    {
    }

    // ---------------------------------------------------------------------------------------------------------
    // Factory

    std::string toString(FrontierMethod method)
    {
        switch (method)
        {
            case FrontierMethod::Srm:
                return "srm";
            case FrontierMethod::SrmUnpruned:
                return "srm-unpruned";
            case FrontierMethod::Wavefront:
                return "wfd";
            case FrontierMethod::Naive:
                return "naive";
        }
        return "unknown";
    }

    std::unique_ptr<FrontierDetector> createFrontierDetector(FrontierMethod method, const FrontierOptions &options)
    {
        FrontierOptions o = options;
        switch (method)
        {
            case FrontierMethod::Srm:
                o.pruning = true;
                return std::make_unique<SrmFrontierDetector>(o);
            case FrontierMethod::SrmUnpruned:
                o.pruning = false;
                return std::make_unique<SrmFrontierDetector>(o);
            case FrontierMethod::Wavefront:
                return std::make_unique<WavefrontFrontierDetector>(o);
            case FrontierMethod::Naive:
                return std::make_unique<NaiveFrontierDetector>(o);
        }
        throw InvalidArgument("createFrontierDetector: unknown method " + std::to_string(static_cast<int>(method)));
    }
}  // namespace srm
