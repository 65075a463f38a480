#pragma once
// Which millsense made a result: the version (project() in CMakeLists.txt;
// checkpoints refuse to resume across versions) and the git commit of the
// build (written into summary.json, analysis.json and a sweep's DONE, so a
// study run over several builds says which step came from which).
#include <nlohmann/json.hpp>

#include "common/version.hpp" // kMillsenseVersion

namespace ms {

/// `git describe --always --dirty` of the source tree at build time, or "unknown".
const char* millsense_commit();

/// A hash of the sources that decide what a step computes (engine, mill
/// geometry and filling, case defaults) and of the compile flags: two builds
/// with the same digest step a state to the same bits.
const char* millsense_physics_digest();

/// {"version", "commit"}: the "millsense" block of every result file.
inline nlohmann::json build_json() {
    return {{"version", kMillsenseVersion}, {"commit", millsense_commit()}};
}

} // namespace ms
