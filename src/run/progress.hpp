#pragma once
// Progress of a run (generic or mill). On a terminal: one line redrawn in place,
//   t = 0.512/2.000 s   37 %  ETA 1m12s  4.10 M particle-steps/s
// otherwise (a log file, CI): the same text as a log line every 10 s, or every
// minute when quiet (sweep children: `tail DIR/cases/NAME/log.txt` shows how
// far a case is). With a json path, RUN_DIR/progress.json is written
// atomically at most every 10 s for scripts and the sweep's status line.
// ETA and rate count this sitting only: a resumed run started at t_start.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "io/run_folder.hpp"

namespace ms::run {

using io::RunLog;

std::string format_duration(double seconds); // "1m12s", "2h03m", "8.2s"

struct ProgressOptions {
    bool quiet = false;       // no live line; a log line a minute
    bool force_plain = false; // log lines even on a terminal
    std::string json_path;    // progress.json ("" = none)
};

class Progress {
  public:
    /// log may be null (progress then goes to stderr only).
    Progress(double t_start_s, double t_end_s, RunLog* log, ProgressOptions opt = {});
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    /// A run whose end is an estimate (a mill run's steady state) moves it.
    void set_end(double t_end_s) { t_end_ = t_end_s; }
    /// Text appended to the line when it is printed (the run's phase), asked only then.
    void set_note(std::function<std::string()> note) { note_ = std::move(note); }
    /// Cheap to call every step: reads the clock every 64 calls, prints only when due.
    void update(double t_s, std::uint64_t particle_steps);
    /// Clears the live line and logs a final one with the wall time.
    void finish(double t_s, std::uint64_t particle_steps);
    /// Clears the live line only (a run that stops with its own message).
    void stop();
    double elapsed_s() const;
    std::string line(double t_s, std::uint64_t particle_steps) const;
    /// What progress.json holds.
    nlohmann::json status(double t_s, std::uint64_t particle_steps) const;
    static void clear_line(void* self);

  private:
    using Clock = std::chrono::steady_clock;
    double t_start_, t_end_;
    RunLog* log_;
    std::function<std::string()> note_;
    ProgressOptions opt_;
    bool tty_;
    Clock::time_point start_, last_line_, last_file_;
    bool line_shown_ = false;
    std::uint32_t calls_ = 0;
};

/// RUN_DIR/progress.json of a running (or interrupted) run.
std::string progress_path(const std::string& run_dir);

/// Fraction of the run's simulated time done, from RUN_DIR/progress.json;
/// -1 when there is none or it does not parse.
double progress_fraction(const std::string& run_dir);

} // namespace ms::run
