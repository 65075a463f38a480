#pragma once
// The mill path of `millsense simulate`: a case with a [mill] table. The
// SetupD100 drum (or a user's liner) as rotating walls, the ball load, the
// virtual sensors (signals.csv), the phases up to and through the analysis
// window (summary.json's powers), the front view and VTK output.
#include "dem/world.hpp"
#include "io/case_spec.hpp"
#include "mill/mill_scene.hpp"
#include "run/run_options.hpp"

namespace ms::run {

/// Run (or with opts.dry_run only resolve and build) one mill condition.
/// Returns the process exit code; throws ms::Error for user errors.
int run_mill_case(const io::CaseSpec& c, const SimulateOptions& opts);

/// The case's materials, then the mill's walls, groups and balls into w (not
/// set up: the caller may change settings or load a checkpoint first).
mill::MillScene build_mill_world(const io::CaseSpec& c, dem::World& w);
/// The engine settings of a mill case.
dem::EngineSettings mill_settings(const io::CaseSpec& c);

} // namespace ms::run
