#pragma once
// Instability checks on a World. A DEM run that goes unstable (time step too
// large for the contact stiffness, a particle through a wall) does not stop by
// itself: it turns into noise, then NaN, and every later output is garbage.
// These checks are cheap (one pass over particles and contacts): a mill run
// checks speed and finiteness every step and the container and overlaps every
// few hundred steps, and stops at the first bad state, naming the particle,
// the step and the likely cause.
#include <cstdint>
#include <string>

#include "common/vec3.hpp"
#include "dem/world.hpp"

namespace ms::dem {

/// Bounds of a healthy state. A bound of 0 switches its check off; the
/// non-finite check is always on.
struct HealthLimits {
    double max_speed_m_s = 0;     // translational speed of any particle
    double max_overlap_ratio = 0; // deepest contact overlap / radius
    // Container: a cylinder about the axis (point, unit dir) of radius
    // container_radius_m, axial coordinate in [axial_min_m, axial_max_m]. A
    // particle is out when its centre is beyond that by more than its radius.
    bool check_container = false;
    Vec3 axis_point{0, 0, 0}, axis_dir{0, 0, 1};
    double container_radius_m = 0, axial_min_m = 0, axial_max_m = 0;
    // Or a box (a generic scene): out when the centre is outside [box_lo, box_hi].
    bool check_box = false;
    Vec3 box_lo{0, 0, 0}, box_hi{0, 0, 0};
};

enum class HealthProblem { None, NonFinite, TooFast, Escaped, DeepOverlap };
const char* health_problem_name(HealthProblem p); // "non_finite", "too_fast", ...

struct HealthReport {
    HealthProblem problem = HealthProblem::None;
    std::uint32_t particle_id = 0; // stable id (Particles::id)
    std::uint64_t step = 0;
    double time_s = 0;
    double value = 0, limit = 0; // the offending quantity and its bound (speed, overlap ratio, distance)
    std::string what;            // "particle 17 moves at 83.2 m/s, above the bound 52.1 m/s"
    std::string likely_cause;    // a sentence with the numbers behind it
    bool ok() const { return problem == HealthProblem::None; }
    /// One paragraph for the log: what, where (step, time), likely cause.
    std::string message() const;
};

/// First problem found (non-finite state first, then speed, container,
/// overlap), or an ok report.
HealthReport check_health(const World& w, const HealthLimits& limits);

/// Report for World::step() having thrown (it refuses non-finite positions):
/// the step that failed is step_count() + 1.
HealthReport health_after_step_error(const World& w, const std::string& error_text);

/// Deepest overlap / radius of a head-on impact at speed v_m_s, over the
/// particle materials against themselves and against the wall materials
/// (Hertz: delta = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5); linear:
/// delta = v sqrt(m*/k)). What a healthy run reaches at that speed.
double impact_overlap_ratio(const World& w, double v_m_s);

/// "dt = 1.1e-04 s = 0.20 of the Rayleigh time 5.3e-04 s (...); Hertz contact
/// duration at 5 m/s: 1.0e-03 s = 9.6 steps": the numbers an instability is
/// usually explained by.
std::string time_step_context(const World& w);

} // namespace ms::dem
