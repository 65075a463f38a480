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

inline Vec3 lane(const V3<Pack>& v, int l) {
    return {v.x[l], v.y[l], v.z[l]};
}
inline Pack splat(double v) {
    return Pack{} + v;
}

/// Four lanes built in registers: lane l is get(l). (Writing the lanes of a
/// pack one by one went through the stack, and each pack's load then waited
/// for four stores to retire: a quarter of the kernel's time.)
template <class Get> inline Pack pack4(Get&& get) {
    return Pack{get(0), get(1), get(2), get(3)};
}
template <class Get> inline V3<Pack> pack4_v3(Get&& get) {
    const Vec3 a = get(0), b = get(1), c = get(2), d = get(3);
    return {Pack{a.x, b.x, c.x, d.x}, Pack{a.y, b.y, c.y, d.y}, Pack{a.z, b.z, c.z, d.z}};
}

/// Jobs ahead of the one being packed whose history records are asked for
/// now: the records are read in pair order with gaps (a third of the listed
/// pairs touch), which the hardware prefetcher does not follow.
inline constexpr std::size_t kHistPrefetchAhead = 16;

} // namespace detail

/// Resolves jobs[0..count): forces, torques and dissipation into the pair's
/// two sides, the history updated in place.
template <class N, class R> void resolve_pairs(const PairArrays& a, const PairJob* jobs, std::size_t count) {
    using detail::pack4;
    using detail::pack4_v3;
    const double h = 0.5 * a.dt;
    const Pack hh = detail::splat(h);
    for (std::size_t b = 0; b < count; b += kLanes) {
        const int m = static_cast<int>(std::min<std::size_t>(kLanes, count - b));
        for (std::size_t q = b + detail::kHistPrefetchAhead;
             q < std::min(count, b + detail::kHistPrefetchAhead + kLanes); ++q)
            __builtin_prefetch(&a.hist[jobs[q].k]);
        std::uint32_t kk[kLanes], ii[kLanes], jj[kLanes];
        for (int l = 0; l < kLanes; ++l) {
            const PairJob& job = jobs[b + static_cast<std::size_t>(l < m ? l : 0)];
            kk[l] = job.k;
            ii[l] = job.i;
            jj[l] = a.partner[job.k];
        }
        const V3<Pack> xi = pack4_v3([&](int l) { return a.pos[ii[l]]; });
        const V3<Pack> xj = pack4_v3([&](int l) {
            Vec3 x = a.pos[jj[l]];
            x.z += a.periodic.length * std::nearbyint((a.pos[ii[l]].z - x.z) * a.periodic.inv);
            return x;
        });
        // the velocities at the force time (at_force_time), lane by lane
        const Pack inv_mi = pack4([&](int l) { return a.inv_mass[ii[l]]; });
        const Pack inv_mj = pack4([&](int l) { return a.inv_mass[jj[l]]; });
        const Pack inv_ii = pack4([&](int l) { return a.inv_inertia[ii[l]]; });
        const Pack inv_ij = pack4([&](int l) { return a.inv_inertia[jj[l]]; });
        const V3<Pack> vi = pack4_v3([&](int l) { return a.vel[ii[l]]; }) +
                            pack4_v3([&](int l) { return a.force[ii[l]]; }) * (inv_mi * hh);
        const V3<Pack> vj = pack4_v3([&](int l) { return a.vel[jj[l]]; }) +
                            pack4_v3([&](int l) { return a.force[jj[l]]; }) * (inv_mj * hh);
        const V3<Pack> oi = pack4_v3([&](int l) { return a.omega[ii[l]]; });
        const V3<Pack> oj = pack4_v3([&](int l) { return a.omega[jj[l]]; });
        const V3<Pack> wi = oi + pack4_v3([&](int l) { return a.torque[ii[l]]; }) * (inv_ii * hh);
        const V3<Pack> wj = oj + pack4_v3([&](int l) { return a.torque[jj[l]]; }) * (inv_ij * hh);
        const Pack ri = pack4([&](int l) { return a.radius[ii[l]]; });
        const Pack rj = pack4([&](int l) { return a.radius[jj[l]]; });
        const Pack mi = pack4([&](int l) { return a.mass[ii[l]]; });
        const Pack mj = pack4([&](int l) { return a.mass[jj[l]]; });
        const PairConstants* pc[kLanes];
        for (int l = 0; l < kLanes; ++l)
            pc[l] = &a.constants[a.material[ii[l]] * a.n_materials + a.material[jj[l]]];
        const V3<Pack> spring = pack4_v3([&](int l) { return a.hist[kk[l]].tangential_spring; });
        const V3<Pack> rolling = pack4_v3([&](int l) { return a.hist[kk[l]].rolling_torque; });
        const Pack max_overlap = pack4([&](int l) { return a.hist[kk[l]].max_overlap; });
        auto flag = [](std::uint8_t f) { return f ? std::int64_t{-1} : std::int64_t{0}; };
        const PackMask sliding{flag(a.hist[kk[0]].sliding), flag(a.hist[kk[1]].sliding),
                               flag(a.hist[kk[2]].sliding), flag(a.hist[kk[3]].sliding)};
        const PackMask unloading{flag(a.hist[kk[0]].unloading), flag(a.hist[kk[1]].unloading),
                                 flag(a.hist[kk[2]].unloading), flag(a.hist[kk[3]].unloading)};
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
