#pragma once
// Helpers shared by the io tests.
#include <filesystem>
#include <string>

#include <unistd.h>

namespace ms::io::test {

/// A fresh, empty folder under the system temp dir, unique per process.
inline std::filesystem::path temp_dir(const std::string& name) {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("ms_io_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

} // namespace ms::io::test
