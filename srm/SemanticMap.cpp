/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/SemanticMap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <utility>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"

namespace srm
{
    namespace magic
    {
        /** \brief Percentile of the clearance that gives a region's width (see GeometricLabeller). */
        constexpr double WIDTH_PERCENTILE = 0.98;
        /** \brief Largest region id a LabelMap cell can hold. */
        constexpr int MAX_REGION_ID = std::numeric_limits<std::uint16_t>::max();
    }  // namespace magic

    namespace
    {
        std::string describe(const std::string &field, double value, const std::string &rule)
        {
            std::ostringstream os;
            os << "GeometricLabellerOptions: " << field << " = " << value << " must be " << rule;
            return os.str();
        }

        /** \brief Free mask of a grid, one byte per cell, into \a mask. */
        void freeMask(const OccupancyGrid &grid, std::vector<std::uint8_t> &mask)
        {
            const std::size_t n = grid.geometry().cellCount();
            mask.resize(n);
            for (std::size_t i = 0; i < n; ++i)
                mask[i] = grid.state(i) == CellState::Free ? 1 : 0;
        }

        /** \brief Clearance of every cell [cells, centre to centre] into \a d, truncated at field.maxDistance(). */
        void clearance(DistanceField &field, const std::vector<std::uint8_t> &free, std::vector<float> &d)
        {
            const GridGeometry &g = field.geometry();
            const auto w = static_cast<std::size_t>(g.width);
            field.compute([&](const Index &c) {
                return free[static_cast<std::size_t>(c.y()) * w + static_cast<std::size_t>(c.x())] == 0;
            });
            const std::size_t n = g.cellCount();
            d.resize(n);
            const auto cap = static_cast<float>(field.maxDistance() / g.resolution);
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                {
                    const Index c(x, y);
                    const std::int64_t sq = field.distanceSquaredCells(c);
                    d[g.linear(c)] =
                        sq == DistanceField::kBeyond ? cap : static_cast<float>(std::sqrt(static_cast<double>(sq)));
                }
        }

        /** \brief Shape rule of classifyRegions() on per-cell region indices 0 .. count - 1 (-1 = none). */
        std::vector<PlaceType> classifyIndices(const GridGeometry &g, const std::vector<int> &region, int count,
                                               const std::vector<float> &clear, const GeometricLabellerOptions &o)
        {
            const auto nRegions = static_cast<std::size_t>(count);
            std::vector<std::vector<float>> clearances(nRegions);
            struct Moments
            {
                double n{0}, sx{0}, sy{0}, sxx{0}, syy{0}, sxy{0};
            };
            std::vector<Moments> m(nRegions);
            for (std::size_t i = 0; i < region.size(); ++i)
            {
                if (region[i] < 0)
                    continue;
                const auto r = static_cast<std::size_t>(region[i]);
                clearances[r].push_back(clear[i]);
                const double x = static_cast<double>(i % static_cast<std::size_t>(g.width));
                const double y = static_cast<double>(i / static_cast<std::size_t>(g.width));
                Moments &mm = m[r];
                mm.n += 1.0;
                mm.sx += x;
                mm.sy += y;
                mm.sxx += x * x;
                mm.syy += y * y;
                mm.sxy += x * y;
            }
            // Neighbours: regions sharing at least doorWidth / 4 of border (4-connected cell pairs).
            std::map<std::pair<int, int>, std::size_t> border;
            const auto w = static_cast<std::size_t>(g.width);
            for (std::size_t i = 0; i < region.size(); ++i)
            {
                const int a = region[i];
                if (a < 0)
                    continue;
                const auto link = [&](std::size_t j) {
                    const int b = region[j];
                    if (b >= 0 && b != a)
                        ++border[{std::min(a, b), std::max(a, b)}];
                };
                if (i % w + 1 < w)
                    link(i + 1);
                if (i + w < region.size())
                    link(i + w);
            }
            std::vector<unsigned int> degree(nRegions, 0);
            const double minBorder = 0.25 * o.doorWidth / g.resolution;
            for (const auto &[key, len] : border)
                if (static_cast<double>(len) >= minBorder)
                {
                    ++degree[static_cast<std::size_t>(key.first)];
                    ++degree[static_cast<std::size_t>(key.second)];
                }
            std::vector<PlaceType> types(nRegions, PlaceType::Room);
            for (std::size_t r = 0; r < nRegions; ++r)
            {
                std::vector<float> &c = clearances[r];
                if (c.empty())
                    continue;
                const auto k = static_cast<std::size_t>(magic::WIDTH_PERCENTILE * static_cast<double>(c.size() - 1));
                std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(k), c.end());
                const double width = 2.0 * static_cast<double>(c[k]) * g.resolution;
                const Moments &mm = m[r];
                const double mx = mm.sx / mm.n, my = mm.sy / mm.n;
                // Cell centres of a w x l rectangle have variance (l^2 - 1) / 12: add the 1/12 of the cells' own
                // extent, so that a one-cell-wide strip has a finite elongation.
                const double cxx = mm.sxx / mm.n - mx * mx + 1.0 / 12.0;
                const double cyy = mm.syy / mm.n - my * my + 1.0 / 12.0;
                const double cxy = mm.sxy / mm.n - mx * my;
                const double tr = 0.5 * (cxx + cyy);
                const double disc = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
                const double l1 = tr + disc, l2 = std::max(tr - disc, 1e-12);
                const double elongation = std::sqrt(l1 / l2);
                if (width <= o.corridorWidth || elongation >= o.corridorElongation ||
                    (o.connectionDegree > 0 && degree[r] >= o.connectionDegree))
                    types[r] = PlaceType::Connection;
            }
            return types;
        }

