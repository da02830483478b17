/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_GOAL_BOOK_H
#define SRM_EVALUATION_GOAL_BOOK_H

#include <cstddef>
#include <cstdint>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/Types.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief What the exploration loop remembers about goals: how often each was chosen and whether it is
            blacklisted (goals within the blacklist radius of each other are one entry), and the frontier cells of
            clusters given up because scanning where the robot was sent did not clear them. */
        class GoalBook
        {
        public:
            /** \brief One goal. */
            struct Entry
            {
                Position position{0.0, 0.0};
                unsigned int attempts{0};
                bool blacklisted{false};
                /** \brief The goal was chosen maxAttempts times without the map growing while the run's planner led
                    there: it is planned by the recovery fallback (the grid at the execution clearance) from now on,
                    and blacklisted when that fails as often. */
                bool recovering{false};
            };

            /** \param geometry the grid the frontier cells live in; \param blacklistRadius [m], >= 0. */
            GoalBook(const GridGeometry &geometry, double blacklistRadius);

            /** \brief \a p lies within the blacklist radius of a blacklisted goal. */
            bool isBlacklisted(const Position &p) const;
            /** \brief The entry of the goal at \a p (the first one within the radius; a new one when none is). */
            Entry &entry(const Position &p);
            /** \brief The entry of the goal at \a p, or nullptr when there is none (nothing is added). */
            const Entry *find(const Position &p) const;
            /** \brief Blacklist \a e (counted once). */
            void blacklist(Entry &e);
            const std::vector<Entry> &entries() const
            {
                return entries_;
            }
            /** \brief Goals blacklisted so far. */
            std::size_t blacklistedCount() const
            {
                return blacklisted_;
            }

            /** \brief Give up the frontier cells of one cluster. */
            void block(const std::vector<Index> &cells);
            /** \brief Clusters given up so far. */
            std::size_t blockedClusters() const
            {
                return blockedClusters_;
            }
            /** \brief At least half of \a cells were given up: the cluster is no candidate. */
            bool mostlyBlocked(const std::vector<Index> &cells) const;

        private:
            GridGeometry geometry_;
            double radius_;
            std::vector<Entry> entries_;
            std::vector<std::uint8_t> blocked_;  // 1 per given-up frontier cell
            std::size_t blacklisted_{0};
            std::size_t blockedClusters_{0};
        };
    }  // namespace evaluation
}  // namespace srm

#endif
