#pragma once
// Initial positions of a polydisperse charge: class by class, largest first,
// each class on its own loose lattice from the bottom of the drum upwards,
// every site kept only when clear of the liner, the covers and every
// particle already placed. Smaller classes thus fill the voids of the larger
// ones first, then lie on top; the bed settles under gravity.
#include <vector>

#include "common/vec3.hpp"
#include "mill/charge.hpp"
#include "mill/filling.hpp"
#include "mill/mill_spec.hpp"

namespace ms::mill {

struct PlacedParticle {
    Vec3 pos;
    int charge_class = 0; // index into the classes given to fill_charge
};

/// count particles of every class, body frame at t = 0. The gaps and the
/// jitter of `opt` are fractions of the diameter of the particle being
/// placed (the smaller of any pair, since the larger classes go first).
/// Within a lattice row the sites are tried in a seeded random order, so
/// the last row of a class is filled evenly. Deterministic for a seed.
/// Throws ms::Error naming the class (material, diameter, its
/// [[operating.charge]] entry) when it does not fit.
std::vector<PlacedParticle> fill_charge(const MillGeometrySpec& spec, const std::vector<ChargeClass>& classes,
                                        const LinerClearance& liner, unsigned seed,
                                        const FillOptions& opt = {});

} // namespace ms::mill
