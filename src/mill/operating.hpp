#pragma once
// Operating condition of a mill: rotation speed from the critical speed
// (eq. 1) and load from Table 1's mass for the fill level.
#include "mill/charge.hpp"
#include "mill/mill_spec.hpp"

namespace ms::mill {

/// Table 1 load mass for spec.fill_frac by linear interpolation (exact at the
/// table points), times spec.mass_scale. A fill outside the table throws
/// ms::Error unless spec.allow_fill_extrapolation (then the end segment is
/// extended linearly).
double load_mass_kg(const OperatingSpec& spec);

/// Mass of one ball, rho pi d^3 / 6.
double ball_mass_kg(const OperatingSpec& spec);

/// round(load mass x drum_scale / ball mass); throws ms::Error if that is zero.
int ball_count(const OperatingSpec& spec, double drum_scale = 1);

/// The factor on Table 1's masses for this drum: (D / table_diameter_m)^2 x
/// (L / table_length_m), exactly 1 for the table's own drum.
double table_drum_scale(const MillGeometrySpec& geom, const OperatingSpec& spec);

struct OperatingCondition {
    double critical_speed_rad_s = 0; // eq. 1
    double omega_rad_s = 0;          // speed_frac * critical
    double load_mass_kg = 0;   // Table 1 (times mass_scale and the drum's scale), or what the charge asks for
    int ball_count = 0;        // particles of every class
    double ball_radius_m = 0;  // the one ball size; 0 for a charge of several sizes
    double ball_mass_kg = 0;   // likewise
    double loaded_mass_kg = 0; // what is actually loaded (whole particles)
    // The classes (one for the SetupD100 route). Its material is filled in by
    // the mill scene, which knows the case's ball material.
    std::vector<ChargeClass> charge;
};

/// Everything the operating condition fixes before a run. Throws ms::Error on
/// non-positive speed fraction, diameter, density or ball size. With
/// op.charge the load comes from resolve_charge over `internal_volume_m3`
/// (ignored for the Table 1 route).
OperatingCondition resolve_operating(const MillGeometrySpec& geom, const OperatingSpec& op,
                                     double internal_volume_m3 = 0);

/// Smallest particle diameter of the charge (classes with particles).
double smallest_diameter_m(const std::vector<ChargeClass>& classes);

} // namespace ms::mill
