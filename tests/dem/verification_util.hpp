#pragma once
// Shared helpers of the DEM verification tests: closed forms (written out
// here, independently of the engine's own helpers, so a test never checks
// the engine against itself), scene builders and state hashing.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <omp.h>

#include "dem/world.hpp"

namespace ms::dem::verify {

// ---------------------------------------------------------------- closed forms

/// Hertz contact duration coefficient: t_c = 2 I (15/16)^(2/5) (m*^2/(R* E*^2 v))^(1/5)
/// with I = int_0^1 dx / sqrt(1 - x^(5/2)) = sqrt(pi) Gamma(7/5) / Gamma(9/10) = 1.4716376.
/// Gives 2.86827; the literature's rounded 2.868 differs by 1e-4.
inline constexpr double kHertzTimeCoeff = 2.868265699195333;

inline double effective_modulus(double e1, double nu1, double e2, double nu2) {
    return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}
inline double sphere_mass(double r, double rho) {
    return rho * 4.0 / 3.0 * kPi * r * r * r;
}

/// Maximum overlap of an undamped Hertz impact: (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
inline double hertz_max_overlap(double m_eff, double r_eff, double e_star, double v) {
    return std::pow(15 * m_eff * v * v / (16 * e_star * std::sqrt(r_eff)), 0.4);
}
/// Peak force 4/3 E* sqrt(R*) d_max^1.5.
inline double hertz_peak_force(double m_eff, double r_eff, double e_star, double v) {
    return 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(hertz_max_overlap(m_eff, r_eff, e_star, v), 1.5);
}
inline double hertz_contact_time(double m_eff, double r_eff, double e_star, double v) {
    return kHertzTimeCoeff * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * v), 0.2);
}
/// Elastic energy stored in a Hertz contact: integral of 4/3 E* sqrt(R) d^1.5 = 8/15 E* sqrt(R) d^2.5.
inline double hertz_elastic_energy(double e_star, double r_eff, double overlap) {
    return overlap > 0 ? 8.0 / 15.0 * e_star * std::sqrt(r_eff) * std::pow(overlap, 2.5) : 0.0;
}
/// Overlap at which the Hertz force equals f (static equilibrium under a load f).
inline double hertz_static_overlap(double f, double e_star, double r_eff) {
    return std::pow(3 * f / (4 * e_star * std::sqrt(r_eff)), 2.0 / 3.0);
}
/// Rayleigh time pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
inline double rayleigh_time(double r, double rho, double youngs, double nu) {
    return kPi * r * std::sqrt(rho * 2 * (1 + nu) / youngs) / (0.1631 * nu + 0.8766);
}

inline double rel_err(double measured, double expected) {
    return std::abs(measured - expected) / std::abs(expected);
}
/// Measured numbers for RecordProperty (docs/verification.md is filled from them).
inline std::string sci(double x) {
    return fmt::format("{:.3e}", x);
}

// ---------------------------------------------------------------- materials

struct MaterialSpec {
    const char* name;
    double rho, youngs, nu;
};
/// Sphere material: steel density with the paper's reduced modulus (1e8 Pa).
inline constexpr MaterialSpec kBall{"ball", 7800, 1e8, 0.3};
/// Wall material deliberately different from the ball, so E* mixing is exercised.
inline constexpr MaterialSpec kLiner{"liner", 2500, 2e8, 0.25};
/// Stiff pair (real steel-like moduli) for tests whose closed form is a
/// rigid-body result: overlaps stay ~0.5 % of the radius.
inline constexpr MaterialSpec kStiffBall{"stiff_ball", 7800, 2e10, 0.3};
inline constexpr MaterialSpec kStiffLiner{"stiff_liner", 2500, 4e10, 0.25};

inline MaterialId add_material(World& w, const MaterialSpec& m) {
    return w.materials.add(Material{m.name, m.rho, m.youngs, m.nu});
}
inline Interaction interaction(double e, double mu_s, double mu_k, double mu_r = 0) {
    Interaction in;
    in.restitution = e;
    in.mu_static = mu_s;
    in.mu_dynamic = mu_k;
    in.mu_rolling = mu_r;
    return in;
}
inline double e_star_of(const MaterialSpec& a, const MaterialSpec& b) {
    return effective_modulus(a.youngs, a.nu, b.youngs, b.nu);
}

