#pragma once
// `millsense simulate` for generic scenes (no [mill] table): build the world,
// step to end_time, write outputs at their intervals, checkpoint, resume.
#include "io/case_spec.hpp"
#include "io/simulate_options.hpp"

namespace ms::io {

/// Returns the exit code (0 done, 130/143 stopped by SIGINT/SIGTERM after a checkpoint).
int run_generic_case(const CaseSpec& c, const SimulateOptions& opts);

/// FNV-1a 64 of the resolved case without its source line: identifies the
/// case a checkpoint belongs to, whichever file it was read from.
std::uint64_t case_fingerprint(const CaseSpec& c);

} // namespace ms::io
