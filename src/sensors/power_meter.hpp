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
    /// Every sum, exactly (checkpoints); counts are stored as doubles (exact below 2^53).
    std::vector<double> state() const;
    void set_state(const std::vector<double>& s);

  private:
    double t0_ = 0, time_ = 0, ring_ = 0, c1_ = 0, c2_ = 0;
    double drive0_ = 0, diss0_ = 0, mech0_ = 0;
    double overlap_sum_ = 0, overlap_max_ = 0;
    std::size_t overlap_n_ = 0, steps_ = 0;
};

} // namespace ms::sensors
