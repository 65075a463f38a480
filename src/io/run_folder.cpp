#include "io/run_folder.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>

#include <fmt/format.h>

#include "common/error.hpp"

namespace fs = std::filesystem;

namespace ms::io {

std::vector<std::string> run_markers_in(const std::string& dir) {
    std::vector<std::string> found;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return found;
    static const std::vector<std::string> markers{"summary.json", "signals.csv", "case.resolved.toml",
                                                  "groups.csv"};
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (std::find(markers.begin(), markers.end(), name) != markers.end() ||
            name.rfind("checkpoint", 0) == 0)
            found.push_back(name);
    }
    std::sort(found.begin(), found.end());
    return found;
}

void prepare_run_folder(const std::string& dir, bool force) {
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw Error(fmt::format("--out {}: exists and is not a folder", dir));
    const auto markers = run_markers_in(dir);
    if (!markers.empty() && !force) {
        std::string list;
        for (const auto& m : markers)
            list += (list.empty() ? "" : ", ") + m;
        throw Error(
            fmt::format("--out {}: the folder already holds a run ({}); nothing was changed. Choose another "
                        "folder, pass --force to replace that run, or --resume {} to continue it",
                        dir, list, dir));
    }
    if (!markers.empty()) {
        // a file that cannot be removed would be read as this run's (a stale
        // summary.json, an old frame in vtk/): stop and say which
        std::vector<std::string> names = markers;
        for (const char* extra : {"log.txt", "progress.json", "vtk", "particles", "front_view.csv",
                                  "analysis", "report", "geometry"})
            names.emplace_back(extra);
        for (const auto& m : names) {
            fs::remove_all(fs::path(dir) / m, ec);
            if (ec)
                throw Error(fmt::format("--force {}: cannot remove the previous run's {}: {}; the folder "
                                        "holds part of the old run, nothing new was written",
                                        dir, (fs::path(dir) / m).string(), ec.message()));
        }
    }
    fs::create_directories(dir, ec);
    if (ec) throw Error(fmt::format("--out {}: cannot create the folder: {}", dir, ec.message()));
}

void RunLog::open(const std::string& path, bool append) {
    if (file_) std::fclose(file_);
    path_ = path;
    failed_ = false;
    file_ = std::fopen(path.c_str(), append ? "a" : "w");
    if (!file_)
        throw Error(fmt::format("{}: cannot open the log for writing: {}", path, std::strerror(errno)));
}

RunLog::~RunLog() {
    if (file_) std::fclose(file_);
}

void RunLog::write_file(const std::string& line) {
    if (!file_) return;
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
    const std::string text = fmt::format("[{}] {}\n", stamp, line);
    // A log that cannot be written (a full disk) ends the run: its record is
    // what a user reads after a crash. Once: the error's own message then
    // goes to stderr only.
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0) {
        const int err = errno;
        failed_ = true;
        std::fclose(file_);
        file_ = nullptr;
        throw Error(fmt::format("{}: cannot write the run's log: {}", path_, std::strerror(err)));
    }
}

void RunLog::info(const std::string& msg) {
    if (clear_) clear_(clear_ctx_);
    fmt::print(stderr, "{}\n", msg); // first: a log that fails still shows the line
    write_file(msg);
}

void RunLog::file_only(const std::string& msg) {
    write_file(msg);
}

} // namespace ms::io
