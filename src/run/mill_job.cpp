#include "run/mill_job.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "common/error.hpp"
#include "dem/contact_models.hpp"
#include "dem/health.hpp"
#include "io/engine_stats.hpp"
#include "mill/lifter_outline.hpp"
#include "mill/mill_measure.hpp"
#include "mill/mill_scene.hpp"
#include "run/driver.hpp"
#include "run/mill_frames.hpp"
#include "run/mill_window.hpp"
#include "run/scene_builder.hpp"
#include "run/signals_csv.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::run {
namespace {

constexpr double kSpeedFactor = 10; // speed bound: 10 x (drum tip speed + free-fall speed over D)
constexpr double kOverlapFloor = 0.05;
constexpr double kOverlapFactor = 2; // overlap bound: 2 x the Hertz overlap of a head-on impact at the
                                     // fastest healthy speed (soft reduced moduli reach ~0.15 normally)

nlohmann::json condition_json(const io::CaseSpec& spec, const mill::MillScene& sc,
                              const sensors::SensorLayout& layout, double dt) {
    const auto& m = *spec.mill;
    nlohmann::json j;
    j["speed_frac"] = m.operating.speed_frac;
    j["omega_rad_s"] = sc.op.omega_rad_s;
    j["critical_speed_rad_s"] = sc.op.critical_speed_rad_s;
    j["fill_frac"] = m.operating.fill_frac;
    j["load_mass_kg"] = sc.op.loaded_mass_kg;
    j["table_load_mass_kg"] = sc.op.load_mass_kg;
    j["ball_count"] = sc.op.ball_count;                                          // particles of every class
    if (sc.op.ball_radius_m > 0) j["ball_diameter_m"] = 2 * sc.op.ball_radius_m; // one size only
    nlohmann::json charge = nlohmann::json::array();
    for (const mill::ChargeClass& k : sc.op.charge)
        charge.push_back({{"material", k.material},
                          {"diameter_m", k.diameter_m},
                          {"count", k.count},
                          {"mass_kg", k.mass_kg()},
                          {"requested_mass_kg", k.requested_mass_kg}});
    j["charge"] = charge;
    j["dt_s"] = dt;
    j["n_triangles"] = sc.mesh.n_triangles();
    j["normal_model"] = io::normal_model_name(spec.simulation.engine.normal);
    j["rolling_model"] = io::rolling_model_name(spec.simulation.engine.rolling);
    // lifter 0's row as the paper's trapezoid (its analysis model); the liner diameter is the plates'
    const mill::LifterDimensions lifter0 =
        mill::lifter_dimensions(mill::row_profile(m.geometry, 0), mill::liner_radius_m(m.geometry));
    j["geometry"] = {{"diameter_m", m.geometry.diameter_m},
                     {"length_m", m.geometry.length_m},
                     {"n_lifters", m.geometry.n_lifters},
                     {"lifter_height_m", lifter0.height_m},
                     {"lifter_base_width_m", lifter0.projected_base_width_m},
                     {"front_face_angle_deg", lifter0.front_face_angle_deg},
                     {"first_lifter_back_face_deg", m.geometry.first_lifter_back_face_deg},
                     {"liner_diameter_m", 2 * mill::liner_radius_m(m.geometry)},
                     {"plate_thickness_m", m.geometry.plate_thickness_m},
                     {"back_face_angle_deg", lifter0.back_face_angle_deg},
                     {"lifter_rows", mill::n_profile_rows(m.geometry)}};
    nlohmann::json sensors = nlohmann::json::array();
    for (const auto& s : layout.sensors) {
        // each sheet's centroid and compressive normal, as angles from the sensor's back face
        // (theta0_deg) and the centroid's distance from the axis: the analysis's mesh frames
        nlohmann::json sheets;
        for (int f = 0; f < mill::kFacesPerLifter; ++f) {
            const mill::SheetGeometry& g = s.geometry[static_cast<std::size_t>(f)];
            sheets[std::string(mill::face_name(static_cast<mill::LifterFace>(f)))] = {
                {"centroid_radius_m", g.centroid_radius_m},
                {"centroid_offset_deg", std::remainder(g.centroid_angle_deg - s.theta0_deg, 360.0)},
                {"normal_offset_deg", std::remainder(g.normal_angle_deg - s.theta0_deg, 360.0)},
                {"area_m2", g.area_m2}};
        }
        sensors.push_back(
            {{"name", s.name}, {"lifter", s.lifter}, {"theta0_deg", s.theta0_deg}, {"sheets", sheets}});
    }
    j["sensors"] = sensors;
    return j;
}

// dt the engine will choose, computed without building the load (dry run):
// the shortest Rayleigh time of the classes, each with its own material, as
// rayleigh_time_step takes it over the particles
double planned_dt(const io::CaseSpec& spec, const mill::MillScene& sc) {
    if (spec.simulation.engine.dt_s > 0) return spec.simulation.engine.dt_s;
    double t = 0;
    for (const mill::ChargeClass& k : sc.op.charge) {
        if (k.count == 0) continue;
        const auto mat = std::find_if(spec.materials.begin(), spec.materials.end(),
                                      [&](const dem::Material& m) { return m.name == k.material; });
        if (mat == spec.materials.end())
            throw Error(fmt::format("{}: charge material '{}' is not defined", spec.source_path, k.material));
        const double tk = dem::rayleigh_time(k.diameter_m / 2, mat->density_kg_m3, mat->youngs_modulus_pa,
                                             mat->poisson_ratio);
        t = t == 0 ? tk : std::min(t, tk);
    }
    return spec.simulation.engine.rayleigh_fraction * t;
}

/// "12345 balls of 11.0 mm", or "20512 particles in 5 classes (40-80 mm; steel)".
std::string charge_text(const mill::OperatingCondition& op) {
    if (op.ball_radius_m > 0)
        return fmt::format("{} balls of {:.1f} mm", op.ball_count, 2e3 * op.ball_radius_m);
    double d_lo = 0, d_hi = 0;
    std::vector<std::string> materials;
    for (const auto& k : op.charge) {
        d_lo = d_lo == 0 ? k.diameter_m : std::min(d_lo, k.diameter_m);
        d_hi = std::max(d_hi, k.diameter_m);
        if (std::find(materials.begin(), materials.end(), k.material) == materials.end())
            materials.push_back(k.material);
    }
    std::string names;
    for (const auto& m : materials)
        names += (names.empty() ? "" : ", ") + m;
    return fmt::format("{} particles in {} classes ({:.1f}-{:.1f} mm; {})", op.ball_count, op.charge.size(),
                       1e3 * d_lo, 1e3 * d_hi, names);
}

/// Cell of the front view: one ball; for several sizes the mass-weighted mean diameter.
double front_view_cell_m(const mill::OperatingCondition& op) {
    return op.ball_radius_m > 0 ? 2 * op.ball_radius_m : mill::mass_mean_diameter_m(op.charge);
}

int dry_run(const io::CaseSpec& spec, const SimulateOptions& opt) {
    const mill::MillScene sc = mill::describe_mill_scene(*spec.mill);
    const auto layout = sensors::make_layout(sc.mesh, spec.mill->geometry, spec.mill->sensors);
    nlohmann::json j = condition_json(spec, sc, layout, planned_dt(spec, sc));
    if (sc.mesh.n_lifters > 0) {
        const auto a = mill::measure_face_angles(sc.mesh, 0);
        j["gamma_deg"] = a.gamma_deg;
        j["epsilon_deg"] = a.epsilon_deg;
        j["beta_deg"] = a.beta_deg;
        j["xi_deg"] = a.xi_deg;
    }
    j["internal_volume_m3"] = mill::ring_enclosed_volume_m3(sc.mesh.ring);
    if (opt.json) {
        fmt::print("{}\n", j.dump());
        return 0;
    }
    // as for a generic scene: the resolved case, then what it builds
    fmt::print("{}", io::resolved_toml(spec));
    fmt::print("\n# dry run: {} ({:.2f} kg), speed {:.0f} % of critical ({:.4f} rad/s), fill "
               "{:.1f} %, dt = {:.3g} s, drum internal volume {:.6f} m3; --json gives every value\n",
               charge_text(sc.op), j.value("load_mass_kg", 0.0), 100 * j.value("speed_frac", 0.0),
               j.value("omega_rad_s", 0.0), 100 * j.value("fill_frac", 0.0), j.value("dt_s", 0.0),
               j.value("internal_volume_m3", 0.0));
    return 0;
}

dem::HealthLimits mill_health_limits(const dem::World& w, const mill::MillScene& sc,
                                     const io::MillCaseSpec& m) {
    const double d = m.geometry.diameter_m;
    const double tip = sc.op.omega_rad_s * 0.5 * d;
    const double fall = std::sqrt(2 * norm(w.settings().gravity) * d);
    dem::HealthLimits lim;
    lim.max_speed_m_s = kSpeedFactor * (tip + fall);
    const double v_impact = std::max(w.settings().expected_impact_speed_m_s, tip + fall);
    lim.max_overlap_ratio = std::max(kOverlapFloor, kOverlapFactor * dem::impact_overlap_ratio(w, v_impact));
    lim.check_container = true;
    lim.axis_point = sc.motion.axis_point;
    lim.axis_dir = sc.motion.axis_dir;
    lim.container_radius_m = 0.5 * d;
    lim.axial_min_m = 0;
    lim.axial_max_m = m.geometry.length_m;
    return lim;
}

class MillJobScene final : public Scene {
  public:
    MillJobScene(const io::CaseSpec& spec, dem::World& w, const mill::MillScene& sc,
                 sensors::SensorLayout layout)
        : spec_(spec), m_(*spec.mill), w_(w), sc_(sc), layout_(std::move(layout)),
          limits_(mill_health_limits(w, sc, m_)) {}
    void set_phases(const MillPhases* p) { phases_ = p; }
    dem::World& world() override { return w_; }
    std::string kind() const override { return "mill"; }
    bool done() const override { return phases_->done(); }
    double end_estimate_s() const override { return phases_->end_estimate_s(); }
    std::string phase() const override { return phases_->phase(w_.time()); }
    dem::HealthLimits health_limits() const override { return limits_; }
    std::vector<std::string> start_lines(bool resumed) const override {
        std::vector<std::string> lines{
            fmt::format("millsense mill run{}: {}, {} triangles, speed {:.0f} % of "
                        "critical ({:.4f} rad/s), fill {:.1f} %, dt = {:.3g} s, {}",
                        resumed ? " (resumed)" : "", charge_text(sc_.op), sc_.mesh.n_triangles(),
                        100 * m_.operating.speed_frac, sc_.op.omega_rad_s, 100 * m_.operating.fill_frac,
                        w_.dt(), io::threads_text(w_))};
        if (const double k =
                m_.operating.charge.empty() ? mill::table_drum_scale(m_.geometry, m_.operating) : 1;
            k != 1)
            lines.push_back(
                fmt::format("load table: its masses are for a {} m x {} m drum; this one ({} m x {} m) "
                            "takes {:.4g} times them, {:.3f} kg at this fill",
                            m_.operating.table_diameter_m, m_.operating.table_length_m,
                            m_.geometry.diameter_m, m_.geometry.length_m, k, sc_.op.load_mass_kg));
        return lines;
    }
    void write_inputs(const std::string& dir) const override {
        mill::export_stl(sc_.mesh, (std::filesystem::path(dir) / "geometry").string(), false);
    }
    nlohmann::json describe() const override { return condition_json(spec_, sc_, layout_, w_.dt()); }
    void summarize(nlohmann::json& s, std::uint64_t) const override {
        s["wall_slot_overflows"] = w_.slot_overflows();
        s["sign_convention"] =
            "torques *_tz_nm: z-torque of the force exerted by the particles on the wall; powers: "
            "power the drive delivers, -tz * omega";
    }
    std::string done_line(const nlohmann::json& s) const override {
        return fmt::format(
            "done: P_DEM,Ring = {:.2f} W, P_DEM,Mill = {:.2f} W, energy balance {}, {:.1f} s wall, {:.3g} "
            "particle-steps/s",
            s["p_dem_ring_w"].get<double>(), s["p_dem_mill_w"].get<double>(),
            s["energy_balance_rel_err"].is_number()
                ? fmt::format("{:+.2f} %", 100 * s["energy_balance_rel_err"].get<double>())
                : std::string("none (no drive power)"),
            s["wall_s_this_sitting"].get<double>(), s["particle_steps_per_s"].get<double>());
    }

