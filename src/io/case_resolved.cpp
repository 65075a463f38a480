// CaseSpec -> TOML with every value written out. Numbers use the shortest
// representation that reads back to the same double, so parse(resolved) is
// the same spec bit for bit.
#include <string>

#include <fmt/format.h>

#include "io/case_spec.hpp"

namespace ms::io {
namespace {

std::string num(double v) {
    std::string s = fmt::format("{}", v);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0"; // keep it a TOML float
    return s;
}
std::string str(const std::string& s) {
    std::string out = "\"";
    for (char ch : s) {
        const auto u = static_cast<unsigned char>(ch);
        if (ch == '"' || ch == '\\')
            out += '\\', out += ch;
        else if (u < 0x20 || u == 0x7f)
            out += fmt::format("\\u{:04X}", static_cast<unsigned>(u));
        else
            out += ch;
    }
    return out + "\"";
}
std::string vec(const Vec3& v) {
    return fmt::format("[{}, {}, {}]", num(v.x), num(v.y), num(v.z));
}
std::string list(const std::vector<std::string>& parts) {
    std::string s(1, '[');
    for (std::size_t i = 0; i < parts.size(); ++i) {
        if (i) s.append(", ");
        s.append(parts[i]);
    }
    s.push_back(']');
    return s;
}
std::string nums(const std::vector<double>& v) {
    std::vector<std::string> parts;
    for (double x : v)
        parts.push_back(num(x));
    return list(parts);
}
std::string strs(const std::vector<std::string>& v) {
    std::vector<std::string> parts;
    for (const auto& x : v)
        parts.push_back(str(x));
    return list(parts);
}
const char* boolean(bool b) {
    return b ? "true" : "false";
}

struct Out {
    std::string text;
    void line(const std::string& key, const std::string& value) { text += key + " = " + value + "\n"; }
    void header(const std::string& h) { text += "\n" + h + "\n"; }
};

void simulation(Out& o, const SimulationSpec& s, bool is_mill) {
    o.header("[simulation]");
    if (!is_mill) o.line("end_time_s", num(s.end_time_s)); // a mill run ends after its schedule
    o.line("normal_model", str(normal_model_name(s.normal_model)));
    o.line("rolling_model", str(rolling_model_name(s.rolling_model)));
    o.line("dt_s", num(s.dt_s));
    o.line("rayleigh_fraction", num(s.rayleigh_fraction));
    o.line("gravity_m_s2", vec(s.gravity_m_s2));
    o.line("threads", std::to_string(s.threads));
    o.line("skin_fraction", num(s.skin_fraction));
    o.line("expected_impact_speed_m_s", num(s.expected_impact_speed_m_s));
    o.line("sort_every_rebuilds", std::to_string(s.sort_every_rebuilds));
    o.line("linear_stiffness_scale_pa", num(s.linear_stiffness_scale_pa));
    o.line("tangential_stiffness_ratio", num(s.tangential_stiffness_ratio));
    o.line("rolling_damping_ratio", num(s.rolling_damping_ratio));
    o.line("hertz_damping", str(s.hertz_damping_formula ? "formula" : "calibrated"));
    o.line("torque_axis_point_m", vec(s.torque_axis_point_m));
    o.line("torque_axis_dir", vec(s.torque_axis_dir));
}

void mill(Out& o, const MillCaseSpec& m) {
    const auto& g = m.geometry;
    o.header("[mill]");
    o.line("diameter_m", num(g.diameter_m));
    o.line("length_m", num(g.length_m));
    o.line("n_lifters", std::to_string(g.n_lifters));
    o.line("liner_segments", std::to_string(g.liner_segments));
    o.line("first_lifter_back_face_deg", num(g.first_lifter_back_face_deg));
    o.line("user_stl", strs(g.user_stl));
    o.line("ball_material", str(m.ball_material));
    o.line("ring_material", str(m.ring_material));
    o.line("cover_material", str(m.cover_material));
    o.header("[mill.lifter]");
    o.line("height_m", num(g.lifter.height_m));
    o.line("base_width_m", num(g.lifter.base_width_m));
    o.line("front_face_angle_deg", num(g.lifter.front_face_angle_deg));
    const auto& op = m.operating;
    o.header("[operating]");
    o.line("speed_frac", num(op.speed_frac));
    o.line("fill_frac", num(op.fill_frac));
    o.line("table_fill", nums(op.table_fill));
    o.line("table_mass_kg", nums(op.table_mass_kg));
    o.line("ball_diameter_m", num(op.ball_diameter_m));
    o.line("ball_density_kg_m3", num(op.ball_density_kg_m3));
    o.line("mass_scale", num(op.mass_scale));
    o.line("allow_fill_extrapolation", boolean(op.allow_fill_extrapolation));
    o.header("[sensors]");
    o.line("theta0_deg", nums(m.sensors.theta0_deg));
    o.line("all_lifters", boolean(m.sensors.all_lifters));
    o.line("sample_rate_hz", num(m.sensors.sample_rate_hz));
    const auto& s = m.schedule;
    o.header("[schedule]");
    o.line("settle_s", num(s.settle_s));
    o.line("ramp_s", num(s.ramp_s));
    o.line("steady_start_s", num(s.steady_start_s));
    o.line("revolutions", std::to_string(s.revolutions));
    o.line("seed", std::to_string(s.seed));
}

} // namespace

std::string resolved_toml(const CaseSpec& c) {
    Out o;
    o.text = "# Resolved case: every value millsense used, defaults included.\n"
             "# Source: " +
             c.source_path + "\n";
    simulation(o, c.simulation, c.mill.has_value());
    for (const auto& m : c.materials) {
        o.header("[[materials]]");
        o.line("name", str(m.name));
        o.line("density_kg_m3", num(m.density_kg_m3));
        o.line("youngs_modulus_pa", num(m.youngs_modulus_pa));
        o.line("poisson_ratio", num(m.poisson_ratio));
    }
    for (const auto& in : c.interactions) {
        o.header("[[interactions]]");
        o.line("materials", strs({in.material_a, in.material_b}));
        o.line("restitution", num(in.values.restitution));
        o.line("mu_static", num(in.values.mu_static));
        o.line("mu_dynamic", num(in.values.mu_dynamic));
        o.line("mu_rolling", num(in.values.mu_rolling));
    }
    for (const auto& p : c.particles) {
        o.header("[[particles]]");
        o.line("position_m", vec(p.position_m));
        o.line("velocity_m_s", vec(p.velocity_m_s));
        o.line("angular_velocity_rad_s", vec(p.angular_velocity_rad_s));
        o.line("radius_m", num(p.radius_m));
        o.line("material", str(p.material));
    }
    for (const auto& b : c.blocks) {
        o.header("[[blocks]]");
        o.line("material", str(b.material));
        o.line("radius_min_m", num(b.radius_min_m));
        o.line("radius_max_m", num(b.radius_max_m));
        o.line("min_corner_m", vec(b.min_corner_m));
        o.line("max_corner_m", vec(b.max_corner_m));
        const bool lattice = b.arrangement == Arrangement::Lattice;
        o.line("arrangement", str(lattice ? "lattice" : "random"));
        o.line("count", std::to_string(b.count));
        if (lattice) o.line("spacing_m", num(b.spacing_m));
        o.line("velocity_m_s", vec(b.velocity_m_s));
        o.line("seed", std::to_string(b.seed));
    }
    for (const auto& w : c.walls) {
        o.header("[[walls]]");
        o.line("name", str(w.name));
        o.line("type", str(w.type == WallType::Plane ? "plane" : "stl"));
        o.line("material", str(w.material));
        if (w.type == WallType::Plane) {
            o.line("point_m", vec(w.point_m));
            o.line("normal", vec(w.normal));
        } else {
            o.line("file", str(w.file));
            o.line("scale", num(w.scale));
            o.line("group", str(w.group));
        }
        const auto& k = w.rotation;
        o.header("[walls.rotation]");
        o.line("axis_point_m", vec(k.axis_point));
        o.line("axis_dir", vec(k.axis_dir));
        o.line("omega_rad_s", num(k.omega_rad_s));
        o.line("ramp_start_s", num(k.ramp_start_s));
        o.line("ramp_end_s", num(k.ramp_end_s));
    }
    const auto& out = c.output;
    o.header("[output]");
    o.line("particles_csv_interval_s", num(out.particles_csv_interval_s));
    o.line("vtk_interval_s", num(out.vtk_interval_s));
    o.line("groups_csv_interval_s", num(out.groups_csv_interval_s));
    o.line("checkpoint_interval_s", num(out.checkpoint_interval_s));
    o.line("checkpoint_interval_wall_s", num(out.checkpoint_interval_wall_s));
    o.line("vtk_particles", boolean(out.vtk_particles));
    o.line("vtk_meshes", boolean(out.vtk_meshes));
    if (c.mill) mill(o, *c.mill);
    return o.text;
}

} // namespace ms::io
