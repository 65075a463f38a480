#pragma once
// `millsense sweep`: simulate + analyze every condition of a sweep file as
// child processes, several side by side, resumable, shareable among MPI
// ranks and job-array shards. `millsense sweep-merge`: one summary from all
// finished cases. Layout and semantics: sweep_state.hpp and docs/sweep.md.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sweep/sweep_spec.hpp"

namespace ms::sweep {

struct SweepOptions {
    std::string sweep_file;
    std::string out_dir;
    int jobs = 0;               // cases side by side; 0: one per core of this process (or MPI rank)
    int threads = 0;            // OpenMP threads per case; 0: cores / jobs
    std::optional<Shard> shard; // --shard i/n
    bool merge_only = false;    // only build the summary from the finished cases
    bool dry_run = false;       // list this process's cases and their state; run and write nothing
    bool reanalyze = false;     // analyse this process's finished cases again (simulations kept)
    /// --skip-collected DIR: conditions with a row in DIR/summary.csv (a collected study,
    /// scripts/collect-study.sh) are not run: a study continues on a machine without its runs.
    std::string skip_collected;
};

/// The (speed_frac, fill_frac) pairs of a collected study's summary.csv (ms::Error without one).
std::vector<std::pair<double, double>> collected_conditions(const std::string& study_dir);

/// Exit code: 0 if every case of this process (all ranks under MPI) finished, 1 otherwise.
int run_sweep(const SweepOptions& opt);
/// Build DIR/summary.{csv,json} from every finished case. Exit code 0 if the
/// sweep is complete, 1 if cases are missing or failed (the summary is written anyway).
int merge_sweep(const std::string& sweep_dir);

/// Cores this process may use: its CPU affinity set, divided among the MPI
/// ranks of the node when the launcher did not bind them.
int available_cores(int ranks_on_node = 1);

} // namespace ms::sweep
