#pragma once
// The mill path of `millsense simulate`: a case with a [mill] table. The
// command (cli/cmd_simulate.cpp) parses the case and calls this; the folder
// rules (no overwrite without --force, --resume) are the same as for generic
// scenes (io/run_folder.hpp).
#include "io/case_spec.hpp"
#include "io/simulate_options.hpp"

namespace ms::sensors {

using SimulateOptions = ms::io::SimulateOptions;

/// Exit code of a run stopped by a failed health check (summary.json says why).
inline constexpr int kExitUnstable = 2;

/// Run (or with opts.dry_run only resolve and build) one mill condition.
/// Returns the process exit code; throws ms::Error for user errors.
int run_mill_case(const ms::io::CaseSpec& c, const SimulateOptions& opts);

} // namespace ms::sensors
