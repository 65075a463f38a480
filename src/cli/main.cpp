// millsense: DEM of tumbling mills and the virtual-sensor methodology.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <unistd.h>

#include <fmt/format.h>

#include "cli/command_registry.hpp"
#include "common/build_info.hpp"
#include "common/error.hpp"
#include "common/version.hpp"

namespace ms::cli {
std::vector<std::pair<std::string, CommandSetup>>& command_registry() {
    static std::vector<std::pair<std::string, CommandSetup>> r;
    return r;
}
} // namespace ms::cli

namespace {

/// Tasks runnable right now besides this one (/proc/loadavg's "R/T" field
/// counts the reader); 0 when it cannot be read.
int other_runnable_tasks() {
    std::FILE* f = std::fopen("/proc/loadavg", "r");
    if (!f) return 0;
    double l1, l5, l15;
    int running = 0, total = 0;
    const int got = std::fscanf(f, "%lf %lf %lf %d/%d", &l1, &l5, &l15, &running, &total);
    std::fclose(f);
    return got == 5 && running > 1 ? running - 1 : 0;
}

/// OpenMP threads that wait at a barrier spin for about 300,000 rounds in
/// libgomp before they sleep. On a quiet machine that is the fastest wait;
/// when another process holds a core, a spinning thread can take the very
/// core its late partner needs, and 2 threads ran 3.5 times slower than 1
/// (docs/performance.md). So when another task is runnable at start-up, the
/// spin is cut to 2000 rounds (threads yield within microseconds); on a
/// quiet machine libgomp's default stays. libgomp reads its settings once,
/// before main, so they are set and the program started again; a user's
/// own OMP_WAIT_POLICY or GOMP_SPINCOUNT is left alone.
void set_wait_policy(char** argv) {
    if (std::getenv("MILLSENSE_EXECED")) { // started again: libgomp has read them; children start afresh
        ::unsetenv("MILLSENSE_EXECED");
        ::unsetenv("GOMP_SPINCOUNT");
        return;
    }
    if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
    if (other_runnable_tasks() == 0) return;
    ::setenv("GOMP_SPINCOUNT", "2000", 1);
    ::setenv("MILLSENSE_EXECED", "1", 1);
    ::execv("/proc/self/exe", argv); // returns only on failure: then run with the defaults
}

} // namespace

int main(int argc, char** argv) {
    set_wait_policy(argv);
    CLI::App app{"millsense: DEM simulation of tumbling mills and virtual-sensor analysis of lifter forces"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("millsense ") + ms::kMillsenseVersion + " (git " +
                                          ms::millsense_commit() + ")");
    auto& reg = ms::cli::command_registry();
    std::sort(reg.begin(), reg.end(), [](auto& a, auto& b) { return a.first < b.first; });
    std::map<std::string, std::function<int()>> runners;
    for (auto& [name, setup] : reg)
        runners[name] = setup(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        for (auto* sub : app.get_subcommands())
            if (auto it = runners.find(sub->get_name()); it != runners.end()) return it->second();
    } catch (const ms::Error& e) {
        fmt::print(stderr, "millsense: error: {}\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        fmt::print(stderr, "millsense: internal error: {}\n", e.what());
        return 3;
    }
    return 0;
}
