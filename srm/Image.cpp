/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/Image.h"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "srm/Exceptions.h"

namespace srm
{
    namespace
    {
        namespace magic
        {
            /// Largest accepted image side [pixels]; guards allocations against absurd headers.
            constexpr int maxImageSide = 1 << 16;
            /// Largest accepted number of pixels.
            constexpr std::size_t maxPixelCount = std::size_t{1} << 28;
        }  // namespace magic

        constexpr unsigned char pngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

        [[noreturn]] void fail(const std::string &path, const std::string &field, const std::string &what)
        {
            throw FileError(path, field, what);
        }

        /** Printable form of the first bytes of a file, for "unknown magic" messages. */
        std::string describeMagic(const std::string &bytes)
        {
            std::string out;
            const std::size_t n = std::min<std::size_t>(bytes.size(), 4);
            for (std::size_t i = 0; i < n; ++i)
            {
                const auto c = static_cast<unsigned char>(bytes[i]);
                if (c >= 0x20 && c < 0x7f && c != '\\' && c != '\'')
                    out += static_cast<char>(c);
                else
                {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(c));
                    out += buf;
                }
            }
            return out;
        }

        std::string readWholeFile(const std::string &path)
        {
            std::error_code ec;
            const auto status = std::filesystem::status(path, ec);
            if (!std::filesystem::exists(status))
                fail(path, "", "file does not exist");
            if (std::filesystem::is_directory(status))
                fail(path, "", "is a directory, not a file");
            std::ifstream in(path, std::ios::binary);
            if (!in)
                fail(path, "", std::string("cannot open for reading: ") + std::strerror(errno));
            std::ostringstream buffer;
            buffer << in.rdbuf();
            if (in.bad())
                fail(path, "", "read error");
            return buffer.str();
        }

        void checkDimensions(const std::string &path, long long width, long long height)
        {
            if (width <= 0 || width > magic::maxImageSide)
                fail(path, "width",
                     std::to_string(width) + " is not in [1, " + std::to_string(magic::maxImageSide) + "]");
            if (height <= 0 || height > magic::maxImageSide)
                fail(path, "height",
                     std::to_string(height) + " is not in [1, " + std::to_string(magic::maxImageSide) + "]");
            if (static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > magic::maxPixelCount)
                fail(path, "width",
                     std::to_string(width) + " x " + std::to_string(height) + " pixels is more than supported (" +
                         std::to_string(magic::maxPixelCount) + ")");
        }

        // ---------------------------------------------------------------- PGM

        /** Samples of a PGM as written in the file (not rescaled), row 0 first. */
        struct PgmData
        {
            int width{0};
            int height{0};
            unsigned maxval{0};
            std::vector<std::uint16_t> samples;
        };

        bool isPgmSpace(char c)
        {
            return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
        }

        class PgmParser
        {
        public:
            PgmParser(const std::string &path, const std::string &bytes) : path_(path), bytes_(bytes)
            {
            }

            PgmData parse()
            {
                const bool binary = bytes_[1] == '5';
                pos_ = 2;
                if (pos_ >= bytes_.size() || !isPgmSpace(bytes_[pos_]))
                    fail(path_, "magic", "'" + describeMagic(bytes_) + "' is not followed by whitespace");
                PgmData pgm;
                const long long width = headerNumber("width");
                const long long height = headerNumber("height");
                const long long maxval = headerNumber("maxval");
                checkDimensions(path_, width, height);
                if (maxval < 1 || maxval > 65535)
                    fail(path_, "maxval", std::to_string(maxval) + " is not in [1, 65535]");
                pgm.width = static_cast<int>(width);
                pgm.height = static_cast<int>(height);
                pgm.maxval = static_cast<unsigned>(maxval);
                const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
                if (binary)
                    readBinary(pgm, count);
                else
                    readPlain(pgm, count);
                return pgm;
            }

        private:
            void skipSpaceAndComments()
            {
                while (pos_ < bytes_.size())
                {
                    if (isPgmSpace(bytes_[pos_]))
                        ++pos_;
                    else if (bytes_[pos_] == '#')
                    {
                        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r')
                            ++pos_;
                    }
                    else
                        break;
                }
            }

