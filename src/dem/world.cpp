#include "dem/world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <omp.h>

#include "common/error.hpp"
#include "dem/triangle_contact.hpp"
#include "dem/world_impl.hpp"

namespace ms::dem {

void rebuild_lists(World& w, World::Impl& im, bool sort_now, HugeVector<WallSlot>& slots);

World::World() : impl_(std::make_unique<Impl>()) {}
World::~World() = default;

std::size_t World::add_wall(Wall w) {
    walls.push_back(std::move(w));
    return walls.size() - 1;
}

GroupId World::add_group(const std::string& name, std::uint16_t wall) {
    for (const auto& g : groups)
        if (g.name == name) throw Error(fmt::format("wall group '{}' defined twice", name));
    groups.push_back({name, wall});
    return static_cast<GroupId>(groups.size() - 1);
}

GroupId World::group_id(const std::string& name) const {
    for (std::size_t g = 0; g < groups.size(); ++g)
        if (groups[g].name == name) return static_cast<GroupId>(g);
    throw Error(fmt::format("unknown wall group '{}'", name));
}

double rayleigh_time_step(const Particles& p, const MaterialTable& m, double fraction) {
    double t = 1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Material& mat = m[p.material[i]];
        t = std::min(t,
                     rayleigh_time(p.radius[i], mat.density_kg_m3, mat.youngs_modulus_pa, mat.poisson_ratio));
    }
    return fraction * t;
}

namespace {

/// The Hertz contacts that a time step resolves too coarsely for their
/// restitution: for each pair of a particle material (its smallest sphere)
/// with a particle or wall material, the contact duration at the expected
/// impact speed in steps, against the steps that keep the achieved e within
/// 2 % (steps_for_restitution). The worst pair is named; "" when all are fine.
std::string time_step_warning(const Particles& p, const std::vector<Wall>& walls,
                              const MaterialTable& materials, const World::Impl& im, double dt, double v) {
    const std::size_t nm = materials.size();
    std::vector<double> r_min(nm, 0), m_min(nm, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const MaterialId a = p.material[i];
        if (r_min[a] == 0 || p.radius[i] < r_min[a]) r_min[a] = p.radius[i], m_min[a] = p.mass[i];
    }
    std::string worst;
    double worst_ratio = 1; // steps / steps needed
    auto check = [&](MaterialId a, MaterialId b, double m_eff, double r_eff, const char* what) {
        const PairConstants& c = im.constants(a, b);
        if (!(c.e_star > 0)) return;
        const double tc = hertz_contact_time(m_eff, r_eff, c.e_star, v);
        const double need = steps_for_restitution(c.restitution);
        if (tc / dt / need >= worst_ratio) return;
        worst_ratio = tc / dt / need;
        worst = fmt::format(
            "time step {:.3g} s resolves a {} contact of '{}' with '{}' at {} m/s in {:.1f} steps; "
            "its restitution {} needs {:.0f} for an error within 2 % (docs/verification.md): "
            "lower simulation.rayleigh_fraction or dt_s",
            dt, what, materials[a].name, materials[b].name, v, tc / dt, c.restitution, need);
    };
    for (std::size_t a = 0; a < nm; ++a) {
        if (r_min[a] == 0) continue;
        const auto ma = static_cast<MaterialId>(a);
        for (std::size_t b = a; b < nm; ++b)
            if (r_min[b] > 0)
                check(ma, static_cast<MaterialId>(b), m_min[a] * m_min[b] / (m_min[a] + m_min[b]),
                      r_min[a] * r_min[b] / (r_min[a] + r_min[b]), "sphere-sphere");
        for (const Wall& w : walls)
            check(ma, w.material, m_min[a], r_min[a], "sphere-wall");
    }
    return worst;
}

} // namespace