// ---------------------------------------------------------------- walls

struct PlaneSpec {
    Vec3 point, normal;
    std::string group;
};

/// One wall made of planes, each plane its own group. Returns the wall index.
inline std::size_t add_plane_wall(World& w, const std::string& name, MaterialId mat,
                                  const std::vector<PlaneSpec>& planes, const Kinematics& kin = {}) {
    Wall wall;
    wall.name = name;
    wall.material = mat;
    wall.kinematics = kin;
    const std::size_t wi = w.add_wall(std::move(wall));
    for (const PlaneSpec& p : planes) {
        const GroupId g = w.add_group(p.group, static_cast<std::uint16_t>(wi));
        w.walls[wi].planes.push_back(Plane{p.point, normalized(p.normal), g});
    }
    return wi;
}

/// Box [lo, hi] of inward-facing planes, groups "<name>/x-", "<name>/x+", ...;
/// the y+ plane (lid) only when with_lid.
inline std::size_t add_box(World& w, const std::string& name, MaterialId mat, const Vec3& lo, const Vec3& hi,
                           bool with_lid, const Kinematics& kin = {}) {
    std::vector<PlaneSpec> p{{lo, {1, 0, 0}, name + "/x-"},
                             {hi, {-1, 0, 0}, name + "/x+"},
                             {lo, {0, 1, 0}, name + "/y-"},
                             {lo, {0, 0, 1}, name + "/z-"},
                             {hi, {0, 0, -1}, name + "/z+"}};
    if (with_lid) p.push_back({hi, {0, -1, 0}, name + "/y+"});
    return add_plane_wall(w, name, mat, p, kin);
}

/// Triangulated square in the plane y = y0: x, z in [-half, half], n x n
/// cells each split along the diagonal (x0,z1)-(x1,z0), winding giving +y
/// normals. With n even, the origin is an interior vertex shared by six
/// triangles; every cell edge is shared by two.
inline TriangleMesh triangulated_square(double half, int n, double y0, GroupId g) {
    TriangleMesh m;
    const double h = 2 * half / n;
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) {
            const double x0 = -half + i * h, x1 = x0 + h, z0 = -half + k * h, z1 = z0 + h;
            m.add_triangle({x0, y0, z0}, {x0, y0, z1}, {x1, y0, z0}, g);
            m.add_triangle({x1, y0, z0}, {x0, y0, z1}, {x1, y0, z1}, g);
        }
    return m;
}

/// One mesh wall whose triangles all belong to one new group. Returns the wall index.
inline std::size_t add_mesh_wall(World& w, const std::string& name, MaterialId mat, TriangleMesh mesh,
                                 const Kinematics& kin = {}) {
    Wall wall;
    wall.name = name;
    wall.material = mat;
    wall.kinematics = kin;
    const std::size_t wi = w.add_wall(std::move(wall));
    const GroupId g = w.add_group(name, static_cast<std::uint16_t>(wi));
    for (auto& tg : mesh.triangle_group)
        tg = g;
    w.walls[wi].mesh = std::move(mesh);
    return wi;
}

// ---------------------------------------------------------------- settings and state

/// Runs a test's scenes on one OpenMP thread (restored on exit). The physics
/// does not depend on the thread count (VerificationDeterminism proves it
/// bitwise), and these scenes are small: at 2 threads every step pays ~6
/// fork/joins, which cost 5-9x the CPU time on a shared 2-core machine.
class SingleThread {
  public:
    SingleThread() : previous_(omp_get_max_threads()) { omp_set_num_threads(1); }
    ~SingleThread() { omp_set_num_threads(previous_); }
    SingleThread(const SingleThread&) = delete;
    SingleThread& operator=(const SingleThread&) = delete;

  private:
    int previous_;
};

/// Impact settings: no gravity, explicit time step, no spatial sorting surprises.
inline EngineSettings impact_settings(NormalModel model, double dt_s) {
    EngineSettings s;
    s.normal = model;
    s.gravity = {0, 0, 0};
    s.dt_s = dt_s;
    return s;
}