            /** A decimal number; returns -1 at end of file, -2 when the next character is not a digit. */
            long long number()
            {
                skipSpaceAndComments();
                if (pos_ >= bytes_.size())
                    return -1;
                if (bytes_[pos_] < '0' || bytes_[pos_] > '9')
                    return -2;
                long long value = 0;
                while (pos_ < bytes_.size() && bytes_[pos_] >= '0' && bytes_[pos_] <= '9')
                {
                    value = value * 10 + (bytes_[pos_] - '0');
                    if (value > (1LL << 40))
                        value = 1LL << 40;  // saturate: reported as "too large" by the caller's range check
                    ++pos_;
                }
                return value;
            }

            long long headerNumber(const std::string &name)
            {
                const long long value = number();
                if (value == -1)
                    fail(path_, "header", "truncated header: the file ends before " + name);
                if (value == -2)
                    fail(path_, name,
                         "expected a decimal number, found '" + describeMagic(bytes_.substr(pos_, 1)) + "'");
                return value;
            }

            void readBinary(PgmData &pgm, std::size_t count)
            {
                // Exactly one whitespace character separates maxval from the raster.
                if (pos_ >= bytes_.size())
                    fail(path_, "data", "no pixel data after the header (truncated file)");
                if (!isPgmSpace(bytes_[pos_]))
                    fail(path_, "maxval", "not followed by whitespace");
                ++pos_;
                const std::size_t bytesPerSample = pgm.maxval < 256 ? 1 : 2;
                const std::size_t needed = count * bytesPerSample;
                const std::size_t available = bytes_.size() - pos_;
                if (available < needed)
                    fail(path_, "data",
                         "header announces " + std::to_string(pgm.width) + " x " + std::to_string(pgm.height) +
                             " pixels (" + std::to_string(needed) + " bytes) but only " + std::to_string(available) +
                             " bytes of pixel data follow (truncated file or wrong size in the header)");
                pgm.samples.resize(count);
                const auto *data = reinterpret_cast<const unsigned char *>(bytes_.data() + pos_);
                for (std::size_t i = 0; i < count; ++i)
                {
                    const unsigned v = bytesPerSample == 1 ? data[i] : (unsigned{data[2 * i]} << 8) | data[2 * i + 1];
                    if (v > pgm.maxval)
                        badSample(pgm, i, v);
                    pgm.samples[i] = static_cast<std::uint16_t>(v);
                }
            }

            void readPlain(PgmData &pgm, std::size_t count)
            {
                pgm.samples.reserve(count);
                for (std::size_t i = 0; i < count; ++i)
                {
                    const long long v = number();
                    if (v == -1)
                        fail(path_, "data",
                             "header announces " + std::to_string(pgm.width) + " x " + std::to_string(pgm.height) +
                                 " = " + std::to_string(count) + " samples but the file ends after " +
                                 std::to_string(i) + " (truncated file or wrong size in the header)");
                    if (v == -2)
                        fail(path_, "data",
                             "sample " + std::to_string(i) + " is not a decimal number: '" +
                                 describeMagic(bytes_.substr(pos_, 1)) + "'");
                    if (v > static_cast<long long>(pgm.maxval))
                        badSample(pgm, i, static_cast<unsigned>(std::min<long long>(v, 1LL << 30)));
                    pgm.samples.push_back(static_cast<std::uint16_t>(v));
                }
            }

            [[noreturn]] void badSample(const PgmData &pgm, std::size_t i, unsigned v) const
            {
                const auto w = static_cast<std::size_t>(pgm.width);
                fail(path_, "data",
                     "sample value " + std::to_string(v) + " at column " + std::to_string(i % w) + ", row " +
                         std::to_string(i / w) + " exceeds maxval " + std::to_string(pgm.maxval));
            }

            const std::string &path_;
            const std::string &bytes_;
            std::size_t pos_{0};
        };

        bool isPgm(const std::string &bytes)
        {
            return bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2');
        }

        bool isPng(const std::string &bytes)
        {
            return bytes.size() >= sizeof pngSignature &&
                   std::memcmp(bytes.data(), pngSignature, sizeof pngSignature) == 0;
        }

        [[noreturn]] void failMagic(const std::string &path, const std::string &bytes, const std::string &expected)
        {
            if (bytes.empty())
                fail(path, "magic", "the file is empty");
            if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
                fail(path, "magic",
                     "'" + describeMagic(bytes.substr(0, 2)) + "' is a Netpbm type that is not supported (expected " +
                         expected + ")");
            fail(path, "magic",
                 "unknown image format, file starts with '" + describeMagic(bytes) + "' (expected " + expected + ")");
        }

