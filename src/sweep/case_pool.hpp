#pragma once
// The local part of a sweep: up to `jobs` cases at a time, each a chain of
// child processes (simulate or simulate --resume, then analyze), with the
// completion and failure records of sweep_state.hpp and progress lines.
#include <string>
#include <vector>

#include "common/stop_signals.hpp"
#include "sweep/sweep_spec.hpp"

namespace ms::sweep {

/// Progress and events: to stderr and appended to DIR/sweep.log (one write
/// per line with O_APPEND, so ranks and shards sharing the folder interleave
/// whole lines).
class SweepLog {
  public:
    SweepLog(const std::string& dir, std::string prefix);
    ~SweepLog();
    SweepLog(const SweepLog&) = delete;
    SweepLog& operator=(const SweepLog&) = delete;
    /// To stderr and DIR/sweep.log; throws ms::Error (once) when the log does not take the line.
    void line(const std::string& msg);

  private:
    std::string prefix_;
    std::string path_;
    int fd_ = -1;
};

/// The pool reads ms::StopSignals (common/stop_signals.hpp), which the sweep
/// installs around it: on SIGINT or SIGTERM it stops starting cases, passes
/// SIGTERM on to the running ones (a mill run checkpoints and exits) and
/// returns once they have ended.
using ms::StopSignals;

struct PoolResult {
    int done = 0, failed = 0, skipped = 0;
    int stopped_by = 0;             // signal that interrupted the pool, 0 if it ran to the end
    bool base_case_changed = false; // new cases were held back: the base case file was edited
};

/// Run the cases (none of them finished yet) with `jobs` at a time and
/// `threads` OpenMP threads each. Must run on the main thread (child death
/// signals follow the thread that forked). reanalyze: the cases are finished
/// ones, analysed again (analyze only, DONE rewritten after it succeeds).
PoolResult run_cases(const SweepSpec& spec, const std::string& sweep_dir, const std::vector<SweepCase>& todo,
                     int jobs, int threads, SweepLog& log, bool reanalyze = false);

/// Every condition must be a valid case before anything starts. Throws ms::Error naming the condition.
void validate_cases(const SweepSpec& s, const std::vector<SweepCase>& cases);

} // namespace ms::sweep
