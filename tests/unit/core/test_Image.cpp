#include <gtest/gtest.h>

#include "TestUtils.h"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/Image.h"

namespace fs = std::filesystem;
using srm::Image8;

using srm::test::readBytes;
using srm::test::TempDir;
using srm::test::writeBytes;

namespace
{
    /** A fresh folder under the system's temp directory, removed with everything in it. */



    struct Caught
    {
        bool thrown{false};
        std::string message;
        std::string file;
        std::string field;
    };

    /** Runs \a f and reports the srm::FileError it throws (any other exception fails the test). */
    template <class F>
    Caught catchFileError(F &&f)
    {
        Caught c;
        try
        {
            f();
        }
        catch (const srm::FileError &e)
        {
            c.thrown = true;
            c.message = e.what();
            c.file = e.file();
            c.field = e.field();
        }
        return c;
    }

    /** Expects a FileError on \a file whose message contains every one of \a parts. */
    template <class F>
    void expectFileError(F &&f, const std::string &file, const std::string &field,
                         const std::vector<std::string> &parts)
    {
        const Caught c = catchFileError(std::forward<F>(f));
        ASSERT_TRUE(c.thrown) << "no srm::FileError thrown";
        EXPECT_EQ(c.file, file);
        EXPECT_EQ(c.field, field) << c.message;
        EXPECT_NE(c.message.find(file), std::string::npos) << c.message;
        for (const auto &p : parts)
            EXPECT_NE(c.message.find(p), std::string::npos) << "message '" << c.message << "' lacks '" << p << "'";
    }

    Image8 makeImage(int width, int height, int channels)
    {
        Image8 img;
        img.width = width;
        img.height = height;
        img.channels = channels;
        img.pixels.resize(static_cast<std::size_t>(width * height * channels));
        for (std::size_t i = 0; i < img.pixels.size(); ++i)
            img.pixels[i] = static_cast<std::uint8_t>((i * 37 + 11) % 256);
        return img;
    }

    // A minimal PNG encoder (stored deflate blocks) for formats writePng does not produce: palette, 16 bit, 1 bit.
    std::uint32_t crc32(const std::string &data)
    {
        std::uint32_t crc = 0xffffffffu;
        for (const char ch : data)
        {
            crc ^= static_cast<unsigned char>(ch);
            for (int k = 0; k < 8; ++k)
                crc = (crc & 1u) != 0 ? (crc >> 1) ^ 0xedb88320u : crc >> 1;
        }
        return crc ^ 0xffffffffu;
    }

    std::string be32(std::uint32_t v)
    {
        std::string s(4, '\0');
        for (int i = 0; i < 4; ++i)
            s[static_cast<std::size_t>(i)] = static_cast<char>((v >> (24 - 8 * i)) & 0xffu);
        return s;
    }

    std::string chunk(const std::string &type, const std::string &data)
    {
        return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc32(type + data));
    }

    std::string zlibStored(const std::string &raw)
    {
        std::string out = "\x78\x01";
        std::size_t pos = 0;
        do
        {
            const std::size_t n = std::min<std::size_t>(raw.size() - pos, 65535);
            const bool last = pos + n == raw.size();
            out += static_cast<char>(last ? 1 : 0);
            out += static_cast<char>(n & 0xffu);
            out += static_cast<char>((n >> 8) & 0xffu);
            out += static_cast<char>(~n & 0xffu);
            out += static_cast<char>((~n >> 8) & 0xffu);
            out += raw.substr(pos, n);
            pos += n;
        } while (pos < raw.size());
        std::uint32_t a = 1;
        std::uint32_t b = 0;
        for (const char ch : raw)
        {
            a = (a + static_cast<unsigned char>(ch)) % 65521u;
            b = (b + a) % 65521u;
        }
        return out + be32((b << 16) | a);
    }

    /** A PNG from raw scanlines (each without its filter byte, which is added as 0). */
    std::string makePng(std::uint32_t width, std::uint32_t height, int bitDepth, int colorType,
                        const std::vector<std::string> &scanlines, const std::string &palette = "",
                        const std::string &trns = "")
    {
        std::string ihdr = be32(width) + be32(height);
        ihdr += static_cast<char>(bitDepth);
        ihdr += static_cast<char>(colorType);
        ihdr += std::string(3, '\0');
        std::string raw;
        for (const auto &line : scanlines)
            raw += std::string(1, '\0') + line;
        std::string png = "\x89PNG\r\n\x1a\n";
        png += chunk("IHDR", ihdr);
        if (!palette.empty())
            png += chunk("PLTE", palette);
        if (!trns.empty())
            png += chunk("tRNS", trns);
        png += chunk("IDAT", zlibStored(raw));
        png += chunk("IEND", "");
        return png;
    }
}  // namespace

