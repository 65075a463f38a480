#pragma once
// A sweep file: one base case and a grid of operating conditions (paper
// Table 1 by default) or an explicit list of them. Parsing and the case list live here; running them is
// sweep_runner's job.
#include <array>
#include <string>
#include <vector>

#include "io/case_spec.hpp"

namespace ms::sweep {

/// One operating condition of the sweep. index is the position in the grid
/// (speed-major: index = i_speed * n_fills + i_fill) or in the `conditions`
/// list; it decides the shard and the MPI rank that runs the case.
struct SweepCase {
    int index = 0;
    std::string name; // folder name under DIR/cases, e.g. "c75-j30" or "c75-j27.5"
    double speed_frac = 0, fill_frac = 0;
};

struct SweepSpec {
    std::string source_path;         // the sweep file as given (for messages)
    std::string base_case;           // absolute path of the base case
    std::vector<double> speeds_frac; // fractions of critical speed
    std::vector<double> fills_frac;  // fractions of the internal volume
    /// `conditions`: an explicit list of (speed, fill) pairs instead of the
    /// grid speeds x fills (which then hold the distinct values, for the
    /// manifest); index = position in the list.
    std::vector<std::array<double, 2>> conditions;
    std::vector<std::string> sets;         // "KEY=VALUE" passed as --set to every simulate
    std::vector<std::string> analyze_args; // extra arguments of every `analyze`
    /// Order in which the cases run (not their index, names or shards):
    /// "grid" (speed-major) or "coarse_first" (corners, then the centre lines,
    /// then ever finer bisections of each axis), so that a sweep spanning
    /// several sittings covers the whole grid coarsely before it refines it.
    std::string order = "grid";
    /// FNV-1a 64 of the base case file's bytes when the sweep file was read:
    /// the manifest keeps it, so a study is never resumed, nor continued by a
    /// running sweep, on a base case edited in between.
    std::string base_case_digest;
};

/// Hex FNV-1a 64 of a file's bytes (a change detector, not a security hash).
std::string file_digest(const std::string& path);

/// Table 1 of the paper: 55..95 % of critical speed in steps of 5 %, and
/// 25..45 % fill in steps of 2.5 %.
std::vector<double> table1_speeds_frac();
std::vector<double> table1_fills_frac();

/// Values from, from+step, ..., to (inclusive, to within step/1000), rounded
/// to 1e-9 so that 0.55 + 2 * 0.05 prints as 0.65.
std::vector<double> grid_range(double from, double to, double step);

/// Read and validate a sweep file (format: docs/sweep.md). Throws ms::Error
/// naming file, line and key.
SweepSpec load_sweep(const std::string& path);
SweepSpec parse_sweep(const std::string& toml_text, const std::string& path);

/// "c<speed %>-j<fill %>", trailing zeros dropped: c75-j30, c72.5-j27.5.
std::string case_name(double speed_frac, double fill_frac);
std::vector<SweepCase> sweep_cases(const SweepSpec& s);

/// The base case resolved for condition c: its speed and fill, then the
/// sweep's `set` overrides (the case every child process of c runs). Throws
/// ms::Error (a value out of range, an unknown key).
io::CaseSpec load_sweep_case(const SweepSpec& s, const SweepCase& c);

/// Bisection level of each of n axis positions: the ends are level 0, the
/// middle level 1, the quarter points level 2, ... (n = 9: 0 3 2 3 1 3 2 3 0).
std::vector<int> bisection_levels(int n);

/// `cases` (a subset of sweep_cases(s)) in the order they should run, as
/// set by s.order. "coarse_first" sorts by the larger of the two axis levels
/// (3 x 3, then 5 x 5, ...), then by the fill's level, the speed's level and
/// the index: within a level the speed curves of the fills already covered are
/// completed before new fills start (on Table 1, cases 26-45 are the other
/// four speeds at the 5 coarse fills).
std::vector<SweepCase> run_order(const SweepSpec& s, std::vector<SweepCase> cases);

/// --shard i/n: this process runs the cases with index % n == i.
struct Shard {
    int index = 0, count = 1;
};
Shard parse_shard(const std::string& text); // "i/n", 0 <= i < n; throws ms::Error
inline bool in_shard(int case_index, Shard s) {
    return case_index % s.count == s.index;
}

} // namespace ms::sweep
