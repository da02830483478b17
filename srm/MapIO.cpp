/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/MapIO.h"
#include "srm/detail/Yaml.h"
#include "srm/detail/YamlText.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <locale>
#include <map>
#include <sstream>

#include "srm/Exceptions.h"
#include "srm/Image.h"

namespace srm
{
    namespace
    {
        namespace magic
        {
            /// Pixel values of a saved trinary map (those of ROS map_saver).
            constexpr std::uint8_t savedFree = 254;
            constexpr std::uint8_t savedOccupied = 0;
            constexpr std::uint8_t savedUnknown = 205;
            /// Thresholds written with a saved map; they classify 254 / 0 / 205 as free / occupied / unknown.
            constexpr double savedOccupiedThresh = 0.65;
            constexpr double savedFreeThresh = 0.196;
            /// Largest region id a 16-bit label image can hold.
            constexpr int maxRegionId = 65535;
        }  // namespace magic

        namespace fs = std::filesystem;

        [[noreturn]] void fail(const std::string &file, const std::string &field, const std::string &what)
        {
            throw FileError(file, field, what);
        }

        using detail::YamlReader;

        /** Shortest decimal text that reads back as exactly \a v. */
        std::string formatDouble(double v)
        {
            for (int precision = 1; precision <= 17; ++precision)
            {
                std::ostringstream out;
                out.imbue(std::locale::classic());
                out << std::setprecision(precision) << v;
                std::istringstream in(out.str());
                in.imbue(std::locale::classic());
                double back = 0.0;
                in >> back;
                if (back == v)
                    return out.str();
            }
            std::ostringstream out;
            out.imbue(std::locale::classic());
            out << std::setprecision(17) << v;
            return out.str();
        }

        /** A map or label YAML: a mapping of fields. */
        YAML::Node loadYamlMapping(const YamlReader &yaml)
        {
            const YAML::Node root = yaml.load();
            yaml.requireMapping(root, "", "a YAML mapping of fields");
            return root;
        }

        /** Fields shared by map and label YAMLs. */
        struct Placement
        {
            std::string image;
            fs::path imagePath;  ///< resolved against the YAML's folder
            double resolution{0.0};
            double originX{0.0};
            double originY{0.0};
            double originYaw{0.0};
        };

        Placement readPlacement(const YamlReader &yaml, const YAML::Node &root)
        {
            Placement p;
            const YAML::Node image = yaml.required(root, "image", "image");
            p.image = yaml.string(image, "image", "an image file name");
            if (p.image.empty())
                yaml.fail("image", "empty file name" + YamlReader::where(image));

            const YAML::Node resolution = yaml.required(root, "resolution", "resolution");
            p.resolution = yaml.number(resolution, "resolution");
            if (!(p.resolution > 0.0) || !std::isfinite(p.resolution))
                yaml.fail("resolution", "'" + resolution.Scalar() + "' is not a positive, finite cell size [m/cell]" +
                                            YamlReader::where(resolution));

            const YAML::Node origin = yaml.required(root, "origin", "origin");
            yaml.requireSequence(origin, "origin", "[x, y, yaw]");
            if (origin.size() != 3)
                yaml.fail("origin", "expected [x, y, yaw] (3 numbers), got a list of " + std::to_string(origin.size()) +
                                        YamlReader::where(origin));
            p.originX = yaml.finiteNumber(origin[0], "origin", "x");
            p.originY = yaml.finiteNumber(origin[1], "origin", "y");
            p.originYaw = yaml.finiteNumber(origin[2], "origin", "yaw");
            if (std::abs(p.originYaw) > 1e-12)
                yaml.fail(
                    "origin",
                    "yaw '" + origin[2].Scalar() +
                        "' is not supported: only maps with origin yaw 0 can be loaded (rotate the image instead)" +
                        YamlReader::where(origin));

            return p;
        }

