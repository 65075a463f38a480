#pragma once
// The one place where a contact's force is assembled from the evaluators.
// Particle-particle and particle-wall contacts both call resolve_contact, so a
// model is written once and both contact kinds use the same constants.
#include "dem/contact_evaluators.hpp"

namespace ms::dem {

struct ContactResult {
    Vec3 force{};   // N, on particle i
    Vec3 rolling{}; // N m, rolling-resistance torque on particle i
    double dissipated_j = 0;
};

template <class Normal, class Rolling>
inline ContactResult resolve_contact(const PairConstants& p, const ContactState& c, ContactHistory& h) {
    ContactResult r;
    const NormalForce nf = Normal::normal(p, c, h);
    r.dissipated_j = nf.dissipated_j;
    const Vec3 ft = tangential_force(p, c, nf, h, r.dissipated_j);
    r.force = c.n * nf.fn + ft;
    r.rolling = Rolling::torque(p, c, nf, h, r.dissipated_j);
    return r;
}

} // namespace ms::dem
