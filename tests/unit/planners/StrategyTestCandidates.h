// Shared fixtures of the exploration strategy tests: target candidates, place labels and decision contexts.

#ifndef SRM_TESTS_STRATEGY_TEST_CANDIDATES_H
#define SRM_TESTS_STRATEGY_TEST_CANDIDATES_H

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "srm/planners/ExplorationStrategy.h"

using srm::PlaceLabel;
using srm::PlaceType;
using srm::Position;
using srm::planners::DecisionContext;
using srm::planners::PathEstimate;
using srm::planners::TargetCandidate;

namespace sp = srm::planners;

namespace srm_test_fixtures
{
    TargetCandidate candidate(std::size_t cluster, double distance, double information, std::size_t frontierCells = 10,
                              std::optional<PlaceLabel> label = {}, Position position = Position(0.0, 0.0))
    {
        TargetCandidate c;
        c.cluster = cluster;
        c.distance = distance;
        c.information = information;
        c.frontierCells = frontierCells;
        c.label = label;
        c.position = position;
        return c;
    }

    PlaceLabel room(int id)
    {
        return PlaceLabel{PlaceType::Room, id};
    }

    PlaceLabel connection(int id)
    {
        return PlaceLabel{PlaceType::Connection, id};
    }

    DecisionContext contextOf(std::vector<TargetCandidate> candidates)
    {
        DecisionContext context;
        context.candidates = std::move(candidates);
        return context;
    }
}  // namespace srm_test_fixtures
using namespace srm_test_fixtures;

#endif