/// Current slot of the particle with stable id `id` (slots are re-sorted at list rebuilds).
inline std::size_t slot_of(const Particles& p, std::uint32_t id) {
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.id[i] == id) return i;
    return p.size();
}

/// FNV-1a hash of position, velocity and angular velocity bytes, in id order
/// (the form of Box2D's determinism test): equal hashes mean bitwise equal states.
inline std::uint64_t hash_state(const Particles& p) {
    std::vector<std::size_t> by_id(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        by_id[p.id[i]] = i;
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const Vec3& v) {
        unsigned char b[sizeof(double) * 3];
        const double a[3] = {v.x, v.y, v.z};
        std::memcpy(b, a, sizeof b);
        for (unsigned char c : b) {
            h ^= c;
            h *= 1099511628211ull;
        }
    };
    for (std::size_t i : by_id) {
        mix(p.pos[i]);
        mix(p.vel[i]);
        mix(p.omega[i]);
    }
    return h;
}

/// Deterministic pseudo-random numbers in [0, 1) (splitmix64): the scenes do
/// not depend on the standard library's distributions.
struct Rng {
    std::uint64_t s;
    double uniform() {
        std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return static_cast<double>(z >> 11) * 0x1.0p-53;
    }
    double range(double a, double b) { return a + (b - a) * uniform(); }
};

/// Fill the box [lo, hi] with spheres on a cubic lattice of pitch `pitch`
/// (radius r_mean (1 +- spread), small random velocities), up to n spheres.
inline void fill_lattice(World& w, MaterialId mat, double rho, const Vec3& lo, const Vec3& hi, double pitch,
                         double r_mean, double spread, double v_max, std::size_t n, Rng& rng) {
    for (double y = lo.y + 0.5 * pitch; y < hi.y - 0.5 * pitch + 1e-12 && w.particles.size() < n; y += pitch)
        for (double x = lo.x + 0.5 * pitch; x < hi.x - 0.5 * pitch + 1e-12 && w.particles.size() < n;
             x += pitch)
            for (double z = lo.z + 0.5 * pitch; z < hi.z - 0.5 * pitch + 1e-12 && w.particles.size() < n;
                 z += pitch) {
                const double r = r_mean * (1 + rng.range(-spread, spread));
                const Vec3 v{rng.range(-v_max, v_max), rng.range(-v_max, v_max), rng.range(-v_max, v_max)};
                w.particles.add({x, y, z}, v, {}, r, rho, mat);
            }
}

} // namespace ms::dem::verify

