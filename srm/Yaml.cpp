/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/detail/Yaml.h"
#include "srm/detail/YamlText.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>

#include "srm/Exceptions.h"

namespace srm
{
    namespace detail
    {
        namespace
        {
            std::string malformed(const YAML::Mark &mark, const std::string &msg)
            {
                return "malformed YAML at line " + std::to_string(mark.line + 1) + ", column " +
                       std::to_string(mark.column + 1) + ": " + msg;
            }
        }  // namespace

        YamlReader::YamlReader(std::string file) : file_(std::move(file))
        {
        }

        void YamlReader::fail(const std::string &field, const std::string &what) const
        {
            throw FileError(file_, field, what);
        }

        std::string YamlReader::where(const YAML::Node &node)
        {
            const YAML::Mark mark = node.Mark();
            return mark.is_null() ? std::string() : " (line " + std::to_string(mark.line + 1) + ")";
        }

        std::string YamlReader::describe(const YAML::Node &node)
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

        YAML::Node YamlReader::load() const
        {
            namespace fs = std::filesystem;
            std::error_code ec;
            const auto status = fs::status(file_, ec);
            if (!fs::exists(status))
                fail("", "file does not exist");
            if (fs::is_directory(status))
                fail("", "is a directory, not a YAML file");
            try
            {
                return YAML::LoadFile(file_);
            }
            catch (const YAML::ParserException &e)
            {
                fail("", malformed(e.mark, e.msg));
            }
            catch (const YAML::BadFile &)
            {
                fail("", "cannot open for reading");
            }
            catch (const YAML::Exception &e)
            {
                fail("", std::string("malformed YAML: ") + e.what());
            }
        }

        YAML::Node YamlReader::parse(const std::string &text) const
        {
            try
            {
                return YAML::Load(text);
            }
            catch (const YAML::ParserException &e)
            {
                fail("", malformed(e.mark, e.msg));
            }
            catch (const YAML::Exception &e)
            {
                fail("", std::string("malformed YAML: ") + e.what());
            }
        }

        void YamlReader::requireMapping(const YAML::Node &node, const std::string &field, const std::string &what) const
        {
            if (!node.IsMap())
                fail(field, "expected " + what + ", got " + describe(node) + where(node));
        }

        void YamlReader::requireSequence(const YAML::Node &node, const std::string &field,
                                         const std::string &what) const
        {
            if (!node.IsSequence())
                fail(field, "expected " + what + ", got " + describe(node) + where(node));
        }

        void YamlReader::checkKeys(const YAML::Node &node, const std::string &field,
                                   const std::set<std::string> &allowed) const
        {
            for (auto it = node.begin(); it != node.end(); ++it)
            {
                const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
                if (allowed.count(key) == 0)
                {
                    std::string list;
                    for (const auto &a : allowed)
                        list += (list.empty() ? "" : ", ") + a;
                    fail(field.empty() ? key : field + "." + key,
                         "unknown field (expected one of " + list + ")" + where(it->first));
                }
            }
        }

        YAML::Node YamlReader::required(const YAML::Node &parent, const std::string &key,
                                        const std::string &field) const
        {
            const YAML::Node node = parent[key];
            if (!node.IsDefined())
                fail(field, "missing (required field)");
            return node;
        }

        double YamlReader::number(const YAML::Node &node, const std::string &field) const
        {
            if (!node.IsScalar())
                fail(field, "expected a number, got " + describe(node) + where(node));
            try
            {
                return node.as<double>();
            }
            catch (const YAML::Exception &)
            {
                fail(field, "expected a number, got '" + node.Scalar() + "'" + where(node));
            }
        }

        double YamlReader::finiteNumber(const YAML::Node &node, const std::string &field,
                                        const std::string &label) const
        {
            const double v = number(node, field);
            if (!std::isfinite(v))
                fail(field, (label.empty() ? std::string() : label + " ") + "'" + node.Scalar() +
                                "' is not a finite number" + where(node));
            return v;
        }

        long long YamlReader::integer(const YAML::Node &node, const std::string &field) const
        {
            if (!node.IsScalar())
                fail(field, "expected an integer, got " + describe(node) + where(node));
            const std::string &text = node.Scalar();
            long long value = 0;
            const char *begin = text.data();
            const char *end = text.data() + text.size();
            if (begin != end && *begin == '+' && (end - begin < 2 || begin[1] != '-'))
                ++begin;
            const auto result = std::from_chars(begin, end, value);
            if (begin == end || result.ec != std::errc() || result.ptr != end)
                fail(field, "expected an integer, got '" + text + "'" + where(node));
            return value;
        }

        std::string YamlReader::string(const YAML::Node &node, const std::string &field, const std::string &what) const
        {
            if (!node.IsScalar())
                fail(field, "expected " + what + ", got " + describe(node) + where(node));
            return node.Scalar();
        }

        std::string quoteYaml(const std::string &s)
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
    }  // namespace detail
}  // namespace srm