TEST(Image, PgmRoundTrip)
{
    TempDir dir;
    const Image8 img = makeImage(7, 5, 1);
    srm::writePgm(dir.file("a.pgm"), img);
    const Image8 back = srm::readGreyImage(dir.file("a.pgm"));
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.channels, 1);
    EXPECT_EQ(back.pixels, img.pixels);
}

TEST(Image, PgmRowZeroIsFirstInFile)
{
    TempDir dir;
    writeBytes(dir.file("a.pgm"), std::string("P5\n2 2\n255\n") + "\x01\x02\x03\x04");
    const Image8 img = srm::readGreyImage(dir.file("a.pgm"));
    EXPECT_EQ(img.at(0, 0), 1);
    EXPECT_EQ(img.at(1, 0), 2);
    EXPECT_EQ(img.at(0, 1), 3);
    EXPECT_EQ(img.at(1, 1), 4);
}

TEST(Image, PgmHeaderCommentsAndWhitespace)
{
    TempDir dir;
    writeBytes(dir.file("a.pgm"), std::string("P5 # a comment\n#another\n 3\t#w\n1\r\n# maxval next\n255\n") +
                                      std::string("\x00\x7f\xff", 3));
    const Image8 img = srm::readGreyImage(dir.file("a.pgm"));
    ASSERT_EQ(img.width, 3);
    ASSERT_EQ(img.height, 1);
    EXPECT_EQ(img.pixels, (std::vector<std::uint8_t>{0, 127, 255}));
}

TEST(Image, PlainPgmP2)
{
    TempDir dir;
    writeBytes(dir.file("a.pgm"), "P2\n# plain\n3 2\n255\n0 10 20\n# mid comment\n254 205\n255\n");
    const Image8 img = srm::readGreyImage(dir.file("a.pgm"));
    ASSERT_EQ(img.width, 3);
    ASSERT_EQ(img.height, 2);
    EXPECT_EQ(img.pixels, (std::vector<std::uint8_t>{0, 10, 20, 254, 205, 255}));
}

TEST(Image, PgmSmallMaxvalIsRescaled)
{
    TempDir dir;
    writeBytes(dir.file("a.pgm"), "P2 3 1 15 0 15 7");
    const Image8 img = srm::readGreyImage(dir.file("a.pgm"));
    EXPECT_EQ(img.pixels, (std::vector<std::uint8_t>{0, 255, 119}));
}

TEST(Image, PgmTrailingBytesAreIgnored)
{
    TempDir dir;
    writeBytes(dir.file("a.pgm"), std::string("P5\n2 1\n255\n") + "\x05\x06" + "extra");
    EXPECT_EQ(srm::readGreyImage(dir.file("a.pgm")).pixels, (std::vector<std::uint8_t>{5, 6}));
}

TEST(Image, PngRoundTripAllChannelCounts)
{
    TempDir dir;
    for (int channels = 1; channels <= 4; ++channels)
    {
        const Image8 img = makeImage(9, 4, channels);
        const std::string path = dir.file("c" + std::to_string(channels) + ".png");
        srm::writePng(path, img);
        const Image8 back = srm::readImage(path);
        EXPECT_EQ(back.width, 9);
        EXPECT_EQ(back.height, 4);
        EXPECT_EQ(back.channels, channels);
        EXPECT_EQ(back.pixels, img.pixels) << channels << " channels";
    }
}

TEST(Image, GreyImageKeepsFirstChannel)
{
    TempDir dir;
    const Image8 img = makeImage(5, 3, 4);
    srm::writePng(dir.file("rgba.png"), img);
    const Image8 grey = srm::readGreyImage(dir.file("rgba.png"));
    ASSERT_EQ(grey.channels, 1);
    ASSERT_EQ(grey.pixels.size(), 15u);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            EXPECT_EQ(grey.at(x, y), img.at(x, y, 0));
}

