#pragma once
// The mill job: build the SetupD100-style scene from a case, fill, settle,
// ramp the drive, detect steady state, record the virtual sensors and the
// powers over whole revolutions, and write the run folder.
#include <string>

#include "io/case_spec.hpp"

namespace ms::sensors {

struct SimulateOptions {
    std::string case_path;
    std::string out_dir;
    std::string resume_dir; // non-empty: continue the run in this folder
    bool force = false;     // allow writing into a folder that holds a run
    int threads = 0;        // 0: OpenMP default
    bool dry_run = false;   // resolve + build geometry, no stepping
    bool json = false;      // with dry_run: print the resolved condition as JSON
    bool quiet = false;
};

/// Run a case that has a [mill] table. Returns the process exit code.
int run_mill_case(const io::CaseSpec& spec, const SimulateOptions& opt);

} // namespace ms::sensors
