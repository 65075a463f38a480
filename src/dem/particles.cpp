#include "dem/particles.hpp"

#include <algorithm>

namespace ms::dem {

std::uint32_t Particles::add(const Vec3& x, const Vec3& v, const Vec3& w, double r, double density,
                             MaterialId mat) {
    const double m = density * 4.0 / 3.0 * kPi * r * r * r;
    const auto new_id = static_cast<std::uint32_t>(pos.size());
    pos.push_back(x);
    vel.push_back(v);
    omega.push_back(w);
    force.push_back({});
    torque.push_back({});
    radius.push_back(r);
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    inv_inertia.push_back(1.0 / (0.4 * m * r * r));
    material.push_back(mat);
    id.push_back(new_id);
    return new_id;
}

// The gathered copy goes to a buffer kept per element type and thread, swapped
// with the array: a sort at every list rebuild then allocates nothing (fresh
// 240 kB arrays were mapped and cleared page by page at each one).
template <class T> static void apply(std::vector<T>& a, const std::vector<std::uint32_t>& perm, int team) {
    // bound here, the caller's: inside the region `scratch` would name each thread's own
    static thread_local std::vector<T> scratch;
    std::vector<T>& b = scratch;
    b.resize(a.size());
    const auto n = static_cast<long>(perm.size());
#pragma omp parallel for schedule(static) if (n >= 2000 && team > 1) num_threads(team)
    for (long k = 0; k < n; ++k)
        b[static_cast<std::size_t>(k)] = a[perm[static_cast<std::size_t>(k)]];
    a.swap(b);
}

void Particles::permute(const std::vector<std::uint32_t>& perm, int team) {
    apply(pos, perm, team);
    apply(vel, perm, team);
    apply(omega, perm, team);
    apply(force, perm, team);
    apply(torque, perm, team);
    apply(radius, perm, team);
    apply(mass, perm, team);
    apply(inv_mass, perm, team);
    apply(inv_inertia, perm, team);
    apply(material, perm, team);
    apply(id, perm, team);
}

double Particles::kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i)
        e += 0.5 * mass[i] * norm2(vel[i]) + 0.5 / inv_inertia[i] * norm2(omega[i]);
    return e;
}

double Particles::min_radius() const {
    double r = radius.empty() ? 0 : radius[0];
    for (double v : radius)
        r = std::min(r, v);
    return r;
}

double Particles::max_radius() const {
    double r = 0;
    for (double v : radius)
        r = std::max(r, v);
    return r;
}

} // namespace ms::dem
