// Helpers shared by the unit tests: a temporary folder removed at the end of a test, and whole-file I/O.
#ifndef SRM_TESTS_TEST_UTILS_H
#define SRM_TESTS_TEST_UTILS_H

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <system_error>

#include <unistd.h>

namespace srm::test
{
    /** \brief A fresh folder under the system's temporary directory, removed with its content on destruction. */
    class TempDir
    {
    public:
        explicit TempDir(const std::string &prefix = "srm_test_")
        {
            std::random_device rd;
            path_ = std::filesystem::temp_directory_path() /
                    (prefix + std::to_string(::getpid()) + "_" + std::to_string(rd()) + std::to_string(rd()));
            std::filesystem::create_directories(path_);
        }
        ~TempDir()
        {
            std::error_code ec;
            std::filesystem::remove_all(path_, ec);
        }
        TempDir(const TempDir &) = delete;
        TempDir &operator=(const TempDir &) = delete;

        /** \brief Path of \a name inside the folder. */
        std::string file(const std::string &name) const
        {
            return (path_ / name).string();
        }
        const std::filesystem::path &path() const
        {
            return path_;
        }

    private:
        std::filesystem::path path_;
    };

    /** \brief Write \a bytes to \a path (binary). */
    inline void writeBytes(const std::string &path, const std::string &bytes)
    {
        std::ofstream out(path, std::ios::binary);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }

    /** \brief The whole content of \a path (binary); empty when it cannot be read. */
    inline std::string readBytes(const std::string &path)
    {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
}  // namespace srm::test

#endif