namespace {

// An axially periodic domain (dem/periodic.hpp): the period must hold three
// cells of the list cutoff, so that a particle meets one image of each
// neighbour only, and every turning wall must turn about an axis along z, so
// that a body frame's z is the world's and a move is measured to the same
// nearest image in both. Positions start wrapped into the period.
void setup_periodic(World& w, World::Impl& im, const EngineSettings& s, double rmax) {
    im.periodic = PeriodicZ::make(s.periodic_z_length_m, s.periodic_z_origin_m);
    if (s.periodic_z_length_m < 0)
        throw Error(fmt::format("periodic length along z must be > 0 (or 0: not periodic), got {} m",
                                s.periodic_z_length_m));
    if (!im.periodic.on()) return;
    const double cutoff = 2 * rmax + im.skin;
    if (s.periodic_z_length_m < 3 * cutoff)
        throw Error(fmt::format("periodic length along z {:.4g} m is shorter than three list cutoffs "
                                "(3 x (2 r_max + skin) = {:.4g} m): a particle would meet two images of "
                                "a neighbour",
                                s.periodic_z_length_m, 3 * cutoff));
    for (const Wall& wall : w.walls) {
        const Vec3 a = wall.kinematics.axis_dir;
        if (wall.kinematics.moving() && (std::abs(a.x) > 1e-12 || std::abs(a.y) > 1e-12))
            throw Error("wall '" + wall.name +
                        "' turns about an axis that is not z: a periodic domain along z needs every "
                        "turning wall to turn about z");
    }
    for (Vec3& x : w.particles.pos)
        x.z = im.periodic.wrap(x.z);
}

} // namespace

void World::setup(const EngineSettings& s) {
    settings_ = s;
    governor_.reset(omp_get_max_threads(), adaptive_threads_);
    Impl& im = *impl_;
    const std::size_t nm = materials.size();
    im.n_materials = nm;
    im.pair_constants.assign(nm * nm, PairConstants{});
    for (std::size_t a = 0; a < nm; ++a)
        for (std::size_t b = 0; b < nm; ++b) {
            const auto ma = static_cast<MaterialId>(a), mb = static_cast<MaterialId>(b);
            if (!materials.has_interaction(ma, mb)) continue;
            const Interaction& in = materials.interaction(ma, mb);
            PairConstants& c = im.pair_constants[a * nm + b];
            c.e_star = effective_youngs(materials[ma], materials[mb]);
            c.g_star = effective_shear(materials[ma], materials[mb]);
            c.restitution = in.restitution;
            const bool hertz = s.normal == NormalModel::HertzMindlin;
            c.damping_ratio = (hertz && !s.uniform_hertz_damping_formula)
                                  ? hertz_damping_ratio(in.restitution)
                                  : linear_damping_ratio(in.restitution);
            c.mu_static = in.mu_static;
            c.mu_dynamic = in.mu_dynamic;
            c.mu_rolling = in.mu_rolling;
            c.linear_stiffness_scale = s.linear_stiffness_scale > 0 ? s.linear_stiffness_scale : c.e_star;
            c.tangential_ratio = s.tangential_ratio;
            c.rolling_damping_ratio = s.rolling_damping_ratio;
        }
    // every pair that can touch must have been given
    std::vector<char> used(nm, 0);
    for (MaterialId m : particles.material)
        used[m] = 1;
    for (std::size_t a = 0; a < nm; ++a) {
        if (!used[a]) continue;
        for (std::size_t b = 0; b < nm; ++b)
            if (used[b]) (void)materials.interaction(static_cast<MaterialId>(a), static_cast<MaterialId>(b));
        for (const Wall& w : walls)
            (void)materials.interaction(static_cast<MaterialId>(a), w.material);
    }

    const std::size_t n = particles.size();
    const double rmax = n ? particles.max_radius() : 0;
    dt_ = s.dt_s > 0 ? s.dt_s : rayleigh_time_step(particles, materials, s.rayleigh_fraction);
    if (n && s.normal == NormalModel::HertzMindlin)
        if (std::string w =
                time_step_warning(particles, walls, materials, im, dt_, s.expected_impact_speed_m_s);
            !w.empty())
            warnings_.push_back(std::move(w));
    // The skin is a fraction of the smallest radius: in a charge of 40-80 mm
    // balls, 0.4 of the largest listed 3.9 pairs per ball and rebuilt every 29
    // steps; of the smallest, 2.95 and every 15, +4 % in the median pair
    // (docs/performance.md). One size: the same skin as before.
    im.skin = s.skin_fraction * particles.min_radius();
    setup_periodic(*this, im, s, rmax);
    im.grids.assign(walls.size(), MeshGrid{});
    for (std::size_t w = 0; w < walls.size(); ++w)
        if (!walls[w].mesh.triangles.empty()) im.grids[w].build(walls[w].mesh, 2 * (rmax + im.skin));
    im.ref_body.assign(walls.size(), {});
    wall_slots_.assign(n * kWallSlots, WallSlot{});
    im.slot_mask.assign(n, 0);
    group_loads_.assign(groups.size(), GroupLoad{});
    im.plane_maps.assign(walls.size(), PlaneMap{});
    for (std::size_t w = 0; w < walls.size(); ++w) {
        if (walls[w].plane_map.triangles.empty()) continue;
        const std::string what = "wall '" + walls[w].name + "'";
        if (walls[w].planes.size() != 1)
            throw Error(what + ": a force map needs a wall of exactly one plane");
        im.plane_maps[w].build(walls[w].plane_map, walls[w].planes[0], what.c_str());
    }
    tri_force_sum_.assign(walls.size(), {});
    tri_wear_sum_.assign(walls.size(), {});
    slot_wear_.assign(s.accumulate_triangle_forces ? n * kWallSlots : 0, TriangleWear{});
    if (s.accumulate_triangle_forces)
        for (std::size_t w = 0; w < walls.size(); ++w) {
            tri_force_sum_[w].assign(walls[w].output_triangles(), {});
            tri_wear_sum_[w].assign(walls[w].output_triangles(), {});
        }
    im.poses.resize(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w)
        im.poses[w] = walls[w].pose_at(time_);
    if (n) {
        rebuild_lists(*this, im, true, wall_slots_);
        ++rebuilds_;
    }
    compute_forces(false);
}

