/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap: the text file format (save(), load()).

#include "srm/RoadMap.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <string_view>
#include <system_error>

#include "srm/Image.h"

#include "RoadMapGraph.h"

namespace srm
{
    namespace magic
    {
        /** \brief Relative tolerance of a stored edge length against the vertex distance in load(). */
        constexpr double LOAD_LENGTH_TOLERANCE = 1e-9;
        /** \brief Version of the text format written by save(). */
        constexpr int FILE_VERSION = 1;
        /** \brief First token of the file format's header line. */
        constexpr const char *FILE_MAGIC = "srm-roadmap";
    }  // namespace magic

    namespace
    {
        const char *labelName(PlaceType t)
        {
            return t == PlaceType::Connection ? "connection" : "room";
        }

        const char *validityName(EdgeValidity v)
        {
            switch (v)
            {
                case EdgeValidity::Valid:
                    return "valid";
                case EdgeValidity::Invalid:
                    return "invalid";
                case EdgeValidity::Unchecked:
                    break;
            }
            return "unchecked";
        }

        /** \brief Reader of the line-based road-map file: lines with their numbers, comments and blank lines
            skipped, and the number parsers that report errors as FileError. */
        class LineReader
        {
        public:
            LineReader(const std::string &file, std::string content) : file_(file), content_(std::move(content))
            {
            }

            /** \brief Next non-blank, non-comment line split into tokens; false at the end of the file. */
            bool next(std::vector<std::string_view> &tokens)
            {
                while (pos_ < content_.size())
                {
                    std::size_t end = content_.find('\n', pos_);
                    if (end == std::string::npos)
                        end = content_.size();
                    std::string_view line(content_.data() + pos_, end - pos_);
                    pos_ = end + 1;
                    ++lineNumber_;
                    tokens.clear();
                    std::size_t i = 0;
                    while (i < line.size())
                    {
                        while (i < line.size() && isSpace(line[i]))
                            ++i;
                        std::size_t j = i;
                        while (j < line.size() && !isSpace(line[j]))
                            ++j;
                        if (j > i)
                            tokens.push_back(line.substr(i, j - i));
                        i = j;
                    }
                    if (tokens.empty() || tokens.front().front() == '#')
                        continue;
                    return true;
                }
                return false;
            }

            std::size_t lineNumber() const
            {
                return lineNumber_;
            }

            [[noreturn]] void fail(const std::string &field, const std::string &what) const
            {
                throw FileError(file_, field, "line " + std::to_string(lineNumber_) + ": " + what);
            }

            [[noreturn]] void failAtEnd(const std::string &field, const std::string &what) const
            {
                throw FileError(file_, field, "line " + std::to_string(lineNumber_) + " (end of file): " + what);
            }

            std::size_t parseSize(std::string_view token, const std::string &field) const
            {
                unsigned long long v = 0;
                const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
                if (r.ec != std::errc() || r.ptr != token.data() + token.size() ||
                    v > std::numeric_limits<std::size_t>::max())
                    fail(field, "expected a non-negative integer, got '" + std::string(token) + "'");
                return static_cast<std::size_t>(v);
            }

            int parseInt(std::string_view token, const std::string &field) const
            {
                int v = 0;
                const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
                if (r.ec != std::errc() || r.ptr != token.data() + token.size())
                    fail(field, "expected an integer, got '" + std::string(token) + "'");
                return v;
            }

            double parseFinite(std::string_view token, const std::string &field) const
            {
                double v = 0.0;
                const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
                if (r.ec != std::errc() || r.ptr != token.data() + token.size() || !std::isfinite(v))
                    fail(field, "expected a finite number, got '" + std::string(token) + "'");
                return v;
            }

            /** \brief Check the token count of a line. */
            void expectTokens(const std::vector<std::string_view> &tokens, std::size_t n,
                              const std::string &field) const
            {
                if (tokens.size() != n)
                {
                    std::string line;
                    for (const auto &t : tokens)
                        line += (line.empty() ? "" : " ") + std::string(t);
                    fail(field, "expected " + std::to_string(n) + " values, got " + std::to_string(tokens.size()) +
                                    ": '" + line + "'");
                }
            }

        private:
            static bool isSpace(char c)
            {
                return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
            }

            std::string file_;
            std::string content_;
            std::size_t pos_{0};
            std::size_t lineNumber_{0};
        };
    }  // namespace

    void RoadMap::save(const std::string &path) const
    {
        const Impl &m = impl();
        std::ostringstream out;
        out.imbue(std::locale::classic());
        out << std::setprecision(17);
        out << magic::FILE_MAGIC << ' ' << magic::FILE_VERSION << '\n';
        out << "# id x y label roomId informationGain open\n";
        out << "vertices " << m.size() << '\n';
        for (std::size_t v = 0; v < m.size(); ++v)
        {
            const RoadMapVertex &a = m.graph[v];
            out << v << ' ' << a.position.x() << ' ' << a.position.y() << ' ' << labelName(a.label) << ' ' << a.roomId
                << ' ' << a.informationGain << ' ' << (a.open ? 1 : 0) << '\n';
        }
        const auto all = edges();
        out << "# u v length cost validity\n";
        out << "edges " << all.size() << '\n';
        for (const auto &[u, v] : all)
        {
            const RoadMapEdge &a = *m.findEdge(u, v);
            out << u << ' ' << v << ' ' << a.length << ' ' << a.cost << ' ' << validityName(a.validity) << '\n';
        }
        writeFileAtomically(path, out.str());
    }

