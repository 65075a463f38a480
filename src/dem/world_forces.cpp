// The contact passes of one step: pair kernel over the half list, then one
// pass per particle that gathers its pair results in a fixed order and
// resolves its wall contacts. Every write goes to a slot owned by exactly one
// iteration, so the results are bitwise independent of the thread count.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <omp.h>

#include "dem/model_list.hpp"
#include "dem/triangle_contact.hpp"
#include "dem/wall_kinds.hpp"
#include "dem/wall_slot_match.hpp"
#include "dem/world_impl.hpp"

namespace ms::dem {

void World::compute_forces(bool in_step) {
    // the enums follow the lists' order (world.hpp)
    static_assert(static_cast<int>(NormalModel::LinearHysteretic) == 1 && NormalModels::size == 2);
    static_assert(static_cast<int>(RollingModel::EPSD) == 2 && RollingModels::size == 3);
    dispatch_models(static_cast<std::size_t>(settings_.normal), static_cast<std::size_t>(settings_.rolling),
                    [this, in_step]<class N, class R>() { force_pass<N, R>(in_step); });
}

namespace {

// the wall contacts' velocities at the force time (at_force_time, pair_kernel.hpp)
inline Vec3 predicted_velocity(const Particles& p, std::size_t i, double h) {
    return at_force_time(p.vel[i], p.force[i], p.inv_mass[i], h);
}
inline Vec3 predicted_omega(const Particles& p, std::size_t i, double h) {
    return at_force_time(p.omega[i], p.torque[i], p.inv_inertia[i], h);
}

} // namespace

namespace {

constexpr int kMaxLocal = 16;
constexpr std::size_t kSlotPrefetchAhead = 4; // particles ahead: a few hundred ns of work each
constexpr std::size_t kPassChunk = 128;       // particles per dynamic chunk of the per-particle pass

} // namespace

// One parallel region for the three passes of the step (pairs, particles,
// accounting): threads meet at the barriers of the work-sharing loops only,
// instead of being woken three times. The master thread reads the clock
// after each barrier for the phase times.
template <class N, class R> void World::force_pass(bool in_step) {
    using Clock = std::chrono::steady_clock;
    auto t = Clock::now();
    auto lap = [&t](double& acc) {
        const auto now = Clock::now();
        acc += std::chrono::duration<double>(now - t).count();
        t = now;
    };
    if (in_step) prepare_accounting();
    place_planes();
    const std::size_t n = particles.size();
    long overflow = 0;
    if (impl_->pair_jobs.size() < static_cast<std::size_t>(team()))
        impl_->pair_jobs.resize(static_cast<std::size_t>(team()));
#pragma omp parallel reduction(+ : overflow) if (static_cast <long>(n) >= kParallelMin) num_threads(team())
    {
        pair_pass<N, R>();
#pragma omp master
        lap(phase_times_.pairs_s);
        overflow += particle_pass<N, R>(in_step);
#pragma omp master
        lap(phase_times_.walls_s);
        if (in_step) {
            account_step();
#pragma omp master
            lap(phase_times_.accounting_s);
        }
    }
    slot_overflows_ += static_cast<std::uint64_t>(overflow);
}

// 1. Pairs: each thread tests the listed pairs of its rows, forgets the
// contacts that ended, and compacts the touching ones into its own job list,
// which it then resolves four at a time (pair_kernel.hpp). A pair's result
// goes to its i side (slot k) and its j side (the partner's reverse slot):
// slots owned by that pair alone, so the threads need no order between them.
template <class N, class R> void World::pair_pass() {
    Impl& im = *impl_;
    Particles& p = particles;
    const auto ni = static_cast<long>(p.size());
    std::vector<PairJob>& jobs = im.pair_jobs[static_cast<std::size_t>(omp_get_thread_num())];
    std::size_t njobs = 0;
#pragma omp for schedule(dynamic, 128) nowait
    for (long ii = 0; ii < ni; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        const Vec3 xi = p.pos[i];
        const double ri = p.radius[i];
        const std::uint32_t k0 = im.row_start[i], k1 = im.row_start[i + 1];
        if (jobs.size() < njobs + (k1 - k0)) jobs.resize(2 * (njobs + (k1 - k0)));
        for (std::uint32_t k = k0; k < k1; ++k) {
            const std::uint32_t j = im.partner[k];
            const double rsum = ri + p.radius[j];
            const bool touch = norm2(im.periodic.image(xi - p.pos[j])) < rsum * rsum;
            // written always, kept when touching: a third of the listed pairs
            // touch, and a branch on it was mispredicted
            jobs[njobs] = {k, static_cast<std::uint32_t>(i)};
            njobs += touch;
            if (!touch && im.pair_active[k]) { // contact just ended: forget its history, zero its results
                im.pair_hist[k] = ContactHistory{};
                im.side_i[k] = PairSide{};
                im.side_j[im.rev_slot[k]] = PairSide{};
                im.pair_dissipated_j[k] = 0;
            }
            im.pair_active[k] = touch;
        }
    }
    const PairArrays arrays{p.pos.data(),
                            p.vel.data(),
                            p.force.data(),
                            p.omega.data(),
                            p.torque.data(),
                            p.radius.data(),
                            p.mass.data(),
                            p.inv_mass.data(),
                            p.inv_inertia.data(),
                            p.material.data(),
                            im.partner.data(),
                            im.rev_slot.data(),
                            im.pair_constants.data(),
                            im.n_materials,
                            im.pair_hist.data(),
                            im.side_i.data(),
                            im.side_j.data(),
                            im.pair_dissipated_j.data(),
                            dt_,
                            im.periodic};
    resolve_pairs<N, R>(arrays, jobs.data(), njobs);
    // the particle pass reads every thread's results
#pragma omp barrier
}

// 2. Per particle: gravity, its gathered pair results (both rows summed whole,
// in a fixed order), its wall contacts and, in a step, the closing half kick
// (it reads only the particle's own force). Returns the wall contacts this
// thread dropped for want of a slot.
template <class N, class R> long World::particle_pass(bool kick) {
    Impl& im = *impl_;
    Particles& p = particles;
    const auto ni = static_cast<long>(p.size());
    const double dt = dt_, h = 0.5 * dt_;
    const Vec3 a0 = settings_.torque_axis_point; // wall-group torques are about this point
    long overflow = 0;
    {
        // per-thread scratch, declared once: zero-initialising these arrays per
        // particle and wall cost 7 % of the step
        LocalContact local[kMaxLocal];
        WallContact mc[kMaxLocal];
        SlotKey keys[kMaxLocal];
        int slot_of[kMaxLocal];
        // A wall's candidate triangles, all of them: sphere_mesh_contacts keeps
        // the 64 nearest (a cap here kept the 64 lowest indices, and a sphere
        // on a finely triangulated STL could lose every triangle it touched).
        // On the stack up to 64; more (fine STL meshes only) go to tri_large,
        // which allocates only then: this region runs every step.
        std::uint32_t tri_small[64];
        std::vector<std::uint32_t> tri_large;
#pragma omp for schedule(dynamic, kPassChunk)
        for (long ii = 0; ii < ni; ++ii) {
            const auto i = static_cast<std::size_t>(ii);
            // A particle's wall slots are 1.1 kB apart from the next one's and
            // only particles at a wall touch theirs: the hardware prefetcher
            // cannot guess them, and the first read of a slot stalled on memory
            // (16 % of this pass). Ask for a later particle's active slots now.
            // Only within this thread's chunk of 128: the mask of a particle
            // in another chunk may be being written by another thread.
            if (const auto ip = i + kSlotPrefetchAhead; ip < p.size() && ip / kPassChunk == i / kPassChunk)
                for (unsigned m = im.slot_mask[ip]; m; m &= m - 1) {
                    const char* sp =
                        reinterpret_cast<const char*>(&wall_slots_[ip * kWallSlots + __builtin_ctz(m)]);
                    for (std::size_t b = 0; b < sizeof(WallSlot); b += 64)
                        __builtin_prefetch(sp + b);
                }
            Vec3 f = settings_.gravity * p.mass[i], t{};
            // pairs not in contact hold zeros: both ranges are summed whole,
            // in a fixed order
            for (std::uint32_t k = im.row_start[i]; k < im.row_start[i + 1]; ++k) {
                f += im.side_i[k].force;
                t += im.side_i[k].torque;
            }
            for (std::uint32_t q = im.rev_start[i]; q < im.rev_start[i + 1]; ++q) {
                f += im.side_j[q].force;
                t += im.side_j[q].torque;
            }

            WallSlot* slots = &wall_slots_[i * kWallSlots];
            unsigned mask = im.slot_mask[i], touched = 0;
            const Vec3 xi = p.pos[i], vi = predicted_velocity(p, i, h), wi = predicted_omega(p, i, h);
            const double ri = p.radius[i], mi = p.mass[i], Ii = 1.0 / p.inv_inertia[i];
            std::uint32_t cand_k = im.wall_start[i];
            const std::uint32_t cand_end = im.wall_start[i + 1];
            for (std::size_t w = 0; w < walls.size(); ++w) {
                const Wall& wall = walls[w];
                const WallPose& pose = im.poses[w];
                // candidates of this wall are contiguous (the list is built wall by wall)
                const std::uint32_t cand0 = cand_k;
                while (cand_k < cand_end && im.wall_cand[cand_k].wall == w)
                    ++cand_k;
                const int ntri = static_cast<int>(cand_k - cand0);
                if (ntri > 64) tri_large.resize(static_cast<std::size_t>(ntri));
                std::uint32_t* tri = ntri > 64 ? tri_large.data() : tri_small;
                for (int q = 0; q < ntri; ++q)
                    tri[q] = im.wall_cand[cand0 + static_cast<std::uint32_t>(q)].triangle;
                if (ntri == 0 && wall.planes.empty()) continue;
                BodyPoint body{pose, xi};
                int nl = PlaneWallKind::contacts(wall, im.planes_world.data() + im.planes_world_start[w],
                                                 body, xi, ri, local, kMaxLocal);
                nl += MeshWallKind::contacts(wall, tri, ntri, body, ri, mc, local + nl, kMaxLocal - nl);
                if (nl == 0) continue; // last step's slots of this wall, if any, end below
                const PairConstants& pc = im.constants(p.material[i], wall.material);
                for (int q = 0; q < nl; ++q)
                    keys[q] = {local[q].c.primitive, local[q].plane, local[q].c.normal};
                match_wall_slots(slots, mask, touched, static_cast<std::uint16_t>(w), keys, nl, slot_of);
                for (int q = 0; q < nl; ++q) {
                    const WallContact& wc = local[q].c;
                    const int s = slot_of[q];
                    ContactHistory scratch{};
                    ContactHistory& hist = s >= 0 ? slots[s].hist : scratch;
                    if (s >= 0 && !(mask & (1u << s))) hist = ContactHistory{};
                    const Vec3 n = pose.dir_to_world(wc.normal);
                    const Vec3 arm = n * -(ri - 0.5 * wc.overlap);
                    const Vec3 cpt = xi + arm;
                    const Vec3 vw = pose.velocity_at(cpt);
                    const Vec3 vrel = vi + cross(wi, arm) - vw;
                    ContactState c;
                    c.overlap = wc.overlap;
                    c.n = lanes(n);
                    c.vn = dot(vrel, n);
                    c.vt = lanes(vrel - n * c.vn);
                    const Vec3 wrel = p.omega[i] - pose.angular_velocity();
                    c.omega_rel = lanes(wrel - n * dot(wrel, n));
                    c.r_eff = ri;
                    c.m_eff = mi;
                    c.i_rolling = Ii + mi * ri * ri;
                    c.i_spin = Ii;
                    c.dt = dt;
                    const ContactResult r = resolve_contact<N, R>(pc, c, hist);
                    f += r.force;
                    t += cross(arm, r.force) + r.rolling;
                    if (s < 0) {
                        ++overflow; // force applied, but no history and no group accounting
                        continue;
                    }
                    WallSlot& sl = slots[s];
                    mask |= 1u << s;
                    touched |= 1u << s;
                    sl.active = 1;
                    sl.wall = static_cast<std::uint16_t>(w);
                    sl.primitive = wc.primitive;
                    sl.is_plane = local[q].plane;
                    sl.map_triangle = 0xffffffffu;
                    if (local[q].plane && settings_.accumulate_triangle_forces && !im.plane_maps[w].empty()) {
                        const std::int64_t mt = im.plane_maps[w].locate(wc.point); // body frame, on the plane
                        if (mt >= 0) sl.map_triangle = static_cast<std::uint32_t>(mt);
                    }
                    sl.group = wc.group;
                    sl.normal_body = wc.normal;
                    sl.force = r.force;
                    // the wall feels the contact force and the rolling couple
                    // (both reversed): a rolling ball resists the drum with
                    // both, and the drum's power is their power
                    sl.wall_torque = cross(cpt - a0, -r.force) - r.rolling;
                    sl.power_w = dot(r.force, vw) + dot(r.rolling, pose.angular_velocity());
                    sl.dissipated_j = r.dissipated_j;
                    sl.overlap = wc.overlap;
                    if (!slot_wear_.empty()) {
                        const double fn = dot(r.force, n);
                        const Vec3 ft = r.force - n * fn;
                        slot_wear_[i * kWallSlots + static_cast<std::size_t>(s)] = {
                            std::abs(dot(ft, vrel - n * c.vn)) * dt, std::abs(fn * c.vn) * dt};
                    }
                }
            }
            for (unsigned m = mask & ~touched; m; m &= m - 1)
                slots[__builtin_ctz(m)] = WallSlot{};
            im.slot_mask[i] = static_cast<std::uint8_t>(touched);
            p.force[i] = f;
            p.torque[i] = t;
            if (kick) {
                p.vel[i] += f * (p.inv_mass[i] * h);
                p.omega[i] += t * (p.inv_inertia[i] * h);
            }
        }
    }
    return overflow;
}

// Every wall's planes in the world frame at this step (PlaneWallKind's
// cheap rejection test).
void World::place_planes() {
    Impl& im = *impl_;
    im.planes_world_start.resize(walls.size() + 1);
    im.planes_world.clear();
    for (std::size_t w = 0; w < walls.size(); ++w) {
        im.planes_world_start[w] = im.planes_world.size();
        for (const Plane& P : walls[w].planes)
            im.planes_world.push_back({im.poses[w].to_world(P.point), im.poses[w].dir_to_world(P.normal)});
    }
    im.planes_world_start[walls.size()] = im.planes_world.size();
}

// Wall-group loads, dissipation and drive power of the step, reduced over
// fixed chunks of particles and then over chunks in order: the sums are the
// same for any thread count.
namespace {
constexpr std::size_t kAcctChunk = 2048;
}

// per-chunk partial sums: scratch kept in Impl, so the step allocates nothing
void World::prepare_accounting() {
    Impl& im = *impl_;
    const std::size_t n = particles.size(), ng = groups.size();
    const std::size_t nchunk = (n + kAcctChunk - 1) / kAcctChunk;
    im.acct_partial.assign(nchunk * ng, GroupLoad{});
    im.acct_dissipated.assign(nchunk, 0.0);
    im.acct_drive.assign(nchunk, 0.0);
}

// Called by every thread of the step's region (or outside one, serially).
void World::account_step() {
    Impl& im = *impl_;
    const std::size_t n = particles.size(), ng = groups.size();
    constexpr std::size_t kChunk = kAcctChunk;
    const std::size_t nchunk = (n + kChunk - 1) / kChunk;
    std::vector<GroupLoad>& partial = im.acct_partial;
    std::vector<double>& diss = im.acct_dissipated;
    std::vector<double>& drive = im.acct_drive;
    const auto nc = static_cast<long>(nchunk);
#pragma omp for schedule(static)
    for (long cc = 0; cc < nc; ++cc) {
        const auto c = static_cast<std::size_t>(cc);
        GroupLoad* g = partial.data() + c * ng; // no groups (no walls): an empty vector, no element to bind
        double d = 0, pw = 0;
        for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
            for (std::uint32_t k = im.row_start[i]; k < im.row_start[i + 1]; ++k)
                d += im.pair_dissipated_j[k];
            const WallSlot* s = &wall_slots_[i * kWallSlots];
            for (unsigned m = im.slot_mask[i]; m; m &= m - 1) {
                const int q = __builtin_ctz(m);
                GroupLoad& L = g[s[q].group];
                const Vec3 fw = -s[q].force; // on the wall
                L.force += fw;
                L.torque += s[q].wall_torque;
                L.power_w += s[q].power_w;
                ++L.contacts;
                d += s[q].dissipated_j;
                pw += s[q].power_w;
            }
        }
        diss[c] = d;
        drive[c] = pw;
    }
#pragma omp single
    finish_accounting();
}

