/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/planners/ExplorationStrategy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "srm/Exceptions.h"

namespace srm
{
    namespace planners
    {
        namespace
        {
            void requireCandidates(const DecisionContext &context, const std::string &who)
            {
                if (context.candidates.empty())
                    throw InvalidArgument(who + "::decide: no candidates");
            }

            std::string number(double v)
            {
                char buffer[64];
                std::snprintf(buffer, sizeof buffer, "%g", v);
                return buffer;
            }

            double straightLine(const TargetCandidate &a, const TargetCandidate &b)
            {
                return (a.position - b.position).norm();
            }
        }  // namespace

        ExplorationStrategy::~ExplorationStrategy() = default;

        Decision NearestFrontierStrategy::decide(const DecisionContext &context)
        {
            requireCandidates(context, "NearestFrontierStrategy");
            const auto &c = context.candidates;
            std::size_t best = 0;
            for (std::size_t i = 1; i < c.size(); ++i)
                if (c[i].distance < c[best].distance ||
                    (c[i].distance == c[best].distance && c[i].frontierCells > c[best].frontierCells))
                    best = i;
            return {best, "nearest, " + number(c[best].distance) + " m"};
        }

        Decision MaxEntropyStrategy::decide(const DecisionContext &context)
        {
            requireCandidates(context, "MaxEntropyStrategy");
            const auto &c = context.candidates;
            std::size_t best = 0;
            for (std::size_t i = 1; i < c.size(); ++i)
                if (c[i].information > c[best].information ||
                    (c[i].information == c[best].information && c[i].distance < c[best].distance))
                    best = i;
            return {best, "max information, " + number(c[best].information) + " bits"};
        }

        void CombinedOptions::validate() const
        {
            if (!(gamma1 >= 0.0) || !std::isfinite(gamma1))
                throw InvalidArgument("CombinedOptions.gamma1 must be finite and >= 0, got " + number(gamma1));
            if (!(gamma2 >= 0.0) || !std::isfinite(gamma2))
                throw InvalidArgument("CombinedOptions.gamma2 must be finite and >= 0, got " + number(gamma2));
        }

        CombinedStrategy::CombinedStrategy(const CombinedOptions &options) : options_(options)
        {
            options_.validate();
        }

        Decision CombinedStrategy::decide(const DecisionContext &context)
        {
            requireCandidates(context, "CombinedStrategy");
            const auto &c = context.candidates;
            auto score = [this](const TargetCandidate &t)
            { return options_.gamma1 * t.information - options_.gamma2 * t.distance; };
            std::size_t best = 0;
            for (std::size_t i = 1; i < c.size(); ++i)
                if (score(c[i]) > score(c[best]))
                    best = i;
            return {best, "gamma1 I - gamma2 cost = " + number(score(c[best]))};
        }

        void SrmStrategyOptions::validate() const
        {
            if (!(lambda >= 0.0) || !std::isfinite(lambda))
                throw InvalidArgument("SrmStrategyOptions.lambda must be finite and >= 0 [1/m], got " + number(lambda));
            if (optimizedCandidates < 1)
                throw InvalidArgument("SrmStrategyOptions.optimizedCandidates must be >= 1, got 0");
            if (!(minRoomInformation >= 0.0) || !std::isfinite(minRoomInformation))
                throw InvalidArgument("SrmStrategyOptions.minRoomInformation must be finite and >= 0 [bits], got " +
                                      number(minRoomInformation));
        }

        SrmStrategy::SrmStrategy(const SrmStrategyOptions &options) : options_(options)
        {
            options_.validate();
        }

        void SrmStrategy::reset()
        {
            order_.clear();
            lastRoomCase_ = false;
        }

