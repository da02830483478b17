/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// parseMapSpec() and loadMapSpec(): a map spec YAML (outline, start, regions of rects, doors, obstacles) read with
// srm::detail::YamlReader, whose errors name the source, the field path and the value; then validateMapSpec() and the
// doors' sides.

#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/detail/Yaml.h"
#include "srm/evaluation/MapSpec.h"

#include "MapSpecGeometry.h"

namespace srm::evaluation
{
    using namespace mapspec;

    namespace
    {
        using srm::detail::YamlReader;

        /** \brief An integer that fits an int. */
        int intValue(const YamlReader &yaml, const YAML::Node &node, const std::string &field)
        {
            const long long v = yaml.integer(node, field);
            if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
                yaml.fail(field, "integer '" + node.Scalar() + "' is out of range" + YamlReader::where(node));
            return static_cast<int>(v);
        }

        /** \brief A sequence of \a minCount to \a maxCount finite numbers. */
        std::vector<double> numbers(const YamlReader &yaml, const YAML::Node &node, const std::string &field,
                                    std::size_t minCount, std::size_t maxCount)
        {
            const std::string expected =
                minCount == maxCount ? std::to_string(minCount) + " numbers"
                                     : std::to_string(minCount) + " or " + std::to_string(maxCount) + " numbers";
            yaml.requireSequence(node, field, "a sequence of " + expected);
            if (node.size() < minCount || node.size() > maxCount)
                yaml.fail(field,
                          "expected " + expected + ", got " + std::to_string(node.size()) + YamlReader::where(node));
            std::vector<double> values;
            for (std::size_t i = 0; i < node.size(); ++i)
                values.push_back(yaml.finiteNumber(node[i], field + "[" + std::to_string(i) + "]"));
            return values;
        }

        /** \brief [x0, y0, x1, y1] with x1 > x0 and y1 > y0. */
        Rect rect(const YamlReader &yaml, const YAML::Node &node, const std::string &field)
        {
            const std::vector<double> v = numbers(yaml, node, field, 4, 4);
            Rect r{v[0], v[1], v[2], v[3]};
            if (r.x1 <= r.x0 + magic::EPS || r.y1 <= r.y0 + magic::EPS)
                yaml.fail(field, "rect " + rectString(r) +
                                     " is empty: expected [x0, y0, x1, y1] with x1 > x0 and y1 > y0" +
                                     YamlReader::where(node));
            return r;
        }

        RegionKind parseKind(const YamlReader &yaml, const YAML::Node &node, const std::string &field)
        {
            const std::string s = yaml.string(node, field);
            if (s == "room")
                return RegionKind::Room;
            if (s == "corridor" || s == "connection")
                return RegionKind::Corridor;
            if (s == "hall")
                return RegionKind::Hall;
            yaml.fail(field, "unknown type '" + s + "' (expected room, corridor, connection or hall)" +
                                 YamlReader::where(node));
        }
    }  // namespace

    MapSpec parseMapSpec(const std::string &yamlText, const std::string &sourceName, const MapSpecRules &rules)
    {
        const YamlReader yaml(sourceName);
        const YAML::Node root = yaml.parse(yamlText);
        yaml.requireMapping(root, "", "a mapping at the top level");
        yaml.checkKeys(root, "", {"name", "description", "outline", "start", "regions", "doors", "obstacles"});

        MapSpec spec;
        spec.source = sourceName;
        spec.name = yaml.string(yaml.required(root, "name", "name"), "name");
        if (const YAML::Node d = root["description"]; YamlReader::given(d))
            spec.description = yaml.string(d, "description");
        spec.outline = rect(yaml, yaml.required(root, "outline", "outline"), "outline");
        const std::vector<double> start = numbers(yaml, yaml.required(root, "start", "start"), "start", 2, 3);
        spec.start = Pose2D{start[0], start[1], start.size() > 2 ? start[2] : 0.0};

        const YAML::Node regions = yaml.required(root, "regions", "regions");
        yaml.requireSequence(regions, "regions", "a sequence of regions");
        for (std::size_t i = 0; i < regions.size(); ++i)
        {
            const std::string field = regionsField(i);
            const YAML::Node node = regions[i];
            yaml.requireMapping(node, field);
            yaml.checkKeys(node, field, {"id", "name", "type", "rects"});
            RegionSpec region;
            region.id = intValue(yaml, yaml.required(node, "id", field + ".id"), field + ".id");
            region.name = yaml.string(yaml.required(node, "name", field + ".name"), field + ".name");
            region.kind = parseKind(yaml, yaml.required(node, "type", field + ".type"), field + ".type");
            const YAML::Node rects = yaml.required(node, "rects", field + ".rects");
            yaml.requireSequence(rects, field + ".rects", "a sequence of rects");
            for (std::size_t j = 0; j < rects.size(); ++j)
                region.rects.push_back(rect(yaml, rects[j], rectField(i, j)));
            spec.regions.push_back(std::move(region));
        }

        if (const YAML::Node doors = root["doors"]; YamlReader::given(doors))
        {
            yaml.requireSequence(doors, "doors", "a sequence of doors");
            for (std::size_t i = 0; i < doors.size(); ++i)
            {
                const std::string field = doorField(i);
                const YAML::Node node = doors[i];
                yaml.requireMapping(node, field);
                yaml.checkKeys(node, field, {"rect", "region"});
                DoorSpec door;
                door.rect = rect(yaml, yaml.required(node, "rect", field + ".rect"), field + ".rect");
                if (const YAML::Node r = node["region"]; YamlReader::given(r))
                    door.region = intValue(yaml, r, field + ".region");
                spec.doors.push_back(door);
            }
        }

        if (const YAML::Node obstacles = root["obstacles"]; YamlReader::given(obstacles))
        {
            yaml.requireSequence(obstacles, "obstacles", "a sequence of rects");
            for (std::size_t i = 0; i < obstacles.size(); ++i)
                spec.obstacles.push_back(rect(yaml, obstacles[i], "obstacles[" + std::to_string(i) + "]"));
        }

        validateMapSpec(spec, rules);
        for (auto &door : spec.doors)
        {
            const DoorAnalysis a = analyseDoor(spec, door.rect);
            door.connects = a.connects;
            door.width = a.width;
            if (door.region == 0)
                door.region = defaultDoorRegion(spec, a.connects);
        }
        return spec;
    }

    MapSpec loadMapSpec(const std::string &path, const MapSpecRules &rules)
    {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            throw FileError(path, "", "cannot open the file");
        std::ostringstream text;
        text << in.rdbuf();
        if (in.bad())
            throw FileError(path, "", "cannot read the file");
        return parseMapSpec(text.str(), path, rules);
    }
}  // namespace srm::evaluation
