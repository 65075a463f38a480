#pragma once
// DIR/summary.csv and DIR/summary.json: one row per finished condition, from
// each case's summary.json (simulate) and analysis/analysis.json (analyze).
// Both files are written atomically, so a reader never sees half a table.
#include <array>
#include <string>
#include <vector>

#include "common/file_schema.hpp"
#include "sweep/sweep_spec.hpp"
#include "sweep/sweep_state.hpp"

namespace ms::sweep {

/// The summary columns, in order (common/file_schema.hpp).
using schema::kSummaryColumns;

struct SummaryRow {
    SweepCase c;
    std::array<double, kSummaryColumns.size()> values{}; // NaN where a run did not report the value
    std::string simulated_by, analysed_by; // git commit of the build of each step ("" if not recorded)
};

/// The row of a finished case. Throws ms::Error if its JSON files are missing or unreadable.
SummaryRow read_summary_row(const std::string& sweep_dir, const SweepCase& c);

struct SweepSummary {
    std::vector<SummaryRow> rows;     // finished cases, grid order
    std::vector<CaseFailure> failed;  // recorded failures (or unreadable finished cases)
    std::vector<std::string> missing; // neither finished nor failed (not run, or interrupted)
    int total = 0;
    bool complete() const { return failed.empty() && missing.empty(); }
};

SweepSummary collect_summary(const std::string& sweep_dir, const std::vector<SweepCase>& cases);
std::string summary_csv(const SweepSummary& s);
/// Writes DIR/summary.csv and DIR/summary.json.
void write_summary(const std::string& sweep_dir, const SweepSummary& s, const std::string& base_case);

} // namespace ms::sweep
