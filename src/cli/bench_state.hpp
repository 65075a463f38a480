#pragma once
// The state `millsense bench` times: the SetupD100 mill as a study case is
// after its first revolution at speed (settled, ramped, one or more whole
// revolutions: a cataracting charge with its real list-rebuild rate), made
// once and kept as a run folder (case.resolved.toml + checkpoint.bin) under a
// name that holds the build's physics digest, so a state stepped by another
// engine is never reused and `bench --from` of an older build times the very
// same state.
#include <string>

#include "dem/world.hpp"

namespace ms::cli {

struct BenchCase {
    double speed = 0.75, fill = 0.30;
    double ball_diameter_m = 0.011;
    double skin_fraction = 0.4; // Verlet skin / smallest radius (the engine default)
    double scale = 1;           // drum length x scale at the same fill: scale x the balls
    double revolutions = 1;     // whole revolutions at speed after the ramp
};

/// The bench's mill case as case-file text (SetupD100 defaults, EPSD rolling).
std::string bench_case_text(const BenchCase& c);

/// The folder that holds (or will hold) c's state under state_dir.
std::string bench_state_folder(const std::string& state_dir, const BenchCase& c);

/// Loads c's kept state into w, or makes it (progress on stderr unless quiet)
/// and keeps it. Returns the folder.
std::string load_or_make_bench_state(const std::string& state_dir, const BenchCase& c, dem::World& w,
                                     bool quiet);

/// Default state folder: bench-state/ beside the millsense executable (build/).
std::string default_bench_state_dir();

} // namespace ms::cli
