#include "quick_run.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>

namespace fs = std::filesystem;

namespace e2e {

std::string binary() {
    return MILLSENSE_BINARY;
}

int run(const std::string& cmd, const std::string& log) {
    // a command that redirects stderr itself keeps its stdout clean in log
    const bool own_stderr = cmd.find(" 2>") != std::string::npos;
    const int rc = std::system((cmd + " > " + log + (own_stderr ? "" : " 2>&1")).c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    return nlohmann::json::parse(in);
}

const std::string& quick_run_dir() {
    static std::once_flag once;
    // made by the ctest fixture e2e_quick_run; made here when the test binary runs alone
    static std::string dir = MILLSENSE_E2E_DIR;
    std::call_once(once, [] {
        // reused only when this binary made it: an analysis older than the
        // binary is from another build and proves nothing about this one
        const fs::path ana = fs::path(dir) / "analysis" / "analysis.json";
        std::error_code ec;
        if (fs::exists(ana, ec) && fs::last_write_time(ana, ec) > fs::last_write_time(binary(), ec) && !ec)
            return;
        const std::string src = MILLSENSE_SOURCE_DIR;
        if (run(binary() + " simulate " + src + "/cases/quick.toml --out " + dir + " --force --quiet",
                dir + ".simulate.log") != 0)
            throw std::runtime_error("simulate of cases/quick.toml failed, see " + dir + ".simulate.log");
        if (run(binary() + " analyze " + dir, dir + ".analyze.log") != 0)
            throw std::runtime_error("analyze failed, see " + dir + ".analyze.log");
    });
    return dir;
}

} // namespace e2e