void World::rebuild_neighbor_lists() {
    if (particles.size() == 0) return;
    rebuild_lists(*this, *impl_, false, wall_slots_);
    ++rebuilds_;
}

namespace {
using PhaseClock = std::chrono::steady_clock;

/// The two largest squared moves of a set of particles: merging two sets'
/// keeps the two largest of the four, so the result does not depend on how
/// the threads split the particles.
struct LargestTwo {
    double first = 0, second = 0;
    void add(double v) {
        if (v > first) {
            second = first;
            first = v;
        } else if (v > second) {
            second = v;
        }
    }
    void merge(const LargestTwo& o) {
        add(o.first);
        add(o.second);
    }
};
#pragma omp declare reduction(largest_two:LargestTwo                                                         \
                              : omp_out.merge(omp_in)) initializer(omp_priv = LargestTwo{})
/// Seconds since t, and t moved to now: one clock read per phase boundary.
inline double lap(PhaseClock::time_point& t) {
    const auto now = PhaseClock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
}
} // namespace

// Opening kick, drift and the rebuild test in one pass over the particles.
//
// The rebuild test: two particles approach each other by at most the sum of
// their moves, so no pair outside the list can touch while the two largest
// moves since the build sum to less than the skin. (Half the skin for the
// largest move, the usual test, is the same bound with the second move taken
// as large as the first: it rebuilt a cataracting charge for its single
// fastest ball.) A mesh is rigid in its body
// frame: a particle meets a triangle missing from its candidates (those
// within r + skin at the build) only after moving a whole skin in that frame.
// Balls falling past the rotating lifters move fastest in the drum's frame,
// so the whole skin there halves the rebuilds of a tumbling load.
bool World::kick_drift() {
    Impl& im = *impl_;
    Particles& p = particles;
    const double h = 0.5 * dt_, dt = dt_;
    const auto ni = static_cast<long>(p.size());
    const double wall_lim2 = im.skin * im.skin;
    const PeriodicZ per = im.periodic; // moves to the nearest image along z (zero shifts when off)
    const std::size_t nw = walls.size();
    long bad = -1;
    int flag = 0;
    LargestTwo moved;
#pragma omp parallel for schedule(static) reduction(max                                                      \
                                                    : bad) reduction(|                                       \
                                                                     : flag)                                 \
    reduction(largest_two                                                                                    \
              : moved) if (ni >= kParallelMin) num_threads(governor_.team())
    for (long i = 0; i < ni; ++i) {
        p.vel[i] += p.force[i] * (p.inv_mass[i] * h);
        p.omega[i] += p.torque[i] * (p.inv_inertia[i] * h);
        Vec3 x = p.pos[i] + p.vel[i] * dt;
        if (per.on()) x.z = per.wrap(x.z);
        p.pos[i] = x;
        if (!std::isfinite(x.x + x.y + x.z)) bad = std::max(bad, i);
        moved.add(norm2(per.image(x - im.ref_pos[i])));
        int f = 0;
        for (std::size_t w = 0; w < nw; ++w)
            if (!im.ref_body[w].empty())
                f |= norm2(per.image(im.poses[w].to_body(x) - im.ref_body[w][i])) > wall_lim2;
        flag |= f;
    }
    // a NaN move (a non-finite position) fails the comparison: it throws below
    if (std::sqrt(moved.first) + std::sqrt(moved.second) >= im.skin) flag = 1;
    if (bad >= 0)
        throw Error(
            fmt::format("particle {} has a non-finite position at step {} (t = {:.6g} s): the time step "
                        "{:.3g} s is probably too large for the contact stiffness",
                        p.id[static_cast<std::size_t>(bad)], step_, time_ - dt_, dt_));
    return flag != 0;
}

