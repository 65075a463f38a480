#include "sensors/wear_meter.hpp"

#include <map>

#include "common/error.hpp"

namespace ms::sensors {
namespace {

nlohmann::json total_json(const WearTotal& t, double window_s, const WearCoefficients& k) {
    nlohmann::json j{{"shear_j", t.shear_j},
                     {"impact_j", t.impact_j},
                     {"shear_w", t.shear_j / window_s},
                     {"impact_w", t.impact_j / window_s},
                     {"area_m2", t.area_m2},
                     {"triangles", t.triangles}};
    if (t.area_m2 > 0) {
        j["shear_w_m2"] = t.shear_j / window_s / t.area_m2;
        j["impact_w_m2"] = t.impact_j / window_s / t.area_m2;
    }
    if (k.given()) {
        const double volume_m3_s = (k.shear_m3_per_j * t.shear_j + k.impact_m3_per_j * t.impact_j) / window_s;
        j["volume_rate_m3_h"] = volume_m3_s * 3600;
        if (t.area_m2 > 0) j["depth_rate_mm_per_1000h"] = volume_m3_s / t.area_m2 * 1e3 * 3.6e6;
    }
    return j;
}

} // namespace

std::string face_type_of(const std::string& name) {
    const auto u = name.rfind('_');
    if (name.rfind("lifter", 0) == 0 && u != std::string::npos) return name.substr(u + 1);
    return name;
}

nlohmann::json wear_summary(const dem::World& w, double window_s, const WearCoefficients& k) {
    if (!(window_s > 0)) throw Error("wear summary: the window has no duration");
    const auto& sums = w.triangle_wear_sums();
    std::map<std::string, WearTotal> by_face, by_group;
    std::map<std::string, WearTotal> by_wall;
    for (std::size_t wi = 0; wi < w.walls.size() && wi < sums.size(); ++wi) {
        const dem::Wall& wall = w.walls[wi];
        if (sums[wi].size() != wall.output_triangles()) continue; // not accumulated
        const std::vector<double> area = wall.output_triangle_areas();
        const std::vector<dem::GroupId> group = wall.output_triangle_groups();
        for (std::size_t t = 0; t < sums[wi].size(); ++t) {
            const std::string& gname = w.groups.at(group[t]).name;
            by_group[gname].add(sums[wi][t], area[t]);
            by_face[face_type_of(gname)].add(sums[wi][t], area[t]);
            by_wall[wall.name].add(sums[wi][t], area[t]);
        }
    }
    nlohmann::json out;
    out["window_s"] = window_s;
    out["definition"] = "shear = sum |F_t . v_t| dt (friction work, Archard), impact = sum |F_n v_n| dt, "
                        "v the contact point relative to the wall surface";
    if (k.given()) {
        out["shear_coefficient_m3_per_j"] = k.shear_m3_per_j;
        out["impact_coefficient_m3_per_j"] = k.impact_m3_per_j;
    }
    for (const auto& [name, t] : by_face)
        out["faces"][name] = total_json(t, window_s, k);
    for (const auto& [name, t] : by_wall)
        out["walls"][name] = total_json(t, window_s, k);
    for (const auto& [name, t] : by_group)
        out["groups"][name] = total_json(t, window_s, k);
    return out;
}

} // namespace ms::sensors
