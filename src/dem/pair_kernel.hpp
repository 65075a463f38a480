#pragma once
// The particle-pair kernel: the touching pairs of the step, compacted by the
// pair pass (PairJob), resolved four at a time in Pack lanes. A pack's lanes
// beyond the last job repeat its first job and their results are dropped,
// so every pair goes through the same vector code: no scalar tail whose
// rounding could differ, and a pair's bits do not depend on which lane, pack
// or thread it lands in.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dem/contact_kernel.hpp"
#include "dem/materials.hpp"
#include "dem/periodic.hpp"

namespace ms::dem {

/// What one pair contributes to one of its two particles.
struct PairSide {
    Vec3 force{};
    Vec3 torque{};
};

/// A listed pair that touches at this step: its slot k in the half list and
/// its row particle i (the partner is partner[k]).
struct PairJob {
    std::uint32_t k, i;
};

/// The arrays the kernel reads and writes (World's, or a test's).
struct PairArrays {
    const Vec3 *pos, *vel, *force, *omega, *torque;
    const double *radius, *mass, *inv_mass, *inv_inertia;
    const MaterialId* material;
    const std::uint32_t* partner;  // by pair k
    const std::uint32_t* rev_slot; // by pair k: where the partner reads its side
    const PairConstants* constants;
    std::size_t n_materials;
    ContactHistory* hist; // by pair k
    PairSide* side_i;     // by pair k
    PairSide* side_j;     // by reverse slot
    double* dissipated_j; // by pair k
    double dt;
    PeriodicZ periodic{}; // the partner at its nearest image along z (no shift when off)
};

/// A velocity (or spin) at the force time t + dt, to second order: the
/// contact passes run after the drift, when v holds v(t + dt/2); adding the
/// last force's half kick gives v(t + dt) + O(dt^2). Damping and the energy
/// booked as dissipation then use the velocity that belongs to the positions,
/// so energy balances close to O(dt^2) instead of O(dt). h = dt / 2.
inline Vec3 at_force_time(const Vec3& v, const Vec3& f, double inv_m, double h) {
    return v + f * (inv_m * h);
}

namespace detail {

template <class T> inline void put(V3<Pack>& v, int l, const T& x) {
    v.x[l] = x.x;
    v.y[l] = x.y;
    v.z[l] = x.z;
}
inline Vec3 lane(const V3<Pack>& v, int l) {
    return {v.x[l], v.y[l], v.z[l]};
}
inline Pack splat(double v) {
    return Pack{} + v;
}

} // namespace detail

/// Resolves jobs[0..count): forces, torques and dissipation into the pair's
/// two sides, the history updated in place.
template <class N, class R> void resolve_pairs(const PairArrays& a, const PairJob* jobs, std::size_t count) {
    using detail::put;
    const double h = 0.5 * a.dt;
    for (std::size_t b = 0; b < count; b += kLanes) {
        const int m = static_cast<int>(std::min<std::size_t>(kLanes, count - b));
        std::uint32_t kk[kLanes];
        V3<Pack> xi, xj, vi, vj, wi, wj, oi, oj, spring, rolling;
        Pack ri, rj, mi, mj, inv_ii, inv_ij, max_overlap;
        PackMask sliding, unloading;
        const PairConstants* pc[kLanes];
        for (int l = 0; l < kLanes; ++l) {
            const PairJob& job = jobs[b + static_cast<std::size_t>(l < m ? l : 0)];
            const std::uint32_t i = job.i, j = a.partner[job.k];
            kk[l] = job.k;
            put(xi, l, a.pos[i]);
            Vec3 xj_image = a.pos[j];
            xj_image.z += a.periodic.length * std::nearbyint((a.pos[i].z - xj_image.z) * a.periodic.inv);
            put(xj, l, xj_image);
            put(vi, l, at_force_time(a.vel[i], a.force[i], a.inv_mass[i], h));
            put(vj, l, at_force_time(a.vel[j], a.force[j], a.inv_mass[j], h));
            put(wi, l, at_force_time(a.omega[i], a.torque[i], a.inv_inertia[i], h));
            put(wj, l, at_force_time(a.omega[j], a.torque[j], a.inv_inertia[j], h));
            put(oi, l, a.omega[i]);
            put(oj, l, a.omega[j]);
            ri[l] = a.radius[i];
            rj[l] = a.radius[j];
            mi[l] = a.mass[i];
            mj[l] = a.mass[j];
            inv_ii[l] = a.inv_inertia[i];
            inv_ij[l] = a.inv_inertia[j];
            pc[l] = &a.constants[a.material[i] * a.n_materials + a.material[j]];
            const ContactHistory& hs = a.hist[job.k];
            put(spring, l, hs.tangential_spring);
            put(rolling, l, hs.rolling_torque);
            max_overlap[l] = hs.max_overlap;
            sliding[l] = hs.sliding ? -1 : 0;
            unloading[l] = hs.unloading ? -1 : 0;
        }
        PairConstantsT<Pack> k;
        if (pc[0] == pc[1] && pc[0] == pc[2] && pc[0] == pc[3]) { // one material pair: the common case
            const PairConstants& c = *pc[0];
            k = {detail::splat(c.e_star),           detail::splat(c.g_star),
                 detail::splat(c.restitution),      detail::splat(c.damping_ratio),
                 detail::splat(c.mu_static),        detail::splat(c.mu_dynamic),
                 detail::splat(c.mu_rolling),       detail::splat(c.linear_stiffness_scale),
                 detail::splat(c.tangential_ratio), detail::splat(c.rolling_damping_ratio)};
        } else {
            for (int l = 0; l < kLanes; ++l) {
                const PairConstants& c = *pc[l];
                k.e_star[l] = c.e_star;
                k.g_star[l] = c.g_star;
                k.restitution[l] = c.restitution;
                k.damping_ratio[l] = c.damping_ratio;
                k.mu_static[l] = c.mu_static;
                k.mu_dynamic[l] = c.mu_dynamic;
                k.mu_rolling[l] = c.mu_rolling;
                k.linear_stiffness_scale[l] = c.linear_stiffness_scale;
                k.tangential_ratio[l] = c.tangential_ratio;
                k.rolling_damping_ratio[l] = c.rolling_damping_ratio;
            }
        }

        // geometry: n from j to i, contact point at the middle of the overlap
        const V3<Pack> d = xi - xj;
        const Pack rsum = ri + rj;
        const Pack dist = lane_sqrt(norm2(d));
        const V3<Pack> n = d / dist;
        const Pack overlap = rsum - dist;
        const V3<Pack> ci = n * -(ri - 0.5 * overlap), cj = n * (rj - 0.5 * overlap);
        const V3<Pack> vrel = (vi + cross(wi, ci)) - (vj + cross(wj, cj));
        ContactStateT<Pack> c;
        c.overlap = overlap;
        c.n = n;
        c.vn = dot(vrel, n);
        c.vt = vrel - n * c.vn;
        // rolling reads the half-step spin the torque will act on: the cap of
        // the constant-torque model must not count the last torque twice
        const V3<Pack> wrel = oi - oj;
        c.omega_rel = wrel - n * dot(wrel, n);
        const Pack Ii = 1.0 / inv_ii, Ij = 1.0 / inv_ij;
        c.r_eff = ri * rj / rsum;
        c.m_eff = mi * mj / (mi + mj);
        c.i_rolling = 1.0 / (1.0 / (Ii + mi * ri * ri) + 1.0 / (Ij + mj * rj * rj));
        c.i_spin = 1.0 / (inv_ii + inv_ij);
        c.dt = detail::splat(a.dt);
        HistoryT<Pack> hist{spring, rolling, max_overlap, sliding, unloading};
        const ContactResultT<Pack> r = resolve_contact<N, R, Pack>(k, c, hist);
        const V3<Pack> ti = cross(ci, r.force) + r.rolling;
        const V3<Pack> tj = cross(cj, -r.force) - r.rolling;

        for (int l = 0; l < m; ++l) {
            const std::uint32_t q = kk[l];
            const Vec3 f = detail::lane(r.force, l);
            a.side_i[q] = {f, detail::lane(ti, l)};
            a.side_j[a.rev_slot[q]] = {-f, detail::lane(tj, l)};
            a.dissipated_j[q] = r.dissipated_j[l];
            ContactHistory& hs = a.hist[q];
            hs.tangential_spring = detail::lane(hist.tangential_spring, l);
            hs.rolling_torque = detail::lane(hist.rolling_torque, l);
            hs.max_overlap = hist.max_overlap[l];
            hs.sliding = hist.sliding[l] ? 1 : 0;
            hs.unloading = hist.unloading[l] ? 1 : 0;
        }
    }
}

} // namespace ms::dem
