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
    /** \brief An 8-bit image, row 0 at the top, `channels` interleaved samples per pixel (1 grey, 2 grey+alpha, 3 RGB,
        4 RGBA). `pixels` holds width * height * channels samples. */
    struct Image8
    {
        int width{0};
        int height{0};
        int channels{1};
        std::vector<std::uint8_t> pixels;

        std::uint8_t &at(int x, int y, int c = 0)
        {
            return pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                              static_cast<std::size_t>(channels) +
                          static_cast<std::size_t>(c)];
        }
        std::uint8_t at(int x, int y, int c = 0) const
        {
            return pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                              static_cast<std::size_t>(channels) +
                          static_cast<std::size_t>(c)];
        }
    };

    /** \brief Read a PGM (P5 or P2, maxval <= 255) or a PNG keeping its channels: 1 grey, 2 grey+alpha, 3 RGB,
        4 RGBA. Palette and low-bit-depth PNGs are expanded to 8 bit (a tRNS chunk becomes an alpha channel), 16-bit
        PNG samples keep their high byte; no gamma correction. PGM samples are rescaled to 0..255 when maxval is not
        255. The format is recognised by the file's magic bytes, not its extension.
        \throw FileError naming the file, the field (`magic`, `header`, `width`, `height`, `maxval`, `data`, `png`)
        and the offending value: missing file, unknown magic, truncated header, fewer pixel bytes than the header
        announces, maxval above 255, corrupt PNG. */
    Image8 readImage(const std::string &path);

    /** \brief Read an image as readImage() and keep only its first channel (grey, or R for colour images).
        \throw FileError as readImage(). */
    Image8 readGreyImage(const std::string &path);

    /** \brief Write an image as an 8-bit PNG (1, 2, 3 or 4 channels), through writeFileAtomically().
        \throw InvalidArgument when the image is empty, has another channel count or a pixel buffer of the wrong size.
        \throw FileError when the file cannot be written. */
    void writePng(const std::string &path, const Image8 &image);

    /** \brief Write a one-channel image as binary P5 PGM (maxval 255), through writeFileAtomically().
        \throw InvalidArgument when the image is empty, not one channel or its buffer has the wrong size.
        \throw FileError when the file cannot be written. */
    void writePgm(const std::string &path, const Image8 &image);

    /** \brief Read a P5 (or P2) PGM with maxval up to 65535 into raw sample values (not rescaled), row 0 at the top,
        row-major; 2-byte samples are big-endian. \a width and \a height [pixels] are set on success.
        \throw FileError as readImage() (also when the file is a PNG or any other format). */
    std::vector<std::uint16_t> readPgm16(const std::string &path, int &width, int &height);

    /** \brief Write a 16-bit P5 PGM (maxval 65535, big-endian), row 0 first, through writeFileAtomically().
        \throw InvalidArgument when width or height is not positive or values.size() != width * height.
        \throw FileError when the file cannot be written. */
    void writePgm16(const std::string &path, const std::vector<std::uint16_t> &values, int width, int height);

    /** \brief Write \a content to \a path through a temporary file in the same folder (created exclusively, flushed
        with fsync) and a rename, so that readers see either the old file or the whole new one.
        \throw FileError when it cannot (missing folder, no permission, disk full); the temporary file is removed. */
    void writeFileAtomically(const std::string &path, const std::string &content);
}  // namespace srm

#endif