        // ---------------------------------------------------------------- PNG (libpng, setjmp error handling)
        //
        // libpng reports errors by longjmp. The functions that call setjmp create no C++ object after it: the
        // state lives in the caller-owned PngReadState / PngWriteState, whose destructors release libpng's structs.

        struct PngErrorSink
        {
            char message[256]{};
        };

        void pngOnError(png_structp png, png_const_charp message)
        {
            auto *sink = static_cast<PngErrorSink *>(png_get_error_ptr(png));
            std::snprintf(sink->message, sizeof sink->message, "%s", message != nullptr ? message : "libpng error");
            png_longjmp(png, 1);
        }

        void pngOnWarning(png_structp /*png*/, png_const_charp /*message*/)
        {
        }

        struct PngReadState
        {
            const std::string *bytes{nullptr};
            std::size_t pos{0};
            PngErrorSink sink;
            png_structp png{nullptr};
            png_infop info{nullptr};

            ~PngReadState()
            {
                if (png != nullptr)
                    png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
            }
        };

        void pngReadFromMemory(png_structp png, png_bytep out, png_size_t length)
        {
            auto *state = static_cast<PngReadState *>(png_get_io_ptr(png));
            if (state->bytes->size() - state->pos < length)
                png_error(png, "unexpected end of file (truncated PNG)");
            std::memcpy(out, state->bytes->data() + state->pos, length);
            state->pos += length;
        }

