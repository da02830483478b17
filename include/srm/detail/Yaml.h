/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_DETAIL_YAML_H
#define SRM_DETAIL_YAML_H

// Private to the toolkit's own sources (srm_core and srm_evaluation, which link yaml-cpp): no public header includes
// this one, so that yaml-cpp stays out of the toolkit's interfaces.

#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

namespace srm
{
    namespace detail
    {
        /** \brief Reads the typed fields of one YAML file (map YAMLs, label layers, snapshots, map specs). Every error
            is a FileError naming the file, the field (a path such as "regions[2].id") and the offending value, with
            its line when yaml-cpp knows it. */
        class YamlReader
        {
        public:
            /** \brief Reader of the YAML of \a file (a path, or a name for text that comes from elsewhere). */
            explicit YamlReader(std::string file);

            /** \brief The file the errors name. */
            const std::string &file() const
            {
                return file_;
            }

            /** \brief Throw FileError(file(), \a field, \a what). */
            [[noreturn]] void fail(const std::string &field, const std::string &what) const;

            /** \brief " (line N)" for a node read from a file or text, empty when yaml-cpp knows no position. */
            static std::string where(const YAML::Node &node);

            /** \brief The value of \a node as a user recognises it in the file: "'text'", "a list", "a mapping" or
                "no value". */
            static std::string describe(const YAML::Node &node);

            /** \brief The document in file(): "file does not exist", "is a directory, not a YAML file", "cannot open
                for reading", "malformed YAML at line L, column C: ...". */
            YAML::Node load() const;

            /** \brief The document in \a text (file() names its source): "malformed YAML at line L, column C: ...". */
            YAML::Node parse(const std::string &text) const;

            /** \brief Unless \a node is a mapping: fail(\a field, "expected <what>, got <value> (line N)"). */
            void requireMapping(const YAML::Node &node, const std::string &field,
                                const std::string &what = "a mapping") const;

            /** \brief Unless \a node is a sequence: fail(\a field, "expected <what>, got <value> (line N)"). */
            void requireSequence(const YAML::Node &node, const std::string &field, const std::string &what) const;

            /** \brief Every key of the mapping \a node is one of \a allowed; otherwise fail("<field>.<key>", "unknown
                field (expected one of ...)"). */
            void checkKeys(const YAML::Node &node, const std::string &field,
                           const std::set<std::string> &allowed) const;

            /** \brief \a parent[\a key]; fail(\a field, "missing (required field)") when the key is absent. A key
                without a value is present: the typed reads below then report "no value" with its line. */
            YAML::Node required(const YAML::Node &parent, const std::string &key, const std::string &field) const;

            /** \brief True when an optional field is given: present and not null. */
            static bool given(const YAML::Node &node)
            {
                return node.IsDefined() && !node.IsNull();
            }

            /** \brief A number as yaml-cpp reads it (".inf" and ".nan" included): "expected a number, got ...". */
            double number(const YAML::Node &node, const std::string &field) const;

            /** \brief A finite number: as number(), and "[<label> ]'<text>' is not a finite number". */
            double finiteNumber(const YAML::Node &node, const std::string &field, const std::string &label = "") const;

            /** \brief A decimal integer (an optional sign, then digits only; "0x10", "1e3" and "2.0" are not):
                "expected an integer, got ...". */
            long long integer(const YAML::Node &node, const std::string &field) const;

            /** \brief A scalar's text: "expected <what>, got ..." for a list, a mapping or no value. */
            std::string string(const YAML::Node &node, const std::string &field,
                               const std::string &what = "a string") const;

        private:
            std::string file_;
        };
    }  // namespace detail
}  // namespace srm

#endif
