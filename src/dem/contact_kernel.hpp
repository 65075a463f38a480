#pragma once
// The one place where a contact's force is assembled from the evaluators.
// Particle-particle contacts (four at a time, Pack lanes) and particle-wall
// contacts (one at a time, double) both call resolve_contact, so a model is
// written once and both contact kinds use the same constants and arithmetic.
#include "dem/contact_evaluators.hpp"

namespace ms::dem {

template <class S> struct ContactResultT {
    V3<S> force;   // N, on particle i
    V3<S> rolling; // N m, rolling-resistance torque on particle i
    S dissipated_j;
};

template <class Normal, class Rolling, class S>
inline ContactResultT<S> resolve_contact(const PairConstantsT<S>& p, const ContactStateT<S>& c,
                                         HistoryT<S>& h) {
    ContactResultT<S> r;
    const NormalForceT<S> nf = Normal::normal(p, c, h);
    r.dissipated_j = nf.dissipated_j;
    const V3<S> ft = tangential_force(p, c, nf, h, r.dissipated_j);
    r.force = c.n * nf.fn + ft;
    r.rolling = Rolling::torque(p, c, nf, h, r.dissipated_j);
    return r;
}

inline V3<double> lanes(const Vec3& v) {
    return {v.x, v.y, v.z};
}
inline Vec3 vec3(const V3<double>& v) {
    return {v.x, v.y, v.z};
}

/// One contact resolved on its stored history (wall contacts, tests).
struct ContactResult {
    Vec3 force{};   // N, on particle i
    Vec3 rolling{}; // N m, rolling-resistance torque on particle i
    double dissipated_j = 0;
};

template <class Normal, class Rolling>
inline ContactResult resolve_contact(const PairConstants& p, const ContactState& c, ContactHistory& stored) {
    HistoryT<double> h{lanes(stored.tangential_spring), lanes(stored.rolling_torque), stored.max_overlap,
                       stored.sliding != 0, stored.unloading != 0};
    const ContactResultT<double> r = resolve_contact<Normal, Rolling, double>(p, c, h);
    stored.tangential_spring = vec3(h.tangential_spring);
    stored.rolling_torque = vec3(h.rolling_torque);
    stored.max_overlap = h.max_overlap;
    stored.sliding = h.sliding ? 1 : 0;
    stored.unloading = h.unloading ? 1 : 0;
    return {vec3(r.force), vec3(r.rolling), r.dissipated_j};
}

} // namespace ms::dem
