#pragma once
// Inline bodies of the contact evaluators declared in contact_models.hpp:
// they run once per contact per step, so they must inline into the loop.
// Written once over the lane type S (lanes.hpp): double for a wall contact,
// Pack for four particle pairs. Every branch of the model is a select, so
// a lane's value is what the branch it takes computes; quantities of the
// branch not taken may be inf or NaN in a lane (0/0 in a sticking lane's
// sliding direction) and are never selected.
#include "dem/contact_models.hpp"

namespace ms::dem {

namespace detail {
inline constexpr double kHertzDampingCoeff = 1.8257418583505538; // 2 sqrt(5/6)
}

template <class S>
inline NormalForceT<S> HertzMindlin::normal(const PairConstantsT<S>& p, const ContactStateT<S>& c,
                                            HistoryT<S>&) {
    NormalForceT<S> r;
    const S sqrt_rd = lane_sqrt(c.r_eff * c.overlap);
    const S sn = 2.0 * p.e_star * sqrt_rd;     // dFn/dd
    r.fn_elastic = 2.0 / 3.0 * sn * c.overlap; // 4/3 E* sqrt(R*) d^1.5
    const S eta_n = detail::kHertzDampingCoeff * p.damping_ratio * lane_sqrt(sn * c.m_eff);
    const S f_damp = -eta_n * c.vn; // vn < 0 approaching: repulsive
    r.fn = lane_max(r.fn_elastic + f_damp, S{} + 0.0);
    // dissipation rate of the normal law is (F - F_el) * ddot, with ddot = -vn
    r.dissipated_j = (r.fn - r.fn_elastic) * (-c.vn) * c.dt;
    r.kn_tangent = sn;
    r.kt = 8.0 * p.g_star * sqrt_rd;
    r.eta_t = detail::kHertzDampingCoeff * p.damping_ratio * lane_sqrt(r.kt * c.m_eff);
    return r;
}

template <class S>
inline NormalForceT<S> LinearHysteretic::normal(const PairConstantsT<S>& p, const ContactStateT<S>& c,
                                                HistoryT<S>& h) {
    NormalForceT<S> r;
    const S kl = p.linear_stiffness_scale * 2.0 * c.r_eff;
    const S ku = kl / (p.restitution * p.restitution);
    const S d = c.overlap;
    const MaskOf<S> loading = d >= h.max_overlap;
    // loading branch (a turn from unloading back to loading is continuous).
    // The loss of a cycle is 1/2 kl dmax^2 (1 - kl/ku): it is booked as the
    // maximum overlap grows, so partial unload-reload cycles never count the
    // same loss twice.
    const S loss = 0.5 * kl * (d * d - h.max_overlap * h.max_overlap) * (1.0 - kl / ku);
    // unloading branch: ku from the zero-force overlap d0
    const S d0 = h.max_overlap * (1.0 - kl / ku);
    const S f_unload = lane_max(ku * (d - d0), S{} + 0.0);
    r.dissipated_j = select(loading, loss, S{} + 0.0);
    r.fn_elastic = select(loading, kl * d, f_unload);
    r.kn_tangent = select(loading, kl, ku);
    h.max_overlap = select(loading, d, h.max_overlap);
    h.unloading = mask_not(loading);
    r.fn = r.fn_elastic;
    r.kt = p.tangential_ratio * kl;
    r.eta_t = 2.0 * p.damping_ratio * lane_sqrt(r.kt * c.m_eff);
    return r;
}

template <class S>
inline V3<S> tangential_force(const PairConstantsT<S>& p, const ContactStateT<S>& c,
                              const NormalForceT<S>& nf, HistoryT<S>& h, S& dissipated_j) {
    const S zero = S{} + 0.0;
    // keep the spring in the current tangent plane (contacts rotate)
    V3<S> s = h.tangential_spring;
    const S s_len2 = norm2(s);
    s = s - c.n * dot(s, c.n);
    const S s_new2 = norm2(s);
    s = s * select(s_new2 > 0.0, lane_sqrt(s_len2 / s_new2), S{} + 1.0);
    s = s + c.vt * c.dt;

    const V3<S> f_spring = s * (-nf.kt);
    const V3<S> f_damp = c.vt * (-nf.eta_t);
    const V3<S> trial = f_spring + f_damp;
    const S trial2 = norm2(trial);
    const S limit = select(h.sliding, p.mu_dynamic, p.mu_static) * nf.fn;
    const MaskOf<S> stick = trial2 <= limit * limit;

    // gross sliding: |Ft| = mu_k Fn along the trial direction; the spring is
    // truncated to the force it can carry, and the elastic energy released by
    // the truncation (which includes this step's slip work) is dissipated
    const S fk = p.mu_dynamic * nf.fn;
    const V3<S> ft = trial / lane_sqrt(trial2) * fk;
    const MaskOf<S> has_spring = nf.kt > 0.0;
    const V3<S> s_trunc = ft * (-1.0 / nf.kt);
    // What the contact takes from the particles: the work of the tangential
    // force on their relative motion, -F_t . v_t dt, sticking or sliding
    // (steady sliding: exactly mu_k Fn |vt| dt). The spring's stored share of
    // it comes back as negative entries when the spring relaxes, so a
    // contact's sum over its life is exactly what it dissipated. (Booking the
    // loss as this work minus the change of 1/2 kt |s|^2 assumed a potential
    // that the Mindlin spring has not: kt grows and shrinks with the overlap,
    // and the books were 5-33 % above the energy an oblique impact lost.)
    const S stick_loss = -dot(trial, c.vt) * c.dt;
    const S slide_loss = -dot(ft, c.vt) * c.dt;

    dissipated_j = dissipated_j + select(stick, stick_loss, select(has_spring, slide_loss, zero));
    h.tangential_spring = select(stick, s, select(has_spring, s_trunc, h.tangential_spring));
    h.sliding = mask_not(stick);
    return select(stick, trial, ft);
}

template <class S>
inline V3<S> RollingConstantTorque::torque(const PairConstantsT<S>& p, const ContactStateT<S>& c,
                                           const NormalForceT<S>& nf, HistoryT<S>&, S& dissipated_j) {
    const S zero = S{} + 0.0;
    const S w = lane_sqrt(norm2(c.omega_rel));
    const MaskOf<S> on = mask_and(w > 0.0, p.mu_rolling > 0.0);
    const S m_full = p.mu_rolling * c.r_eff * nf.fn;
    const S m_stop = c.i_spin * w / c.dt; // torque that stops the rolling in one step
    const S m = lane_min(m_full, m_stop);
    const V3<S> t = c.omega_rel * (-m / w);
    dissipated_j = dissipated_j + select(on, m * w * c.dt, zero);
    return select(on, t, V3<S>{zero, zero, zero});
}

template <class S>
inline V3<S> RollingEPSD::torque(const PairConstantsT<S>& p, const ContactStateT<S>& c,
                                 const NormalForceT<S>& nf, HistoryT<S>& h, S& dissipated_j) {
    const S zero = S{} + 0.0;
    const MaskOf<S> on = p.mu_rolling > 0.0;
    const S kr = 2.25 * nf.kn_tangent * p.mu_rolling * p.mu_rolling * c.r_eff * c.r_eff;
    // keep the spring torque in the tangent plane
    V3<S> ms = h.rolling_torque;
    ms = ms - c.n * dot(ms, c.n);
    ms = ms - c.omega_rel * (kr * c.dt);
    const S m_lim = p.mu_rolling * c.r_eff * nf.fn;
    const S ms2 = norm2(ms);
    const MaskOf<S> full = ms2 > m_lim * m_lim;
    // full mobilisation: spring torque at the limit, no damping (EPSD2).
    // Loss = work of the relative rotation against the torque minus the
    // change of the stored spring energy, as for sliding friction; steady
    // rolling at the limit loses exactly M_lim |omega| dt. ((|M_trial|^2 -
    // M_lim^2) / 2 k_r counted the whole increment as stored: 25 % too much
    // at 40 rad/s in the rolling test.)
    const V3<S> lim = ms * (m_lim / lane_sqrt(ms2));
    // as for the tangential force: the work of the rolling torque on the
    // relative rotation (k_r follows the overlap, like kt)
    const S full_loss = select(kr > 0.0, -dot(lim, c.omega_rel) * c.dt, zero);
    // below the limit: spring plus viscous damping
    const S eta_r = 2.0 * p.rolling_damping_ratio * lane_sqrt(c.i_rolling * kr);
    const V3<S> md = c.omega_rel * (-eta_r);
    const S elastic_loss = -dot(ms + md, c.omega_rel) * c.dt;

    dissipated_j = dissipated_j + select(on, select(full, full_loss, elastic_loss), zero);
    h.rolling_torque = select(on, select(full, lim, ms), h.rolling_torque);
    return select(on, select(full, lim, ms + md), V3<S>{zero, zero, zero});
}

} // namespace ms::dem