        /** Resolves the image against the YAML's folder and checks that it exists. */
        void resolveImage(const YamlReader &yaml, const YAML::Node &root, Placement &p)
        {
            p.imagePath = fs::path(p.image);
            if (p.imagePath.is_relative())
                p.imagePath = fs::path(yaml.file()).parent_path() / p.imagePath;
            std::error_code ec;
            const auto status = fs::status(p.imagePath, ec);
            if (!fs::exists(status))
                yaml.fail("image", "'" + p.image + "' does not exist (looked for '" + p.imagePath.string() + "')" +
                                       YamlReader::where(root["image"]));
            if (fs::is_directory(status))
                yaml.fail("image", "'" + p.image + "' is a directory, not an image" + YamlReader::where(root["image"]));
        }

        double readThreshold(const YamlReader &yaml, const YAML::Node &root, const std::string &key)
        {
            const YAML::Node node = yaml.required(root, key, key);
            const double v = yaml.number(node, key);
            if (!(v >= 0.0 && v <= 1.0))
                yaml.fail(key, "'" + node.Scalar() + "' is not in [0, 1]" + YamlReader::where(node));
            return v;
        }

        bool readNegate(const YamlReader &yaml, const YAML::Node &root)
        {
            const YAML::Node node = root["negate"];
            if (!node.IsDefined())
                return false;
            if (node.IsScalar())
            {
                const std::string &s = node.Scalar();
                if (s == "0")
                    return false;
                if (s == "1")
                    return true;
                bool b = false;
                if (YAML::convert<bool>::decode(node, b))
                    return b;
            }
            yaml.fail("negate",
                      "expected 0, 1, true or false, got " + YamlReader::describe(node) + YamlReader::where(node));
        }

        MapMode readMode(const YamlReader &yaml, const YAML::Node &root)
        {
            const YAML::Node node = root["mode"];
            if (!node.IsDefined())
                return MapMode::Trinary;
            const std::string s = yaml.string(node, "mode", "trinary, scale or raw");
            if (s == "trinary")
                return MapMode::Trinary;
            if (s == "scale")
                return MapMode::Scale;
            if (s == "raw")
                return MapMode::Raw;
            yaml.fail("mode", "unknown value '" + s + "' (expected trinary, scale or raw)" + YamlReader::where(node));
        }

        CellState stateOf(int v, const MapMetadata &meta)
        {
            if (v == 0)
                return CellState::Free;
            if (v == 100)
                return CellState::Occupied;
            if (v < 0 || v > 100)
                return CellState::Unknown;
            const double p = v / 100.0;
            if (p > meta.occupiedThresh)
                return CellState::Occupied;
            if (p < meta.freeThresh)
                return CellState::Free;
            return CellState::Unknown;
        }

        /** Occupancy value of one pixel, as map_server computes it. */
        std::int8_t pixelValue(const std::uint8_t *px, int channels, const MapMetadata &meta)
        {
            const int colour = channels >= 3 ? 3 : 1;
            const bool hasAlpha = channels == 2 || channels == 4;
            int sum = 0;
            for (int c = 0; c < colour; ++c)
                sum += px[c];
            if (meta.mode == MapMode::Raw)
            {
                const int v = (2 * sum + colour) / (2 * colour);  // rounded mean
                return static_cast<std::int8_t>(v <= 100 ? v : -1);
            }
            const int full = 255 * colour;
            const double occ = static_cast<double>(meta.negate ? sum : full - sum) / static_cast<double>(full);
            if (occ > meta.occupiedThresh)
                return 100;
            if (occ < meta.freeThresh)
                return 0;
            if (meta.mode == MapMode::Trinary || (hasAlpha && px[channels - 1] != 255))
                return -1;
            const double ratio = (occ - meta.freeThresh) / (meta.occupiedThresh - meta.freeThresh);
            return static_cast<std::int8_t>(std::clamp(static_cast<int>(std::lround(1.0 + 98.0 * ratio)), 1, 99));
        }

