#pragma once
// The sweep's time left. Conditions differ in cost by more than 2x (SetupD100:
// 8,454 to 15,215 balls; a revolution at 55 % of critical lasts 1.7 times one
// at 95 %, and the run is a number of revolutions), so "time per case x cases
// left" misleads, worst of all right after a restart, when the first case to
// finish had run mostly in an earlier sitting. Each condition's cost is
// estimated before it runs in ball-seconds (balls x expected simulated time);
// finished cases give the wall seconds per estimated ball-second.
#include <string>
#include <vector>

#include "mill/mill_spec.hpp"
#include "sweep/sweep_spec.hpp"

namespace ms::sweep {

/// Revolutions of transient the steady-state detector usually grants (at
/// least 2, then two consecutive revolution means within 3 %): what every
/// SetupD100 condition has taken so far. Only the ETA uses it.
inline constexpr double kExpectedTransientRevolutions = 3;

/// Balls x expected simulated time: settle + ramp + transient + window, the
/// transient being schedule.steady_start_s when the case fixes it.
double expected_ball_seconds(int ball_count, double omega_rad_s, const mill::ScheduleSpec& schedule);

/// expected_ball_seconds of every case, from the base case with the sweep's
/// overrides (the same resolution as validate_cases). Throws ms::Error.
std::vector<double> expected_case_costs(const SweepSpec& s, const std::vector<SweepCase>& cases);

/// A case that is running: its expected cost, the wall seconds it has taken
/// (all sittings) and the fraction of its simulated time done (its
/// progress.json; -1 when not known yet).
struct RunningCost {
    double cost = 0, spent_s = 0, fraction = -1;
};

/// Wall seconds per expected ball-second, from finished cases.
class EtaModel {
  public:
    void add(double expected_ball_seconds, double wall_s);
    bool known() const { return cost_ > 0; }
    int cases() const { return n_; }
    /// Seconds until `left_cost` (cases not started) and the running cases
    /// are done at `parallel` cases at a time; -1 while nothing has finished.
    /// A running case has (1 - fraction) of its expected wall time left, or,
    /// before its first progress report, that time minus what it has taken.
    double seconds_left(double left_cost, const std::vector<RunningCost>& running, int parallel) const;

    /// The rate to use: this sitting's once it has kMinCasesThisSitting
    /// finished cases (the machine or --jobs may differ from earlier
    /// sittings), else earlier and this sitting's cases pooled: one case,
    /// finished right after a restart and slowed by whatever shared the
    /// machine, doubled the SetupD100 ETA on its own.
    static EtaModel choose(const EtaModel& earlier, const EtaModel& this_sitting);
    static constexpr int kMinCasesThisSitting = 3;

  private:
    double cost_ = 0, wall_ = 0;
    int n_ = 0;
};

/// Before any case has finished: the running cases' own pace, a case that is
/// a fraction f into its run having spent f of its cost in its wall seconds
/// (from kMinRunningFraction on, so that a first progress report does not set it alone).
EtaModel eta_from_running(const std::vector<RunningCost>& running);
inline constexpr double kMinRunningFraction = 0.02;

/// An EtaModel seeded from the cases already finished in the sweep folder
/// (their summary.json: ball_count, omega_rad_s and the wall time of all
/// their sittings), so the first progress line after a restart has an ETA.
EtaModel eta_from_finished(const std::string& sweep_dir, const mill::ScheduleSpec& schedule);

/// The schedule the sweep's cases run (base case with the sweep's --set overrides).
mill::ScheduleSpec sweep_schedule(const SweepSpec& s);

} // namespace ms::sweep
