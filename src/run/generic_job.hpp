#pragma once
// `millsense simulate` for generic scenes (no [mill] table): the World built
// from the case's particles, blocks and walls, stepped to end_time_s, with
// groups.csv, VTK and particle CSV frames as the case asks.
#include "io/case_spec.hpp"
#include "run/run_options.hpp"

namespace ms::run {

/// Returns the exit code (0 done, kExitUnstable, 130/143 stopped by SIGINT/SIGTERM after a checkpoint).
int run_generic_case(const io::CaseSpec& c, const SimulateOptions& opts);

} // namespace ms::run