namespace ms::dem::verify {

// ---------------------------------------------------------------- single impacts

struct ImpactSpec {
    NormalModel model = NormalModel::HertzMindlin;
    double restitution = 1;
    double mu_static = 0, mu_dynamic = 0;
    double radius = 0.005;               // m
    double v_normal = 1;                 // m/s, approach speed (relative speed for a pair)
    double v_tangential = 0;             // m/s, sphere-wall only, along +x
    double steps_per_contact = 400;      // dt = t_c / steps_per_contact (t_c from the closed form)
    double linear_stiffness_scale = 1e7; // N/m per m of 2R*: k_l = scale * 2 R*
    double tangential_ratio = 1;
    MaterialSpec ball = kBall, wall = kLiner;
};

struct ImpactResult {
    double dt_s = 0, tc_expected_s = 0;
    double contact_time_geometric_s = 0; // overlap > 0, entry/exit interpolated linearly
    double contact_time_force_s = 0;     // steps with a non-zero force, times dt (+- dt)
    double peak_force_n = 0;
    double restitution = 0;       // -v_n,out / v_n,in
    double vt_in = 0, vt_out = 0; // sphere-wall: tangential centre velocity (x)
    double omega_out = 0;         // sphere-wall: omega_z after the impact
    double ke_lost_j = 0, dissipated_j = 0;
    int contact_steps = 0, sliding_steps = 0;
};

/// Undamped-Hertz (or linear-loading) contact time of the spec, used to choose dt.
inline double impact_time_scale(const ImpactSpec& s, double m_eff, double r_eff, double e_star) {
    if (s.model == NormalModel::HertzMindlin) return hertz_contact_time(m_eff, r_eff, e_star, s.v_normal);
    const double kl = s.linear_stiffness_scale * 2 * r_eff;
    return kPi * std::sqrt(m_eff / kl);
}

/// Sphere (kBall) onto the fixed plane y = 0 (kLiner), no gravity.
inline ImpactResult run_wall_impact(const ImpactSpec& s) {
    World w;
    const MaterialId ball = add_material(w, s.ball), liner = add_material(w, s.wall);
    const Interaction in = interaction(s.restitution, s.mu_static, s.mu_dynamic);
    w.materials.set_interaction(ball, ball, in);
    w.materials.set_interaction(ball, liner, in);
    add_plane_wall(w, "floor", liner, {{{0, 0, 0}, {0, 1, 0}, "floor"}});
    const double r = s.radius, m = sphere_mass(r, s.ball.rho);
    ImpactResult out;
    out.tc_expected_s = impact_time_scale(s, m, r, e_star_of(s.ball, s.wall));
    out.dt_s = out.tc_expected_s / s.steps_per_contact;
    const double gap = 0.02 * s.v_normal * out.tc_expected_s;
    w.particles.add({0, r + gap, 0}, {s.v_tangential, -s.v_normal, 0}, {}, r, s.ball.rho, ball);
    EngineSettings es = impact_settings(s.model, out.dt_s);
    es.linear_stiffness_scale = s.linear_stiffness_scale;
    es.tangential_ratio = s.tangential_ratio;
    w.setup(es);
    const double ke0 = w.particles.kinetic_energy();
    double prev_overlap = r - w.particles.pos[0].y, t_in = -1, t_out = -1;
    const auto max_steps = static_cast<int>(10 * s.steps_per_contact);
    for (int k = 0; k < max_steps && t_out < 0; ++k) {
        w.step();
        const double overlap = r - w.particles.pos[0].y;
        const double t = w.time();
        if (prev_overlap <= 0 && overlap > 0) t_in = t - w.dt() * overlap / (overlap - prev_overlap);
        if (prev_overlap > 0 && overlap <= 0) t_out = t - w.dt() * overlap / (overlap - prev_overlap);
        prev_overlap = overlap;
        const double f = norm(w.particles.force[0]);
        out.peak_force_n = std::max(out.peak_force_n, f);
        if (f > 0) {
            ++out.contact_steps;
            const WallSlot* slots = w.wall_slots(0);
            for (int q = 0; q < kWallSlots; ++q)
                if (slots[q].active && slots[q].hist.sliding) {
                    ++out.sliding_steps;
                    break;
                }
        }
    }
    out.contact_time_geometric_s = (t_in >= 0 && t_out >= 0) ? t_out - t_in : 0;
    out.contact_time_force_s = out.contact_steps * w.dt();
    out.restitution = w.particles.vel[0].y / s.v_normal;
    out.vt_in = s.v_tangential;
    out.vt_out = w.particles.vel[0].x;
    out.omega_out = w.particles.omega[0].z;
    out.ke_lost_j = ke0 - w.particles.kinetic_energy();
    out.dissipated_j = w.energy().dissipated_j;
    return out;
}

/// Two equal spheres (kBall) approaching head-on along x with relative speed v_normal, no gravity.
inline ImpactResult run_pair_impact(const ImpactSpec& s) {
    World w;
    const MaterialId ball = add_material(w, s.ball);
    w.materials.set_interaction(ball, ball, interaction(s.restitution, s.mu_static, s.mu_dynamic));
    const double r = s.radius, m = sphere_mass(r, s.ball.rho);
    ImpactResult out;
    const double e_star = effective_modulus(s.ball.youngs, s.ball.nu, s.ball.youngs, s.ball.nu);
    out.tc_expected_s = impact_time_scale(s, 0.5 * m, 0.5 * r, e_star);
    out.dt_s = out.tc_expected_s / s.steps_per_contact;
    const double gap = 0.02 * s.v_normal * out.tc_expected_s;
    w.particles.add({-r - 0.5 * gap, 0, 0}, {0.5 * s.v_normal, 0, 0}, {}, r, s.ball.rho, ball);
    w.particles.add({r + 0.5 * gap, 0, 0}, {-0.5 * s.v_normal, 0, 0}, {}, r, s.ball.rho, ball);
    EngineSettings es = impact_settings(s.model, out.dt_s);
    es.linear_stiffness_scale = s.linear_stiffness_scale;
    es.tangential_ratio = s.tangential_ratio;
    w.setup(es);
    const double ke0 = w.particles.kinetic_energy();
    auto overlap_now = [&]() { return 2 * r - norm(w.particles.pos[1] - w.particles.pos[0]); };
    double prev_overlap = overlap_now(), t_in = -1, t_out = -1;
    const auto max_steps = static_cast<int>(10 * s.steps_per_contact);
    for (int k = 0; k < max_steps && t_out < 0; ++k) {
        w.step();
        const double overlap = overlap_now(), t = w.time();
        if (prev_overlap <= 0 && overlap > 0) t_in = t - w.dt() * overlap / (overlap - prev_overlap);
        if (prev_overlap > 0 && overlap <= 0) t_out = t - w.dt() * overlap / (overlap - prev_overlap);
        prev_overlap = overlap;
        const double f = norm(w.particles.force[0]);
        out.peak_force_n = std::max(out.peak_force_n, f);
        if (f > 0) ++out.contact_steps;
    }
    const std::size_t a = slot_of(w.particles, 0), b = slot_of(w.particles, 1);
    out.contact_time_geometric_s = (t_in >= 0 && t_out >= 0) ? t_out - t_in : 0;
    out.contact_time_force_s = out.contact_steps * w.dt();
    out.restitution = (w.particles.vel[b].x - w.particles.vel[a].x) / s.v_normal;
    out.ke_lost_j = ke0 - w.particles.kinetic_energy();
    out.dissipated_j = w.energy().dissipated_j;
    return out;
}

// ---------------------------------------------------------------- shared scenes

/// Dense granular scene: ~400 polydisperse spheres in a box of planes turning
/// about z, friction, EPSD rolling; optionally a fixed triangulated floor.
/// large: a box 2 x wider and taller with 2400 spheres, no floor mesh, above kParallelMin, so
/// the passes really run on 2 threads (below it they run serially).
inline void build_dense_scene(World& w, bool with_mesh, bool large = false) {
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.5, 0.4, 0.05));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.5, 0.4, 0.05));
    Kinematics spin;
    spin.axis_point = {0, 0, 0};
    spin.axis_dir = {0, 0, 1};
    spin.omega_rad_s = 4;
    spin.ramp_end_s = 0.02;
    const double half_xy = large ? 0.1 : 0.05, half_z = large ? 0.03 : 0.02;
    add_box(w, "drum", liner, {-half_xy, -half_xy, -half_z}, {half_xy, half_xy, half_z}, true, spin);
    if (with_mesh && large) {
        // a floor sheet turning with the box, 0.5 mm above its bottom plane: the
        // load rests on the mesh, which also exercises mesh kinematics
        add_mesh_wall(w, "floor", liner, triangulated_square(half_xy, 10, -half_xy + 0.0005, 0), spin);
    } else if (with_mesh) {
        // a raised inner floor that the turning box never reaches (corner distance < 0.05)
        TriangleMesh floor = triangulated_square(0.03, 6, -0.035, 0);
        add_mesh_wall(w, "floor", liner, std::move(floor));
    }
    Rng rng{2024};
    if (large) {
        fill_lattice(w, ball, kBall.rho, {-0.1, -0.095, -0.03}, {0.1, 0.095, 0.03}, 0.0095, 0.0042, 0.08, 0.3,
                     2400, rng);
    } else {
        fill_lattice(w, ball, kBall.rho, {-0.05, -0.034, -0.02}, {0.05, 0.045, 0.02}, 0.0095, 0.0042, 0.08,
                     0.3, 400, rng);
    }
}

} // namespace ms::dem::verify
