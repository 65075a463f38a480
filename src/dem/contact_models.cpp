#include "dem/contact_models.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

namespace ms::dem {

double linear_damping_ratio(double e) {
    if (e >= 1) return 0;
    const double l = std::log(e);
    return -l / std::sqrt(l * l + kPi * kPi);
}

// Dimensionless Hertz impact: m = 1, K = 1 (Fn = K d^1.5), v0 = 1. With
// Sn = 1.5 K sqrt(d), the EDEM damping force is c sqrt(1.5) d^0.25 ddot with
// c = 2 sqrt(5/6) beta. The problem is self-similar in v0, m and K, so the
// restitution depends on beta alone. The force is clipped at zero, as in the
// engine, so the calibration sees exactly the engine's law.
static double hertz_restitution(double beta) {
    const double c = detail::kHertzDampingCoeff * beta * std::sqrt(1.5);
    auto acc = [c](double d, double ddot) {
        if (d <= 0) return 0.0;
        const double sd = std::sqrt(d);
        const double f = d * sd + c * std::sqrt(sd) * ddot;
        return -std::max(f, 0.0);
    };
    // contact time for v0 = 1, m = K = 1 is ~3.2; 20000 RK4 steps are ample
    const double h = 2e-4;
    double d = 0, v = 1; // v = ddot, approaching
    for (int k = 0; k < 200000; ++k) {
        const double k1d = v, k1v = acc(d, v);
        const double k2d = v + 0.5 * h * k1v, k2v = acc(d + 0.5 * h * k1d, v + 0.5 * h * k1v);
        const double k3d = v + 0.5 * h * k2v, k3v = acc(d + 0.5 * h * k2d, v + 0.5 * h * k2v);
        const double k4d = v + h * k3v, k4v = acc(d + h * k3d, v + h * k3v);
        d += h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (d <= 0 && v < 0) return -v;
    }
    return 0;
}

double hertz_damping_ratio(double e) {
    if (e >= 1) return 0;
    // the same e is asked for by every material pair and test: remember it
    static std::mutex mutex;
    static std::map<double, double> cache;
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(e); it != cache.end()) return it->second;
    double lo = 0, hi = 5.0; // restitution falls monotonically with beta
    for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (hertz_restitution(mid) > e)
            lo = mid;
        else
            hi = mid;
    }
    const double beta = 0.5 * (lo + hi);
    cache.emplace(e, beta);
    return beta;
}

double hertz_contact_time(double m_eff, double r_eff, double e_star, double v) {
    return 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * v), 0.2);
}

double rayleigh_time(double radius, double density, double youngs, double poisson) {
    const double g = youngs / (2 * (1 + poisson));
    return kPi * radius * std::sqrt(density / g) / (0.1631 * poisson + 0.8766);
}

double steps_for_restitution(double e) {
    // (e, steps) measured: (0.44, 10), (0.69, 6), (0.91, 4)
    if (e >= 0.91) return 4;
    if (e >= 0.69) return 4 + (0.91 - e) / (0.91 - 0.69) * 2;
    if (e >= 0.44) return 6 + (0.69 - e) / (0.69 - 0.44) * 4;
    return std::min(20.0, 10 + (0.44 - e) / 0.24 * 5); // 15 at e = 0.2 (measured 2.0 % at 13.8)
}

} // namespace ms::dem
