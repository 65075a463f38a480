// millsense: DEM of tumbling mills and the virtual-sensor methodology.
#include <algorithm>
#include <cstdio>
#include <map>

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

int main(int argc, char** argv) {
    // named, so that usage lines say "millsense", not the binary's full path
    CLI::App app{"millsense: DEM simulation of tumbling mills and virtual-sensor analysis of lifter forces",
                 "millsense"};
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
