#pragma once
// An axially periodic domain: the world repeats along z with period L, so a
// slice of a long drum stands for its middle without end walls. Positions are
// kept in [z0, z0 + L) (wrapped at every drift); a pair and a move since the
// last list build are measured to the nearest image along z.
//
// Off (L = 0, inv = 0) every image shift is exactly zero: d - 0 * 0 = d bit
// for bit, so the non-periodic arithmetic is unchanged by the code path.
#include <cmath>

#include "common/vec3.hpp"

namespace ms::dem {

struct PeriodicZ {
    double length = 0; // m, 0: not periodic
    double origin = 0; // m, z0
    double inv = 0;    // 1 / length, 0 when off

    static PeriodicZ make(double length_m, double origin_m) {
        PeriodicZ p;
        if (length_m > 0) {
            p.length = length_m;
            p.origin = origin_m;
            p.inv = 1.0 / length_m;
        }
        return p;
    }
    bool on() const { return length > 0; }
    /// The nearest image of a separation's z component.
    double image_dz(double dz) const { return dz - length * std::nearbyint(dz * inv); }
    Vec3 image(Vec3 d) const {
        d.z = image_dz(d.z);
        return d;
    }
    /// z brought into [origin, origin + length).
    double wrap(double z) const {
        if (!on()) return z;
        double w = z - length * std::floor((z - origin) * inv);
        // floor can leave z0 + L itself after rounding: that is z0's image
        if (w >= origin + length) w -= length;
        return w;
    }
};

} // namespace ms::dem
