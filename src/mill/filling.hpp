#pragma once
// Initial ball positions: a loose jittered cubic lattice filled from the
// bottom of the lined drum upwards, clear of every wall and of each other.
#include <functional>
#include <vector>

#include "common/vec3.hpp"
#include "dem/walls.hpp"
#include "mill/mill_spec.hpp"

namespace ms::mill {

struct FillOptions {
    double pair_gap_frac = 0.01; // least gap between two balls, fraction of the diameter
    double wall_gap_frac = 0.01; // least gap between a ball and any wall, fraction of the diameter
    double jitter_frac = 0.02;   // random displacement per axis, fraction of the diameter
};

/// n ball centres (radius `radius_m`) inside the lined drum, body frame at
/// t = 0 (lifter 0's back face at first_lifter_back_face_deg). Lattice pitch
/// d (1 + pair_gap + 2 jitter) in x and y; in z the layers are spread evenly
/// between the covers. The lowest lattice sites are taken (ties in the top
/// row broken by a seeded shuffle), then jittered; the result is sorted by
/// lattice row (y), column (x), layer (z). Deterministic for a seed. Volume
/// fraction of the bed ~0.43-0.5: it settles under gravity.
/// Throws ms::Error if the balls do not fit.
std::vector<Vec3> fill_positions(const MillGeometrySpec& spec, int n, double radius_m, unsigned seed,
                                 const FillOptions& opt = {});

/// The same lattice for a user's liner (mill.user_stl): a lattice column is
/// kept when every ball of it, jittered, stays r + wall gap clear of every
/// triangle of `liner`, lies on the particle side of the liner (a ray outwards
/// first meets a triangle's front, the side its STL winding faces) and inside
/// the nominal ring (spec.diameter_m), instead of testing the parametric profile.
std::vector<Vec3> fill_positions_clear_of(const MillGeometrySpec& spec, const dem::TriangleMesh& liner, int n,
                                          double radius_m, unsigned seed, const FillOptions& opt = {});

/// Whether a sphere centre p is at least `clearance` inside the lined drum:
/// clear of the ring and lifters (the covers, in z, are the caller's).
using LinerClearance = std::function<bool(const Vec3& p, double clearance)>;

/// The parametric liner: signed_profile_distance on build_profile(spec).
LinerClearance profile_clearance(const MillGeometrySpec& spec);

/// A user's liner: clear of every triangle of `liner` (which must outlive
/// the test), on its particle side and inside the nominal ring, as
/// fill_positions_clear_of tests a column. Clearances up to max_clearance.
LinerClearance mesh_clearance(const MillGeometrySpec& spec, const dem::TriangleMesh& liner,
                              double max_clearance);

/// Distance from (x, y) to the lined cross-section's boundary, negative when
/// outside the drum (in the lifters or beyond the liner).
double signed_profile_distance(const std::vector<Vec3>& profile_points, double x, double y);

} // namespace ms::mill
