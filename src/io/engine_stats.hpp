#pragma once
// How a run's steps used the machine, for summary.json and bench's JSON:
// each phase's share of the step time and the thread governor's choices.
// Wall-clock figures: two runs of the same case differ here and nowhere else.
#include <string>

#include <nlohmann/json.hpp>

#include "dem/world.hpp"

namespace ms::io {

/// {"1": steps at 1 thread, "2": ..., "switches": n, "adaptive": bool}
inline nlohmann::json thread_governor_json(const dem::ThreadGovernor& g) {
    nlohmann::json j;
    nlohmann::json steps = nlohmann::json::object();
    for (int t = 1; t <= g.max_threads(); ++t)
        if (g.steps_at(t) > 0) steps[std::to_string(t)] = g.steps_at(t);
    j["steps_at_threads"] = steps;
    j["switches"] = g.switches();
    j["adaptive"] = g.adaptive();
    return j;
}

/// "1 thread", "up to 2 threads" (the governor may use fewer), "2 threads" (fixed)
inline std::string threads_text(const dem::World& w) {
    const int n = w.thread_governor().max_threads();
    if (n == 1) return "1 thread";
    return std::string(w.thread_governor().adaptive() ? "up to " : "") + std::to_string(n) + " threads";
}

/// {"integration": share, "list_rebuild": ..., ...} of the steps since the last reset
inline nlohmann::json phase_share_json(const dem::PhaseTimes& t) {
    nlohmann::json j;
    const auto sh = t.shares();
    for (std::size_t k = 0; k < sh.size(); ++k)
        j[dem::PhaseTimes::kNames[k]] = sh[k];
    return j;
}

} // namespace ms::io
