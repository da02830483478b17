/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/GoalBook.h"

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"

namespace srm
{
    namespace evaluation
    {
        GoalBook::GoalBook(const GridGeometry &geometry, double blacklistRadius)
          : geometry_(geometry), radius_(blacklistRadius), blocked_(geometry.cellCount(), 0)
        {
            if (!(blacklistRadius >= 0.0))
                throw InvalidArgument("GoalBook: blacklist radius must be >= 0 m, got " +
                                      detail::formatNumber(blacklistRadius));
        }

        bool GoalBook::isBlacklisted(const Position &p) const
        {
            for (const Entry &e : entries_)
                if (e.blacklisted && (e.position - p).norm() <= radius_)
                    return true;
            return false;
        }

        GoalBook::Entry &GoalBook::entry(const Position &p)
        {
            for (Entry &e : entries_)
                if ((e.position - p).norm() <= radius_)
                    return e;
            entries_.push_back(Entry{p, 0, false, false});
            return entries_.back();
        }

        const GoalBook::Entry *GoalBook::find(const Position &p) const
        {
            for (const Entry &e : entries_)
                if ((e.position - p).norm() <= radius_)
                    return &e;
            return nullptr;
        }

        void GoalBook::blacklist(Entry &e)
        {
            if (!e.blacklisted)
                ++blacklisted_;
            e.blacklisted = true;
        }

        void GoalBook::block(const std::vector<Index> &cells)
        {
            for (const Index &c : cells)
                blocked_[geometry_.linear(c)] = 1;
            ++blockedClusters_;
        }

        bool GoalBook::mostlyBlocked(const std::vector<Index> &cells) const
        {
            std::size_t blocked = 0;
            for (const Index &c : cells)
                blocked += blocked_[geometry_.linear(c)];
            return 2 * blocked >= cells.size();
        }
    }  // namespace evaluation
}  // namespace srm
