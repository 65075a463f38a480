#pragma once
// Which millsense made a result: the version (project() in CMakeLists.txt;
// checkpoints refuse to resume across versions) and the git commit of the
// build (written into summary.json, analysis.json and a sweep's DONE, so a
// study run over several builds says which step came from which).
#include "common/version.hpp" // kMillsenseVersion

namespace ms {

/// `git describe --always --dirty` of the source tree at build time, or "unknown".
const char* millsense_commit();

} // namespace ms
