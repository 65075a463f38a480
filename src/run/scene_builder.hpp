#pragma once
// CaseSpec -> dem::World for generic scenes: materials, interactions,
// explicit particles, blocks (no overlaps), plane and STL walls with their
// kinematics and groups. The mill path builds its own walls and filling but
// reuses add_materials, settings_from and check_initial_state.
#include <string>
#include <vector>

#include "dem/world.hpp"
#include "io/case_spec.hpp"

namespace ms::run {

using io::BlockSpec;
using io::CaseSpec;

dem::EngineSettings settings_from(const CaseSpec& c);

/// Materials and the interaction table.
void add_materials(const CaseSpec& c, dem::World& w);

/// Everything of the generic part of the case. Throws ms::Error when a block
/// cannot be filled or when particles start overlapping / outside a wall.
void build_world(const CaseSpec& c, dem::World& w);

/// Sphere centres and radii for one block, avoiding `existing` spheres
/// (x, r pairs). Deterministic for a given seed.
struct Sphere {
    Vec3 x;
    double r;
};
std::vector<Sphere> fill_block(const BlockSpec& b, std::size_t block_index,
                               const std::vector<Sphere>& existing);

/// Particles overlapping each other or a wall by more than overlap_tol times
/// the smaller radius, or with the centre behind a plane wall, at t = 0.
/// Returns one line per problem (empty if none), first `max_report` of them.
std::vector<std::string> initial_state_problems(const dem::World& w, double overlap_tol = 1e-3,
                                                std::size_t max_report = 5);
/// Throws ms::Error listing the problems if there are any.
void check_initial_state(const dem::World& w, double overlap_tol = 1e-3);

} // namespace ms::run