void World::finish_accounting() {
    Impl& im = *impl_;
    const std::size_t n = particles.size(), ng = groups.size();
    const std::size_t nchunk = (n + kAcctChunk - 1) / kAcctChunk;
    const std::vector<GroupLoad>& partial = im.acct_partial;
    const Vec3 axis = normalized(settings_.torque_axis_dir);
    double d = 0, pw = 0;
    for (std::size_t gi = 0; gi < ng; ++gi)
        group_loads_[gi] = GroupLoad{};
    for (std::size_t c = 0; c < nchunk; ++c) {
        d += im.acct_dissipated[c];
        pw += im.acct_drive[c];
        for (std::size_t gi = 0; gi < ng; ++gi) {
            const GroupLoad& s = partial[c * ng + gi];
            GroupLoad& L = group_loads_[gi];
            L.force += s.force;
            L.torque += s.torque;
            L.power_w += s.power_w;
            L.contacts += s.contacts;
        }
    }
    for (auto& L : group_loads_)
        L.torque_axis = dot(L.torque, axis);
    im.last_dissipation_w = d / dt_;
    im.last_drive_w = pw;
    im.dissipated_j += d;
    im.drive_work_j += pw * dt_;

    if (settings_.accumulate_triangle_forces) {
        for (std::size_t i = 0; i < n; ++i) {
            const WallSlot* s = &wall_slots_[i * kWallSlots];
            for (unsigned m = im.slot_mask[i]; m; m &= m - 1) {
                const int q = __builtin_ctz(m);
                const std::uint16_t w = s[q].wall;
                std::size_t t = s[q].primitive;
                if (s[q].is_plane) {
                    if (s[q].map_triangle == 0xffffffffu) continue;      // no force map, or off it
                    t = walls[w].mesh.n_triangles() + s[q].map_triangle; // found in the particle pass
                }
                tri_force_sum_[w][t] -= s[q].force;
                const TriangleWear& sw = slot_wear_[i * kWallSlots + static_cast<std::size_t>(q)];
                tri_wear_sum_[w][t].shear_j += sw.shear_j;
                tri_wear_sum_[w][t].impact_j += sw.impact_j;
            }
        }
        ++tri_force_steps_;
    }
}

} // namespace ms::dem
