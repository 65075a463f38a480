#pragma once
// What a sweep folder DIR holds and how completion is recorded:
//   DIR/sweep.json             the grid (manifest); a resumed or merged sweep checks against it
//   DIR/cases/<name>/          one run folder per condition (simulate + analysis/)
//   DIR/cases/<name>/DONE      written atomically after simulate AND analyze succeeded: the only
//                              proof that a case is finished
//   DIR/cases/<name>/FAILED    the failed step, its exit status and log tail (removed on retry)
//   DIR/cases/<name>/sweep.log stdout and stderr of the case's simulate and analyze
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep/sweep_spec.hpp"

namespace ms::sweep {

std::string case_dir(const std::string& sweep_dir, const std::string& name);
std::string done_path(const std::string& sweep_dir, const std::string& name);
std::string failed_path(const std::string& sweep_dir, const std::string& name);
std::string case_log_path(const std::string& sweep_dir, const std::string& name);
std::string manifest_path(const std::string& sweep_dir);

bool case_done(const std::string& sweep_dir, const std::string& name);
/// The case's simulate finished: its summary.json says "completed" (written
/// last, atomically, after every other output of the run). cdir: case_dir(...).
bool simulation_completed(const std::string& cdir);

/// The manifest of a sweep: spec (base case, overrides) and its case list.
nlohmann::json manifest_json(const SweepSpec& s, const std::vector<SweepCase>& cases);
/// Write DIR/sweep.json, or check that the one there describes the same
/// sweep (a different grid in the same folder would mix two studies). Throws ms::Error.
void write_or_check_manifest(const std::string& sweep_dir, const nlohmann::json& manifest);
/// Read DIR/sweep.json (for merge): the cases in grid order. Throws ms::Error.
nlohmann::json read_manifest(const std::string& sweep_dir);
std::vector<SweepCase> manifest_cases(const nlohmann::json& manifest);

/// A failed step of a case, as recorded in FAILED.
struct CaseFailure {
    std::string name;
    std::string step;     // "simulate" or "analyze"
    std::string status;   // "exit code 1", "killed by signal 9 (Killed)"
    std::string log_tail; // last lines of sweep.log
};
void record_failure(const std::string& sweep_dir, const CaseFailure& f);
/// The recorded failure, or a failure with an empty step if none is recorded.
CaseFailure read_failure(const std::string& sweep_dir, const std::string& name);
void record_done(const std::string& sweep_dir, const SweepCase& c, double simulate_wall_s,
                 double analyze_wall_s);

} // namespace ms::sweep
