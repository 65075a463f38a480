#include "dem/health.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "dem/world_impl.hpp"

namespace ms::dem {

// ---- read-only World accessors declared in world.hpp (diagnostics only) ----

const PairConstants& World::pair_constants(MaterialId a, MaterialId b) const {
    return impl_->constants(a, b);
}

// ---- checks ----

namespace {

bool finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

double rayleigh_time_s(const World& w) {
    return w.particles.size() ? rayleigh_time_step(w.particles, w.materials, 1.0) : 0.0;
}

/// Hertz contact duration of a head-on particle-particle impact at the
/// expected impact speed, shortest over the particle materials.
double shortest_contact_time_s(const World& w) {
    const Particles& p = w.particles;
    double tc = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const PairConstants& c = w.pair_constants(p.material[i], p.material[i]);
        if (c.e_star <= 0) continue;
        const double t = hertz_contact_time(0.5 * p.mass[i], 0.5 * p.radius[i], c.e_star,
                                            w.settings().expected_impact_speed_m_s);
        tc = tc > 0 ? std::min(tc, t) : t;
    }
    return tc;
}

// Why a run goes bad, from the numbers: a time step beyond ~0.3 of the
// Rayleigh time (or a contact resolved in fewer than ~5 steps) makes the
// explicit integration of a stiff contact gain energy at every impact.
std::string cause_for(const World& w, HealthProblem problem) {
    const double tr = rayleigh_time_s(w), tc = shortest_contact_time_s(w);
    const double frac = tr > 0 ? w.dt() / tr : 0;
    const bool dt_large = frac > 0.3 || (tc > 0 && tc / w.dt() < 5);
    std::string s;
    if (dt_large)
        s = "time step too large for the stiffness: ";
    else if (problem == HealthProblem::Escaped)
        s = "a particle passed through a wall (a gap in the mesh, or an impact too fast for the contact "
            "stiffness and the wall thickness): ";
    else if (problem == HealthProblem::DeepOverlap)
        s = "contacts too soft for the load or the impact speeds (raise youngs_modulus_pa or "
            "linear_stiffness_scale_pa): ";
    else
        s = "energy gained in contacts (check restitution, rolling parameters, the time step): ";
    s += time_step_context(w);
    if (dt_large)
        s += w.settings().dt_s > 0 ? "; lower simulation.dt_s (or remove it and use rayleigh_fraction <= 0.2)"
                                   : "; lower simulation.rayleigh_fraction (0.1-0.2 is usual)";
    return s;
}

HealthReport make_report(const World& w, HealthProblem problem, std::size_t slot, double value, double limit,
                         std::string what) {
    HealthReport r;
    r.problem = problem;
    r.particle_id = w.particles.id[slot];
    r.step = w.step_count();
    r.time_s = w.time();
    r.value = value;
    r.limit = limit;
    r.what = std::move(what);
    r.likely_cause = cause_for(w, problem);
    return r;
}

} // namespace

const char* health_problem_name(HealthProblem p) {
    switch (p) {
    case HealthProblem::None:
        return "none";
    case HealthProblem::NonFinite:
        return "non_finite";
    case HealthProblem::TooFast:
        return "too_fast";
    case HealthProblem::Escaped:
        return "escaped";
    case HealthProblem::DeepOverlap:
        return "deep_overlap";
    }
    return "unknown";
}

std::string HealthReport::message() const {
    if (ok()) return "healthy";
    return fmt::format("instability at step {} (t = {:.6g} s): {}. Likely cause: {}", step, time_s, what,
                       likely_cause);
}

std::string time_step_context(const World& w) {
    const double tr = rayleigh_time_s(w), tc = shortest_contact_time_s(w);
    std::string s = fmt::format("dt = {:.3g} s", w.dt());
    if (tr > 0)
        s += fmt::format(" = {:.3g} of the Rayleigh time {:.3g} s ({})", w.dt() / tr, tr,
                         w.settings().dt_s > 0
                             ? "dt set by simulation.dt_s"
                             : fmt::format("Rayleigh fraction {:.3g}", w.settings().rayleigh_fraction));
    if (tc > 0)
        s += fmt::format("; Hertz contact duration at {:.3g} m/s: {:.3g} s = {:.3g} steps",
                         w.settings().expected_impact_speed_m_s, tc, tc / w.dt());
    return s;
}

