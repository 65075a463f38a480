#pragma once
// Inline bodies of the contact evaluators declared in contact_models.hpp:
// they run once per contact per step, so they must inline into the loop.
#include <algorithm>
#include <cmath>

#include "dem/contact_models.hpp"

namespace ms::dem {

namespace detail {
inline constexpr double kHertzDampingCoeff = 1.8257418583505538; // 2 sqrt(5/6)
}

inline NormalForce HertzMindlin::normal(const PairConstants& p, const ContactState& c, ContactHistory&) {
    NormalForce r;
    const double sqrt_rd = std::sqrt(c.r_eff * c.overlap);
    const double sn = 2 * p.e_star * sqrt_rd;  // dFn/dd
    r.fn_elastic = 2.0 / 3.0 * sn * c.overlap; // 4/3 E* sqrt(R*) d^1.5
    const double eta_n = detail::kHertzDampingCoeff * p.damping_ratio * std::sqrt(sn * c.m_eff);
    const double f_damp = -eta_n * c.vn; // vn < 0 approaching: repulsive
    r.fn = std::max(r.fn_elastic + f_damp, 0.0);
    // dissipation rate of the normal law is (F - F_el) * ddot, with ddot = -vn
    r.dissipated_j = (r.fn - r.fn_elastic) * (-c.vn) * c.dt;
    r.kn_tangent = sn;
    r.kt = 8 * p.g_star * sqrt_rd;
    r.eta_t = detail::kHertzDampingCoeff * p.damping_ratio * std::sqrt(r.kt * c.m_eff);
    return r;
}

inline NormalForce LinearHysteretic::normal(const PairConstants& p, const ContactState& c,
                                            ContactHistory& h) {
    NormalForce r;
    const double kl = p.linear_stiffness_scale * 2 * c.r_eff;
    const double ku = kl / (p.restitution * p.restitution);
    const double d = c.overlap;
    if (d >= h.max_overlap) {
        // loading branch (a turn from unloading back to loading is continuous).
        // The loss of a cycle is 1/2 kl dmax^2 (1 - kl/ku): it is booked as the
        // maximum overlap grows, so partial unload-reload cycles never count
        // the same loss twice.
        r.dissipated_j = 0.5 * kl * (d * d - h.max_overlap * h.max_overlap) * (1 - kl / ku);
        h.max_overlap = d;
        h.unloading = 0;
        r.fn_elastic = kl * d;
        r.kn_tangent = kl;
    } else {
        h.unloading = 1;
        const double d0 = h.max_overlap * (1 - kl / ku); // zero-force overlap
        r.fn_elastic = std::max(ku * (d - d0), 0.0);
        r.kn_tangent = ku;
    }
    r.fn = r.fn_elastic;
    r.kt = p.tangential_ratio * kl;
    r.eta_t = 2 * p.damping_ratio * std::sqrt(r.kt * c.m_eff);
    return r;
}

inline Vec3 tangential_force(const PairConstants& p, const ContactState& c, const NormalForce& nf,
                             ContactHistory& h, double& dissipated_j) {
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

inline Vec3 RollingConstantTorque::torque(const PairConstants& p, const ContactState& c,
                                          const NormalForce& nf, ContactHistory&, double& dissipated_j) {
    const double w = norm(c.omega_rel);
    if (w <= 0 || p.mu_rolling <= 0) return {};
    const double m_full = p.mu_rolling * c.r_eff * nf.fn;
    const double m_stop = c.i_spin * w / c.dt; // torque that stops the rolling in one step
    const double m = std::min(m_full, m_stop);
    const Vec3 t = c.omega_rel * (-m / w);
    dissipated_j += m * w * c.dt;
    return t;
}

inline Vec3 RollingEPSD::torque(const PairConstants& p, const ContactState& c, const NormalForce& nf,
                                ContactHistory& h, double& dissipated_j) {
    if (p.mu_rolling <= 0) return {};
    const double kr = 2.25 * nf.kn_tangent * p.mu_rolling * p.mu_rolling * c.r_eff * c.r_eff;
    // keep the spring torque in the tangent plane
    Vec3 ms = h.rolling_torque;
    ms -= c.n * dot(ms, c.n);
    const Vec3 m_old = ms;
    ms -= c.omega_rel * (kr * c.dt);
    const double m_lim = p.mu_rolling * c.r_eff * nf.fn;
    const double ms2 = norm2(ms);
    if (ms2 > m_lim * m_lim) {
        // full mobilisation: spring torque at the limit, no damping (EPSD2).
        // Loss = work of the relative rotation against the torque minus the
        // change of the stored spring energy, as for sliding friction; steady
        // rolling at the limit loses exactly M_lim |omega| dt. ((|M_trial|^2 -
        // M_lim^2) / 2 k_r counted the whole increment as stored: 25 % too much
        // at 40 rad/s in the rolling test.)
        const Vec3 lim = ms * (m_lim / std::sqrt(ms2));
        if (kr > 0) dissipated_j += -dot(lim, c.omega_rel) * c.dt - (m_lim * m_lim - norm2(m_old)) / (2 * kr);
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
