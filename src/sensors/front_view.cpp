#include "sensors/front_view.hpp"

#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::sensors {

FrontViewGrid::FrontViewGrid(double half_width_m, double cell_m, double length_m)
    : lo_(-half_width_m), cell_(cell_m), length_(length_m) {
    n_ = static_cast<int>(std::ceil(2 * half_width_m / cell_m));
    const auto nn = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
    vol_.assign(nn, 0);
    vx_.assign(nn, 0);
    vy_.assign(nn, 0);
    sp_.assign(nn, 0);
    cnt_.assign(nn, 0);
}

void FrontViewGrid::add(const dem::Particles& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        const int ix = static_cast<int>(std::floor((p.pos[i].x - lo_) / cell_));
        const int iy = static_cast<int>(std::floor((p.pos[i].y - lo_) / cell_));
        if (ix < 0 || iy < 0 || ix >= n_ || iy >= n_) continue;
        const std::size_t k = static_cast<std::size_t>(iy) * n_ + ix;
        const double r = p.radius[i];
        vol_[k] += 4.0 / 3.0 * kPi * r * r * r;
        vx_[k] += p.vel[i].x;
        vy_[k] += p.vel[i].y;
        sp_[k] += std::hypot(p.vel[i].x, p.vel[i].y);
        cnt_[k] += 1;
    }
    ++samples_;
}

std::vector<double> FrontViewGrid::state() const {
    std::vector<double> s{static_cast<double>(samples_)};
    for (const auto* v : {&vol_, &vx_, &vy_, &sp_, &cnt_})
        s.insert(s.end(), v->begin(), v->end());
    return s;
}

void FrontViewGrid::set_state(const std::vector<double>& s) {
    const std::size_t nn = vol_.size();
    if (s.size() != 1 + 5 * nn) throw Error("checkpoint front-view grid does not match the mill size");
    samples_ = static_cast<std::size_t>(s[0]);
    auto it = s.begin() + 1;
    for (auto* v : {&vol_, &vx_, &vy_, &sp_, &cnt_}) {
        std::copy(it, it + static_cast<std::ptrdiff_t>(nn), v->begin());
        it += static_cast<std::ptrdiff_t>(nn);
    }
}

std::string FrontViewGrid::to_csv() const {
    std::string s = "# time-averaged front view of the load; occupancy = solid volume fraction of the cell "
                    "(cell area x drum length); velocities are particle means in the cell, m/s\n";
    s += "x_m,y_m,occupancy,vx_m_s,vy_m_s,speed_m_s\n";
    const double cell_vol = cell_ * cell_ * length_;
    const double ns = samples_ ? static_cast<double>(samples_) : 1.0;
    for (int iy = 0; iy < n_; ++iy)
        for (int ix = 0; ix < n_; ++ix) {
            const std::size_t k = static_cast<std::size_t>(iy) * n_ + ix;
            const double c = cnt_[k] > 0 ? cnt_[k] : 1.0;
            s += fmt::format("{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f}\n", lo_ + (ix + 0.5) * cell_,
                             lo_ + (iy + 0.5) * cell_, vol_[k] / cell_vol / ns, vx_[k] / c, vy_[k] / c,
                             sp_[k] / c);
        }
    return s;
}

} // namespace ms::sensors