HealthReport check_health(const World& w, const HealthLimits& lim) {
    const Particles& p = w.particles;
    // One cheap pass (a run calls this every step): a NaN fails every
    // comparison, so one test per particle catches both non-finite states and
    // speeds above the bound; the offender is then looked at in detail.
    const double lim2 =
        lim.max_speed_m_s > 0 ? lim.max_speed_m_s * lim.max_speed_m_s : std::numeric_limits<double>::max();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 sum = p.pos[i] + p.omega[i] + p.force[i];
        if (norm2(p.vel[i]) <= lim2 && std::isfinite(sum.x + sum.y + sum.z)) continue;
        if (!finite(p.pos[i]) || !finite(p.vel[i]) || !finite(p.omega[i]) || !finite(p.force[i]))
            return make_report(
                w, HealthProblem::NonFinite, i, 0, 0,
                fmt::format("particle {} has a non-finite position, velocity or force", p.id[i]));
        const double v = norm(p.vel[i]);
        return make_report(w, HealthProblem::TooFast, i, v, lim.max_speed_m_s,
                           fmt::format("particle {} moves at {:.4g} m/s, above the bound {:.4g} m/s", p.id[i],
                                       v, lim.max_speed_m_s));
    }
    if (lim.check_container) {
        const Vec3 a = lim.axis_dir / norm(lim.axis_dir);
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Vec3 d = p.pos[i] - lim.axis_point;
            const double axial = dot(d, a);
            const double radial = norm(d - a * axial), r = p.radius[i];
            const double out_radial = radial - (lim.container_radius_m + r);
            const double out_axial = std::max(lim.axial_min_m - r - axial, axial - (lim.axial_max_m + r));
            if (out_radial > 0 || out_axial > 0)
                return make_report(
                    w, HealthProblem::Escaped, i, std::max(out_radial, out_axial), 0,
                    fmt::format("particle {} left the container: {:.4g} m from the axis (radius {:.4g} m), "
                                "axial position {:.4g} m (range {:.4g} to {:.4g} m)",
                                p.id[i], radial, lim.container_radius_m, axial, lim.axial_min_m,
                                lim.axial_max_m));
        }
    }
    if (lim.check_box) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Vec3& x = p.pos[i];
            const double out = std::max({lim.box_lo.x - x.x, lim.box_lo.y - x.y, lim.box_lo.z - x.z,
                                         x.x - lim.box_hi.x, x.y - lim.box_hi.y, x.z - lim.box_hi.z});
            if (out > 0)
                return make_report(
                    w, HealthProblem::Escaped, i, out, 0,
                    fmt::format("particle {} left the scene: at ({:.4g}, {:.4g}, {:.4g}) m, {:.4g} m outside "
                                "the box ({:.4g}, {:.4g}, {:.4g}) to ({:.4g}, {:.4g}, {:.4g}) m",
                                p.id[i], x.x, x.y, x.z, out, lim.box_lo.x, lim.box_lo.y, lim.box_lo.z,
                                lim.box_hi.x, lim.box_hi.y, lim.box_hi.z));
        }
    }
    if (lim.max_overlap_ratio > 0) {
        const World::DeepestContact d = w.deepest_contact();
        if (d.overlap_ratio > lim.max_overlap_ratio) {
            const std::string with =
                d.partner >= 0 ? fmt::format("particle {}", p.id[static_cast<std::size_t>(d.partner)])
                               : fmt::format("wall '{}'", w.walls[d.wall].name);
            return make_report(w, HealthProblem::DeepOverlap, d.particle, d.overlap_ratio,
                               lim.max_overlap_ratio,
                               fmt::format("particle {} overlaps {} by {:.3g} of its radius, above the bound "
                                           "{:.3g}",
                                           p.id[d.particle], with, d.overlap_ratio, lim.max_overlap_ratio));
        }
    }
    HealthReport ok;
    ok.step = w.step_count();
    ok.time_s = w.time();
    return ok;
}

HealthReport health_after_step_error(const World& w, const std::string& error_text) {
    HealthReport r = check_health(w, HealthLimits{});
    if (r.ok()) r = make_report(w, HealthProblem::NonFinite, 0, 0, 0, error_text);
    r.what = error_text;
    r.step = w.step_count() + 1;
    r.time_s = w.time() + w.dt();
    return r;
}

double impact_overlap_ratio(const World& w, double v) {
    const Particles& p = w.particles;
    const bool hertz = w.settings().normal == NormalModel::HertzMindlin;
    // m*, R* of a head-on impact on an equal sphere or on a wall
    auto ratio = [&](double m_eff, double r_eff, const PairConstants& c, double r) {
        if (hertz)
            return c.e_star > 0 ? std::pow(15 * m_eff * v * v / (16 * c.e_star * std::sqrt(r_eff)), 0.4) / r
                                : 0.0;
        const double k = c.linear_stiffness_scale * 2 * r_eff;
        return k > 0 ? v * std::sqrt(m_eff / k) / r : 0.0;
    };
    double worst = 0;
    std::vector<char> seen(w.materials.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const MaterialId mi = p.material[i];
        if (seen[mi]) continue; // the ratio does not depend on the radius (delta scales as R)
        seen[mi] = 1;
        const double m = p.mass[i], r = p.radius[i];
        if (w.materials.has_interaction(mi, mi))
            worst = std::max(worst, ratio(0.5 * m, 0.5 * r, w.pair_constants(mi, mi), r));
        for (const Wall& wall : w.walls)
            if (w.materials.has_interaction(mi, wall.material))
                worst = std::max(worst, ratio(m, r, w.pair_constants(mi, wall.material), r));
    }
    return worst;
}

} // namespace ms::dem
