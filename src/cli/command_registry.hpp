#pragma once
// Subcommands register themselves (one file per command) so adding one never
// edits main.cpp.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ms::cli {

/// A command adds its CLI::App subcommand and returns the function run when it
/// is selected; that function returns the process exit code.
using CommandSetup = std::function<std::function<int()>(CLI::App& app)>;

std::vector<std::pair<std::string, CommandSetup>>& command_registry();

struct RegisterCommand {
    RegisterCommand(std::string name, CommandSetup setup) {
        command_registry().emplace_back(std::move(name), std::move(setup));
    }
};

} // namespace ms::cli
