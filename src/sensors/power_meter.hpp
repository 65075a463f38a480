#pragma once
// The power meter of a mill run (paper eqs. 4-7): over the analysis window,
// the mean axial torques on the ring and on each cover, turned into the
// power the drive delivers to the charge, beside the engine's own energy
// counters (drive work, dissipation, stored energy) that check it.
#include <vector>

#include "dem/world.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::sensors {

struct WindowResult {
    double p_ring_w = 0, p_cover1_w = 0, p_cover2_w = 0; // -mean(tz) * omega
    double drive_power_w = 0;                            // mean power delivered by the walls (engine counter)
    double dissipation_w = 0;                            // mean power dissipated in contacts
    double energy_change_w = 0; // d(kinetic + potential)/dt over the window (~0 in steady state)
    double mean_overlap_ratio = 0, max_overlap_ratio = 0;
};

/// Batch means of a window: one batch per revolution, the standard error of
/// the window's mean as sd / sqrt(n) (batches of whole revolutions are nearly
/// independent; docs/sweep.md, "Error bars").
struct BatchError {
    int n = 0;
    double ring_mean_w = 0, ring_stderr_w = 0, mill_mean_w = 0, mill_stderr_w = 0;
    double ring_rel() const;
    double mill_rel() const;
};
BatchError batch_error(const std::vector<double>& ring_w, const std::vector<double>& mill_w);

/// The sized window's rule after `n` complete revolutions (n = ring_w.size()):
/// go on below min_revs; stop once both relative standard errors are at most
/// target (TargetMet) or at max_revs (MaxReached).
enum class WindowVerdict { Continue, TargetMet, MaxReached };
WindowVerdict sized_window_verdict(const std::vector<double>& ring_w, const std::vector<double>& mill_w,
                                   double target_rel, int min_revs, int max_revs);

/// Revolutions a sized window is likely to need, from its batches so far, for
/// a progress line's end estimate (the verdict above decides the real end):
/// the standard error falls as 1 / sqrt(n), so n (e / target)^2 for the larger
/// of the two relative errors, rounded up, within [max(n, min_revs), max_revs];
/// min_revs while fewer than two batches give no error.
int sized_window_forecast(const std::vector<double>& ring_w, const std::vector<double>& mill_w,
                          double target_rel, int min_revs, int max_revs);

/// Sums over the analysis window: torques (for P_DEM, eqs. 4-7), energy
/// counters and overlap statistics.
class WindowSums {
  public:
    void begin(const dem::World& w);
    void add_step(const dem::World& w, const SensorLayout& layout, double dt);
    WindowResult result(const dem::World& w, double omega_rad_s) const;
    /// P_DEM,Mill so far (cheap: the torque sums only), W; 0 before the first step.
    double mill_power_w(double omega_rad_s) const {
        return time_ > 0 ? -(ring_ + c1_ + c2_) / time_ * omega_rad_s : 0;
    }
    /// Ends a batch (a revolution): its mean ring and mill powers are kept.
    void close_batch(double omega_rad_s);
    const std::vector<double>& batch_ring_w() const { return batch_ring_w_; }
    const std::vector<double>& batch_mill_w() const { return batch_mill_w_; }
    /// Every sum, exactly (checkpoints); counts are stored as doubles (exact below 2^53).
    std::vector<double> state() const;
    void set_state(const std::vector<double>& s);

  private:
    double batch_ring0_ = 0, batch_mill0_ = 0, batch_time0_ = 0; // the sums at the last batch's end
    std::vector<double> batch_ring_w_, batch_mill_w_;
    double t0_ = 0, time_ = 0, ring_ = 0, c1_ = 0, c2_ = 0;
    double drive0_ = 0, diss0_ = 0, mech0_ = 0;
    double overlap_sum_ = 0, overlap_max_ = 0;
    std::size_t overlap_n_ = 0, steps_ = 0;
};

} // namespace ms::sensors