        Decision SrmStrategy::decide(const DecisionContext &context)
        {
            requireCandidates(context, "SrmStrategy");
            const auto &c = context.candidates;

            // Case 1: the nearest candidate of each room with frontiers.
            std::map<int, std::size_t> roomTarget;
            for (std::size_t i = 0; i < c.size(); ++i)
                if (c[i].label && c[i].label->type == PlaceType::Room && c[i].information >= options_.minRoomInformation)
                {
                    const auto it = roomTarget.find(c[i].label->regionId);
                    if (it == roomTarget.end() || c[i].distance < c[it->second].distance)
                        roomTarget[c[i].label->regionId] = i;
                }
            if (!roomTarget.empty())
            {
                lastRoomCase_ = true;
                std::set<int> rooms;
                for (const auto &[id, i] : roomTarget)
                    rooms.insert(id);
                const auto between = context.distanceBetween ? context.distanceBetween : straightLine;
                auto target = [&](int room) -> const TargetCandidate & { return c[roomTarget.at(room)]; };
                if (order_.empty() || rooms.count(order_.front()) == 0)
                {
                    // No order yet, or the room being visited is finished: a new TSP path over the rooms. Node 0 is
                    // the robot, node k >= 1 the target of the k-th room.
                    std::vector<int> ids(rooms.begin(), rooms.end());
                    auto d = [&](std::size_t a, std::size_t b) -> double
                    {
                        if (a == b)
                            return 0.0;
                        if (a == 0 || b == 0)
                            return target(ids[std::max(a, b) - 1]).distance;
                        return between(target(ids[a - 1]), target(ids[b - 1]));
                    };
                    const auto order = tspOrder(ids.size() + 1, d);
                    order_.clear();
                    for (std::size_t k = 1; k < order.size(); ++k)
                        order_.push_back(ids[order[k] - 1]);
                }
                else
                {
                    // The room being visited keeps its place at the head: rooms finished meanwhile leave the order,
                    // rooms that appeared are inserted where they lengthen the tour least (not after the head).
                    std::vector<int> kept;
                    for (const int id : order_)
                        if (rooms.count(id) != 0)
                            kept.push_back(id);
                    for (const int id : rooms)
                    {
                        if (std::find(kept.begin(), kept.end(), id) != kept.end())
                            continue;
                        std::size_t at = kept.size();
                        double cheapest = std::numeric_limits<double>::infinity();
                        for (std::size_t k = 1; k <= kept.size(); ++k)
                        {
                            double added = between(target(kept[k - 1]), target(id));
                            if (k < kept.size())
                                added += between(target(id), target(kept[k])) -
                                         between(target(kept[k - 1]), target(kept[k]));
                            if (added < cheapest)
                            {
                                cheapest = added;
                                at = k;
                            }
                        }
                        kept.insert(kept.begin() + static_cast<std::ptrdiff_t>(at), id);
                    }
                    order_ = std::move(kept);
                }
                const std::size_t best = roomTarget.at(order_.front());
                return {best, "room " + std::to_string(order_.front()) + " (first of " + std::to_string(order_.size()) +
                                  " rooms in TSP order)"};
            }

            // Case 2: only connections, unlabelled places or room slivers have frontiers.
            lastRoomCase_ = false;
            order_.clear();
            std::vector<std::size_t> ranked(c.size());
            std::iota(ranked.begin(), ranked.end(), std::size_t{0});
            auto quick = [&](std::size_t i) { return c[i].information * std::exp(-options_.lambda * c[i].distance); };
            std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) { return quick(a) > quick(b); });
            if (!context.optimizedPath)
                return {ranked.front(), "connection, I exp(-lambda d) = " + number(quick(ranked.front()))};
            std::optional<std::size_t> best;
            double bestReward = -std::numeric_limits<double>::infinity();
            const std::size_t k = std::min<std::size_t>(options_.optimizedCandidates, ranked.size());
            for (std::size_t r = 0; r < k; ++r)
            {
                const auto estimate = context.optimizedPath(c[ranked[r]]);
                if (!estimate)
                    continue;
                const double reward = estimate->information * std::exp(-options_.lambda * estimate->length);
                if (reward > bestReward)
                {
                    bestReward = reward;
                    best = ranked[r];
                }
            }
            if (!best)
                return {ranked.front(), "connection (no optimized path), I exp(-lambda d) = " +
                                            number(quick(ranked.front()))};
            return {*best, "connection, I(P_opt) exp(-lambda l(P_opt)) = " + number(bestReward)};
        }

        double tourLength(const std::vector<std::size_t> &order,
                          const std::function<double(std::size_t, std::size_t)> &distance)
        {
            double sum = 0.0;
            for (std::size_t i = 1; i < order.size(); ++i)
                sum += distance(order[i - 1], order[i]);
            return sum;
        }

        std::vector<std::size_t> tspOrder(std::size_t n, const std::function<double(std::size_t, std::size_t)> &distance)
        {
            if (n == 0)
                return {};
            std::vector<std::size_t> order{0};
            std::vector<bool> used(n, false);
            used[0] = true;
            for (std::size_t step = 1; step < n; ++step)
            {
                const std::size_t from = order.back();
                std::size_t next = n;
                double best = std::numeric_limits<double>::infinity();
                for (std::size_t j = 1; j < n; ++j)
                    if (!used[j] && (next == n || distance(from, j) < best))
                    {
                        best = distance(from, j);
                        next = j;
                    }
                used[next] = true;
                order.push_back(next);
            }
            // 2-opt for an open path with a fixed first node: reverse order[i..j] (1 <= i < j <= n-1). The edges
            // (i-1, i) and (j, j+1) become (i-1, j) and (i, j+1); the last node has no successor.
            bool improved = true;
            for (int round = 0; improved && round < 1000; ++round)
            {
                improved = false;
                for (std::size_t i = 1; i + 1 < n; ++i)
                    for (std::size_t j = i + 1; j < n; ++j)
                    {
                        const double before = distance(order[i - 1], order[i]) +
                                              (j + 1 < n ? distance(order[j], order[j + 1]) : 0.0);
                        const double after = distance(order[i - 1], order[j]) +
                                             (j + 1 < n ? distance(order[i], order[j + 1]) : 0.0);
                        if (after < before - 1e-12)
                        {
                            std::reverse(order.begin() + static_cast<std::ptrdiff_t>(i),
                                         order.begin() + static_cast<std::ptrdiff_t>(j) + 1);
                            improved = true;
                        }
                    }
            }
            return order;
        }

        std::vector<std::string> strategyNames()
        {
            return {"srm", "nearest", "maxent", "combined"};
        }

        std::unique_ptr<ExplorationStrategy> createStrategy(const std::string &name)
        {
            if (name == "srm")
                return std::make_unique<SrmStrategy>();
            if (name == "nearest")
                return std::make_unique<NearestFrontierStrategy>();
            if (name == "maxent")
                return std::make_unique<MaxEntropyStrategy>();
            if (name == "combined")
                return std::make_unique<CombinedStrategy>();
            throw InvalidArgument("unknown strategy '" + name + "' (known: srm, nearest, maxent, combined)");
        }
    }  // namespace planners
}  // namespace srm
