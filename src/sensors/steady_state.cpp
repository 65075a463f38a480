#include "sensors/steady_state.hpp"

#include <cmath>

#include "common/error.hpp"

namespace ms::sensors {

bool SteadyStateDetector::add_revolution(double mean_torque) {
    means_.push_back(mean_torque);
    const int n = static_cast<int>(means_.size());
    // agreement is tested first: means that agree at the last allowed
    // revolution are a detected steady state, not a forced one
    if (n >= 2 && n >= min_ + 1) {
        const double a = means_[n - 2], b = means_[n - 1];
        const double scale = std::max(std::abs(a), std::abs(b));
        if (scale == 0 || std::abs(a - b) <= tol_ * scale) return true;
    }
    if (n >= max_) {
        forced_ = true;
        return true;
    }
    return false;
}

std::vector<double> SteadyStateDetector::state() const {
    std::vector<double> s{forced_ ? 1.0 : 0.0};
    s.insert(s.end(), means_.begin(), means_.end());
    return s;
}

void SteadyStateDetector::set_state(const std::vector<double>& s) {
    if (s.empty()) throw Error("checkpoint steady-state detector state is empty");
    forced_ = s[0] != 0;
    means_.assign(s.begin() + 1, s.end());
}

} // namespace ms::sensors