        /** Checks shared by saveMap and saveLabelMap; throws InvalidArgument. */
        void checkGeometry(const std::string &yamlPath, const GridGeometry &g, std::size_t cells)
        {
            if (g.width <= 0 || g.height <= 0)
                throw InvalidArgument("cannot save '" + yamlPath + "': grid size " + std::to_string(g.width) + " x " +
                                      std::to_string(g.height) + " is not positive");
            if (!(g.resolution > 0.0) || !std::isfinite(g.resolution))
                throw InvalidArgument("cannot save '" + yamlPath + "': resolution " + formatDouble(g.resolution) +
                                      " is not a positive, finite cell size");
            if (!std::isfinite(g.origin.x()) || !std::isfinite(g.origin.y()))
                throw InvalidArgument("cannot save '" + yamlPath + "': origin (" + formatDouble(g.origin.x()) + ", " +
                                      formatDouble(g.origin.y()) + ") is not finite");
            if (cells != g.cellCount())
                throw InvalidArgument("cannot save '" + yamlPath + "': " + std::to_string(cells) + " cells for a " +
                                      std::to_string(g.width) + " x " + std::to_string(g.height) + " grid");
        }

        /** The image written next to a YAML: same folder and stem, extension .pgm. */
        fs::path imagePathFor(const std::string &yamlPath)
        {
            fs::path p(yamlPath);
            if (p.extension() == ".pgm")
                throw InvalidArgument(
                    "cannot save '" + yamlPath +
                    "': the YAML file name must not end in .pgm (the image is written as <stem>.pgm)");
            return p.replace_extension(".pgm");
        }

        std::string placementYaml(const fs::path &image, const GridGeometry &g)
        {
            return "image: " + detail::quoteYaml(image.filename().string()) +
                   "\nresolution: " + formatDouble(g.resolution) + "\norigin: [" + formatDouble(g.origin.x()) + ", " +
                   formatDouble(g.origin.y()) + ", 0.0]\n";
        }
    }  // namespace

    const char *toString(MapMode mode)
    {
        switch (mode)
        {
            case MapMode::Trinary:
                return "trinary";
            case MapMode::Scale:
                return "scale";
            case MapMode::Raw:
                return "raw";
        }
        return "trinary";
    }

    CellState MapFile::state(const Index &index) const
    {
        if (!geometry.contains(index))
            return CellState::Unknown;
        const std::size_t i = geometry.linear(index);
        return i < data.size() ? stateOf(data[i], meta) : CellState::Unknown;
    }

    std::size_t MapFile::count(CellState s) const
    {
        return static_cast<std::size_t>(
            std::count_if(data.begin(), data.end(), [&](std::int8_t v) { return stateOf(v, meta) == s; }));
    }

    MapFile loadMap(const std::string &yamlPath)
    {
        const YamlReader yaml(yamlPath);
        const YAML::Node root = loadYamlMapping(yaml);
        MapFile map;
        MapMetadata &meta = map.meta;
        // Every field is checked before the image is looked at, so a wrong field is reported as such.
        Placement placement = readPlacement(yaml, root);
        meta.occupiedThresh = readThreshold(yaml, root, "occupied_thresh");
        meta.freeThresh = readThreshold(yaml, root, "free_thresh");
        if (!(meta.freeThresh < meta.occupiedThresh))
            yaml.fail("free_thresh", "'" + root["free_thresh"].Scalar() + "' must be smaller than occupied_thresh '" +
                                         root["occupied_thresh"].Scalar() + "'" +
                                         YamlReader::where(root["free_thresh"]));
        meta.negate = readNegate(yaml, root);
        meta.mode = readMode(yaml, root);
        resolveImage(yaml, root, placement);
        meta.image = placement.image;
        meta.resolution = placement.resolution;
        meta.originX = placement.originX;
        meta.originY = placement.originY;
        meta.originYaw = placement.originYaw;

        const Image8 img = readImage(placement.imagePath.string());
        map.geometry.resolution = meta.resolution;
        map.geometry.origin = Position(meta.originX, meta.originY);
        map.geometry.width = img.width;
        map.geometry.height = img.height;
        map.data.resize(map.geometry.cellCount());
        const auto width = static_cast<std::size_t>(img.width);
        const auto height = static_cast<std::size_t>(img.height);
        const auto channels = static_cast<std::size_t>(img.channels);
        for (std::size_t row = 0; row < height; ++row)
        {
            const std::size_t y = height - 1 - row;
            for (std::size_t x = 0; x < width; ++x)
                map.data[y * width + x] = pixelValue(&img.pixels[(row * width + x) * channels], img.channels, meta);
        }
        return map;
    }

