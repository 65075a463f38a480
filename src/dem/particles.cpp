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

template <class T> static void apply(std::vector<T>& a, const std::vector<std::uint32_t>& perm) {
    std::vector<T> b(a.size());
    for (std::size_t k = 0; k < perm.size(); ++k)
        b[k] = a[perm[k]];
    a.swap(b);
}

void Particles::permute(const std::vector<std::uint32_t>& perm) {
    apply(pos, perm);
    apply(vel, perm);
    apply(omega, perm);
    apply(force, perm);
    apply(torque, perm);
    apply(radius, perm);
    apply(mass, perm);
    apply(inv_mass, perm);
    apply(inv_inertia, perm);
    apply(material, perm);
    apply(id, perm);
}

double Particles::kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i)
        e += 0.5 * mass[i] * norm2(vel[i]) + 0.5 / inv_inertia[i] * norm2(omega[i]);
    return e;
}

double Particles::max_radius() const {
    double r = 0;
    for (double v : radius)
        r = std::max(r, v);
    return r;
}

} // namespace ms::dem