TEST(Image, FormatIsFoundByMagicNotExtension)
{
    TempDir dir;
    const Image8 img = makeImage(4, 4, 1);
    srm::writePng(dir.file("really_png.pgm"), img);
    srm::writePgm(dir.file("really_pgm.png"), img);
    EXPECT_EQ(srm::readGreyImage(dir.file("really_png.pgm")).pixels, img.pixels);
    EXPECT_EQ(srm::readGreyImage(dir.file("really_pgm.png")).pixels, img.pixels);
}

TEST(Image, PngPaletteIsExpanded)
{
    TempDir dir;
    const std::string palette = std::string("\x10\x20\x30", 3) + std::string("\xfe\xfd\xfc", 3);
    writeBytes(dir.file("p.png"), makePng(3, 1, 8, 3, {std::string("\x00\x01\x00", 3)}, palette));
    const Image8 img = srm::readImage(dir.file("p.png"));
    ASSERT_EQ(img.channels, 3);
    EXPECT_EQ(img.pixels, (std::vector<std::uint8_t>{0x10, 0x20, 0x30, 0xfe, 0xfd, 0xfc, 0x10, 0x20, 0x30}));
    EXPECT_EQ(srm::readGreyImage(dir.file("p.png")).pixels, (std::vector<std::uint8_t>{0x10, 0xfe, 0x10}));
}

TEST(Image, PngPaletteTransparencyBecomesAlpha)
{
    TempDir dir;
    const std::string palette = std::string("\x10\x20\x30", 3) + std::string("\xfe\xfd\xfc", 3);
    writeBytes(dir.file("p.png"), makePng(2, 1, 8, 3, {std::string("\x00\x01", 2)}, palette, std::string("\x00", 1)));
    const Image8 img = srm::readImage(dir.file("p.png"));
    ASSERT_EQ(img.channels, 4);
    EXPECT_EQ(img.at(0, 0, 3), 0);
    EXPECT_EQ(img.at(1, 0, 3), 255);
}

TEST(Image, Png16BitKeepsHighByte)
{
    TempDir dir;
    writeBytes(dir.file("g16.png"), makePng(2, 1, 16, 0, {std::string("\xab\xcd\x12\x34", 4)}));
    EXPECT_EQ(srm::readGreyImage(dir.file("g16.png")).pixels, (std::vector<std::uint8_t>{0xab, 0x12}));
}

TEST(Image, Png1BitIsExpandedTo8Bit)
{
    TempDir dir;
    writeBytes(dir.file("g1.png"), makePng(4, 1, 1, 0, {std::string("\xa0", 1)}));  // 1 0 1 0
    EXPECT_EQ(srm::readGreyImage(dir.file("g1.png")).pixels, (std::vector<std::uint8_t>{255, 0, 255, 0}));
}

TEST(Image, Pgm16RoundTrip)
{
    TempDir dir;
    const std::vector<std::uint16_t> values = {0, 1, 255, 256, 4660, 65535};
    srm::writePgm16(dir.file("ids.pgm"), values, 3, 2);
    int w = 0;
    int h = 0;
    EXPECT_EQ(srm::readPgm16(dir.file("ids.pgm"), w, h), values);
    EXPECT_EQ(w, 3);
    EXPECT_EQ(h, 2);
    const std::string bytes = readBytes(dir.file("ids.pgm"));
    EXPECT_EQ(bytes.substr(0, 15), std::string("P5\n3 2\n65535\n\x00\x00", 15));
    EXPECT_EQ(bytes.substr(bytes.size() - 4), "\x12\x34\xff\xff");  // big-endian
}

TEST(Image, Pgm16ReadsEightBitFilesUnscaled)
{
    TempDir dir;
    writeBytes(dir.file("ids.pgm"), "P2 3 1 9 0 4 9");
    int w = 0;
    int h = 0;
    EXPECT_EQ(srm::readPgm16(dir.file("ids.pgm"), w, h), (std::vector<std::uint16_t>{0, 4, 9}));
}

TEST(Image, GreyImageRejectsSixteenBitPgm)
{
    TempDir dir;
    srm::writePgm16(dir.file("ids.pgm"), {1, 2}, 2, 1);
    expectFileError([&] { srm::readGreyImage(dir.file("ids.pgm")); }, dir.file("ids.pgm"), "maxval",
                    {"65535", "readPgm16"});
}

TEST(Image, Pgm16RejectsPng)
{
    TempDir dir;
    srm::writePng(dir.file("a.png"), makeImage(2, 2, 1));
    expectFileError(
        [&]
        {
            int w = 0;
            int h = 0;
            srm::readPgm16(dir.file("a.png"), w, h);
        },
        dir.file("a.png"), "magic", {"PGM"});
}