  private:
    const io::CaseSpec& spec_;
    const io::MillCaseSpec& m_;
    dem::World& w_;
    const mill::MillScene& sc_;
    sensors::SensorLayout layout_;
    dem::HealthLimits limits_;
    const MillPhases* phases_ = nullptr;
};

} // namespace

mill::MillScene build_mill_world(const io::CaseSpec& c, dem::World& w) {
    if (!c.mill) throw Error(fmt::format("{}: the case has no [mill] table", c.source_path));
    add_materials(c, w);
    return mill::build_mill_scene(*c.mill, w);
}

dem::EngineSettings mill_settings(const io::CaseSpec& c) {
    return mill::mill_engine_settings(settings_from(c), c.mill->geometry);
}

int run_mill_case(const io::CaseSpec& spec, const SimulateOptions& opt) {
    if (opt.dry_run) return dry_run(spec, opt);
    const std::string dir = claim_run_folder(opt);
    const io::MillCaseSpec& m = *spec.mill;
    dem::World w;
    apply_thread_options(opt, spec, w);
    const mill::MillScene sc = build_mill_world(spec, w);
    w.setup(mill_settings(spec));
    const sensors::SensorLayout layout = sensors::make_layout(sc.mesh, m.geometry, m.sensors);
    MillJobScene scene(spec, w, sc, layout);

    // In this order: the sensors read the step, the front view sees the
    // window as it was during the step, then the phases move on.
    auto phases = std::make_unique<MillPhases>(sc, m, layout);
    std::vector<std::unique_ptr<Observer>> obs;
    obs.push_back(std::make_unique<SignalsCsv>(layout, 1.0 / m.sensors.sample_rate_hz, sc.motion));
    obs.push_back(std::make_unique<EdgeContactSampler>(*phases, sc.mesh));
    obs.push_back(std::make_unique<FrontViewSampler>(*phases, 0.5 * m.geometry.diameter_m,
                                                     front_view_cell_m(sc.op), m.geometry.length_m));
    scene.set_phases(phases.get());
    const MillPhases* phases_ptr = phases.get();
    obs.push_back(std::move(phases));
    const io::OutputSpec& o = spec.output;
    obs.push_back(std::make_unique<MillVtkFrames>(
        MillVtkFrames::Options{.interval_s = o.vtk_interval_s,
                               .window_frames_per_rev = o.vtk_window_frames_per_revolution,
                               .particles = o.vtk_particles,
                               .drum = o.vtk_meshes},
        *phases_ptr, sc.revolution_s, w.dt()));
    RunDriver driver(spec, opt, dir, scene, std::move(obs));
    return driver.run();
}

} // namespace ms::run
