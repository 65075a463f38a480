#include "sensors/power_meter.hpp"

#include <algorithm>

#include "common/error.hpp"

namespace ms::sensors {

void WindowSums::begin(const dem::World& w) {
    *this = WindowSums{};
    t0_ = w.time();
    const dem::EnergyReport e = w.energy();
    drive0_ = e.drive_work_j;
    diss0_ = e.dissipated_j;
    mech0_ = e.kinetic_j + e.potential_j;
}

void WindowSums::add_step(const dem::World& w, const SensorLayout& layout, double dt) {
    const auto& L = w.group_loads();
    ring_ += ring_torque_nm(layout, L) * dt;
    c1_ += L[layout.cover1].torque_axis * dt;
    c2_ += L[layout.cover2].torque_axis * dt;
    time_ += dt;
    if (++steps_ % 200 == 0) {
        const dem::World::OverlapStats o = w.overlap_stats();
        overlap_sum_ += o.mean_ratio;
        overlap_max_ = std::max(overlap_max_, o.max_ratio());
        ++overlap_n_;
    }
}

WindowResult WindowSums::result(const dem::World& w, double omega) const {
    WindowResult r;
    if (time_ <= 0) return r;
    r.p_ring_w = -ring_ / time_ * omega;
    r.p_cover1_w = -c1_ / time_ * omega;
    r.p_cover2_w = -c2_ / time_ * omega;
    const dem::EnergyReport e = w.energy();
    const double span = w.time() - t0_;
    r.drive_power_w = (e.drive_work_j - drive0_) / span;
    r.dissipation_w = (e.dissipated_j - diss0_) / span;
    r.energy_change_w = (e.kinetic_j + e.potential_j - mech0_) / span;
    const dem::World::OverlapStats o = w.overlap_stats();
    r.mean_overlap_ratio = overlap_n_ ? overlap_sum_ / static_cast<double>(overlap_n_) : o.mean_ratio;
    r.max_overlap_ratio = std::max(overlap_max_, o.max_ratio());
    return r;
}

std::vector<double> WindowSums::state() const {
    return {t0_,
            time_,
            ring_,
            c1_,
            c2_,
            drive0_,
            diss0_,
            mech0_,
            overlap_sum_,
            overlap_max_,
            static_cast<double>(overlap_n_),
            static_cast<double>(steps_)};
}

void WindowSums::set_state(const std::vector<double>& s) {
    if (s.size() != 12) throw Error("checkpoint window sums have the wrong size");
    t0_ = s[0], time_ = s[1], ring_ = s[2], c1_ = s[3], c2_ = s[4];
    drive0_ = s[5], diss0_ = s[6], mech0_ = s[7], overlap_sum_ = s[8], overlap_max_ = s[9];
    overlap_n_ = static_cast<std::size_t>(s[10]);
    steps_ = static_cast<std::size_t>(s[11]);
}

} // namespace ms::sensors
