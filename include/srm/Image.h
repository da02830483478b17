/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_IMAGE_H
#define SRM_IMAGE_H

#include <cstdint>
#include <string>
#include <vector>

namespace srm
{
    /** \brief An 8-bit image, row 0 at the top, `channels` interleaved samples per pixel (1 grey, 3 RGB, 4 RGBA). */
    struct Image8
    {
        int width{0};
        int height{0};
        int channels{1};
        std::vector<std::uint8_t> pixels;

        std::uint8_t &at(int x, int y, int c = 0)
        {
            return pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                              static_cast<std::size_t>(channels) +
                          static_cast<std::size_t>(c)];
        }
        std::uint8_t at(int x, int y, int c = 0) const
        {
            return pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                              static_cast<std::size_t>(channels) +
                          static_cast<std::size_t>(c)];
        }
    };

    /** \brief Read a grey PGM (P5 or P2, maxval <= 255) or a PNG (grey, grey+alpha, RGB, RGBA, palette; 8 or 16 bit,
        16 bit reduced to 8) as one grey channel: the first channel (R for colour images).
        \throw FileError naming the file and what is wrong (missing, bad magic, truncated, size mismatch). */
    Image8 readGreyImage(const std::string &path);

    /** \brief Write an image as PNG (1, 3 or 4 channels), to a temporary name then renamed.
        \throw FileError when the file cannot be written. */
    void writePng(const std::string &path, const Image8 &image);

    /** \brief Write a grey image as binary P5 PGM (maxval 255), atomically. \throw FileError */
    void writePgm(const std::string &path, const Image8 &image);

    /** \brief Read a 16-bit P5 PGM (maxval 65535 or less) into values, row 0 at the top. \throw FileError */
    std::vector<std::uint16_t> readPgm16(const std::string &path, int &width, int &height);

    /** \brief Write a 16-bit P5 PGM (maxval 65535), atomically. \throw FileError */
    void writePgm16(const std::string &path, const std::vector<std::uint16_t> &values, int width, int height);

    /** \brief Write \a content to \a path through a temporary file in the same folder and a rename.
        \throw FileError when it cannot. */
    void writeFileAtomically(const std::string &path, const std::string &content);
}  // namespace srm

#endif
