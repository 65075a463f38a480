#pragma once
// Particle storage, structure of arrays. Hot data (what the step loop touches
// every step) lives in flat arrays indexed by the current slot; `id` is the
// stable identity that survives the spatial re-sorting done at list rebuilds.
#include <cstdint>
#include <vector>

#include "common/vec3.hpp"
#include "dem/materials.hpp"

namespace ms::dem {

struct Particles {
    // hot: integrated every step
    std::vector<Vec3> pos, vel, omega; // m, m/s, rad/s
    std::vector<Vec3> force, torque;   // N, N m (sum of contacts + body force)
    // per-particle constants
    std::vector<double> radius;      // m
    std::vector<double> mass;        // kg
    std::vector<double> inv_mass;    // 1/kg
    std::vector<double> inv_inertia; // 1/(kg m^2), solid sphere 2/5 m r^2
    std::vector<MaterialId> material;
    std::vector<std::uint32_t> id; // stable identity, 0..n-1 in creation order

    std::size_t size() const { return pos.size(); }

    /// Append a solid sphere; returns its stable id.
    std::uint32_t add(const Vec3& x, const Vec3& v, const Vec3& w, double r, double density, MaterialId mat);

    /// Reorder every per-particle array so that new slot k holds old slot perm[k]
    /// (copied by up to `team` threads).
    void permute(const std::vector<std::uint32_t>& perm, int team = 1);

    double kinetic_energy() const; // translational + rotational, J
    double max_radius() const;
    double min_radius() const;
};

} // namespace ms::dem
