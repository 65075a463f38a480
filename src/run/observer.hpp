#pragma once
// What the run driver (run/driver.hpp) steps and what it calls after each
// step. A run is one Scene (a World and when it is done) plus Observers that
// read the World and write outputs, each on its own Trigger. Every observer
// keeps its own state for checkpoints, so a resumed run continues each of
// them bit for bit.
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/health.hpp"
#include "dem/world.hpp"
#include "io/run_folder.hpp"
#include "run/trigger.hpp"

namespace ms::run {

/// What observers see of the run.
struct RunContext {
    dem::World& world;
    io::RunLog& log;
    std::string dir;      // the run folder
    bool resumed = false; // this sitting continues from a checkpoint
    dem::HealthLimits
        limits{}; // the full health bounds (an observer that finds a bad value diagnoses with them)
};

/// Thrown by an observer that finds the run unsound (a non-finite signal):
/// the driver stops the run as for a failed health check.
struct RunFailure : std::runtime_error {
    explicit RunFailure(dem::HealthReport r) : std::runtime_error(r.message()), report(std::move(r)) {}
    dem::HealthReport report;
};

class Observer {
  public:
    virtual ~Observer() = default;
    /// Its section in checkpoints: unique within a run, stable across versions.
    virtual std::string name() const = 0;
    /// When after_step() runs.
    virtual Trigger trigger() const { return Trigger::every_step(); }
    /// Before the first step of this sitting (after restore() on resume):
    /// open or reopen files; a new run writes its t = 0 output.
    virtual void begin(RunContext&) {}
    virtual void after_step(RunContext&) = 0;
    /// The state passed the full health check: write out what is held back.
    /// Outputs hold rows until then, so a failed run leaves only sound rows.
    virtual void commit(RunContext&) {}
    /// The run failed: drop what is held since the last commit. Returns what
    /// is kept, for the log ("812 signal rows (3 later rows dropped)"), or "".
    virtual std::string discard(RunContext&) { return {}; }
    /// The run stopped (completed, failed or by a signal): close files.
    virtual void close(RunContext&) {}
    /// The run completed: last outputs, and its entries of summary.json;
    /// warnings go to summary["warnings"] (the driver logs them).
    virtual void finish(RunContext&, nlohmann::json& summary) { (void)summary; }
    /// Its entries of the summary of a failed run.
    virtual void report(nlohmann::json& summary) const { (void)summary; }
    /// Everything after_step() needs to continue bit for bit.
    virtual void save(std::ostream&) const {}
    virtual void restore(std::istream&) {}
};

/// What a run steps: a World set up from a case, and when it is done.
class Scene {
  public:
    virtual ~Scene() = default;
    virtual dem::World& world() = 0;
    /// "mill" or "generic": written into checkpoints, which resume only the same kind.
    virtual std::string kind() const = 0;
    virtual bool done() const = 0;
    /// Simulated time the run is expected to end at (the progress line).
    virtual double end_estimate_s() const = 0;
    /// What the run is doing now, for the progress line ("" if nothing to say).
    virtual std::string phase() const { return {}; }
    /// Bounds of a healthy state (dem/health.hpp).
    virtual dem::HealthLimits health_limits() const = 0;
    /// Lines for the log when the run starts (sizes, condition, threads).
    virtual std::vector<std::string> start_lines(bool resumed) const = 0;
    /// What a new run writes beside case.resolved.toml (the mill's geometry).
    virtual void write_inputs(const std::string& dir) const { (void)dir; }
    /// The scene's part of summary.json, completed or failed: the condition and its sizes.
    virtual nlohmann::json describe() const = 0;
    /// Entries only a completed run has (energies, counts).
    virtual void summarize(nlohmann::json& summary, std::uint64_t steps_this_sitting) const {
        (void)summary, (void)steps_this_sitting;
    }
    /// The log's last line of a completed run.
    virtual std::string done_line(const nlohmann::json& summary) const = 0;
};

} // namespace ms::run
