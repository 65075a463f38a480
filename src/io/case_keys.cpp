// The declaration of every case key (case_keys.hpp), and the code that
// reads, writes and documents the plain ones.
#include "io/case_keys.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"
#include "io/toml_reader.hpp"

namespace ms::io {
namespace {

template <class S, class F> std::function<ValueRef(void*)> at(F f) {
    return [f](void* p) -> ValueRef { return f(*static_cast<S*>(p)); };
}
#define MS_AT(S, member) at<S>([](S& s) { return &s.member; })

template <class S, class F> std::function<std::string(const void*, const CaseSpec&)> text(F f) {
    return [f](const void* p, const CaseSpec& c) -> std::string { return f(*static_cast<const S*>(p), c); };
}

using K = KeyType;
using mill::ChargeComponentSpec;

/// Resolved text of an optional list or share of a charge entry: "" (not
/// written) when the case did not give it.
std::function<std::string(const void*, const CaseSpec&)>
numbers_if_given(std::vector<double> ChargeComponentSpec::*v) {
    return [v](const void* p, const CaseSpec&) -> std::string {
        const auto& c = *static_cast<const ChargeComponentSpec*>(p);
        return (c.*v).empty() ? std::string() : toml_value(const_cast<std::vector<double>*>(&(c.*v)));
    };
}
std::function<std::string(const void*, const CaseSpec&)> number_if_given(double ChargeComponentSpec::*v) {
    return [v](const void* p, const CaseSpec&) -> std::string {
        const auto& c = *static_cast<const ChargeComponentSpec*>(p);
        return c.*v > 0 ? toml_number(c.*v) : std::string();
    };
}
using dem::Kinematics;
using dem::Material;

void append(std::vector<CaseKey>& to, std::vector<CaseKey> more) {
    for (auto& k : more)
        to.push_back(std::move(k));
}

std::string toml_pairs(const std::vector<std::array<double, 2>>& pairs) {
    std::string s = "[";
    for (std::size_t i = 0; i < pairs.size(); ++i)
        s += fmt::format("{}[{}, {}]", i ? ", " : "", toml_number(pairs[i][0]), toml_number(pairs[i][1]));
    return s + "]";
}

/// The keys of one lifter profile in `table`, whose struct S holds it at
/// profile(s). inherited: the default a key takes when absent ("" for the
/// struct's own, SetupD100's). The trapezoid's keys are written only for a
/// trapezoid, so that a resolved polyline lifter reads back without them.
template <class S, class P>
std::vector<CaseKey> lifter_keys(const std::string& table, P profile, const std::string& inherited) {
    const auto trapezoid_only = [profile](auto member) {
        return text<S>([profile, member](const S& s, const CaseSpec&) {
            const mill::LifterProfile& p = profile(const_cast<S&>(s));
            return p.profile_polyline_m.empty() ? toml_number(p.*member) : std::string();
        });
    };
    const auto ref = [profile](auto member) {
        return at<S>([profile, member](S& s) { return &(profile(s).*member); });
    };
    using L = mill::LifterProfile;
    return {
        {.table = table,
         .name = "height_m",
         .type = K::Number,
         .unit = "m",
         .doc = "h, from the liner along the radial through the BF foot; below the liner radius",
         .ref = ref(&L::height_m),
         .range = positive(),
         .default_doc = inherited,
         .write = trapezoid_only(&L::height_m)},
        {.table = table,
         .name = "base_width_m",
         .type = K::Number,
         .unit = "m",
         .doc =
             "w_b0, projected base width (where the FF meets the tangent to the liner at the BF foot); the "
             "top width `base_width_m − height_m (tan α + tan(back_face_angle_deg))` must be positive; 0: "
             "from `top_width_m` (give one of the two; giving only `top_width_m` sets this to 0)",
         .ref = ref(&L::base_width_m),
         .range = non_negative(),
         .default_doc = inherited,
         .write = trapezoid_only(&L::base_width_m)},
        {.table = table,
         .name = "top_width_m",
         .type = K::Number,
         .unit = "m",
         .doc = "w_top, the flat top's width, instead of `base_width_m`; 0: from `base_width_m`",
         .ref = ref(&L::top_width_m),
         .range = non_negative(),
         .default_doc = inherited,
         .write = trapezoid_only(&L::top_width_m)},
        {.table = table,
         .name = "front_face_angle_deg",
         .type = K::Number,
         .unit = "deg",
         .doc = "α, the FF's lean from the radial through the BF foot (0: rectangular lifter)",
         .ref = ref(&L::front_face_angle_deg),
         .range = between(0, true, 80, false),
         .default_doc = inherited,
         .write = trapezoid_only(&L::front_face_angle_deg)},
        {.table = table,
         .name = "back_face_angle_deg",
         .type = K::Number,
         .unit = "deg",
         .doc =
             "the BF's lean back (away from the FF) from that radial, its foot staying at the lifter's angle "
             "(0: radial, as SetupD100's)",
         .ref = ref(&L::back_face_angle_deg),
         .range = between(0, true, 80, false),
         .default_doc = inherited,
         .write = trapezoid_only(&L::back_face_angle_deg)},
        {.table = table,
         .name = "profile_polyline_m",
         .type = K::Pairs,
         .unit = "m",
         .doc = "the lifter's own profile instead of the keys above (which it excludes): [height, offset] "
                "points from the BF foot `[0.0, 0.0]` over the top to the FF foot, height from the tangent "
                "to the liner at the BF foot, offset towards the FF; the FF follows its last segment to the "
                "liner circle (docs/mill-geometry.md, \"General liner profiles\"); [] : the trapezoid",
         .default_doc = inherited.empty() ? "`[]`" : inherited,
         .write = text<S>([profile](const S& s, const CaseSpec&) {
             return toml_pairs(profile(const_cast<S&>(s)).profile_polyline_m);
         })},
        {.table = table,
         .name = "profile_bf_segments",
         .type = K::Integer,
         .unit = "",
         .doc = "the polyline's first segments that form the BF (the segments between BF and FF form the TF)",
         .ref = ref(&L::profile_bf_segments),
         .range = at_least(1),
         .default_doc = inherited},
        {.table = table,
         .name = "profile_ff_segments",
         .type = K::Integer,
         .unit = "",
         .doc = "the polyline's last segments that form the FF",
         .ref = ref(&L::profile_ff_segments),
         .range = at_least(1),
         .default_doc = inherited},
    };
}

std::vector<CaseKey> declare() {
    const std::string req = "required";
    std::vector<CaseKey> keys{
        // ---- [simulation]
        {.table = "simulation",
         .name = "end_time_s",
         .type = K::Number,
         .unit = "s",
         .doc = "simulated time, > 0; a mill case refuses it (its run ends after `[schedule]`: for a short "
                "trial give fewer `schedule.revolutions`)",
         .default_doc = "required (generic scenes)",
         .write = text<SimulationSpec>([](const SimulationSpec& s, const CaseSpec& c) {
             return c.mill ? std::string() : toml_number(s.end_time_s);
         })},
        {.table = "simulation",
         .name = "normal_model",
         .type = K::String,
         .unit = "",
         .doc = "`\"hertz_mindlin\"` or `\"linear_hysteretic\"` (Walton–Braun)",
         .default_doc = "`\"hertz_mindlin\"`",
         .write = text<SimulationSpec>([](const SimulationSpec& s, const CaseSpec&) {
             return toml_string(normal_model_name(s.engine.normal));
         })},
        {.table = "simulation",
         .name = "rolling_model",
         .type = K::String,
         .unit = "",
         .doc = "`\"none\"`, `\"constant_torque\"` (EDEM type A), `\"epsd\"` (Ai et al. 2011, type C)",
         .default_doc = "`\"none\"` (mill: `\"epsd\"`)",
         .write = text<SimulationSpec>([](const SimulationSpec& s, const CaseSpec&) {
             return toml_string(rolling_model_name(s.engine.rolling));
         })},
        {.table = "simulation",
         .name = "dt_s",
         .type = K::Number,
         .unit = "s",
         .doc = "time step; 0 = `rayleigh_fraction` × Rayleigh time of the smallest particle",
         .ref = MS_AT(SimulationSpec, engine.dt_s),
         .range = non_negative()},
        {.table = "simulation",
         .name = "rayleigh_fraction",
         .type = K::Number,
         .unit = "",
         .doc = "fraction of the Rayleigh time taken as the time step",
         .ref = MS_AT(SimulationSpec, engine.rayleigh_fraction),
         .range = between(0, false, 1, true)},
        {.table = "simulation",
         .name = "gravity_m_s2",
         .type = K::Vec3,
         .unit = "m/s²",
         .doc = "",
         .ref = MS_AT(SimulationSpec, engine.gravity)},
        {.table = "simulation",
         .name = "threads",
         .type = K::Integer,
         .unit = "",
         .doc = "OpenMP threads, 0 = all (`--threads` wins)",
         .ref = MS_AT(SimulationSpec, threads),
         .range = non_negative()},
        {.table = "simulation",
         .name = "skin_fraction",
         .type = K::Number,
         .unit = "",
         .doc = "Verlet skin, fraction of the smallest particle radius",
         .ref = MS_AT(SimulationSpec, engine.skin_fraction),
         .range = positive()},
        {.table = "simulation",
         .name = "expected_impact_speed_m_s",
         .type = K::Number,
         .unit = "m/s",
         .doc = "speed for the time-step check against the Hertz contact duration",
         .ref = MS_AT(SimulationSpec, engine.expected_impact_speed_m_s),
         .range = positive()},
        {.table = "simulation",
         .name = "sort_every_rebuilds",
         .type = K::Integer,
         .unit = "",
         .doc = "spatial sort of particles every N list rebuilds (0 = never; a sorted rebuild searches half "
                "the cells)",
         .ref = MS_AT(SimulationSpec, engine.sort_every_rebuilds),
         .range = non_negative()},
        {.table = "simulation",
         .name = "linear_stiffness_scale_pa",
         .type = K::Number,
         .unit = "Pa",
         .doc = "linear model: k = scale × 2R*; 0 = E*",
         .ref = MS_AT(SimulationSpec, engine.linear_stiffness_scale),
         .range = non_negative()},
        {.table = "simulation",
         .name = "tangential_stiffness_ratio",
         .type = K::Number,
         .unit = "",
         .doc = "linear model: k_t / k_n",
         .ref = MS_AT(SimulationSpec, engine.tangential_ratio),
         .range = positive()},
        {.table = "simulation",
         .name = "rolling_damping_ratio",
         .type = K::Number,
         .unit = "",
         .doc = "EPSD rolling damping ratio",
         .ref = MS_AT(SimulationSpec, engine.rolling_damping_ratio),
         .range = non_negative()},
        {.table = "simulation",
         .name = "hertz_damping",
         .type = K::String,
         .unit = "",
         .doc = "`\"calibrated\"` (achieved e exact) or `\"formula\"` (β = ln e / √(ln²e + π²))",
         .default_doc = "`\"calibrated\"`",
         .write = text<SimulationSpec>([](const SimulationSpec& s, const CaseSpec&) {
             return toml_string(s.engine.uniform_hertz_damping_formula ? "formula" : "calibrated");
         })},
        {.table = "simulation",
         .name = "torque_axis_point_m",
         .type = K::Vec3,
         .unit = "m",
         .doc = "wall-group torques are about this axis",
         .ref = MS_AT(SimulationSpec, engine.torque_axis_point)},
        {.table = "simulation",
         .name = "torque_axis_dir",
         .type = K::Vec3,
         .unit = "",
         .doc = "(normalised)",
         .ref = MS_AT(SimulationSpec, engine.torque_axis_dir)},

        // ---- [[materials]]
        {.table = "materials",
         .name = "name",
         .type = K::String,
         .unit = "",
         .doc = "unique; letters, digits, `_`, `-`, `.`, starting with a letter or digit, at most 64 "
                "characters (names become CSV columns and file names)",
         .ref = MS_AT(Material, name),
         .required = true},
        {.table = "materials",
         .name = "density_kg_m3",
         .type = K::Number,
         .unit = "kg/m³",
         .doc = "",
         .ref = MS_AT(Material, density_kg_m3),
         .range = positive(),
         .required = true},
        {.table = "materials",
         .name = "youngs_modulus_pa",
         .type = K::Number,
         .unit = "Pa",
         .doc = "",
         .ref = MS_AT(Material, youngs_modulus_pa),
         .range = positive(),
         .required = true},
        {.table = "materials",
         .name = "poisson_ratio",
         .type = K::Number,
         .unit = "",
         .doc = "",
         .ref = MS_AT(Material, poisson_ratio),
         .range = between(-1, false, 0.5, false)},

        // ---- [[interactions]]
        {.table = "interactions",
         .name = "materials",
         .type = K::Strings,
         .unit = "",
         .doc = "two names, e.g. `[\"steel\", \"technyl\"]` (order does not matter)",
         .default_doc = req,
         .write = text<InteractionSpec>([](const InteractionSpec& in, const CaseSpec&) {
             return fmt::format("[{}, {}]", toml_string(in.material_a), toml_string(in.material_b));
         })},
        {.table = "interactions",
         .name = "restitution",
         .type = K::Number,
         .unit = "",
         .doc = "e",
         .ref = MS_AT(InteractionSpec, values.restitution),
         .range = between(0, false, 1, true),
         .required = true},
        {.table = "interactions",
         .name = "mu_static",
         .type = K::Number,
         .unit = "",
         .doc = "contact sticks while \\|Ft\\| ≤ μs Fn",
         .ref = MS_AT(InteractionSpec, values.mu_static),
         .range = non_negative(),
         .required = true},
        {.table = "interactions",
         .name = "mu_dynamic",
         .type = K::Number,
         .unit = "",
         .doc = "0 ≤ μk ≤ μs; \\|Ft\\| while sliding",
         .default_doc = "= `mu_static`",
         .write = text<InteractionSpec>(
             [](const InteractionSpec& in, const CaseSpec&) { return toml_number(in.values.mu_dynamic); })},
        {.table = "interactions",
         .name = "mu_rolling",
         .type = K::Number,
         .unit = "",
         .doc = "used by `rolling_model` (a warning if set while the model is `\"none\"`)",
         .ref = MS_AT(InteractionSpec, values.mu_rolling),
         .range = non_negative()},

        // ---- [[particles]]
        {.table = "particles",
         .name = "position_m",
         .type = K::Vec3,
         .unit = "m",
         .doc = "",
         .ref = MS_AT(ParticleSpec, position_m),
         .required = true},
        {.table = "particles",
         .name = "velocity_m_s",
         .type = K::Vec3,
         .unit = "m/s",
         .doc = "",
         .ref = MS_AT(ParticleSpec, velocity_m_s)},
        {.table = "particles",
         .name = "angular_velocity_rad_s",
         .type = K::Vec3,
         .unit = "rad/s",
         .doc = "",
         .ref = MS_AT(ParticleSpec, angular_velocity_rad_s)},
        {.table = "particles",
         .name = "radius_m",
         .type = K::Number,
         .unit = "m",
         .doc = "",
         .ref = MS_AT(ParticleSpec, radius_m),
         .range = positive(),
         .required = true},
        {.table = "particles",
         .name = "material",
         .type = K::String,
         .unit = "",
         .doc = "a name from `[[materials]]`",
         .ref = MS_AT(ParticleSpec, material),
         .required = true},

        // ---- [[blocks]]
        {.table = "blocks",
         .name = "material",
         .type = K::String,
         .unit = "",
         .doc = "a name from `[[materials]]`",
         .ref = MS_AT(BlockSpec, material),
         .required = true},
        {.table = "blocks",
         .name = "radius_m",
         .type = K::Number,
         .unit = "m",
         .doc = "monodisperse; or give both `radius_min_m` and `radius_max_m`",
         .default_doc = "",
         .write = text<BlockSpec>([](const BlockSpec&, const CaseSpec&) { return std::string(); })},
        {.table = "blocks",
         .name = "radius_min_m",
         .type = K::Number,
         .unit = "m",
         .doc = "polydisperse: radii uniform in [min, max], 0 < min ≤ max",
         .default_doc = "",
         .write = text<BlockSpec>(
             [](const BlockSpec& b, const CaseSpec&) { return toml_number(b.radius_min_m); })},
        {.table = "blocks",
         .name = "radius_max_m",
         .type = K::Number,
         .unit = "m",
         .doc = "",
         .default_doc = "",
         .write = text<BlockSpec>(
             [](const BlockSpec& b, const CaseSpec&) { return toml_number(b.radius_max_m); })},
        {.table = "blocks",
         .name = "min_corner_m",
         .type = K::Vec3,
         .unit = "m",
         .doc = "the box, at least one diameter wide on each axis",
         .ref = MS_AT(BlockSpec, min_corner_m),
         .required = true},
        {.table = "blocks",
         .name = "max_corner_m",
         .type = K::Vec3,
         .unit = "m",
         .doc = "",
         .ref = MS_AT(BlockSpec, max_corner_m),
         .required = true},
        {.table = "blocks",
         .name = "arrangement",
         .type = K::String,
         .unit = "",
         .doc = "`\"lattice\"` (simple cubic) or `\"random\"` (random sequential addition)",
         .default_doc = "`\"lattice\"`",
         .write = text<BlockSpec>([](const BlockSpec& b, const CaseSpec&) {
             return toml_string(b.arrangement == Arrangement::Lattice ? "lattice" : "random");
         })},
        {.table = "blocks",
         .name = "count",
         .type = K::Integer,
         .unit = "",
         .doc = "number of spheres; an error if they do not fit",
         .default_doc = "lattice: 0 = every site; random: required",
         .write =
             text<BlockSpec>([](const BlockSpec& b, const CaseSpec&) { return std::to_string(b.count); })},
        {.table = "blocks",
         .name = "spacing_m",
         .type = K::Number,
         .unit = "m",
         .doc = "lattice only, ≥ 2 × radius_max_m",
         .default_doc = "2.02 × radius_max_m",
         .write = text<BlockSpec>([](const BlockSpec& b, const CaseSpec&) {
             return b.arrangement == Arrangement::Lattice ? toml_number(b.spacing_m) : std::string();
         })},
        {.table = "blocks",
         .name = "velocity_m_s",
         .type = K::Vec3,
         .unit = "m/s",
         .doc = "initial velocity of every sphere",
         .ref = MS_AT(BlockSpec, velocity_m_s)},
        {.table = "blocks",
         .name = "seed",
         .type = K::Integer,
         .unit = "",
         .doc = "radii and random positions",
         .ref = MS_AT(BlockSpec, seed)},

        // ---- [[walls]]
        {.table = "walls",
         .name = "name",
         .type = K::String,
         .unit = "",
         .doc = "unique; the characters of a material name",
         .ref = MS_AT(WallSpec, name),
         .required = true},
        {.table = "walls",
         .name = "type",
         .type = K::String,
         .unit = "",
         .doc = "`\"plane\"` or `\"stl\"`",
         .default_doc = req,
         .write = text<WallSpec>([](const WallSpec& w, const CaseSpec&) {
             return toml_string(w.type == WallType::Plane ? "plane" : "stl");
         })},
        {.table = "walls",
         .name = "material",
         .type = K::String,
         .unit = "",
         .doc = "a name from `[[materials]]`",
         .ref = MS_AT(WallSpec, material),
         .required = true},
        {.table = "walls",
         .name = "point_m",
         .type = K::Vec3,
         .unit = "m",
         .doc = "a point on the plane",
         .default_doc = "plane: required",
         .write = text<WallSpec>([](const WallSpec& w, const CaseSpec&) {
             return w.type == WallType::Plane ? toml_value(const_cast<Vec3*>(&w.point_m)) : std::string();
         })},
        {.table = "walls",
         .name = "normal",
         .type = K::Vec3,
         .unit = "",
         .doc = "points to the particle side (normalised)",
         .default_doc = "plane: required",
         .write = text<WallSpec>([](const WallSpec& w, const CaseSpec&) {
             return w.type == WallType::Plane ? toml_value(const_cast<Vec3*>(&w.normal)) : std::string();
         })},
        {.table = "walls",
         .name = "file",
         .type = K::String,
         .unit = "",
         .doc = "binary or ASCII STL, relative to the case file",
         .default_doc = "stl: required",
         .write = text<WallSpec>([](const WallSpec& w, const CaseSpec&) {
             return w.type == WallType::Stl ? toml_string(w.file) : std::string();
         })},
        {.table = "walls",
         .name = "scale",
         .type = K::Number,
         .unit = "",
         .doc = "stl: multiplies the file's coordinates (0.001 for mm)",
         .default_doc = "1.0",
         .write = text<WallSpec>([](const WallSpec& w, const CaseSpec&) {
             return w.type == WallType::Stl ? toml_number(w.scale) : std::string();
         })},
        {.table = "walls",
         .name = "group",
         .type = K::String,
         .unit = "",
         .doc = "stl: wall group name (the characters of a material name)",
         .default_doc = "= `name`",
         .write = text<WallSpec>([](const WallSpec& w, const CaseSpec&) {
             return w.type == WallType::Stl ? toml_string(w.group) : std::string();
         })},

        // ---- [walls.rotation]
        {.table = "walls.rotation",
         .name = "axis_point_m",
         .type = K::Vec3,
         .unit = "m",
         .doc = "",
         .ref = MS_AT(Kinematics, axis_point)},
        {.table = "walls.rotation",
         .name = "axis_dir",
         .type = K::Vec3,
         .unit = "",
         .doc = "normalised; positive ω turns counter-clockwise about it",
         .ref = MS_AT(Kinematics, axis_dir)},
        {.table = "walls.rotation",
         .name = "omega_rad_s",
         .type = K::Number,
         .unit = "rad/s",
         .doc = "final angular speed",
         .ref = MS_AT(Kinematics, omega_rad_s),
         .required = true},
        {.table = "walls.rotation",
         .name = "ramp_start_s",
         .type = K::Number,
         .unit = "s",
         .doc = "ω = 0 before",
         .ref = MS_AT(Kinematics, ramp_start_s),
         .range = non_negative()},
        {.table = "walls.rotation",
         .name = "ramp_end_s",
         .type = K::Number,
         .unit = "s",
         .doc = "ω rises linearly to `omega_rad_s` (equal: a step)",
         .default_doc = "= `ramp_start_s`",
         .write = text<Kinematics>(
             [](const Kinematics& k, const CaseSpec&) { return toml_number(k.ramp_end_s); })},

        // ---- [output]
        {.table = "output",
         .name = "particles_csv_interval_s",
         .type = K::Number,
         .unit = "s",
         .doc = "`particles/particles_NNNNNN.csv`, one row per particle in id order: "
                "`id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,fx_N,fy_N,fz_N,radius_m,"
                "material`",
         .ref = MS_AT(OutputSpec, particles_csv_interval_s),
         .range = non_negative()},
        {.table = "output",
         .name = "vtk_interval_s",
         .type = K::Number,
         .unit = "s",
         .doc =
             "`vtk/particles_NNNNNN.vtp` (+ `vtk/particles.pvd`) and, with mesh walls, `vtk/mesh_NNNNNN.vtp` "
             "(+ `vtk/mesh.pvd`)",
         .ref = MS_AT(OutputSpec, vtk_interval_s),
         .range = non_negative()},
        {.table = "output",
         .name = "groups_csv_interval_s",
         .type = K::Number,
         .unit = "s",
         .doc =
             "`groups.csv`: `t_s`, then per group `G_fx_N, G_fy_N, G_fz_N, G_torque_axis_Nm` — the force "
             "exerted by the particles on the wall (world frame) and its torque about the torque axis, each "
             "row the mean over the steps since the previous row",
         .ref = MS_AT(OutputSpec, groups_csv_interval_s),
         .range = non_negative()},
        {.table = "output",
         .name = "checkpoint_interval_s",
         .type = K::Number,
         .unit = "s",
         .doc = "`checkpoint.bin` (exact state of the run) for `--resume`, by simulated time",
         .ref = MS_AT(OutputSpec, checkpoint_interval_s),
         .range = non_negative()},
        {.table = "output",
         .name = "checkpoint_interval_wall_s",
         .type = K::Number,
         .unit = "s",
         .doc =
             "the same by wall-clock time (on by default: a killed run loses at most 5 minutes; 0 turns it "
             "off)",
         .ref = MS_AT(OutputSpec, checkpoint_interval_wall_s),
         .range = non_negative()},
        {.table = "output",
         .name = "vtk_window_frames_per_revolution",
         .type = K::Integer,
         .unit = "",
         .doc =
             "mill runs: VTK frames (balls and the turned drum) per revolution over the first revolution of "
             "the analysis window, so that one revolution plays smoothly; 0: none (frames elsewhere every "
             "`vtk_interval_s`)",
         .ref = MS_AT(OutputSpec, vtk_window_frames_per_revolution),
         .range = non_negative()},
        {.table = "output",
         .name = "vtk_particles",
         .type = K::Boolean,
         .unit = "",
         .doc = "particle .vtp files",
         .ref = MS_AT(OutputSpec, vtk_particles)},
        {.table = "output",
         .name = "vtk_meshes",
         .type = K::Boolean,
         .unit = "",
         .doc = "mesh .vtp files (a mill run: the drum, ring and covers' discs, turned to the mill angle of "
                "each frame, `vtk/drum_NNNNNN.vtp` + `vtk/drum.pvd`, and the window's mean force per "
                "triangle, `vtk/<wall>_force_avg.vtp`)",
         .ref = MS_AT(OutputSpec, vtk_meshes)},

        // ---- [mill]
        {.table = "mill",
         .name = "diameter_m",
         .type = K::Number,
         .unit = "m",
         .doc = "D_M, inside diameter of the shell; the liner (the lifters' base, the AL) lies at D_M − 2 "
                "`mill.lifter.plate_thickness_m`, which eq. 1's critical speed uses (without plates, as "
                "SetupD100, the two are one)",
         .ref = MS_AT(MillCaseSpec, geometry.diameter_m),
         .range = positive()},
        {.table = "mill",
         .name = "length_m",
         .type = K::Number,
         .unit = "m",
         .doc = "inner length between covers",
         .ref = MS_AT(MillCaseSpec, geometry.length_m),
         .range = positive()},
        {.table = "mill",
         .name = "n_lifters",
         .type = K::Integer,
         .unit = "",
         .doc = "rows of lifters (the face angles of eqs. 8–11 use the pitch between them); with "
                "`[[mill.lifter_rows]]` lifter i has row i mod count's profile",
         .ref = MS_AT(MillCaseSpec, geometry.n_lifters),
         .range = at_least(2)},
        {.table = "mill",
         .name = "liner_segments",
         .type = K::Integer,
         .unit = "",
         .doc = "facets per liner span between lifters; 0: automatic (facets of at most 1.5°)",
         .ref = MS_AT(MillCaseSpec, geometry.liner_segments),
         .range = non_negative()},
        {.table = "mill",
         .name = "periodic",
         .type = K::Boolean,
         .unit = "",
         .doc = "true: the drum is an axial slice of length_m repeated along the axis, without covers "
                "(the middle of a long mill: no end-wall effects; P_DEM,Covers is 0, compare powers per "
                "metre, summary.json p_dem_mill_w_per_m)",
         .ref = MS_AT(MillCaseSpec, geometry.periodic)},
        {.table = "mill",
         .name = "first_lifter_back_face_deg",
         .type = K::Number,
         .unit = "deg",
         .doc = "angle of lifter 0 at t = 0: that of its BF foot on the liner (lifter i at this + i "
                "360°/n_lifters)",
         .ref = MS_AT(MillCaseSpec, geometry.first_lifter_back_face_deg)},
        {.table = "mill",
         .name = "user_stl",
         .type = K::Strings,
         .unit = "",
         .doc =
             "one STL per group, group = file stem, relative to the case file; lifter sheets named "
             "`lifter{i}_BF/TF/FF/AL`; `millsense simulate CASE.toml --export-geometry DIR` writes the "
             "case's "
             "own drum in these files, to start from. The balls are filled clear of these triangles and the "
             "sensors start at their back faces; `[mill.lifter]` should still describe the lifter, since the "
             "analysis takes the face angles (eqs. 8–11) and lever arms from it",
         .write = text<MillCaseSpec>([](const MillCaseSpec& m, const CaseSpec&) {
             return toml_value(const_cast<std::vector<std::string>*>(&m.geometry.user_stl));
         })},
        {.table = "mill",
         .name = "ball_material",
         .type = K::String,
         .unit = "",
         .doc = "a name from `[[materials]]`; not with `[[operating.charge]]` (each entry names its own)",
         .default_doc = "`\"steel\"`",
         .write = text<MillCaseSpec>([](const MillCaseSpec& m, const CaseSpec&) {
             return m.operating.charge.empty() ? toml_string(m.ball_material) : std::string();
         })},
        {.table = "mill",
         .name = "ring_material",
         .type = K::String,
         .unit = "",
         .doc = "a name from `[[materials]]`",
         .default_doc = "`\"technyl\"`",
         .write = text<MillCaseSpec>(
             [](const MillCaseSpec& m, const CaseSpec&) { return toml_string(m.ring_material); })},
        {.table = "mill",
         .name = "cover_material",
         .type = K::String,
         .unit = "",
         .doc = "a name from `[[materials]]`",
         .default_doc = "`\"acrylic\"`",
         .write = text<MillCaseSpec>(
             [](const MillCaseSpec& m, const CaseSpec&) { return toml_string(m.cover_material); })},

        // ---- [operating]
        {.table = "operating",
         .name = "speed_frac",
         .type = K::Number,
         .unit = "",
         .doc = "fraction of critical speed (eq. 1); above 1 only with `allow_supercritical`",
         .ref = MS_AT(MillCaseSpec, operating.speed_frac),
         .range = positive()},
        {.table = "operating",
         .name = "fill_frac",
         .type = K::Number,
         .unit = "",
         .doc = "J_c, within the load-mass table; with `[[operating.charge]]` the bulk volume of the "
                "charge as a fraction of the drum's internal volume (any value in (0, 1))",
         .ref = MS_AT(MillCaseSpec, operating.fill_frac),
         .range = between(0, false, 1, false)},
        {.table = "operating",
         .name = "internal_volume_m3",
         .type = K::Number,
         .unit = "m³",
         .doc = "removed (it had no effect; refused with a message unless it is the old default 0.0396): the "
                "load mass comes from the table below, which refers to the paper's 0.0396 m³",
         .default_doc = "—",
         .removed = true},
        {.table = "operating",
         .name = "table_fill",
         .type = K::Numbers,
         .unit = "",
         .doc = "fill levels of the load-mass table (Table 1), increasing, at least 2; not with "
                "`[[operating.charge]]`",
         .ref = MS_AT(MillCaseSpec, operating.table_fill),
         .write = text<MillCaseSpec>([](const MillCaseSpec& m, const CaseSpec&) {
             return m.operating.charge.empty()
                        ? toml_value(const_cast<decltype(m.operating.table_fill)*>(&m.operating.table_fill))
                        : std::string();
         })},
        {.table = "operating",
         .name = "table_mass_kg",
         .type = K::Numbers,
         .unit = "kg",
         .doc = "load mass at each fill level, > 0",
         .ref = MS_AT(MillCaseSpec, operating.table_mass_kg),
         .write = text<MillCaseSpec>([](const MillCaseSpec& m, const CaseSpec&) {
             return m.operating.charge.empty() ? toml_value(const_cast<decltype(m.operating.table_mass_kg)*>(
                                                     &m.operating.table_mass_kg))
                                               : std::string();
         })},
        {.table = "operating",
         .name = "table_diameter_m",
         .type = K::Number,
         .unit = "m",
         .doc = "shell diameter of the drum the table's masses are for; another `mill.diameter_m` "
                "scales them by D²",
         .ref = MS_AT(MillCaseSpec, operating.table_diameter_m),
         .range = positive(),
         .write = text<MillCaseSpec>([](const MillCaseSpec& m, const CaseSpec&) {
             return m.operating.charge.empty() ? toml_number(m.operating.table_diameter_m) : std::string();
         })},
        {.table = "operating",
         .name = "table_length_m",
         .type = K::Number,
         .unit = "m",
         .doc = "length of the drum the table's masses are for; another `mill.length_m` scales them by L",
         .ref = MS_AT(MillCaseSpec, operating.table_length_m),
         .range = positive(),
         .write = text<MillCaseSpec>([](const MillCaseSpec& m, const CaseSpec&) {
             return m.operating.charge.empty() ? toml_number(m.operating.table_length_m) : std::string();
         })},
        {.table = "operating",
         .name = "ball_diameter_m",
         .type = K::Number,
         .unit = "m",
         .doc = "the one ball size of the Table 1 route; not with `[[operating.charge]]`",
         .ref = MS_AT(MillCaseSpec, operating.ball_diameter_m),
         .range = positive(),
         .write = text<MillCaseSpec>([](const MillCaseSpec& m, const CaseSpec&) {
             return m.operating.charge.empty() ? toml_number(m.operating.ball_diameter_m) : std::string();
         })},
        {.table = "operating",
         .name = "ball_density_kg_m3",
         .type = K::Number,
         .unit = "kg/m³",
         .doc = "must agree with the ball material's density",
         .default_doc = "the ball material's density",
         .write = text<MillCaseSpec>([](const MillCaseSpec& m, const CaseSpec&) {
             return m.operating.charge.empty() ? toml_number(m.operating.ball_density_kg_m3) : std::string();
         })},
        {.table = "operating",
         .name = "mass_scale",
         .type = K::Number,
         .unit = "",
         .doc = "reduced cases: fraction of the Table 1 mass (or of the charge's) to load",
         .ref = MS_AT(MillCaseSpec, operating.mass_scale),
         .range = between(0, false, 1, true)},
        {.table = "operating",
         .name = "allow_fill_extrapolation",
         .type = K::Boolean,
         .unit = "",
         .doc = "a fill outside the table is an error; true: the end segment is extended linearly",
         .ref = MS_AT(MillCaseSpec, operating.allow_fill_extrapolation)},
        {.table = "operating",
         .name = "allow_supercritical",
         .type = K::Boolean,
         .unit = "",
         .doc = "a speed_frac above 1 (the charge centrifuges) is an error; true: it runs, with a warning",
         .ref = MS_AT(MillCaseSpec, operating.allow_supercritical)},
        {.table = "operating",
         .name = "bulk_porosity",
         .type = K::Number,
         .unit = "",
         .doc = "with `[[operating.charge]]` (else it must keep its default): void fraction of the charge's "
                "bulk; solid volume = fill × "
                "internal volume × (1 − porosity) (docs/charge.md)",
         .ref = MS_AT(MillCaseSpec, operating.bulk_porosity),
         .range = between(0, true, 1, false)},
        {.table = "operating",
         .name = "charge_mass_kg",
         .type = K::Number,
         .unit = "kg",
         .doc = "with `[[operating.charge]]` (else it must keep its default): total load mass instead of "
                "the one `fill_frac` gives; 0: from `fill_frac`",
         .ref = MS_AT(MillCaseSpec, operating.charge_mass_kg),
         .range = non_negative()},

        // ---- [[operating.charge]]
        {.table = "operating.charge",
         .name = "material",
         .type = K::String,
         .unit = "",
         .doc = "a name from `[[materials]]` (its density gives the particles' mass)",
         .ref = MS_AT(ChargeComponentSpec, material),
         .required = true},
        {.table = "operating.charge",
         .name = "diameters_m",
         .type = K::Numbers,
         .unit = "m",
         .doc = "size classes, each of equal spheres, distinct, > 0; one diameter alone needs no fractions",
         .ref = MS_AT(ChargeComponentSpec, diameters_m),
         .write = numbers_if_given(&ChargeComponentSpec::diameters_m)},
        {.table = "operating.charge",
         .name = "mass_fractions",
         .type = K::Numbers,
         .unit = "",
         .doc = "the classes' shares of the component's mass, one per diameter, adding up to 1 (±0.001, "
                "normalised)",
         .ref = MS_AT(ChargeComponentSpec, mass_fractions),
         .write = numbers_if_given(&ChargeComponentSpec::mass_fractions)},
        {.table = "operating.charge",
         .name = "number_fractions",
         .type = K::Numbers,
         .unit = "",
         .doc = "instead of `mass_fractions`: the classes' shares of the particle count",
         .ref = MS_AT(ChargeComponentSpec, number_fractions),
         .write = numbers_if_given(&ChargeComponentSpec::number_fractions)},
        {.table = "operating.charge",
         .name = "sizes_m",
         .type = K::Numbers,
         .unit = "m",
         .doc = "instead of `diameters_m`: a size distribution table, sizes increasing; each interval with "
                "mass becomes a class at the geometric mean of its bounds",
         .ref = MS_AT(ChargeComponentSpec, sizes_m),
         .write = numbers_if_given(&ChargeComponentSpec::sizes_m)},
        {.table = "operating.charge",
         .name = "passing_fractions",
         .type = K::Numbers,
         .unit = "",
         .doc = "cumulative mass fraction passing each of `sizes_m`: non-decreasing, 0 first, 1 last",
         .ref = MS_AT(ChargeComponentSpec, passing_fractions),
         .write = numbers_if_given(&ChargeComponentSpec::passing_fractions)},
        {.table = "operating.charge",
         .name = "volume_fraction_of_mill",
         .type = K::Number,
         .unit = "",
         .doc = "the component's bulk volume as a fraction of the internal volume (e.g. balls 0.12)",
         .ref = MS_AT(ChargeComponentSpec, volume_fraction_of_mill),
         .range = between(0, false, 1, false),
         .default_doc = "—",
         .write = number_if_given(&ChargeComponentSpec::volume_fraction_of_mill)},
        {.table = "operating.charge",
         .name = "mass_fraction",
         .type = K::Number,
         .unit = "",
         .doc = "instead: the component's share of the total load mass. One entry may give neither share: "
                "it takes the rest of the load",
         .ref = MS_AT(ChargeComponentSpec, mass_fraction),
         .range = between(0, false, 1, true),
         .default_doc = "—",
         .write = number_if_given(&ChargeComponentSpec::mass_fraction)},

        // ---- [sensors]
        {.table = "sensors",
         .name = "theta0_deg",
         .type = K::Numbers,
         .unit = "deg",
         .doc = "angles of the recorded lifters at t = 0, those of their BF feet (each within 0.5° of a "
                "lifter's)",
         .ref = MS_AT(MillCaseSpec, sensors.theta0_deg)},
        {.table = "sensors",
         .name = "all_lifters",
         .type = K::Boolean,
         .unit = "",
         .doc = "record every lifter",
         .ref = MS_AT(MillCaseSpec, sensors.all_lifters)},
        {.table = "sensors",
         .name = "sample_rate_hz",
         .type = K::Number,
         .unit = "Hz",
         .doc = "each sample is the mean force over its interval",
         .ref = MS_AT(MillCaseSpec, sensors.sample_rate_hz),
         .range = positive()},

        // ---- [schedule]
        {.table = "schedule",
         .name = "settle_s",
         .type = K::Number,
         .unit = "s",
         .doc = "settling under gravity before the drive starts",
         .ref = MS_AT(MillCaseSpec, schedule.settle_s),
         .range = non_negative()},
        {.table = "schedule",
         .name = "ramp_s",
         .type = K::Number,
         .unit = "s",
         .doc = "linear ramp to full speed",
         .ref = MS_AT(MillCaseSpec, schedule.ramp_s),
         .range = non_negative()},
        {.table = "schedule",
         .name = "steady_start_s",
         .type = K::Number,
         .unit = "s",
         .doc = "0: detect the steady state; else the start of the analysis window after the ramp",
         .ref = MS_AT(MillCaseSpec, schedule.steady_start_s),
         .range = non_negative()},
        {.table = "schedule",
         .name = "revolutions",
         .type = K::Integer,
         .unit = "",
         .doc = "whole revolutions in the analysis window (a fixed window: window_rel_stderr = 0)",
         .ref = MS_AT(MillCaseSpec, schedule.revolutions),
         .range = positive()},
        {.table = "schedule",
         .name = "window_rel_stderr",
         .type = K::Number,
         .unit = "",
         .doc = "> 0: the window grows by whole revolutions until the batch-means standard errors of "
                "P_DEM,Ring and P_DEM,Mill (one batch per revolution) are at most this fraction of their "
                "means, within min_revolutions..max_revolutions (summary.json: window_revolutions, "
                "p_dem_ring_stderr_w, p_dem_mill_stderr_w, window_target_met); 0: `revolutions`",
         .ref = MS_AT(MillCaseSpec, schedule.window_rel_stderr),
         .range = non_negative()},
        {.table = "schedule",
         .name = "min_revolutions",
         .type = K::Integer,
         .unit = "",
         .doc = "sized window: at least this many revolutions (the batch error needs a few batches)",
         .ref = MS_AT(MillCaseSpec, schedule.min_revolutions),
         .range = positive()},
        {.table = "schedule",
         .name = "max_revolutions",
         .type = K::Integer,
         .unit = "",
         .doc = "sized window: at most this many revolutions (then window_target_met = false, a warning)",
         .ref = MS_AT(MillCaseSpec, schedule.max_revolutions),
         .range = positive()},
        {.table = "schedule",
         .name = "seed",
         .type = K::Integer,
         .unit = "",
         .doc = "filling RNG",
         .ref = MS_AT(MillCaseSpec, schedule.seed)},
        // ---- [wear]
        {.table = "wear",
         .name = "shear_coefficient_m3_per_j",
         .type = K::Number,
         .unit = "m^3/J",
         .doc = "liner wear volume per joule of friction work (Archard's k / H); 0: report the work only",
         .ref = MS_AT(MillCaseSpec, wear.shear_coefficient_m3_per_j),
         .range = non_negative()},
        {.table = "wear",
         .name = "impact_coefficient_m3_per_j",
         .type = K::Number,
         .unit = "m^3/J",
         .doc = "liner wear volume per joule of impact (normal) work; 0: report the work only",
         .ref = MS_AT(MillCaseSpec, wear.impact_coefficient_m3_per_j),
         .range = non_negative()},
    };
    // [mill.lifter] and each [[mill.lifter_rows]] entry: one lifter profile
    append(keys, lifter_keys<MillCaseSpec>(
                     "mill.lifter", [](MillCaseSpec & m) -> auto& { return m.geometry.lifter; }, ""));
    keys.push_back({.table = "mill.lifter",
                    .name = "plate_thickness_m",
                    .type = K::Number,
                    .unit = "m",
                    .doc =
                        "liner plates on the shell between the lifters: the liner (the AL) is the circle of "
                        "diameter `diameter_m − 2 plate_thickness_m`, the lifters stand on it; every row",
                    .ref = MS_AT(MillCaseSpec, geometry.plate_thickness_m),
                    .range = non_negative()});
    append(keys,
           lifter_keys<mill::LifterProfile>(
               "mill.lifter_rows", [](mill::LifterProfile & p) -> auto& { return p; }, "[mill.lifter]'s"));
    return keys;
}
#undef MS_AT

} // namespace

// ---- Ranges -------------------------------------------------------------------

bool Range::contains(double v) const {
    const bool above = lo_closed ? v >= lo : v > lo;
    const bool below = hi_closed ? v <= hi : v < hi;
    return above && below; // NaN is in no range
}

std::string Range::text() const {
    if (std::isinf(hi)) return fmt::format("{} {}", lo_closed ? ">=" : ">", lo);
    return fmt::format("in {}{}, {}{}", lo_closed ? "[" : "(", lo, hi, hi_closed ? "]" : ")");
}

Range positive() {
    return {.lo = 0, .lo_closed = false};
}
Range non_negative() {
    return {.lo = 0};
}
Range at_least(double lo) {
    return {.lo = lo};
}
Range between(double lo, bool lo_closed, double hi, bool hi_closed) {
    return {.lo = lo, .hi = hi, .lo_closed = lo_closed, .hi_closed = hi_closed};
}

const char* key_type_name(KeyType t) {
    switch (t) {
    case KeyType::Number:
        return "number";
    case KeyType::Integer:
        return "integer";
    case KeyType::Boolean:
        return "boolean";
    case KeyType::String:
        return "string";
    case KeyType::Vec3:
        return "[x, y, z]";
    case KeyType::Numbers:
        return "array of numbers";
    case KeyType::Strings:
        return "array of strings";
    case KeyType::Pairs:
        return "array of [a, b]";
    }
    return "?";
}

// ---- The tables --------------------------------------------------------------

const std::vector<CaseTable>& case_tables() {
    static const std::vector<CaseTable> tables{
        {"simulation", false, false, "the engine"},
        {"materials", true, false, "one entry per material"},
        {"interactions", true, false, "one entry per pair of materials that can touch"},
        {"particles", true, false, "explicit spheres"},
        {"blocks", true, false, "a box filled with spheres"},
        {"walls", true, false, "rigid walls: planes and STL meshes"},
        {"walls.rotation", false, false, "the motion of the [[walls]] entry before it"},
        {"output", false, false, "what a run writes"},
        {"mill", false, true, "the parametric drum (its presence makes the case a mill case)"},
        {"mill.lifter", false, true, "the lifter profile and the liner plates"},
        {"mill.lifter_rows", true, true,
         "rows of different lifters (high-low): lifter i is entry i mod count"},
        {"operating", false, true, "the operating condition"},
        {"operating.charge", true, true,
         "a polydisperse charge, one entry per component (replaces the ball size and Table 1; "
         "docs/charge.md)"},
        {"sensors", false, true, "the virtual sensors"},
        {"schedule", false, true, "the phases of a mill run"},
        {"wear", false, true, "liner wear coefficients (summary.json `wear`)"},
    };
    return tables;
}

const std::vector<CaseKey>& case_keys() {
    static const std::vector<CaseKey> keys = declare();
    return keys;
}

std::vector<const CaseKey*> keys_of(const std::string& table) {
    std::vector<const CaseKey*> out;
    for (const auto& k : case_keys())
        if (k.table == table) out.push_back(&k);
    return out;
}

namespace {

/// A default-constructed struct of the table: the defaults the docs show.
const void* default_object(const std::string& table) {
    static const SimulationSpec sim;
    static const Material mat;
    static const InteractionSpec inter;
    static const ParticleSpec part;
    static const BlockSpec block;
    static const WallSpec wall;
    static const Kinematics rot;
    static const OutputSpec out;
    static const MillCaseSpec mill;
    static const mill::LifterProfile lifter;
    static const ChargeComponentSpec charge;
    if (table == "operating.charge") return &charge;
    if (table == "simulation") return &sim;
    if (table == "materials") return &mat;
    if (table == "interactions") return &inter;
    if (table == "particles") return &part;
    if (table == "blocks") return &block;
    if (table == "walls") return &wall;
    if (table == "walls.rotation") return &rot;
    if (table == "output") return &out;
    if (table == "mill.lifter_rows") return &lifter;
    return &mill;
}

ValueRef ref_of(const CaseKey& k, const void* object) {
    return k.ref(const_cast<void*>(object)); // read only here: the writers take the values, never store
}

} // namespace

// ---- Reading --------------------------------------------------------------------

void read_plain_keys(const TomlReader& r, const std::string& table, void* object) {
    for (const CaseKey* k : keys_of(table)) {
        if (!k->ref) continue;
        const std::string& key = k->name;
        if (!k->required && !r.has(key)) continue; // the struct's value is the default
        std::visit(
            [&](auto* v) {
                using T = std::remove_pointer_t<decltype(v)>;
                if constexpr (std::is_same_v<T, double>) {
                    *v = k->required ? r.number(key) : r.number(key, *v);
                    if (k->range && !k->range->contains(*v))
                        r.fail(key, fmt::format("must be {}, got {}", k->range->text(), *v));
                } else if constexpr (std::is_same_v<T, int>) {
                    *v = r.integer(key, *v);
                    if (k->range && !k->range->contains(*v))
                        r.fail(key, fmt::format("must be {}, got {}", k->range->text(), *v));
                } else if constexpr (std::is_same_v<T, bool>) {
                    *v = r.boolean(key, *v);
                } else if constexpr (std::is_same_v<T, std::string>) {
                    *v = k->required ? r.string(key) : r.string(key, *v);
                } else if constexpr (std::is_same_v<T, Vec3>) {
                    *v = k->required ? r.vec3(key) : r.vec3(key, *v);
                } else if constexpr (std::is_same_v<T, std::vector<double>>) {
                    *v = r.numbers(key, *v);
                } else {
                    *v = k->required ? r.strings(key) : r.strings(key, *v);
                }
            },
            k->ref(object));
    }
}

// ---- Writing --------------------------------------------------------------------

std::string toml_number(double v) {
    std::string s = fmt::format("{}", v);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0"; // keep it a TOML float
    return s;
}

std::string toml_string(const std::string& s) {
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

std::string toml_value(const ValueRef& ref) {
    return std::visit(
        [](auto* v) -> std::string {
            using T = std::remove_pointer_t<decltype(v)>;
            if constexpr (std::is_same_v<T, double>) {
                return toml_number(*v);
            } else if constexpr (std::is_same_v<T, int>) {
                return std::to_string(*v);
            } else if constexpr (std::is_same_v<T, bool>) {
                return *v ? "true" : "false";
            } else if constexpr (std::is_same_v<T, std::string>) {
                return toml_string(*v);
            } else if constexpr (std::is_same_v<T, Vec3>) {
                return fmt::format("[{}, {}, {}]", toml_number(v->x), toml_number(v->y), toml_number(v->z));
            } else {
                std::string s = "[";
                for (std::size_t i = 0; i < v->size(); ++i) {
                    if (i) s += ", ";
                    if constexpr (std::is_same_v<T, std::vector<double>>)
                        s += toml_number((*v)[i]);
                    else
                        s += toml_string((*v)[i]);
                }
                return s + "]";
            }
        },
        ref);
}

std::string resolved_lines(const std::string& table, const void* object, const CaseSpec& c) {
    std::string out;
    for (const CaseKey* k : keys_of(table)) {
        if (k->removed) continue;
        const std::string value = k->write ? k->write(object, c) : toml_value(ref_of(*k, object));
        if (!value.empty()) out += k->name + " = " + value + "\n";
    }
    return out;
}

// ---- Documentation ----------------------------------------------------------------

namespace {

std::string doc_default(const CaseKey& k) {
    if (k.required) return "required";
    if (!k.default_doc.empty() || !k.ref) return k.default_doc;
    std::string v = toml_value(ref_of(k, default_object(k.table)));
    if (v == "[]") return "[] (none)";
    return fmt::format("`{}`", v);
}

std::string doc_allowed(const CaseKey& k) {
    return k.range ? k.range->text() : "";
}

std::string cell(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

} // namespace

std::string case_keys_markdown(const std::string& table) {
    std::string out =
        "| key | type | unit | default | allowed | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
    for (const CaseKey* k : keys_of(table))
        out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k->name, key_type_name(k->type), k->unit,
                           cell(doc_default(*k)), doc_allowed(*k), cell(k->doc));
    return out;
}

std::string with_generated_key_tables(const std::string& doc) {
    static const std::string begin = "<!-- case-keys ", end = "<!-- end case-keys -->";
    std::string out;
    std::size_t pos = 0;
    while (true) {
        const std::size_t b = doc.find(begin, pos);
        if (b == std::string::npos) break;
        const std::size_t name_end = doc.find(" -->", b);
        const std::size_t e = doc.find(end, b);
        if (name_end == std::string::npos || e == std::string::npos)
            throw Error("docs/case-format.md: a '" + begin + "TABLE -->' marker without its '" + end + "'");
        const std::string table = doc.substr(b + begin.size(), name_end - b - begin.size());
        if (keys_of(table).empty()) throw Error("docs/case-format.md: no case table [" + table + "]");
        out += doc.substr(pos, name_end + 4 - pos) + "\n" + case_keys_markdown(table);
        pos = e;
    }
    return out + doc.substr(pos);
}

} // namespace ms::io