        /** \brief Union-find root with path halving. */
        int findRoot(std::vector<int> &parent, int a)
        {
            while (parent[static_cast<std::size_t>(a)] != a)
            {
                auto &p = parent[static_cast<std::size_t>(a)];
                p = parent[static_cast<std::size_t>(p)];
                a = p;
            }
            return a;
        }
    }  // namespace

    void GeometricLabellerOptions::validate() const
    {
        if (updateEvery < 1)
            throw InvalidArgument(describe("updateEvery", updateEvery, ">= 1"));
        if (!(doorWidth > 0.0) || !std::isfinite(doorWidth))
            throw InvalidArgument(describe("doorWidth", doorWidth, "> 0 and finite [m]"));
        if (!(minRegionArea >= 0.0) || !std::isfinite(minRegionArea))
            throw InvalidArgument(describe("minRegionArea", minRegionArea, ">= 0 and finite [m^2]"));
        if (!(corridorWidth > 0.0) || !std::isfinite(corridorWidth))
            throw InvalidArgument(describe("corridorWidth", corridorWidth, "> 0 and finite [m]"));
        if (!(corridorElongation > 1.0) || std::isnan(corridorElongation))
            throw InvalidArgument(describe("corridorElongation", corridorElongation, "> 1"));
        if (connectionDegree == 1)
            throw InvalidArgument(describe("connectionDegree", connectionDegree, "0 (off) or >= 2"));
    }

    std::vector<RegionInfo> classifyRegions(const OccupancyGrid &grid, const LabelMap &regions,
                                            const GeometricLabellerOptions &options)
    {
        options.validate();
        const GridGeometry &g = grid.geometry();
        if (regions.geometry != g || regions.cells.size() != g.cellCount())
            throw InvalidArgument("classifyRegions: the label layer (" + std::to_string(regions.geometry.width) + " x " +
                                  std::to_string(regions.geometry.height) + ", " +
                                  std::to_string(regions.cells.size()) + " cells) does not match the grid (" +
                                  std::to_string(g.width) + " x " + std::to_string(g.height) + ")");
        std::vector<std::uint8_t> free;
        freeMask(grid, free);
        std::vector<int> index(static_cast<std::size_t>(magic::MAX_REGION_ID) + 1, -1);
        std::vector<int> ids;
        for (const std::uint16_t id : regions.cells)
            if (id != 0 && index[id] < 0)
            {
                index[id] = 0;
                ids.push_back(id);
            }
        std::sort(ids.begin(), ids.end());
        for (std::size_t k = 0; k < ids.size(); ++k)
            index[static_cast<std::size_t>(ids[k])] = static_cast<int>(k);
        std::vector<int> region(regions.cells.size(), -1);
        std::vector<std::size_t> queue;
        for (std::size_t i = 0; i < region.size(); ++i)
            if (free[i] != 0 && regions.cells[i] != 0)
            {
                region[i] = index[regions.cells[i]];
                queue.push_back(i);
            }
        // Unlabelled Free cells (lines drawn between rooms, door gaps) join the nearest region, as in the labeller's
        // growth, so that neighbouring regions touch.
        const auto w = static_cast<std::size_t>(g.width);
        for (std::size_t head = 0; head < queue.size(); ++head)
        {
            const std::size_t i = queue[head];
            const auto visit = [&](std::size_t j) {
                if (free[j] != 0 && region[j] < 0)
                {
                    region[j] = region[i];
                    queue.push_back(j);
                }
            };
            if (i % w > 0)
                visit(i - 1);
            if (i % w + 1 < w)
                visit(i + 1);
            if (i >= w)
                visit(i - w);
            if (i + w < region.size())
                visit(i + w);
        }
        DistanceField field(g, std::max(options.corridorWidth, options.doorWidth));
        std::vector<float> clear;
        clearance(field, free, clear);
        const std::vector<PlaceType> types = classifyIndices(g, region, static_cast<int>(ids.size()), clear, options);
        std::vector<RegionInfo> out;
        for (std::size_t k = 0; k < ids.size(); ++k)
            out.push_back(RegionInfo{ids[k], "region_" + std::to_string(ids[k]), types[k]});
        return out;
    }

    // ---------------------------------------------------------------------------------------------------------
    // SemanticLabeller

    SemanticLabeller::~SemanticLabeller() = default;

    // ---------------------------------------------------------------------------------------------------------
    // GroundTruthLabeller

    struct GroundTruthLabeller::Impl
    {
        LabelMap labels;
        /** \brief Type per region id (after misclassification); index = id. */
        std::vector<std::optional<PlaceType>> types;
        GridGeometry gridGeometry;
        std::vector<std::uint8_t> free;
    };

    GroundTruthLabeller::GroundTruthLabeller(LabelMap labels, double misclassificationRate, std::uint_fast32_t seed)
      : impl_(std::make_unique<Impl>())
    {
        if (!(misclassificationRate >= 0.0 && misclassificationRate <= 1.0))
        {
            std::ostringstream os;
            os << "GroundTruthLabeller: misclassificationRate = " << misclassificationRate << " must be in [0, 1]";
            throw InvalidArgument(os.str());
        }
        if (labels.cells.size() != labels.geometry.cellCount())
            throw InvalidArgument("GroundTruthLabeller: the label layer has " + std::to_string(labels.cells.size()) +
                                  " cells, its geometry " + std::to_string(labels.geometry.cellCount()));
        impl_->types.assign(static_cast<std::size_t>(magic::MAX_REGION_ID) + 1, std::nullopt);
        // One draw per region in ascending id order, from the raw 32-bit output of mt19937 (the distributions of the
        // standard library differ between implementations; this does not).
        std::mt19937 rng(static_cast<std::mt19937::result_type>(seed));
        std::vector<RegionInfo> regions = labels.regions;
        std::sort(regions.begin(), regions.end(), [](const RegionInfo &a, const RegionInfo &b) { return a.id < b.id; });
        for (const RegionInfo &r : regions)
        {
            const double u = static_cast<double>(rng()) / 4294967296.0;
            if (r.id < 1 || r.id > magic::MAX_REGION_ID)
                continue;
            PlaceType t = r.type;
            if (u < misclassificationRate)
                t = t == PlaceType::Room ? PlaceType::Connection : PlaceType::Room;
            impl_->types[static_cast<std::size_t>(r.id)] = t;
        }
        impl_->labels = std::move(labels);
    }

    GroundTruthLabeller::~GroundTruthLabeller() = default;

    void GroundTruthLabeller::update(const OccupancyGrid &grid)
    {
        impl_->gridGeometry = grid.geometry();
        freeMask(grid, impl_->free);
    }

    std::optional<PlaceLabel> GroundTruthLabeller::labelAt(const Position &position) const
    {
        const auto gridCell = impl_->gridGeometry.worldToCell(position);
        if (!gridCell || impl_->free.empty() || impl_->free[impl_->gridGeometry.linear(*gridCell)] == 0)
            return std::nullopt;
        const auto cell = impl_->labels.geometry.worldToCell(position);
        if (!cell)
            return std::nullopt;
        const int id = impl_->labels.cells[impl_->labels.geometry.linear(*cell)];
        if (id < 1 || !impl_->types[static_cast<std::size_t>(id)])
            return std::nullopt;
        return PlaceLabel{*impl_->types[static_cast<std::size_t>(id)], id};
    }

    std::string GroundTruthLabeller::name() const
    {
        return "ground-truth";
    }

    // ---------------------------------------------------------------------------------------------------------
    // GeometricLabeller

    struct GeometricLabeller::Impl
    {
        GeometricLabellerOptions options;
        unsigned long calls{0};
        LabelMap labels;
        /** \brief Type per region id; index = id. */
        std::vector<PlaceType> types;
        int nextId{1};
        // Scratch kept between segmentations (no allocation once the grid size is steady).
        std::unique_ptr<DistanceField> field;
        std::vector<std::uint8_t> free;
        std::vector<float> clear;
        std::vector<int> region;
        std::vector<std::uint32_t> queue;
        std::vector<std::uint8_t> used;

        void run(const OccupancyGrid &grid);
        int freshId();
    };

    int GeometricLabeller::Impl::freshId()
    {
        for (int tries = 0; tries < magic::MAX_REGION_ID; ++tries)
        {
            const int id = nextId;
            nextId = nextId >= magic::MAX_REGION_ID ? 1 : nextId + 1;
            if (used[static_cast<std::size_t>(id)] == 0)
                return id;
        }
        return 0;  // more than 65535 regions: left unlabelled
    }

    void GeometricLabeller::Impl::run(const OccupancyGrid &grid)
    {
        const GridGeometry &g = grid.geometry();
        const std::size_t n = g.cellCount();
        const int w = g.width, h = g.height;
        freeMask(grid, free);
        if (!field || field->geometry() != g)
            field = std::make_unique<DistanceField>(g, std::max(options.corridorWidth, options.doorWidth));
        clearance(*field, free, clear);
        const float seedClearance = static_cast<float>(0.5 * options.doorWidth / g.resolution);

        // 1-2. Seeds: 4-connected components of the free cells with clearance above half a door.
        region.assign(n, -1);
        queue.clear();
        queue.reserve(n);
        int count = 0;
        const auto neighbours = [&](std::size_t i, auto &&visit) {
            const int x = static_cast<int>(i % static_cast<std::size_t>(w));
            const int y = static_cast<int>(i / static_cast<std::size_t>(w));
            if (x > 0)
                visit(i - 1);
            if (x + 1 < w)
                visit(i + 1);
            if (y > 0)
                visit(i - static_cast<std::size_t>(w));
            if (y + 1 < h)
                visit(i + static_cast<std::size_t>(w));
        };
        for (std::size_t s = 0; s < n; ++s)
        {
            if (free[s] == 0 || clear[s] <= seedClearance || region[s] >= 0)
                continue;
            std::size_t head = queue.size();
            region[s] = count;
            queue.push_back(static_cast<std::uint32_t>(s));
            while (head < queue.size())
            {
                const std::size_t i = queue[head++];
                neighbours(i, [&](std::size_t j) {
                    if (free[j] != 0 && clear[j] > seedClearance && region[j] < 0)
                    {
                        region[j] = count;
                        queue.push_back(static_cast<std::uint32_t>(j));
                    }
                });
            }
            ++count;
        }
        // 3. Growth: multi-source breadth-first wavefront from all seed cells at once.
        for (std::size_t head = 0; head < queue.size(); ++head)
        {
            const std::size_t i = queue[head];
            const int r = region[i];
            neighbours(i, [&](std::size_t j) {
                if (free[j] != 0 && region[j] < 0)
                {
                    region[j] = r;
                    queue.push_back(static_cast<std::uint32_t>(j));
                }
            });
        }
        // Free components without a seed.
        const auto minCells = static_cast<std::size_t>(std::ceil(options.minRegionArea / g.cellArea() - 1e-9));
        for (std::size_t s = 0; s < n; ++s)
        {
            if (free[s] == 0 || region[s] != -1)
                continue;
            const std::size_t start = queue.size();
            region[s] = count;
            queue.push_back(static_cast<std::uint32_t>(s));
            for (std::size_t head = start; head < queue.size(); ++head)
                neighbours(queue[head], [&](std::size_t j) {
                    if (free[j] != 0 && region[j] == -1)
                    {
                        region[j] = count;
                        queue.push_back(static_cast<std::uint32_t>(j));
                    }
                });
            if (queue.size() - start < minCells)
            {
                for (std::size_t k = start; k < queue.size(); ++k)
                    region[queue[k]] = -2;  // too small: unlabelled
            }
            else
                ++count;
        }
        for (auto &r : region)
            r = std::max(r, -1);

        // 4. Merging of small regions into the neighbour with the longest border.
        const auto nr = static_cast<std::size_t>(count);
        std::vector<std::size_t> area(nr, 0);
        std::vector<std::map<int, std::size_t>> border(nr);
        for (std::size_t i = 0; i < n; ++i)
        {
            const int a = region[i];
            if (a < 0)
                continue;
            ++area[static_cast<std::size_t>(a)];
            const int x = static_cast<int>(i % static_cast<std::size_t>(w));
            const int y = static_cast<int>(i / static_cast<std::size_t>(w));
            const auto link = [&](std::size_t j) {
                const int b = region[j];
                if (b >= 0 && b != a)
                {
                    ++border[static_cast<std::size_t>(a)][b];
                    ++border[static_cast<std::size_t>(b)][a];
                }
            };
            if (x + 1 < w)
                link(i + 1);
            if (y + 1 < h)
                link(i + static_cast<std::size_t>(w));
        }
        std::vector<int> parent(nr);
        for (std::size_t r = 0; r < nr; ++r)
            parent[r] = static_cast<int>(r);
        std::vector<std::uint8_t> alive(nr, 1);
        for (;;)
        {
            int smallest = -1;
            for (std::size_t r = 0; r < nr; ++r)
                if (alive[r] != 0 && area[r] < minCells && !border[r].empty() &&
                    (smallest < 0 || area[r] < area[static_cast<std::size_t>(smallest)]))
                    smallest = static_cast<int>(r);
            if (smallest < 0)
                break;
            const auto s = static_cast<std::size_t>(smallest);
            int target = -1;
            std::size_t best = 0;
            for (const auto &[b, len] : border[s])
                if (len > best)
                {
                    best = len;
                    target = b;
                }
            const auto t = static_cast<std::size_t>(target);
            parent[s] = target;
            alive[s] = 0;
            area[t] += area[s];
            for (const auto &[b, len] : border[s])
            {
                auto &nb = border[static_cast<std::size_t>(b)];
                nb.erase(smallest);
                if (b != target)
                {
                    border[t][b] += len;
                    nb[target] += len;
                }
            }
            border[s].clear();
        }
        std::vector<int> compact(nr, -1);
        int compactCount = 0;
        for (std::size_t r = 0; r < nr; ++r)
            if (alive[r] != 0)
                compact[r] = compactCount++;
        for (auto &r : region)
            if (r >= 0)
                r = compact[static_cast<std::size_t>(findRoot(parent, r))];

        // 5. Classification.
        const std::vector<PlaceType> regionTypes = classifyIndices(g, region, compactCount, clear, options);

        // 6. Stable ids: greedy matching by overlap with the previous segmentation.
        const auto nc = static_cast<std::size_t>(compactCount);
        std::vector<int> newId(nc, 0);
        used.assign(static_cast<std::size_t>(magic::MAX_REGION_ID) + 1, 0);
        if (labels.geometry == g && labels.cells.size() == n)
        {
            std::map<std::pair<int, int>, std::size_t> overlap;
            // Runs of equal (new, old) pairs along the rows are counted before touching the map.
            std::pair<int, int> run{-1, 0};
            std::size_t runLength = 0;
            for (std::size_t i = 0; i < n; ++i)
            {
                const std::pair<int, int> key{region[i], labels.cells[i]};
                if (key != run)
                {
                    if (run.first >= 0 && run.second != 0)
                        overlap[run] += runLength;
                    run = key;
                    runLength = 0;
                }
                ++runLength;
            }
            if (run.first >= 0 && run.second != 0)
                overlap[run] += runLength;
            std::vector<std::pair<std::size_t, std::pair<int, int>>> pairs;
            pairs.reserve(overlap.size());
            for (const auto &[key, c] : overlap)
                pairs.push_back({c, key});
            std::sort(pairs.begin(), pairs.end(), [](const auto &a, const auto &b) {
                return a.first != b.first ? a.first > b.first : a.second < b.second;
            });
            for (const auto &[c, key] : pairs)
            {
                const auto r = static_cast<std::size_t>(key.first);
                const auto old = static_cast<std::size_t>(key.second);
                if (newId[r] == 0 && used[old] == 0)
                {
                    newId[r] = key.second;
                    used[old] = 1;
                }
            }
        }
        for (std::size_t r = 0; r < nc; ++r)
            if (newId[r] == 0)
            {
                newId[r] = freshId();
                if (newId[r] != 0)
                    used[static_cast<std::size_t>(newId[r])] = 1;
            }

        LabelMap out;
        out.geometry = g;
        out.cells.assign(n, 0);
        for (std::size_t i = 0; i < n; ++i)
            if (region[i] >= 0)
                out.cells[i] = static_cast<std::uint16_t>(newId[static_cast<std::size_t>(region[i])]);
        types.resize(static_cast<std::size_t>(magic::MAX_REGION_ID) + 1, PlaceType::Room);
        for (std::size_t r = 0; r < nc; ++r)
            if (newId[r] != 0)
            {
                out.regions.push_back(RegionInfo{newId[r], "region_" + std::to_string(newId[r]), regionTypes[r]});
                types[static_cast<std::size_t>(newId[r])] = regionTypes[r];
            }
        std::sort(out.regions.begin(), out.regions.end(),
                  [](const RegionInfo &a, const RegionInfo &b) { return a.id < b.id; });
        labels = std::move(out);
    }

    GeometricLabeller::GeometricLabeller(const GeometricLabellerOptions &options) : impl_(std::make_unique<Impl>())
    {
        options.validate();
        impl_->options = options;
    }

    GeometricLabeller::~GeometricLabeller() = default;

    void GeometricLabeller::update(const OccupancyGrid &grid)
    {
        if (impl_->calls++ % impl_->options.updateEvery == 0)
            segment(grid);
    }

    void GeometricLabeller::segment(const OccupancyGrid &grid)
    {
        impl_->run(grid);
    }

    std::optional<PlaceLabel> GeometricLabeller::labelAt(const Position &position) const
    {
        const LabelMap &l = impl_->labels;
        const auto cell = l.geometry.worldToCell(position);
        if (!cell || l.cells.empty())
            return std::nullopt;
        const int id = l.cells[l.geometry.linear(*cell)];
        if (id == 0)
            return std::nullopt;
        return PlaceLabel{impl_->types[static_cast<std::size_t>(id)], id};
    }

    std::string GeometricLabeller::name() const
    {
        return "geometric";
    }

    const LabelMap &GeometricLabeller::labels() const
    {
        return impl_->labels;
    }

    // ---------------------------------------------------------------------------------------------------------
    // SemanticMap

    SemanticMap::SemanticMap(std::unique_ptr<SemanticLabeller> labeller) : labeller_(std::move(labeller))
    {
        if (!labeller_)
            throw InvalidArgument("SemanticMap: labeller = null, a labeller is required");
    }

    SemanticMap::~SemanticMap() = default;
    SemanticMap::SemanticMap(SemanticMap &&) noexcept = default;
    SemanticMap &SemanticMap::operator=(SemanticMap &&) noexcept = default;

    void SemanticMap::update(const OccupancyGrid &grid, RoadMap &roadMap)
    {
        labeller_->update(grid);
        const std::size_t count = roadMap.vertexCount();
        for (std::size_t v = 0; v < count; ++v)
        {
            RoadMapVertex &vertex = roadMap.vertex(v);
            if (const auto label = labeller_->labelAt(vertex.position))
            {
                vertex.label = label->type;
                vertex.roomId = label->regionId;
            }
        }
    }

    std::optional<PlaceLabel> SemanticMap::labelAt(const Position &position) const
    {
        return labeller_->labelAt(position);
    }

    std::optional<PlaceLabel> SemanticMap::labelOf(const FrontierCluster &cluster, const GridGeometry &geometry) const
    {
        std::map<int, std::pair<std::size_t, PlaceType>> votes;
        for (const Index &cell : cluster.cells)
            if (const auto label = labeller_->labelAt(geometry.cellCenter(cell)))
            {
                auto &vote = votes[label->regionId];
                ++vote.first;
                vote.second = label->type;
            }
        std::optional<PlaceLabel> best;
        std::size_t bestCount = 0;
        for (const auto &[id, vote] : votes)  // ascending ids: a tie keeps the smaller id
            if (vote.first > bestCount)
            {
                bestCount = vote.first;
                best = PlaceLabel{vote.second, id};
            }
        return best;
    }

    const SemanticLabeller &SemanticMap::labeller() const
    {
        return *labeller_;
    }
}  // namespace srm