    void saveMap(const std::string &yamlPath, const MapFile &map)
    {
        const GridGeometry &g = map.geometry;
        checkGeometry(yamlPath, g, map.data.size());
        const fs::path imagePath = imagePathFor(yamlPath);

        Image8 img;
        img.width = g.width;
        img.height = g.height;
        img.channels = 1;
        img.pixels.resize(g.cellCount());
        const auto width = static_cast<std::size_t>(g.width);
        const auto height = static_cast<std::size_t>(g.height);
        for (std::size_t y = 0; y < height; ++y)
        {
            const std::size_t row = height - 1 - y;
            for (std::size_t x = 0; x < width; ++x)
            {
                const CellState s = stateOf(map.data[y * width + x], map.meta);
                img.pixels[row * width + x] = s == CellState::Free       ? magic::savedFree
                                              : s == CellState::Occupied ? magic::savedOccupied
                                                                         : magic::savedUnknown;
            }
        }
        writePgm(imagePath.string(), img);

        const std::string yaml = placementYaml(imagePath, g) +
                                 "negate: 0\noccupied_thresh: " + formatDouble(magic::savedOccupiedThresh) +
                                 "\nfree_thresh: " + formatDouble(magic::savedFreeThresh) + "\nmode: trinary\n";
        writeFileAtomically(yamlPath, yaml);
    }

    LabelMap loadLabelMap(const std::string &yamlPath)
    {
        const YamlReader yaml(yamlPath);
        const YAML::Node root = loadYamlMapping(yaml);
        Placement placement = readPlacement(yaml, root);
        const YAML::Node regions = yaml.required(root, "regions", "regions");
        yaml.requireSequence(regions, "regions", "a list of {id, name, type}");

        LabelMap labels;
        std::map<long long, std::size_t> seen;
        for (std::size_t i = 0; i < regions.size(); ++i)
        {
            const YAML::Node entry = regions[i];
            const std::string prefix = "regions[" + std::to_string(i) + "]";
            yaml.requireMapping(entry, prefix, "a mapping {id, name, type}");
            const long long id = yaml.integer(yaml.required(entry, "id", prefix + ".id"), prefix + ".id");
            if (id < 1 || id > magic::maxRegionId)
                yaml.fail(prefix + ".id", std::to_string(id) + " is not in [1, " + std::to_string(magic::maxRegionId) +
                                              "] (0 means no region)" + YamlReader::where(entry));
            const auto previous = seen.find(id);
            if (previous != seen.end())
                yaml.fail(prefix + ".id", "duplicate id " + std::to_string(id) + " (also regions[" +
                                              std::to_string(previous->second) + "])" + YamlReader::where(entry));
            seen.emplace(id, i);

            RegionInfo region;
            region.id = static_cast<int>(id);
            const YAML::Node name = entry["name"];
            if (YamlReader::given(name))
                region.name = yaml.string(name, prefix + ".name", "a name");
            const YAML::Node typeNode = yaml.required(entry, "type", prefix + ".type");
            const std::string typeText = yaml.string(typeNode, prefix + ".type", "room or connection");
            const auto type = placeTypeFromString(typeText);
            if (!type)
                yaml.fail(prefix + ".type", "unknown type '" + typeText + "' (expected room or connection)" +
                                                YamlReader::where(typeNode));
            region.type = *type;
            labels.regions.push_back(region);
        }

        resolveImage(yaml, root, placement);
        int width = 0;
        int height = 0;
        const std::vector<std::uint16_t> ids = readPgm16(placement.imagePath.string(), width, height);
        labels.geometry.resolution = placement.resolution;
        labels.geometry.origin = Position(placement.originX, placement.originY);
        labels.geometry.width = width;
        labels.geometry.height = height;
        labels.cells.resize(labels.geometry.cellCount());
        const auto w = static_cast<std::size_t>(width);
        const auto h = static_cast<std::size_t>(height);
        for (std::size_t row = 0; row < h; ++row)
        {
            const std::size_t y = h - 1 - row;
            for (std::size_t x = 0; x < w; ++x)
            {
                const std::uint16_t id = ids[row * w + x];
                if (id != 0 && seen.find(id) == seen.end())
                    fail(yamlPath, "regions",
                         "region id " + std::to_string(id) + " appears in image '" + placement.image + "' (column " +
                             std::to_string(x) + ", row " + std::to_string(row) + ") but no region lists it");
                labels.cells[y * w + x] = id;
            }
        }
        std::sort(labels.regions.begin(), labels.regions.end(),
                  [](const RegionInfo &a, const RegionInfo &b) { return a.id < b.id; });
        return labels;
    }

