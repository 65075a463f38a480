#pragma once
// Liner wear from the engine's per-triangle contact work (dem::TriangleWear):
// over the analysis window, the shear (friction) work and the impact (normal)
// work on every wall group, gathered into the lifter faces (FF, BF, TF, AL of
// all lifters), the walls and the groups; per unit area as an intensity
// (W/m^2) and, with energy wear coefficients (m^3/J: Archard's k/H for the
// shear work, an impact analogue), as a volume-loss rate and a mean depth
// rate per face.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/world.hpp"

namespace ms::sensors {

struct WearCoefficients {
    double shear_m3_per_j = 0;  // wear volume per joule of friction work (0: not given)
    double impact_m3_per_j = 0; // wear volume per joule of impact work (0: not given)
    bool given() const { return shear_m3_per_j > 0 || impact_m3_per_j > 0; }
};

/// One set of triangles (a group, a face type, a wall) over the window.
struct WearTotal {
    double shear_j = 0, impact_j = 0; // contact work
    double area_m2 = 0;               // surface
    std::size_t triangles = 0;
    void add(const dem::TriangleWear& t, double area) {
        shear_j += t.shear_j;
        impact_j += t.impact_j;
        area_m2 += area;
        ++triangles;
    }
};

/// "FF" for "lifter12_FF", the group name itself otherwise (cover1, cover2, a user group).
std::string face_type_of(const std::string& group_name);

/// summary.json's `wear`: per face type, per wall and per group: shear_j,
/// impact_j, their rates over the window (W), intensities (W/m^2), area;
/// with coefficients, the volume rate (m^3/h) and mean depth rate (mm per
/// 1000 h) of each. window_s > 0.
nlohmann::json wear_summary(const dem::World& w, double window_s, const WearCoefficients& k);

} // namespace ms::sensors
