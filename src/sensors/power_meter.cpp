#include "sensors/power_meter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

void WindowSums::close_batch(double omega) {
    const double dt = time_ - batch_time0_;
    if (!(dt > 0)) return;
    const double mill = ring_ + c1_ + c2_;
    batch_ring_w_.push_back(-(ring_ - batch_ring0_) / dt * omega);
    batch_mill_w_.push_back(-(mill - batch_mill0_) / dt * omega);
    batch_ring0_ = ring_, batch_mill0_ = mill, batch_time0_ = time_;
}

double BatchError::ring_rel() const {
    return ring_mean_w != 0 ? ring_stderr_w / std::abs(ring_mean_w) : std::numeric_limits<double>::infinity();
}
double BatchError::mill_rel() const {
    return mill_mean_w != 0 ? mill_stderr_w / std::abs(mill_mean_w) : std::numeric_limits<double>::infinity();
}

BatchError batch_error(const std::vector<double>& ring_w, const std::vector<double>& mill_w) {
    BatchError e;
    e.n = static_cast<int>(std::min(ring_w.size(), mill_w.size()));
    const auto stats = [&](const std::vector<double>& x, double& mean, double& se) {
        const auto n = static_cast<std::size_t>(e.n);
        mean = 0;
        for (std::size_t k = 0; k < n; ++k)
            mean += x[k] / static_cast<double>(n);
        double ss = 0;
        for (std::size_t k = 0; k < n; ++k)
            ss += (x[k] - mean) * (x[k] - mean);
        se = n >= 2 ? std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n))
                    : std::numeric_limits<double>::quiet_NaN();
    };
    stats(ring_w, e.ring_mean_w, e.ring_stderr_w);
    stats(mill_w, e.mill_mean_w, e.mill_stderr_w);
    return e;
}

WindowVerdict sized_window_verdict(const std::vector<double>& ring_w, const std::vector<double>& mill_w,
                                   double target, int min_revs, int max_revs) {
    const BatchError e = batch_error(ring_w, mill_w);
    if (e.n < min_revs) return WindowVerdict::Continue;
    if (e.ring_rel() <= target && e.mill_rel() <= target) return WindowVerdict::TargetMet;
    return e.n >= max_revs ? WindowVerdict::MaxReached : WindowVerdict::Continue;
}

int sized_window_forecast(const std::vector<double>& ring_w, const std::vector<double>& mill_w, double target,
                          int min_revs, int max_revs) {
    const BatchError e = batch_error(ring_w, mill_w);
    const int lo = std::min(std::max(e.n, min_revs), max_revs);
    if (e.n < 2 || !(target > 0)) return lo;
    const double worst = std::max(e.ring_rel(), e.mill_rel());
    if (!std::isfinite(worst)) return max_revs;
    const double needed = std::ceil(e.n * (worst / target) * (worst / target) - 1e-9);
    return static_cast<int>(std::clamp(needed, static_cast<double>(lo), static_cast<double>(max_revs)));
}

std::vector<double> WindowSums::state() const {
    std::vector<double> s{t0_,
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
                          static_cast<double>(steps_),
                          batch_ring0_,
                          batch_mill0_,
                          batch_time0_,
                          static_cast<double>(batch_ring_w_.size())};
    s.insert(s.end(), batch_ring_w_.begin(), batch_ring_w_.end());
    s.insert(s.end(), batch_mill_w_.begin(), batch_mill_w_.end());
    return s;
}

void WindowSums::set_state(const std::vector<double>& s) {
    if (s.size() < 16) throw Error("checkpoint window sums have the wrong size");
    const auto nb = static_cast<std::size_t>(s[15]);
    if (s.size() != 16 + 2 * nb) throw Error("checkpoint window sums have the wrong size");
    t0_ = s[0], time_ = s[1], ring_ = s[2], c1_ = s[3], c2_ = s[4];
    drive0_ = s[5], diss0_ = s[6], mech0_ = s[7], overlap_sum_ = s[8], overlap_max_ = s[9];
    overlap_n_ = static_cast<std::size_t>(s[10]);
    steps_ = static_cast<std::size_t>(s[11]);
    batch_ring0_ = s[12], batch_mill0_ = s[13], batch_time0_ = s[14];
    batch_ring_w_.assign(s.begin() + 16, s.begin() + 16 + static_cast<std::ptrdiff_t>(nb));
    batch_mill_w_.assign(s.begin() + 16 + static_cast<std::ptrdiff_t>(nb), s.end());
}

} // namespace ms::sensors
