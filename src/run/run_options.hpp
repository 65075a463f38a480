#pragma once
// What `millsense simulate` was asked to do, for the run driver (run/driver)
// and its two scenes (run/generic_job, run/mill_job).
#include <string>
#include <vector>

#include "io/case_spec.hpp"

namespace ms::run {

using io::Override;

struct SimulateOptions {
    std::string case_path;           // the case file as given ("" with --resume: DIR/case.resolved.toml)
    std::string out_dir;             // --out (with --resume: the run folder)
    bool force = false;              // replace a run already in out_dir
    int threads = 0;                 // --threads; 0: the case's simulation.threads (0 there: all cores)
    bool fixed_threads = false;      // --fixed-threads: all of them every step (no thread governor)
    bool dry_run = false;            // resolve and build, run nothing, write nothing
    bool json = false;               // dry run: print one JSON object on stdout
    bool quiet = false;              // no live progress line: a progress log line a minute
    std::string resume_dir;          // --resume: continue the run in this folder from its checkpoint
    std::vector<Override> overrides; // --speed, --fill, --set key=value (already applied to the case)
};

} // namespace ms::run