    void saveLabelMap(const std::string &yamlPath, const LabelMap &labels)
    {
        const GridGeometry &g = labels.geometry;
        checkGeometry(yamlPath, g, labels.cells.size());
        std::vector<RegionInfo> regions = labels.regions;
        std::sort(regions.begin(), regions.end(), [](const RegionInfo &a, const RegionInfo &b) { return a.id < b.id; });
        std::vector<bool> listed(static_cast<std::size_t>(magic::maxRegionId) + 1, false);
        for (const RegionInfo &r : regions)
        {
            if (r.id < 1 || r.id > magic::maxRegionId)
                throw InvalidArgument("cannot save '" + yamlPath + "': region id " + std::to_string(r.id) +
                                      " is not in [1, " + std::to_string(magic::maxRegionId) + "]");
            if (listed[static_cast<std::size_t>(r.id)])
                throw InvalidArgument("cannot save '" + yamlPath + "': duplicate region id " + std::to_string(r.id));
            listed[static_cast<std::size_t>(r.id)] = true;
        }
        for (std::size_t i = 0; i < labels.cells.size(); ++i)
            if (labels.cells[i] != 0 && !listed[labels.cells[i]])
                throw InvalidArgument("cannot save '" + yamlPath + "': cell " + std::to_string(i) +
                                      " holds region id " + std::to_string(labels.cells[i]) +
                                      ", which no region lists");
        const fs::path imagePath = imagePathFor(yamlPath);

        const auto width = static_cast<std::size_t>(g.width);
        const auto height = static_cast<std::size_t>(g.height);
        std::vector<std::uint16_t> ids(labels.cells.size());
        for (std::size_t y = 0; y < height; ++y)
            std::copy_n(labels.cells.begin() + static_cast<std::ptrdiff_t>(y * width), width,
                        ids.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * width));
        writePgm16(imagePath.string(), ids, g.width, g.height);

        std::string yaml = placementYaml(imagePath, g) + "regions:" + (regions.empty() ? " []\n" : "\n");
        for (const RegionInfo &r : regions)
            yaml += "  - {id: " + std::to_string(r.id) + ", name: " + detail::quoteYaml(r.name) +
                    ", type: " + toString(r.type) + "}\n";
        writeFileAtomically(yamlPath, yaml);
    }
}  // namespace srm