TEST(Image, MissingFile)
{
    TempDir dir;
    expectFileError([&] { srm::readGreyImage(dir.file("none.pgm")); }, dir.file("none.pgm"), "", {"does not exist"});
}

TEST(Image, DirectoryIsNotAnImage)
{
    TempDir dir;
    expectFileError([&] { srm::readGreyImage(dir.path().string()); }, dir.path().string(), "", {"directory"});
}

TEST(Image, EmptyFile)
{
    TempDir dir;
    writeBytes(dir.file("e.pgm"), "");
    expectFileError([&] { srm::readGreyImage(dir.file("e.pgm")); }, dir.file("e.pgm"), "magic", {"empty"});
}

TEST(Image, UnknownMagic)
{
    TempDir dir;
    writeBytes(dir.file("x.pgm"), "GIF89a....");
    expectFileError([&] { srm::readGreyImage(dir.file("x.pgm")); }, dir.file("x.pgm"), "magic",
                    {"'GIF8'", "PNG", "P5"});
}

TEST(Image, UnsupportedNetpbmType)
{
    TempDir dir;
    writeBytes(dir.file("x.ppm"), "P6\n1 1\n255\nabc");
    expectFileError([&] { srm::readGreyImage(dir.file("x.ppm")); }, dir.file("x.ppm"), "magic",
                    {"'P6'", "not supported"});
}

TEST(Image, TruncatedHeader)
{
    TempDir dir;
    writeBytes(dir.file("t.pgm"), "P5\n10 10\n");
    expectFileError([&] { srm::readGreyImage(dir.file("t.pgm")); }, dir.file("t.pgm"), "header",
                    {"truncated", "maxval"});
}

TEST(Image, HeaderFieldNotANumber)
{
    TempDir dir;
    writeBytes(dir.file("t.pgm"), "P5\n10 x 255\n");
    expectFileError([&] { srm::readGreyImage(dir.file("t.pgm")); }, dir.file("t.pgm"), "height", {"'x'"});
}

TEST(Image, ZeroWidth)
{
    TempDir dir;
    writeBytes(dir.file("z.pgm"), "P5\n0 4\n255\n");
    expectFileError([&] { srm::readGreyImage(dir.file("z.pgm")); }, dir.file("z.pgm"), "width", {"0 is not in"});
}

TEST(Image, MaxvalZero)
{
    TempDir dir;
    writeBytes(dir.file("m.pgm"), "P5\n1 1\n0\n\x00");
    expectFileError([&] { srm::readGreyImage(dir.file("m.pgm")); }, dir.file("m.pgm"), "maxval", {"0 is not in"});
}

TEST(Image, NoPixelDataAfterHeader)
{
    TempDir dir;
    writeBytes(dir.file("n.pgm"), "P5\n2 2\n255");
    expectFileError([&] { srm::readGreyImage(dir.file("n.pgm")); }, dir.file("n.pgm"), "data", {"no pixel data"});
}

TEST(Image, PgmDataShorterThanHeader)
{
    TempDir dir;
    writeBytes(dir.file("s.pgm"), "P5\n10 10\n255\n" + std::string(50, '\x7f'));
    expectFileError([&] { srm::readGreyImage(dir.file("s.pgm")); }, dir.file("s.pgm"), "data",
                    {"10 x 10", "100 bytes", "only 50 bytes"});
}

TEST(Image, PlainPgmTooFewSamples)
{
    TempDir dir;
    writeBytes(dir.file("s.pgm"), "P2\n3 3\n255\n1 2 3 4\n");
    expectFileError([&] { srm::readGreyImage(dir.file("s.pgm")); }, dir.file("s.pgm"), "data",
                    {"9 samples", "after 4"});
}

TEST(Image, PlainPgmSampleAboveMaxval)
{
    TempDir dir;
    writeBytes(dir.file("s.pgm"), "P2\n2 1\n100\n7 101\n");
    expectFileError([&] { srm::readGreyImage(dir.file("s.pgm")); }, dir.file("s.pgm"), "data",
                    {"101", "column 1, row 0", "maxval 100"});
}

