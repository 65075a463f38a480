#include "dem/contact_models.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

namespace ms::dem {

namespace {
constexpr double kHertzDampingCoeff = 1.8257418583505538; // 2 sqrt(5/6)
} // namespace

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
    const double c = kHertzDampingCoeff * beta * std::sqrt(1.5);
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
    return 0.5 * (lo + hi);
}

double hertz_contact_time(double m_eff, double r_eff, double e_star, double v) {
    return 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * v), 0.2);
}

double rayleigh_time(double radius, double density, double youngs, double poisson) {
    const double g = youngs / (2 * (1 + poisson));
    return kPi * radius * std::sqrt(density / g) / (0.1631 * poisson + 0.8766);
}

NormalForce HertzMindlin::normal(const PairConstants& p, const ContactState& c, ContactHistory&) {
    NormalForce r;
    const double sqrt_rd = std::sqrt(c.r_eff * c.overlap);
    const double sn = 2 * p.e_star * sqrt_rd;  // dFn/dd
    r.fn_elastic = 2.0 / 3.0 * sn * c.overlap; // 4/3 E* sqrt(R*) d^1.5
    const double eta_n = kHertzDampingCoeff * p.damping_ratio * std::sqrt(sn * c.m_eff);
    const double f_damp = -eta_n * c.vn; // vn < 0 approaching: repulsive
    r.fn = std::max(r.fn_elastic + f_damp, 0.0);
    // dissipation rate of the normal law is (F - F_el) * ddot, with ddot = -vn
    r.dissipated_j = (r.fn - r.fn_elastic) * (-c.vn) * c.dt;
    r.kn_tangent = sn;
    r.kt = 8 * p.g_star * sqrt_rd;
    r.eta_t = kHertzDampingCoeff * p.damping_ratio * std::sqrt(r.kt * c.m_eff);
    return r;
}

NormalForce LinearHysteretic::normal(const PairConstants& p, const ContactState& c, ContactHistory& h) {
    NormalForce r;
    const double kl = p.linear_stiffness_scale * 2 * c.r_eff;
    const double ku = kl / (p.restitution * p.restitution);
    const double d = c.overlap;
    if (d >= h.max_overlap) {
        // loading branch; a turn from unloading back to loading is continuous
        h.max_overlap = d;
        h.unloading = 0;
        r.fn_elastic = kl * d;
        r.kn_tangent = kl;
    } else {
        if (!h.unloading) {
            // the turn from loading to unloading: the stored energy drops from
            // kl dmax^2 / 2 to (kl dmax)^2 / (2 ku); the difference is the loss
            const double dm = h.max_overlap;
            r.dissipated_j = 0.5 * kl * dm * dm * (1 - kl / ku);
            h.unloading = 1;
        }
        const double d0 = h.max_overlap * (1 - kl / ku); // zero-force overlap
        r.fn_elastic = std::max(ku * (d - d0), 0.0);
        r.kn_tangent = ku;
    }
    r.fn = r.fn_elastic;
    r.kt = p.tangential_ratio * kl;
    r.eta_t = 2 * p.damping_ratio * std::sqrt(r.kt * c.m_eff);
    return r;
}

Vec3 tangential_force(const PairConstants& p, const ContactState& c, const NormalForce& nf, ContactHistory& h,
                      double& dissipated_j) {
    // keep the spring in the current tangent plane (contacts rotate)
    Vec3 s = h.tangential_spring;
    const double s_len2 = norm2(s);
    s -= c.n * dot(s, c.n);
    const double s_new2 = norm2(s);
    if (s_new2 > 0) s *= std::sqrt(s_len2 / s_new2);
    s += c.vt * c.dt;

    const Vec3 f_spring = s * (-nf.kt);
    const Vec3 f_damp = c.vt * (-nf.eta_t);
    const Vec3 trial = f_spring + f_damp;
    const double trial2 = norm2(trial);
    const double limit = (h.sliding ? p.mu_dynamic : p.mu_static) * nf.fn;

    if (trial2 <= limit * limit) {
        h.sliding = 0;
        h.tangential_spring = s;
        dissipated_j += -dot(f_damp, c.vt) * c.dt;
        return trial;
    }
    // gross sliding: |Ft| = mu_k Fn along the trial direction; the spring is
    // truncated to the force it can carry, and the elastic energy released by
    // the truncation (which includes this step's slip work) is dissipated
    h.sliding = 1;
    const double fk = p.mu_dynamic * nf.fn;
    const Vec3 dir = trial / std::sqrt(trial2);
    const Vec3 ft = dir * fk;
    if (nf.kt > 0) {
        const Vec3 s_trunc = ft * (-1.0 / nf.kt);
        // loss = work of the relative motion against the force minus the
        // change of the stored spring energy; steady sliding gives exactly
        // mu_k Fn |vt| dt (0.5 kt (|s|^2 - |s_trunc|^2) counted the whole
        // slip increment as stored energy: 3.7x too much at 0.1 m/s, 32x at 1 m/s)
        const Vec3 s_old = s - c.vt * c.dt;
        dissipated_j += -dot(ft, c.vt) * c.dt - 0.5 * nf.kt * (norm2(s_trunc) - norm2(s_old));
        h.tangential_spring = s_trunc;
    }
    return ft;
}

Vec3 RollingConstantTorque::torque(const PairConstants& p, const ContactState& c, const NormalForce& nf,
                                   ContactHistory&, double& dissipated_j) {
    const double w = norm(c.omega_rel);
    if (w <= 0 || p.mu_rolling <= 0) return {};
    const double m_full = p.mu_rolling * c.r_eff * nf.fn;
    const double m_stop = c.i_spin * w / c.dt; // torque that stops the rolling in one step
    const double m = std::min(m_full, m_stop);
    const Vec3 t = c.omega_rel * (-m / w);
    dissipated_j += m * w * c.dt;
    return t;
}

Vec3 RollingEPSD::torque(const PairConstants& p, const ContactState& c, const NormalForce& nf,
                         ContactHistory& h, double& dissipated_j) {
    if (p.mu_rolling <= 0) return {};
    const double kr = 2.25 * nf.kn_tangent * p.mu_rolling * p.mu_rolling * c.r_eff * c.r_eff;
    // keep the spring torque in the tangent plane
    Vec3 ms = h.rolling_torque;
    ms -= c.n * dot(ms, c.n);
    ms -= c.omega_rel * (kr * c.dt);
    const double m_lim = p.mu_rolling * c.r_eff * nf.fn;
    const double ms2 = norm2(ms);
    if (ms2 > m_lim * m_lim) {
        // full mobilisation: spring torque at the limit, no damping (EPSD2)
        const Vec3 lim = ms * (m_lim / std::sqrt(ms2));
        if (kr > 0) dissipated_j += (ms2 - m_lim * m_lim) / (2 * kr);
        h.rolling_torque = lim;
        return lim;
    }
    h.rolling_torque = ms;
    const double eta_r = 2 * p.rolling_damping_ratio * std::sqrt(c.i_rolling * kr);
    const Vec3 md = c.omega_rel * (-eta_r);
    dissipated_j += -dot(md, c.omega_rel) * c.dt;
    return ms + md;
}

} // namespace ms::dem