    RoadMap RoadMap::load(const std::string &path)
    {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            throw FileError(path, "", std::string("cannot open for reading: ") + std::strerror(errno));
        std::ostringstream buffer;
        buffer << in.rdbuf();
        if (in.bad())
            throw FileError(path, "", "read error");
        LineReader reader(path, buffer.str());
        std::vector<std::string_view> t;

        if (!reader.next(t))
            reader.failAtEnd("header", std::string("empty file, expected '") + magic::FILE_MAGIC + " " +
                                           std::to_string(magic::FILE_VERSION) + "'");
        if (t.size() != 2 || t[0] != magic::FILE_MAGIC)
            reader.fail("header", std::string("expected '") + magic::FILE_MAGIC + " " +
                                      std::to_string(magic::FILE_VERSION) + "', got '" + std::string(t[0]) +
                                      (t.size() > 1 ? " ..." : "") + "'");
        const int version = reader.parseInt(t[1], "version");
        if (version != magic::FILE_VERSION)
            reader.fail("version", "unsupported version '" + std::string(t[1]) + "' (this reader knows " +
                                       std::to_string(magic::FILE_VERSION) + ")");

        if (!reader.next(t))
            reader.failAtEnd("vertices", "expected 'vertices <count>'");
        if (t[0] != "vertices")
            reader.fail("vertices", "expected 'vertices <count>', got '" + std::string(t[0]) + "'");
        reader.expectTokens(t, 2, "vertices");
        const std::size_t n = reader.parseSize(t[1], "vertices");

        RoadMap map;
        Impl &m = map.impl();
        for (std::size_t i = 0; i < n; ++i)
        {
            if (!reader.next(t))
                reader.failAtEnd("vertex",
                                 "file ends after " + std::to_string(i) + " of " + std::to_string(n) + " vertices");
            reader.expectTokens(t, 7, "vertex");
            const std::size_t id = reader.parseSize(t[0], "id");
            if (id != i)
                reader.fail("id", "expected vertex id " + std::to_string(i) + ", got '" + std::string(t[0]) + "'");
            const Position p(reader.parseFinite(t[1], "x"), reader.parseFinite(t[2], "y"));
            PlaceType label = PlaceType::Room;
            if (t[3] == "connection")
                label = PlaceType::Connection;
            else if (t[3] != "room")
                reader.fail("label", "expected 'room' or 'connection', got '" + std::string(t[3]) + "'");
            const int roomId = reader.parseInt(t[4], "roomId");
            const double gain = reader.parseFinite(t[5], "informationGain");
            if (t[6] != "0" && t[6] != "1")
                reader.fail("open", "expected 0 or 1, got '" + std::string(t[6]) + "'");
            const std::size_t v = m.addVertex(p);
            RoadMapVertex &a = m.graph[v];
            a.label = label;
            a.roomId = roomId;
            a.informationGain = gain;
            a.open = t[6] == "1";
        }

        if (!reader.next(t))
            reader.failAtEnd("edges", "expected 'edges <count>'");
        if (t[0] != "edges")
            reader.fail("edges", "expected 'edges <count>', got '" + std::string(t[0]) + "'");
        reader.expectTokens(t, 2, "edges");
        const std::size_t edgeCount = reader.parseSize(t[1], "edges");
        for (std::size_t i = 0; i < edgeCount; ++i)
        {
            if (!reader.next(t))
                reader.failAtEnd(
                    "edge", "file ends after " + std::to_string(i) + " of " + std::to_string(edgeCount) + " edges");
            reader.expectTokens(t, 5, "edge");
            const std::size_t u = reader.parseSize(t[0], "u");
            const std::size_t v = reader.parseSize(t[1], "v");
            if (u >= n)
                reader.fail("u",
                            "vertex '" + std::string(t[0]) + "' does not exist (" + std::to_string(n) + " vertices)");
            if (v >= n)
                reader.fail("v",
                            "vertex '" + std::string(t[1]) + "' does not exist (" + std::to_string(n) + " vertices)");
            if (u == v)
                reader.fail("v", "self-loop at vertex '" + std::string(t[0]) + "'");
            if (m.findEdge(u, v))
                reader.fail("edge", "duplicate edge " + std::to_string(u) + "-" + std::to_string(v));
            const double length = reader.parseFinite(t[2], "length");
            const double expected = (m.position(u) - m.position(v)).norm();
            if (std::abs(length - expected) > magic::LOAD_LENGTH_TOLERANCE * std::max(1.0, expected))
                reader.fail("length", "'" + std::string(t[2]) + "' is not the distance of its vertices (" +
                                          numberString(expected) + ")");
            const double cost = reader.parseFinite(t[3], "cost");
            if (cost < 0.0)
                reader.fail("cost", "must be >= 0, got '" + std::string(t[3]) + "'");
            EdgeValidity validity = EdgeValidity::Unchecked;
            if (t[4] == "valid")
                validity = EdgeValidity::Valid;
            else if (t[4] == "invalid")
                validity = EdgeValidity::Invalid;
            else if (t[4] != "unchecked")
                reader.fail("validity", "expected 'unchecked', 'valid' or 'invalid', got '" + std::string(t[4]) + "'");
            m.addEdge(u, v, validity, cost);
        }
        if (reader.next(t))
            reader.fail("edges", "unexpected content after the last edge: '" + std::string(t[0]) + " ...'");
        m.journal.reset();  // a new history: the loaded map as a whole
        return map;
    }
}  // namespace srm
