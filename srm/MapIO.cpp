/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/MapIO.h"
#include "srm/detail/YamlText.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <locale>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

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

        // ---------------------------------------------------------------- YAML reading helpers

        /** " (line N)" for a node read from a file, empty when yaml-cpp knows no position. */
        std::string where(const YAML::Node &node)
        {
            const YAML::Mark mark = node.Mark();
            if (mark.is_null())
                return "";
            return " (line " + std::to_string(mark.line + 1) + ")";
        }

        /** The value of a node as a user would recognise it in the file. */
        std::string describe(const YAML::Node &node)
        {
            switch (node.Type())
            {
                case YAML::NodeType::Scalar:
                    return "'" + node.Scalar() + "'";
                case YAML::NodeType::Sequence:
                    return "a list";
                case YAML::NodeType::Map:
                    return "a mapping";
                default:
                    return "no value";
            }
        }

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


        YAML::Node loadYamlMapping(const std::string &file)
        {
            std::error_code ec;
            const auto status = fs::status(file, ec);
            if (!fs::exists(status))
                fail(file, "", "file does not exist");
            if (fs::is_directory(status))
                fail(file, "", "is a directory, not a YAML file");
            YAML::Node root;
            try
            {
                root = YAML::LoadFile(file);
            }
            catch (const YAML::ParserException &e)
            {
                fail(file, "",
                     "malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
            }
            catch (const YAML::BadFile &)
            {
                fail(file, "", "cannot open for reading");
            }
            catch (const YAML::Exception &e)
            {
                fail(file, "", std::string("malformed YAML: ") + e.what());
            }
            if (!root.IsMap())
                fail(file, "", "expected a YAML mapping of fields, got " + describe(root) + where(root));
            return root;
        }

        YAML::Node requireField(const std::string &file, const YAML::Node &parent, const std::string &key,
                                const std::string &field)
        {
            const YAML::Node node = parent[key];
            if (!node.IsDefined())
                fail(file, field, "missing (required field)");
            return node;
        }

        double readNumber(const std::string &file, const std::string &field, const YAML::Node &node)
        {
            if (!node.IsScalar())
                fail(file, field, "expected a number, got " + describe(node) + where(node));
            try
            {
                return node.as<double>();
            }
            catch (const YAML::Exception &)
            {
                fail(file, field, "expected a number, got '" + node.Scalar() + "'" + where(node));
            }
        }

        double readFiniteNumber(const std::string &file, const std::string &field, const std::string &label,
                                const YAML::Node &node)
        {
            const double v = readNumber(file, field, node);
            if (!std::isfinite(v))
                fail(file, field, label + " '" + node.Scalar() + "' is not a finite number" + where(node));
            return v;
        }

        long long readInteger(const std::string &file, const std::string &field, const YAML::Node &node)
        {
            if (!node.IsScalar())
                fail(file, field, "expected an integer, got " + describe(node) + where(node));
            const std::string &text = node.Scalar();
            long long value = 0;
            const char *begin = text.data();
            const char *end = text.data() + text.size();
            if (begin != end && *begin == '+')
                ++begin;
            const auto result = std::from_chars(begin, end, value);
            if (begin == end || result.ec != std::errc() || result.ptr != end)
                fail(file, field, "expected an integer, got '" + text + "'" + where(node));
            return value;
        }

        std::string readString(const std::string &file, const std::string &field, const YAML::Node &node,
                               const std::string &what)
        {
            if (!node.IsScalar())
                fail(file, field, "expected " + what + ", got " + describe(node) + where(node));
            return node.Scalar();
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

        Placement readPlacement(const std::string &file, const YAML::Node &root)
        {
            Placement p;
            const YAML::Node image = requireField(file, root, "image", "image");
            p.image = readString(file, "image", image, "an image file name");
            if (p.image.empty())
                fail(file, "image", "empty file name" + where(image));

            const YAML::Node resolution = requireField(file, root, "resolution", "resolution");
            p.resolution = readNumber(file, "resolution", resolution);
            if (!(p.resolution > 0.0) || !std::isfinite(p.resolution))
                fail(file, "resolution",
                     "'" + resolution.Scalar() + "' is not a positive, finite cell size [m/cell]" + where(resolution));

            const YAML::Node origin = requireField(file, root, "origin", "origin");
            if (!origin.IsSequence())
                fail(file, "origin", "expected [x, y, yaw], got " + describe(origin) + where(origin));
            if (origin.size() != 3)
                fail(
                    file, "origin",
                    "expected [x, y, yaw] (3 numbers), got a list of " + std::to_string(origin.size()) + where(origin));
            p.originX = readFiniteNumber(file, "origin", "x", origin[0]);
            p.originY = readFiniteNumber(file, "origin", "y", origin[1]);
            p.originYaw = readFiniteNumber(file, "origin", "yaw", origin[2]);
            if (std::abs(p.originYaw) > 1e-12)
                fail(file, "origin",
                     "yaw '" + origin[2].Scalar() +
                         "' is not supported: only maps with origin yaw 0 can be loaded (rotate the image instead)" +
                         where(origin));

            return p;
        }

        /** Resolves the image against the YAML's folder and checks that it exists. */
        void resolveImage(const std::string &file, const YAML::Node &root, Placement &p)
        {
            p.imagePath = fs::path(p.image);
            if (p.imagePath.is_relative())
                p.imagePath = fs::path(file).parent_path() / p.imagePath;
            std::error_code ec;
            const auto status = fs::status(p.imagePath, ec);
            if (!fs::exists(status))
                fail(file, "image",
                     "'" + p.image + "' does not exist (looked for '" + p.imagePath.string() + "')" +
                         where(root["image"]));
            if (fs::is_directory(status))
                fail(file, "image", "'" + p.image + "' is a directory, not an image" + where(root["image"]));
        }

        double readThreshold(const std::string &file, const YAML::Node &root, const std::string &key)
        {
            const YAML::Node node = requireField(file, root, key, key);
            const double v = readNumber(file, key, node);
            if (!(v >= 0.0 && v <= 1.0))
                fail(file, key, "'" + node.Scalar() + "' is not in [0, 1]" + where(node));
            return v;
        }

        bool readNegate(const std::string &file, const YAML::Node &root)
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
            fail(file, "negate", "expected 0, 1, true or false, got " + describe(node) + where(node));
        }

        MapMode readMode(const std::string &file, const YAML::Node &root)
        {
            const YAML::Node node = root["mode"];
            if (!node.IsDefined())
                return MapMode::Trinary;
            const std::string s = readString(file, "mode", node, "trinary, scale or raw");
            if (s == "trinary")
                return MapMode::Trinary;
            if (s == "scale")
                return MapMode::Scale;
            if (s == "raw")
                return MapMode::Raw;
            fail(file, "mode", "unknown value '" + s + "' (expected trinary, scale or raw)" + where(node));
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
            return "image: " + detail::quoteYaml(image.filename().string()) + "\nresolution: " + formatDouble(g.resolution) +
                   "\norigin: [" + formatDouble(g.origin.x()) + ", " + formatDouble(g.origin.y()) + ", 0.0]\n";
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
        const YAML::Node root = loadYamlMapping(yamlPath);
        MapFile map;
        MapMetadata &meta = map.meta;
        // Every field is checked before the image is looked at, so a wrong field is reported as such.
        Placement placement = readPlacement(yamlPath, root);
        meta.occupiedThresh = readThreshold(yamlPath, root, "occupied_thresh");
        meta.freeThresh = readThreshold(yamlPath, root, "free_thresh");
        if (!(meta.freeThresh < meta.occupiedThresh))
            fail(yamlPath, "free_thresh",
                 "'" + root["free_thresh"].Scalar() + "' must be smaller than occupied_thresh '" +
                     root["occupied_thresh"].Scalar() + "'" + where(root["free_thresh"]));
        meta.negate = readNegate(yamlPath, root);
        meta.mode = readMode(yamlPath, root);
        resolveImage(yamlPath, root, placement);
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
        const YAML::Node root = loadYamlMapping(yamlPath);
        Placement placement = readPlacement(yamlPath, root);
        const YAML::Node regions = requireField(yamlPath, root, "regions", "regions");
        if (!regions.IsSequence())
            fail(yamlPath, "regions", "expected a list of {id, name, type}, got " + describe(regions) + where(regions));

        LabelMap labels;
        std::map<long long, std::size_t> seen;
        for (std::size_t i = 0; i < regions.size(); ++i)
        {
            const YAML::Node entry = regions[i];
            const std::string prefix = "regions[" + std::to_string(i) + "]";
            if (!entry.IsMap())
                fail(yamlPath, prefix, "expected a mapping {id, name, type}, got " + describe(entry) + where(entry));
            const long long id =
                readInteger(yamlPath, prefix + ".id", requireField(yamlPath, entry, "id", prefix + ".id"));
            if (id < 1 || id > magic::maxRegionId)
                fail(yamlPath, prefix + ".id",
                     std::to_string(id) + " is not in [1, " + std::to_string(magic::maxRegionId) +
                         "] (0 means no region)" + where(entry));
            const auto previous = seen.find(id);
            if (previous != seen.end())
                fail(yamlPath, prefix + ".id",
                     "duplicate id " + std::to_string(id) + " (also regions[" + std::to_string(previous->second) +
                         "])" + where(entry));
            seen.emplace(id, i);

            RegionInfo region;
            region.id = static_cast<int>(id);
            const YAML::Node name = entry["name"];
            if (name.IsDefined() && !name.IsNull())
                region.name = readString(yamlPath, prefix + ".name", name, "a name");
            const YAML::Node typeNode = requireField(yamlPath, entry, "type", prefix + ".type");
            const std::string typeText = readString(yamlPath, prefix + ".type", typeNode, "room or connection");
            const auto type = placeTypeFromString(typeText);
            if (!type)
                fail(yamlPath, prefix + ".type",
                     "unknown type '" + typeText + "' (expected room or connection)" + where(typeNode));
            region.type = *type;
            labels.regions.push_back(region);
        }

        resolveImage(yamlPath, root, placement);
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

    std::string detail::quoteYaml(const std::string &s)
    {
        std::string out = "\"";
        for (const char c : s)
        {
            const auto u = static_cast<unsigned char>(c);
            if (c == '"' || c == '\\')
            {
                out += '\\';
                out += c;
            }
            else if (u < 0x20 || u == 0x7f)
            {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(u));
                out += buf;
            }
            else
                out += c;
        }
        return out + "\"";
    }
}  // namespace srm