void World::set_adaptive_threads(bool adaptive) {
    adaptive_threads_ = adaptive;
    governor_.reset(omp_get_max_threads(), adaptive);
}

void World::step() {
    // the thread count may have been set after setup (bench, a resumed run)
    if (governor_.max_threads() != omp_get_max_threads())
        governor_.reset(omp_get_max_threads(), adaptive_threads_);
    const auto start = PhaseClock::now();
    auto clock = start;
    Impl& im = *impl_;
    time_ += dt_;
    ++step_;
    for (std::size_t w = 0; w < walls.size(); ++w)
        im.poses[w] = walls[w].pose_at(time_);
    const bool rebuild = kick_drift();
    phase_times_.integrate_s += lap(clock);
    if (rebuild) {
        const int every = std::max(settings_.sort_every_rebuilds, 1);
        rebuild_lists(*this, im, settings_.sort_every_rebuilds > 0 && rebuilds_ % every == 0, wall_slots_);
        ++rebuilds_;
        phase_times_.rebuild_s += lap(clock);
    }
    compute_forces(true); // ends with the closing half kick
    ++phase_times_.steps;
    governor_.record_step(std::chrono::duration<double>(PhaseClock::now() - start).count());
}

void World::run_steps(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k)
        step();
}

void World::reset_triangle_force_sums() {
    for (auto& v : tri_force_sum_)
        std::fill(v.begin(), v.end(), Vec3{});
    for (auto& v : tri_wear_sum_)
        std::fill(v.begin(), v.end(), TriangleWear{});
    tri_force_steps_ = 0;
}

std::int64_t World::plane_map_triangle(std::size_t wall, const Vec3& x_world) const {
    const Impl& im = *impl_;
    if (wall >= im.plane_maps.size() || im.plane_maps[wall].empty()) return -1;
    return im.plane_maps[wall].locate(im.poses[wall].to_body(x_world));
}

std::size_t World::pair_contact_count() const {
    std::size_t c = 0;
    for (const auto& r : impl_->side_i)
        c += (norm2(r.force) > 0);
    return c;
}

std::size_t World::overlapping_listed_pairs() const {
    std::size_t c = 0;
    for (const std::uint8_t a : impl_->pair_active)
        c += a;
    return c;
}

std::size_t World::wall_contact_count() const {
    std::size_t c = 0;
    for (const auto& s : wall_slots_)
        c += s.active;
    return c;
}

std::size_t World::pair_list_size() const {
    return impl_->partner.size();
}
std::size_t World::wall_candidate_count() const {
    return impl_->wall_cand.size();
}

EnergyReport World::energy() const {
    EnergyReport e;
    e.kinetic_j = particles.kinetic_energy();
    for (std::size_t i = 0; i < particles.size(); ++i)
        e.potential_j -= particles.mass[i] * dot(settings_.gravity, particles.pos[i]);
    e.dissipated_j = impl_->dissipated_j;
    e.drive_work_j = impl_->drive_work_j;
    e.dissipation_rate_w = impl_->last_dissipation_w;
    e.drive_power_w = impl_->last_drive_w;
    return e;
}

} // namespace ms::dem
