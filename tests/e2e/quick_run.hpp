#pragma once
// One simulated + analysed run of the reduced case, shared by the end-to-end
// tests (a run takes about a minute; every test reads the same folder).
#include <string>

#include <nlohmann/json.hpp>

namespace e2e {

/// Path of the run folder; simulates and analyses it on first use.
const std::string& quick_run_dir();
nlohmann::json read_json(const std::string& path);
/// Runs a shell command, returns its exit status; output goes to `log`.
int run(const std::string& cmd, const std::string& log);
std::string binary();

} // namespace e2e