TEST(Image, CorruptPngData)
{
    TempDir dir;
    srm::writePng(dir.file("c.png"), makeImage(16, 16, 1));
    std::string bytes = readBytes(dir.file("c.png"));
    const std::size_t idat = bytes.find("IDAT");
    ASSERT_NE(idat, std::string::npos);
    bytes[idat + 6] = static_cast<char>(bytes[idat + 6] ^ 0x55);  // inside the compressed data
    writeBytes(dir.file("c.png"), bytes);
    expectFileError([&] { srm::readGreyImage(dir.file("c.png")); }, dir.file("c.png"), "png", {"corrupt PNG", "IDAT"});
}

TEST(Image, CorruptPngChecksum)
{
    TempDir dir;
    srm::writePng(dir.file("c.png"), makeImage(16, 16, 1));
    std::string bytes = readBytes(dir.file("c.png"));
    const std::size_t iend = bytes.find("IEND");
    ASSERT_NE(iend, std::string::npos);
    const std::size_t idatCrc = iend - 8;  // the 4 bytes before IEND's length field
    bytes[idatCrc] = static_cast<char>(bytes[idatCrc] ^ 0x01);
    writeBytes(dir.file("c.png"), bytes);
    expectFileError([&] { srm::readGreyImage(dir.file("c.png")); }, dir.file("c.png"), "png", {"corrupt PNG", "CRC"});
}

TEST(Image, TruncatedPng)
{
    TempDir dir;
    srm::writePng(dir.file("t.png"), makeImage(16, 16, 3));
    const std::string bytes = readBytes(dir.file("t.png"));
    writeBytes(dir.file("t.png"), bytes.substr(0, bytes.size() / 2));
    expectFileError([&] { srm::readGreyImage(dir.file("t.png")); }, dir.file("t.png"), "png",
                    {"corrupt PNG", "truncated"});
}

TEST(Image, PngWithBadHeader)
{
    TempDir dir;
    std::string bytes = makePng(0, 1, 8, 0, {std::string(1, '\0')});  // width 0 is invalid in IHDR
    writeBytes(dir.file("h.png"), bytes);
    expectFileError([&] { srm::readGreyImage(dir.file("h.png")); }, dir.file("h.png"), "png", {"corrupt PNG"});
}

TEST(Image, WriteRejectsInconsistentImage)
{
    TempDir dir;
    Image8 img = makeImage(3, 3, 1);
    img.pixels.pop_back();
    EXPECT_THROW(srm::writePng(dir.file("a.png"), img), srm::InvalidArgument);
    EXPECT_THROW(srm::writePgm(dir.file("a.pgm"), img), srm::InvalidArgument);
    EXPECT_THROW(srm::writePng(dir.file("a.png"), makeImage(2, 2, 5)), srm::InvalidArgument);
    EXPECT_THROW(srm::writePgm(dir.file("a.pgm"), makeImage(2, 2, 3)), srm::InvalidArgument);
    EXPECT_THROW(srm::writePgm16(dir.file("b.pgm"), {1, 2, 3}, 2, 2), srm::InvalidArgument);
    EXPECT_THROW(srm::writePgm16(dir.file("b.pgm"), {}, 0, 0), srm::InvalidArgument);
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Image, WriteFileAtomicallyReplacesAndLeavesNoTemporary)
{
    TempDir dir;
    const std::string path = dir.file("f.txt");
    srm::writeFileAtomically(path, "first");
    srm::writeFileAtomically(path, std::string("second\0binary", 13));
    EXPECT_EQ(readBytes(path), std::string("second\0binary", 13));
    std::size_t files = 0;
    for (const auto &entry : fs::directory_iterator(dir.path()))
    {
        (void)entry;
        ++files;
    }
    EXPECT_EQ(files, 1u);
}

TEST(Image, WriteFileAtomicallyIntoMissingFolder)
{
    TempDir dir;
    const std::string path = dir.file("no/such/folder/f.txt");
    expectFileError([&] { srm::writeFileAtomically(path, "x"); }, path, "", {"temporary file", "No such file"});
}

TEST(Image, WriteFileAtomicallyOntoDirectoryFails)
{
    TempDir dir;
    fs::create_directory(dir.file("sub"));
    expectFileError([&] { srm::writeFileAtomically(dir.file("sub"), "x"); }, dir.file("sub"), "", {"rename"});
    std::size_t files = 0;
    for (const auto &entry : fs::directory_iterator(dir.path()))
    {
        (void)entry;
        ++files;
    }
    EXPECT_EQ(files, 1u);  // only "sub": the temporary file is removed
}
