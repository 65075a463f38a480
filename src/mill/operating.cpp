#include "mill/operating.hpp"

#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/vec3.hpp"
#include "mill/lifter_outline.hpp"

namespace ms::mill {

double critical_speed_rad_s(double diameter_m) {
    if (!(diameter_m > 0))
        throw Error(fmt::format("critical speed: diameter {} m must be positive", diameter_m));
    const double rpm = 42.3 / std::sqrt(diameter_m); // eq. 1, D in m
    return rpm * 2 * kPi / 60;
}

double load_mass_kg(const OperatingSpec& spec) {
    const auto& f = spec.table_fill;
    const auto& m = spec.table_mass_kg;
    if (f.size() < 2 || f.size() != m.size())
        throw Error(
            fmt::format("load table: need >= 2 fill levels with one mass each (got {} fills, {} masses)",
                        f.size(), m.size()));
    for (std::size_t k = 1; k < f.size(); ++k)
        if (!(f[k] > f[k - 1])) throw Error("load table: fill levels must increase strictly");
    const double j = spec.fill_frac;
    if (!(j > 0) || !std::isfinite(j)) throw Error(fmt::format("fill level {} must be positive", j));
    if ((j < f.front() - 1e-12 || j > f.back() + 1e-12) && !spec.allow_fill_extrapolation)
        throw Error(
            fmt::format("fill level {} is outside Table 1 ({} to {}); set allow_fill_extrapolation to "
                        "extrapolate linearly",
                        j, f.front(), f.back()));
    std::size_t k = 1;
    while (k + 1 < f.size() && j > f[k])
        ++k; // segment [k-1, k] holding j (end segments extrapolate)
    const double w = (j - f[k - 1]) / (f[k] - f[k - 1]);
    const double mass = m[k - 1] + w * (m[k] - m[k - 1]);
    if (!(spec.mass_scale > 0)) throw Error(fmt::format("mass_scale {} must be positive", spec.mass_scale));
    return mass * spec.mass_scale;
}

double ball_mass_kg(const OperatingSpec& spec) {
    const double d = spec.ball_diameter_m;
    if (!(d > 0) || !(spec.ball_density_kg_m3 > 0))
        throw Error(fmt::format("ball diameter ({} m) and density ({} kg/m^3) must be positive", d,
                                spec.ball_density_kg_m3));
    return spec.ball_density_kg_m3 * kPi * d * d * d / 6;
}

double table_drum_scale(const MillGeometrySpec& geom, const OperatingSpec& spec) {
    if (!(spec.table_diameter_m > 0) || !(spec.table_length_m > 0))
        throw Error(fmt::format("load table: its drum's diameter ({} m) and length ({} m) must be positive",
                                spec.table_diameter_m, spec.table_length_m));
    // the table's own drum: 1 x 1 x 1, exactly
    const double d = geom.diameter_m / spec.table_diameter_m;
    return d * d * (geom.length_m / spec.table_length_m);
}

int ball_count(const OperatingSpec& spec, double drum_scale) {
    const double n = std::round(load_mass_kg(spec) * drum_scale / ball_mass_kg(spec));
    if (!(n >= 1)) throw Error("the load mass is less than one ball");
    if (n > 1e8) throw Error(fmt::format("{} balls is too many", n));
    return static_cast<int>(n);
}

OperatingCondition resolve_operating(const MillGeometrySpec& geom, const OperatingSpec& op,
                                     double internal_volume_m3) {
    if (!(op.speed_frac > 0) || !std::isfinite(op.speed_frac))
        throw Error(fmt::format("speed fraction {} must be positive", op.speed_frac));
    OperatingCondition c;
    // inside the liner plates, as industrial practice quotes it (SetupD100 has none: D_M)
    c.critical_speed_rad_s = critical_speed_rad_s(2 * liner_radius_m(geom));
    c.omega_rad_s = op.speed_frac * c.critical_speed_rad_s;
    if (!op.charge.empty()) {
        c.charge = resolve_charge(op, internal_volume_m3);
        for (const ChargeClass& k : c.charge) {
            c.load_mass_kg += k.requested_mass_kg;
            c.loaded_mass_kg += k.mass_kg();
            c.ball_count += k.count;
        }
        if (c.charge.size() == 1) {
            c.ball_radius_m = c.charge[0].diameter_m / 2;
            c.ball_mass_kg = c.charge[0].particle_mass_kg();
        }
        return c;
    }
    const double scale = table_drum_scale(geom, op);
    c.load_mass_kg = load_mass_kg(op) * scale;
    c.ball_count = ball_count(op, scale);
    c.ball_radius_m = op.ball_diameter_m / 2;
    c.ball_mass_kg = ball_mass_kg(op);
    c.loaded_mass_kg = c.ball_count * c.ball_mass_kg;
    c.charge = {ChargeClass{"", op.ball_diameter_m, op.ball_density_kg_m3, c.load_mass_kg, c.ball_count, 0}};
    return c;
}

double smallest_diameter_m(const std::vector<ChargeClass>& classes) {
    double d = 0;
    for (const ChargeClass& k : classes)
        if (k.count > 0 && (d == 0 || k.diameter_m < d)) d = k.diameter_m;
    return d;
}

} // namespace ms::mill
