#pragma once
// Contact force models as small evaluators (HOOMD-blue's pattern): each turns
// (contact state, pair constants) into a force and the energy it dissipates.
// One templated loop (contact_kernel.hpp) owns geometry, history and
// accumulation, for particle-particle and particle-wall contacts alike.
//
// Sign conventions: n points from the other body (particle j or the wall)
// towards particle i; overlap > 0 in contact; v_rel is the velocity of i's
// surface point relative to the other body's surface point at the contact;
// every force and torque returned acts on particle i.
#include <cstdint>

#include "common/vec3.hpp"
#include "dem/lanes.hpp"

namespace ms::dem {

/// History a contact carries from step to step (MercuryDPM: history lives
/// with the contact). Trivially copyable so checkpoints are exact.
struct ContactHistory {
    Vec3 tangential_spring{}; // m, elastic tangential displacement
    Vec3 rolling_torque{};    // N m, EPSD spring torque
    double max_overlap = 0;   // m, Walton-Braun plastic history
    std::uint8_t sliding = 0; // 1 while the Coulomb limit uses mu_dynamic
    std::uint8_t unloading = 0;
    std::uint8_t pad_[6]{};
};

/// Constants of one material pair, precomputed at set-up; S is double for
/// the stored table, Pack when four contacts are resolved at once.
template <class S> struct PairConstantsT {
    S e_star{};                // Pa, effective Young's modulus
    S g_star{};                // Pa, effective shear modulus
    S restitution = S{} + 1.0; // e
    S damping_ratio{};         // Hertz: calibrated |beta| so the achieved e is exact
    S mu_static{}, mu_dynamic{}, mu_rolling{};
    S linear_stiffness_scale{};     // N/m per m of effective diameter (linear model)
    S tangential_ratio = S{} + 1.0; // k_t / k_n for the linear model
    S rolling_damping_ratio = S{} + 0.3;
};
using PairConstants = PairConstantsT<double>;

/// The state the loop hands to the evaluators for one contact (or a pack of
/// four) and step.
template <class S> struct ContactStateT {
    S overlap;       // m
    S vn;            // m/s, dot(v_rel, n): negative while approaching
    V3<S> vt;        // m/s, tangential part of v_rel
    V3<S> n;         // unit normal
    V3<S> omega_rel; // rad/s, omega_i - omega_other, tangential part (rolling)
    S r_eff;         // m, R* = r_i r_j / (r_i + r_j); r_i for a wall
    S m_eff;         // kg
    S i_rolling;     // kg m^2, effective rolling inertia (Ai et al. 2011): 1/(1/(I_i+m_i r_i^2)+...)
    S i_spin;        // kg m^2, 1/(1/I_i + 1/I_j): caps the constant torque (never over-stops)
    S dt;            // s
};
using ContactState = ContactStateT<double>;

/// ContactHistory as the evaluators read and update it (flags as masks).
template <class S> struct HistoryT {
    V3<S> tangential_spring;
    V3<S> rolling_torque;
    S max_overlap;
    MaskOf<S> sliding;
    MaskOf<S> unloading;
};

/// Normal force result: total force (>= 0, repulsive), its elastic part, and
/// the tangential spring stiffness/damping the normal model implies.
template <class S> struct NormalForceT {
    S fn{};         // N, total, clipped at 0 (no cohesion)
    S fn_elastic{}; // N
    S kn_tangent{}; // N/m, dF/d(overlap), used by the EPSD rolling spring
    S kt{};         // N/m
    S eta_t{};      // N s/m
    S dissipated_j{};
};

/// Hertz-Mindlin (no-slip): Fn = 4/3 E* sqrt(R*) d^1.5 + viscous damping of
/// the EDEM/LIGGGHTS form 2 sqrt(5/6) beta sqrt(Sn m*) vn, Sn = 2 E* sqrt(R* d),
/// St = 8 G* sqrt(R* d). beta is calibrated (see hertz_damping_ratio) so the
/// achieved restitution equals e; the printed formula beta = ln e/sqrt(ln^2 e
/// + pi^2) is exact only for a linear spring and is kept as the initial guess.
struct HertzMindlin {
    static constexpr const char* name = "hertz_mindlin";
    template <class S>
    static NormalForceT<S> normal(const PairConstantsT<S>& p, const ContactStateT<S>& c, HistoryT<S>& h);
};

/// Linear hysteretic spring (Walton & Braun 1986), the Rocky DEM normal model:
/// loading stiffness k_l, unloading k_u = k_l / e^2, so e is exact by design.
/// k_l = linear_stiffness_scale * 2 R* (stiffness proportional to size, as Rocky).
struct LinearHysteretic {
    static constexpr const char* name = "linear_hysteretic";
    template <class S>
    static NormalForceT<S> normal(const PairConstantsT<S>& p, const ContactStateT<S>& c, HistoryT<S>& h);
};

/// Coulomb-limited tangential spring-dashpot shared by all normal models.
/// Sticks while |Ft| <= mu_s Fn; once sliding, |Ft| = mu_k Fn until the trial
/// force falls back below mu_k Fn. The spring is truncated to the limit so
/// the stored energy matches the force; the energy removed is dissipation.
template <class S>
V3<S> tangential_force(const PairConstantsT<S>& p, const ContactStateT<S>& c, const NormalForceT<S>& nf,
                       HistoryT<S>& h, S& dissipated_j);

struct RollingNone {
    static constexpr const char* name = "none";
    template <class S>
    static V3<S> torque(const PairConstantsT<S>&, const ContactStateT<S>&, const NormalForceT<S>&,
                        HistoryT<S>&, S&) {
        return {S{}, S{}, S{}};
    }
};

/// EDEM type A: constant torque mu_r R* Fn opposing the relative rolling.
/// Known to flip sign every step near omega_rel = 0; here the torque is capped
/// at what stops the relative rotation within one step (i_spin |omega_rel| / dt,
/// i_spin = 1 / (1/I_i + 1/I_j), the inertia of the relative spin), so it
/// brings the rolling to rest and never reverses it.
struct RollingConstantTorque {
    static constexpr const char* name = "constant_torque";
    template <class S>
    static V3<S> torque(const PairConstantsT<S>& p, const ContactStateT<S>& c, const NormalForceT<S>& nf,
                        HistoryT<S>& h, S& dissipated_j);
};

/// Elastic-plastic spring-dashpot (Ai et al. 2011, EPSD2; Rocky type C):
/// k_r = 2.25 kn mu_r^2 R*^2, spring torque limited to mu_r R* Fn, viscous
/// damping 2 zeta sqrt(I_r k_r) while below the limit.
struct RollingEPSD {
    static constexpr const char* name = "epsd";
    template <class S>
    static V3<S> torque(const PairConstantsT<S>& p, const ContactStateT<S>& c, const NormalForceT<S>& nf,
                        HistoryT<S>& h, S& dissipated_j);
};

/// |beta| that makes a Hertzian impact with the EDEM damping form rebound with
/// restitution e (the problem is self-similar, so one number per e). Solved
/// by bisection on a dimensionless impact integrated with RK4.
double hertz_damping_ratio(double e);
/// The printed formula, -ln e / sqrt(ln^2 e + pi^2).
double linear_damping_ratio(double e);

/// Hertz contact duration for impact speed v: 2.868 (m*^2 / (R* E*^2 v))^(1/5).
double hertz_contact_time(double m_eff, double r_eff, double e_star, double v);
/// Steps per Hertz contact that keep the achieved restitution within 2 % of e
/// (calibrated damping, velocity Verlet). Measured on head-on sphere-sphere
/// and sphere-wall impacts at five entry phases within a step
/// (docs/verification.md, "Steps per contact"): e = 0.91 needs 4 steps,
/// 0.69 needs 6, 0.44 needs 10 (low e: the damping force peaks early in
/// the contact, where few steps miss most). Linear in e between; below 0.44
/// 5 more steps per 0.24 of e (e = 0.2 needed 14), at most 20.
double steps_for_restitution(double e);
/// Rayleigh time pi r sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time(double radius, double density, double youngs, double poisson);

} // namespace ms::dem

// inline definitions of the evaluators (hot path)
#include "dem/contact_evaluators.hpp"