        /** Reads the header and sets up the transformations; false with state.sink.message on error. */
        bool pngReadHeader(PngReadState &state, png_uint_32 &width, png_uint_32 &height, int &channels,
                           png_size_t &rowBytes)
        {
            state.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state.sink, pngOnError, pngOnWarning);
            if (state.png == nullptr)
            {
                std::snprintf(state.sink.message, sizeof state.sink.message, "cannot create the PNG reader");
                return false;
            }
            state.info = png_create_info_struct(state.png);
            if (state.info == nullptr)
            {
                std::snprintf(state.sink.message, sizeof state.sink.message, "cannot create the PNG reader");
                return false;
            }
            if (setjmp(png_jmpbuf(state.png)))
                return false;
            png_set_read_fn(state.png, &state, pngReadFromMemory);
            png_set_user_limits(state.png, static_cast<png_uint_32>(magic::maxImageSide),
                                static_cast<png_uint_32>(magic::maxImageSide));
            png_read_info(state.png, state.info);
            png_set_expand(state.png);
            png_set_strip_16(state.png);
            png_set_interlace_handling(state.png);
            png_read_update_info(state.png, state.info);
            width = png_get_image_width(state.png, state.info);
            height = png_get_image_height(state.png, state.info);
            channels = png_get_channels(state.png, state.info);
            rowBytes = png_get_rowbytes(state.png, state.info);
            return true;
        }

        bool pngReadRows(PngReadState &state, png_bytepp rows)
        {
            if (setjmp(png_jmpbuf(state.png)))
                return false;
            png_read_image(state.png, rows);
            png_read_end(state.png, nullptr);
            return true;
        }

        Image8 decodePng(const std::string &path, const std::string &bytes)
        {
            PngReadState state;
            state.bytes = &bytes;
            png_uint_32 width = 0;
            png_uint_32 height = 0;
            int channels = 0;
            png_size_t rowBytes = 0;
            if (!pngReadHeader(state, width, height, channels, rowBytes))
                fail(path, "png", std::string("corrupt PNG: ") + state.sink.message);
            checkDimensions(path, static_cast<long long>(width), static_cast<long long>(height));
            if (channels < 1 || channels > 4 ||
                rowBytes != static_cast<png_size_t>(width) * static_cast<png_size_t>(channels))
                fail(path, "png",
                     "unsupported PNG layout (" + std::to_string(channels) + " channels, " + std::to_string(rowBytes) +
                         " bytes per row)");
            Image8 image;
            image.width = static_cast<int>(width);
            image.height = static_cast<int>(height);
            image.channels = channels;
            image.pixels.resize(static_cast<std::size_t>(height) * rowBytes);
            std::vector<png_bytep> rows(height);
            for (png_uint_32 r = 0; r < height; ++r)
                rows[r] = image.pixels.data() + static_cast<std::size_t>(r) * rowBytes;
            if (!pngReadRows(state, rows.data()))
                fail(path, "png", std::string("corrupt PNG: ") + state.sink.message);
            return image;
        }

        struct PngWriteState
        {
            std::string *out{nullptr};
            PngErrorSink sink;
            png_structp png{nullptr};
            png_infop info{nullptr};

            ~PngWriteState()
            {
                if (png != nullptr)
                    png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
            }
        };

        void pngWriteToMemory(png_structp png, png_bytep data, png_size_t length)
        {
            auto *state = static_cast<PngWriteState *>(png_get_io_ptr(png));
            bool ok = true;
            try
            {
                state->out->append(reinterpret_cast<const char *>(data), length);
            }
            catch (...)
            {
                ok = false;
            }
            if (!ok)
                png_error(png, "out of memory");
        }

        void pngFlush(png_structp /*png*/)
        {
        }

        bool pngEncode(PngWriteState &state, png_uint_32 width, png_uint_32 height, int colorType, png_bytepp rows)
        {
            state.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state.sink, pngOnError, pngOnWarning);
            if (state.png == nullptr)
            {
                std::snprintf(state.sink.message, sizeof state.sink.message, "cannot create the PNG writer");
                return false;
            }
            state.info = png_create_info_struct(state.png);
            if (state.info == nullptr)
            {
                std::snprintf(state.sink.message, sizeof state.sink.message, "cannot create the PNG writer");
                return false;
            }
            if (setjmp(png_jmpbuf(state.png)))
                return false;
            png_set_write_fn(state.png, &state, pngWriteToMemory, pngFlush);
            png_set_IHDR(state.png, state.info, width, height, 8, colorType, PNG_INTERLACE_NONE,
                         PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
            png_write_info(state.png, state.info);
            png_write_image(state.png, rows);
            png_write_end(state.png, nullptr);
            return true;
        }

        void checkImage(const std::string &path, const Image8 &image)
        {
            if (image.width <= 0 || image.height <= 0)
                throw InvalidArgument("cannot write '" + path + "': image size " + std::to_string(image.width) + " x " +
                                      std::to_string(image.height) + " is not positive");
            const std::size_t expected = static_cast<std::size_t>(image.width) *
                                         static_cast<std::size_t>(image.height) *
                                         static_cast<std::size_t>(std::max(image.channels, 0));
            if (image.pixels.size() != expected)
                throw InvalidArgument("cannot write '" + path + "': pixel buffer holds " +
                                      std::to_string(image.pixels.size()) + " bytes, expected " +
                                      std::to_string(expected) + " for " + std::to_string(image.width) + " x " +
                                      std::to_string(image.height) + " x " + std::to_string(image.channels));
        }

        PgmData readPgmData(const std::string &path)
        {
            const std::string bytes = readWholeFile(path);
            if (!isPgm(bytes))
                failMagic(path, bytes, "P5 or P2 PGM");
            return PgmParser(path, bytes).parse();
        }
    }  // namespace

    Image8 readImage(const std::string &path)
    {
        const std::string bytes = readWholeFile(path);
        if (isPng(bytes))
            return decodePng(path, bytes);
        if (!isPgm(bytes))
            failMagic(path, bytes, "PNG, P5 or P2 PGM");
        PgmData pgm = PgmParser(path, bytes).parse();
        if (pgm.maxval > 255)
            fail(path, "maxval",
                 std::to_string(pgm.maxval) + " is above 255: a 16-bit PGM is not an 8-bit image (use readPgm16)");
        Image8 image;
        image.width = pgm.width;
        image.height = pgm.height;
        image.channels = 1;
        image.pixels.resize(pgm.samples.size());
        const unsigned maxval = pgm.maxval;
        for (std::size_t i = 0; i < pgm.samples.size(); ++i)
        {
            const unsigned v = pgm.samples[i];
            image.pixels[i] = static_cast<std::uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
        }
        return image;
    }

    Image8 readGreyImage(const std::string &path)
    {
        Image8 image = readImage(path);
        if (image.channels == 1)
            return image;
        Image8 grey;
        grey.width = image.width;
        grey.height = image.height;
        grey.channels = 1;
        const std::size_t n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
        const auto stride = static_cast<std::size_t>(image.channels);
        grey.pixels.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            grey.pixels[i] = image.pixels[i * stride];
        return grey;
    }

    void writePng(const std::string &path, const Image8 &image)
    {
        if (image.channels < 1 || image.channels > 4)
            throw InvalidArgument("cannot write '" + path + "' as PNG: " + std::to_string(image.channels) +
                                  " channels (expected 1, 2, 3 or 4)");
        checkImage(path, image);
        static constexpr int colorTypes[4] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                              PNG_COLOR_TYPE_RGB_ALPHA};
        const std::size_t rowBytes = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels);
        std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
        for (std::size_t r = 0; r < rows.size(); ++r)
            rows[r] = const_cast<png_bytep>(image.pixels.data() + r * rowBytes);  // libpng does not write to them
        std::string encoded;
        PngWriteState state;
        state.out = &encoded;
        if (!pngEncode(state, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height),
                       colorTypes[image.channels - 1], rows.data()))
            fail(path, "png", std::string("cannot encode PNG: ") + state.sink.message);
        writeFileAtomically(path, encoded);
    }

    void writePgm(const std::string &path, const Image8 &image)
    {
        if (image.channels != 1)
            throw InvalidArgument("cannot write '" + path + "' as PGM: " + std::to_string(image.channels) +
                                  " channels (expected 1)");
        checkImage(path, image);
        std::string content = "P5\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
        content.append(reinterpret_cast<const char *>(image.pixels.data()), image.pixels.size());
        writeFileAtomically(path, content);
    }

    std::vector<std::uint16_t> readPgm16(const std::string &path, int &width, int &height)
    {
        PgmData pgm = readPgmData(path);
        width = pgm.width;
        height = pgm.height;
        return std::move(pgm.samples);
    }

    void writePgm16(const std::string &path, const std::vector<std::uint16_t> &values, int width, int height)
    {
        if (width <= 0 || height <= 0)
            throw InvalidArgument("cannot write '" + path + "': image size " + std::to_string(width) + " x " +
                                  std::to_string(height) + " is not positive");
        const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
        if (values.size() != count)
            throw InvalidArgument("cannot write '" + path + "': " + std::to_string(values.size()) + " values for " +
                                  std::to_string(width) + " x " + std::to_string(height) + " pixels");
        std::string content = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n65535\n";
        const std::size_t header = content.size();
        content.resize(header + 2 * count);
        for (std::size_t i = 0; i < count; ++i)
        {
            content[header + 2 * i] = static_cast<char>(static_cast<unsigned char>(values[i] >> 8));
            content[header + 2 * i + 1] = static_cast<char>(static_cast<unsigned char>(values[i] & 0xffu));
        }
        writeFileAtomically(path, content);
    }

    void writeFileAtomically(const std::string &path, const std::string &content)
    {
        static std::atomic<unsigned> counter{0};
        if (path.empty())
            fail(path, "", "cannot write a file with an empty name");
        std::string tmp;
        int fd = -1;
        for (int attempt = 0; attempt < 100 && fd < 0; ++attempt)
        {
            tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." +
                  std::to_string(counter.fetch_add(1));
            fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
            if (fd < 0 && errno != EEXIST)
                fail(path, "", "cannot create temporary file '" + tmp + "': " + std::strerror(errno));
        }
        if (fd < 0)
            fail(path, "", "cannot create a unique temporary file next to it");

        auto abandon = [&](const std::string &what)
        {
            const int err = errno;
            if (fd >= 0)
                ::close(fd);
            ::unlink(tmp.c_str());
            fail(path, "", what + ": " + std::strerror(err));
        };

        std::size_t written = 0;
        while (written < content.size())
        {
            const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
            if (n < 0)
            {
                if (errno == EINTR)
                    continue;
                abandon("cannot write temporary file '" + tmp + "'");
            }
            written += static_cast<std::size_t>(n);
        }
        if (::fsync(fd) != 0)
            abandon("cannot flush temporary file '" + tmp + "'");
        const int closeResult = ::close(fd);
        fd = -1;
        if (closeResult != 0)
            abandon("cannot close temporary file '" + tmp + "'");
        if (std::rename(tmp.c_str(), path.c_str()) != 0)
            abandon("cannot rename temporary file '" + tmp + "' to it");
    }
}  // namespace srm
