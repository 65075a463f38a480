#pragma once
// The one run loop of `millsense simulate`, for every kind of scene:
//
//   claim_run_folder()                       a new run claims its folder, a resumed one is checked
//   build the World, the Scene, the observers (run/generic_job, run/mill_job)
//   RunDriver::run():
//     resume: read_checkpoint (World + every observer)  |  new: case.resolved.toml, log
//     observers begin()
//     each step: World::step(); the observers due on this step, in order; done?
//       health (speed and finiteness every step, everything every 100 steps);
//       after a full check: observers commit();
//       checkpoint when due (simulated-time interval, wall-clock interval, a stop signal)
//     completed: observers finish() -> summary.json; checkpoint removed
//     failed: observers discard() and report() -> summary.json with the diagnostic
//
// Observers carry their own trigger (run/trigger.hpp) and checkpoint state.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "io/case_spec.hpp"
#include "run/observer.hpp"
#include "run/progress.hpp"
#include "run/run_options.hpp"

namespace ms::run {

/// Exit code of a run stopped by a failed health check (summary.json says why).
inline constexpr int kExitUnstable = 2;
/// Steps between full health checks (container, overlaps) and wall-clock checkpoint tests.
inline constexpr std::uint64_t kHealthEvery = 100;

/// The folder of the run opts asks for: resume checks it is resumable (not
/// complete); a new run claims it (refused when it holds a run, unless
/// --force) before the slower scene build. Returns the folder.
std::string claim_run_folder(const SimulateOptions& opts);

/// Thread count and governor from --threads / simulation.threads and
/// --fixed-threads. Returns the thread count set (0: all cores).
int apply_thread_options(const SimulateOptions& opts, const io::CaseSpec& c, dem::World& w);

class RunDriver {
  public:
    RunDriver(const io::CaseSpec& c, const SimulateOptions& opts, std::string dir, Scene& scene,
              std::vector<std::unique_ptr<Observer>> observers);
    /// Returns the exit code: 0 completed, kExitUnstable, 128 + signal when
    /// stopped by SIGINT/SIGTERM after a checkpoint. Throws ms::Error for
    /// user errors (a checkpoint that does not belong, a file that cannot be written).
    int run();

  private:
    int fail(const dem::HealthReport& r);
    void checkpoint();
    std::vector<Observer*> observer_list() const;

    const io::CaseSpec& case_;
    const SimulateOptions& opts_;
    std::string dir_;
    Scene& scene_;
    std::vector<std::unique_ptr<Observer>> observers_;
    io::RunLog log_;
    RunContext ctx_;
    std::uint64_t case_fp_;
    double wall_before_ = 0;  // wall time of the earlier sittings of a resumed run
    double last_ckpt_t_ = -1; // simulated time of the last checkpoint (< 0: none)
    std::uint64_t last_good_step_ = 0;
    std::chrono::steady_clock::time_point wall0_; // the start of this sitting
    std::unique_ptr<Progress> progress_;
};

} // namespace ms::run
