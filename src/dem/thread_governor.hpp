#pragma once
// How many of a run's threads the engine's parallel regions use, chosen from
// the measured time per step.
//
// Why: a step has a few barriers, and at each one every thread waits for the
// slowest. When another process holds one of two cores, the thread that lost
// its core arrives late at every barrier and two threads run about twice as
// slow as one (measured: 0.46 M against 0.88 M particle-steps/s). A waiting
// policy that yields does not help a quiet machine (it cost 2.5x there). So
// the governor measures instead: it runs epochs of steps at the current team
// size, now and then one epoch at another size, and keeps the faster. A step
// is bitwise the same for any team size, so the choice changes speed only.
#include <array>
#include <cstdint>

namespace ms::dem {

class ThreadGovernor {
  public:
    static constexpr int kMaxCandidates = 8;

    /// max_threads: the threads the run was given; adaptive = false keeps
    /// exactly that many (benchmarks of scaling, tests).
    void reset(int max_threads, bool adaptive);
    /// Threads for the next step's parallel regions.
    int team() const { return team_[cur_]; }
    int max_threads() const { return team_[0]; }
    bool adaptive() const { return adaptive_; }
    /// Wall-clock seconds of the step just taken (at team()).
    void record_step(double wall_s);
    /// Steps taken so far at each team size (index: team size, 0 unused).
    std::uint64_t steps_at(int team) const;
    /// Team switches so far.
    std::uint64_t switches() const { return switches_; }

    // An epoch is at least this many steps and this much wall time: long
    // enough to average over several list rebuilds (one per ~5 steps on a
    // tumbling load), short enough to react within a second.
    static constexpr std::uint64_t kEpochMinSteps = 64;
    static constexpr double kEpochMinSeconds = 0.2;
    // A probe at another size must win by this much to switch: epoch times
    // scatter by a few per cent on a quiet machine.
    static constexpr double kSwitchMargin = 0.9;
    // Two epochs in a row this much slower than the best at the current size
    // since the last switch (the load on the machine changed) start a probe
    // at once. Two, and 1.5: epochs on a quiet virtual machine scatter by
    // 30 %, and each probe costs more than its own steps (the idle thread
    // sleeps, and its caches go cold).
    static constexpr double kTriggerRatio = 1.5;
    static constexpr int kTriggerEpochs = 2;
    // Epochs between probes: the first comes soon (a core may be taken from
    // the start), then each failed probe makes the wait 4x longer, to a
    // probe share below 1 % on a steady machine.
    static constexpr int kFirstInterval = 2, kIntervalGrowth = 4, kMaxInterval = 128;
    // A probe epoch is half as long: it only has to tell 2x from 1x.
    static constexpr std::uint64_t kProbeMinSteps = 32;
    static constexpr double kProbeMinSeconds = 0.05;

  private:
    void end_epoch(double mean_step_s);
    bool adaptive_ = false;
    int n_cand_ = 1;
    std::array<int, kMaxCandidates> team_{1};  // candidate sizes, team_[0] = max
    std::array<std::uint64_t, 65> steps_at_{}; // by team size, up to 64 threads counted
    int cur_ = 0;                              // index of the current size
    int home_ = 0;                             // size returned to after a probe
    int next_probe_ = 1;                       // candidate probed next (round robin)
    bool probing_ = false;
    double home_time_ = 0; // mean step time of the home size's last epoch
    double home_best_ = 0; // its best since the last switch
    int interval_ = kFirstInterval, epochs_since_probe_ = 0, slow_epochs_ = 0;
    std::uint64_t epoch_steps_ = 0;
    double epoch_s_ = 0;
    std::uint64_t switches_ = 0;
};

} // namespace ms::dem
