#include "run/mill_window.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "common/error.hpp"
#include "io/file_util.hpp"
#include "io/vtk_writer.hpp"
#include "io/world_frames.hpp"
#include "run/binary_io.hpp"
#include "sensors/wear_meter.hpp"

namespace fs = std::filesystem;

namespace ms::run {
namespace {

constexpr double kEnergyBalanceWarn = 0.03; // |energy_balance_rel_err| above this is a warning

/// Time-averaged force per triangle over the window (Fig. 4b "nodal forces"),
/// one file per wall: the ring, and the covers' discs (their plane maps).
void write_mesh_average(const dem::World& w, const std::string& dir) {
    for (std::size_t wi = 0; wi < w.walls.size(); ++wi) {
        if (w.walls[wi].output_triangles() == 0) continue;
        io::write_mesh_vtp(
            (fs::path(dir) / "vtk" / fmt::format("{}_force_avg.vtp", w.walls[wi].name)).string(),
            io::wall_average_frame(w, wi));
    }
}

/// The window's contact work per wall triangle (dem::TriangleWear), for
/// `millsense wear-step`: wall,triangle,group,area_m2,shear_j,impact_j (wall
/// index, triangle index within it, group id: summary.json's groups), one
/// row per output triangle of every wall that has them.
void write_wear_triangles(const dem::World& w, const std::string& dir) {
    std::string csv = "wall,triangle,group,area_m2,shear_j,impact_j\n";
    const auto& sums = w.triangle_wear_sums();
    for (std::size_t wi = 0; wi < w.walls.size() && wi < sums.size(); ++wi) {
        const dem::Wall& wall = w.walls[wi];
        if (sums[wi].size() != wall.output_triangles()) continue;
        const std::vector<double> area = wall.output_triangle_areas();
        const std::vector<dem::GroupId> group = wall.output_triangle_groups();
        for (std::size_t t = 0; t < sums[wi].size(); ++t)
            csv += fmt::format("{},{},{},{:.17g},{:.17g},{:.17g}\n", wi, t, group[t], area[t],
                               sums[wi][t].shear_j, sums[wi][t].impact_j);
    }
    io::write_file_atomic((fs::path(dir) / "wear_triangles.csv").string(), csv);
}

} // namespace

MillPhases::MillPhases(const mill::MillScene& scene, const mill::MillCaseSpec& mill,
                       sensors::SensorLayout layout)
    : sc_(scene), m_(mill), layout_(std::move(layout)),
      revs_(mill.schedule.window_rel_stderr > 0 ? std::max(mill.schedule.min_revolutions, 1)
                                                : std::max(mill.schedule.revolutions, 1)),
      next_boundary_s_(scene.ramp_end_s + scene.revolution_s) {}

void MillPhases::after_step(RunContext& ctx) {
    dem::World& w = ctx.world;
    const double t = w.time(), dt = w.dt();
    if (t > sc_.ramp_end_s) {
        rev_torque_nms_ += sensors::ring_torque_nm(layout_, w.group_loads()) * dt;
        rev_time_s_ += dt;
    }
    if (in_window_) win_.add_step(w, layout_, dt);
    if (t < next_boundary_s_) return;
    const double mean = rev_time_s_ > 0 ? rev_torque_nms_ / rev_time_s_ : 0;
    rev_torque_nms_ = rev_time_s_ = 0;
    next_boundary_s_ += sc_.revolution_s;
    if (in_window_) {
        win_.close_batch(sc_.op.omega_rad_s); // one batch per revolution
        // Boundaries are one revolution apart and fall up to a step late, the window's start too: the
        // end is the boundary nearest window_end_s_. (Half a step of tolerance ran one revolution over
        // whenever the start had fallen later in its step than the end boundary did.)
        if (t < window_end_s_ - 0.5 * sc_.revolution_s) return;
        const auto& sch = m_.schedule;
        if (sized()) {
            verdict_ =
                sensors::sized_window_verdict(win_.batch_ring_w(), win_.batch_mill_w(), sch.window_rel_stderr,
                                              sch.min_revolutions, sch.max_revolutions);
            if (verdict_ == sensors::WindowVerdict::Continue) {
                ++revs_;
                window_end_s_ += sc_.revolution_s;
                return;
            }
            const sensors::BatchError e = sensors::batch_error(win_.batch_ring_w(), win_.batch_mill_w());
            ctx.log.info(
                fmt::format("window of {} revolutions: standard errors P_DEM,Ring {:.2f} %, P_DEM,Mill "
                            "{:.2f} % ({} {:.2g} %)",
                            e.n, 100 * e.ring_rel(), 100 * e.mill_rel(),
                            verdict_ == sensors::WindowVerdict::TargetMet ? "target" : "not met: target",
                            100 * sch.window_rel_stderr));
        }
        window_end_s_ = t, done_ = true;
        return;
    }
    const bool start = m_.schedule.steady_start_s > 0 ? t >= sc_.ramp_end_s + m_.schedule.steady_start_s
                                                      : detector_.add_revolution(mean);
    if (!start) return;
    in_window_ = true;
    window_start_s_ = t;
    window_end_s_ = t + revs_ * sc_.revolution_s;
    win_.begin(w);
    w.reset_triangle_force_sums();
    ctx.log.info(fmt::format("steady state at t = {:.3f} s{}: window of {} revolutions to {:.3f} s", t,
                             detector_.forced() ? " (not detected: started after the transient limit)" : "",
                             revs_, window_end_s_));
}

double MillPhases::end_estimate_s() const {
    if (in_window_ && sized() && !done_) {
        // A sized window's end moves a revolution at a time; the progress line's ETA
        // uses the revolutions its errors so far point at instead.
        if (forecast_revs_ == 0 || forecast_batches_ != win_.batch_ring_w().size()) {
            const auto& sch = m_.schedule;
            forecast_batches_ = win_.batch_ring_w().size();
            forecast_revs_ = sensors::sized_window_forecast(win_.batch_ring_w(), win_.batch_mill_w(),
                                                            sch.window_rel_stderr, sch.min_revolutions,
                                                            sch.max_revolutions);
        }
        return std::max(window_end_s_, window_start_s_ + forecast_revs_ * sc_.revolution_s);
    }
    if (in_window_) return window_end_s_;
    // boundary j (j = 1, 2, ...) at ramp_end + j rev adds revolution mean j
    double j = 0;
    if (m_.schedule.steady_start_s > 0)
        j = std::max(1.0, std::ceil(m_.schedule.steady_start_s / sc_.revolution_s - 1e-9));
    else
        j = static_cast<double>(std::max<std::size_t>(
            detector_.means().size() + 1, static_cast<std::size_t>(detector_.min_transient()) + 1));
    return sc_.ramp_end_s + (j + revs_) * sc_.revolution_s;
}

std::string MillPhases::phase(double t) const {
    if (t < m_.schedule.settle_s) return "settling";
    if (t < sc_.ramp_end_s) return "ramp to speed";
    if (!in_window_)
        return m_.schedule.steady_start_s > 0
                   ? "before the window"
                   : fmt::format("waiting for steady state, revolution {}", detector_.means().size() + 1);
    const int k = std::min(revs_, 1 + static_cast<int>((t - window_start_s_) / sc_.revolution_s));
    if (sized()) {
        const sensors::BatchError e = sensors::batch_error(win_.batch_ring_w(), win_.batch_mill_w());
        return fmt::format("window revolution {} ({}..{} until {:.2g} %{}), P_DEM,Mill {:.1f} W", k,
                           m_.schedule.min_revolutions, m_.schedule.max_revolutions,
                           100 * m_.schedule.window_rel_stderr,
                           e.n >= 2 ? fmt::format(": now ring {:.2f} %, mill {:.2f} %", 100 * e.ring_rel(),
                                                  100 * e.mill_rel())
                                    : std::string(),
                           win_.mill_power_w(sc_.op.omega_rad_s));
    }
    return fmt::format("window revolution {}/{}, P_DEM,Mill {:.1f} W", k, revs_,
                       win_.mill_power_w(sc_.op.omega_rad_s));
}

void MillPhases::finish(RunContext& ctx, nlohmann::json& s) {
    const double omega = sc_.op.omega_rad_s;
    const sensors::WindowResult r = win_.result(ctx.world, omega);
    s["p_dem_ring_w"] = r.p_ring_w;
    s["p_dem_cover1_w"] = r.p_cover1_w;
    s["p_dem_cover2_w"] = r.p_cover2_w;
    s["p_dem_covers_w"] = r.p_cover1_w + r.p_cover2_w;
    s["p_dem_mill_w"] = r.p_ring_w + r.p_cover1_w + r.p_cover2_w;
    // per metre of drum: what compares a periodic slice with a longer one or a whole mill
    s["p_dem_mill_w_per_m"] = (r.p_ring_w + r.p_cover1_w + r.p_cover2_w) / m_.geometry.length_m;
    s["periodic"] = m_.geometry.periodic;
    s["t_dem_ring_nm"] = r.p_ring_w / omega;
    s["drive_power_w"] = r.drive_power_w;
    s["dissipation_w"] = r.dissipation_w;
    s["energy_change_w"] = r.energy_change_w;
    // relative to the drive power: with none (a drum that did not turn in the
    // window) there is no balance to state, and 0 would read as a perfect one
    const bool balanced = std::isfinite(r.drive_power_w) && r.drive_power_w > 0;
    s["energy_balance_rel_err"] = balanced
                                      ? nlohmann::json((r.drive_power_w - r.dissipation_w) / r.drive_power_w)
                                      : nlohmann::json(nullptr);
    s["window_start_s"] = window_start_s_;
    s["window_end_s"] = window_end_s_;
    s["window_revolutions"] = revs_;
    // the batch means (one per revolution) and their standard errors; a sized window's target
    const sensors::BatchError be = sensors::batch_error(win_.batch_ring_w(), win_.batch_mill_w());
    s["p_dem_ring_stderr_w"] =
        std::isfinite(be.ring_stderr_w) ? nlohmann::json(be.ring_stderr_w) : nlohmann::json();
    s["p_dem_mill_stderr_w"] =
        std::isfinite(be.mill_stderr_w) ? nlohmann::json(be.mill_stderr_w) : nlohmann::json();
    s["revolution_p_dem_ring_w"] = win_.batch_ring_w();
    s["revolution_p_dem_mill_w"] = win_.batch_mill_w();
    s["window_rule"] = sized() ? "sized" : "fixed";
    if (sized()) {
        s["window_target_rel_stderr"] = m_.schedule.window_rel_stderr;
        s["window_target_met"] = verdict_ == sensors::WindowVerdict::TargetMet;
        if (verdict_ != sensors::WindowVerdict::TargetMet)
            s["warnings"].push_back(fmt::format(
                "the window reached max_revolutions = {} with standard errors P_DEM,Ring {:.2f} %, "
                "P_DEM,Mill "
                "{:.2f} %, above the target {:.2g} %: the powers' error bars are wider than asked",
                m_.schedule.max_revolutions, 100 * be.ring_rel(), 100 * be.mill_rel(),
                100 * m_.schedule.window_rel_stderr));
    }
    s["steady_state_detected"] = m_.schedule.steady_start_s > 0 ? false : !detector_.forced();
    // how the window start was chosen: "detected" (consecutive revolution means
    // agreed), "set" (schedule.steady_start_s) or "forced" (the transient limit
    // was reached first: the load may still drift; analyze warns)
    s["window_start_rule"] =
        m_.schedule.steady_start_s > 0 ? "set" : (detector_.forced() ? "forced" : "detected");
    s["revolution_mean_ring_tz_nm"] = detector_.means();
    s["mean_overlap_ratio"] = r.mean_overlap_ratio;
    s["max_overlap_ratio"] = r.max_overlap_ratio;
    for (const auto& x : window_warnings(r))
        s["warnings"].push_back(x);
    // the triangle sums run from the window's start (reset there)
    const double wear_window_s = static_cast<double>(ctx.world.triangle_force_steps()) * ctx.world.dt();
    if (wear_window_s > 0)
        s["wear"] =
            sensors::wear_summary(ctx.world, wear_window_s,
                                  {m_.wear.shear_coefficient_m3_per_j, m_.wear.impact_coefficient_m3_per_j});
    write_mesh_average(ctx.world, ctx.dir);
    write_wear_triangles(ctx.world, ctx.dir);
}

void MillPhases::save(std::ostream& o) const {
    put<std::int32_t>(o, revs_);
    put<std::int32_t>(o, static_cast<std::int32_t>(verdict_));
    put(o, next_boundary_s_);
    put(o, rev_torque_nms_);
    put(o, rev_time_s_);
    put<std::uint8_t>(o, in_window_ ? 1 : 0);
    put(o, window_start_s_);
    put(o, window_end_s_);
    put_vec(o, detector_.state());
    put_vec(o, win_.state());
}

void MillPhases::restore(std::istream& i) {
    revs_ = get<std::int32_t>(i);
    verdict_ = static_cast<sensors::WindowVerdict>(get<std::int32_t>(i));
    next_boundary_s_ = get<double>(i);
    rev_torque_nms_ = get<double>(i);
    rev_time_s_ = get<double>(i);
    in_window_ = get<std::uint8_t>(i) != 0;
    window_start_s_ = get<double>(i);
    window_end_s_ = get<double>(i);
    detector_.set_state(get_vec(i));
    win_.set_state(get_vec(i));
}

void FrontViewSampler::finish(RunContext& ctx, nlohmann::json&) {
    io::write_file_atomic((fs::path(ctx.dir) / "front_view.csv").string(), grid_.to_csv());
}

void EdgeContactSampler::save(std::ostream& o) const {
    put_vec(o, meter_.state());
}

void EdgeContactSampler::restore(std::istream& i) {
    meter_.set_state(get_vec(i));
}

void FrontViewSampler::save(std::ostream& o) const {
    put_vec(o, grid_.state());
}

void FrontViewSampler::restore(std::istream& i) {
    grid_.set_state(get_vec(i));
}

std::vector<std::string> window_warnings(const sensors::WindowResult& r) {
    std::vector<std::string> out;
    const bool balanced = std::isfinite(r.drive_power_w) && r.drive_power_w > 0;
    if (!balanced) {
        out.push_back(fmt::format("the drive delivered {} W over the analysis window: there is no energy "
                                  "balance (energy_balance_rel_err is null)",
                                  r.drive_power_w));
        return out;
    }
    // The study's 81 conditions balance within 1.2 % and the reduced case
    // within 0.6 %: 3 % means the run is not what it claims to be (a time
    // step too large for the contacts, a charge not in steady state, a
    // centrifuging mill), and its powers should not be used as they are.
    const double err = (r.drive_power_w - r.dissipation_w) / r.drive_power_w;
    if (std::abs(err) <= kEnergyBalanceWarn) return out;
    // which of the two: the stored energy still changing (not steady), or
    // a bookkeeping that does not close (a time step too large)
    const double closure = (r.drive_power_w - r.dissipation_w - r.energy_change_w) / r.drive_power_w;
    const std::string why =
        std::abs(closure) <= kEnergyBalanceWarn
            ? fmt::format("the stored energy still changes by {:+.2f} W: the charge is not steady over the "
                          "window (a longer settle, ramp or steady_start_s)",
                          r.energy_change_w)
            : fmt::format("drive - dissipation - change of stored energy leaves {:+.1f} %: the time step "
                          "is too large for the contacts (a smaller simulation.rayleigh_fraction)",
                          100 * closure);
    out.push_back(
        fmt::format("energy balance {:+.1f} % over the analysis window (drive {:.2f} W, dissipation "
                    "{:.2f} W): beyond {:.0f} %; {}; do not use the powers as they are",
                    100 * err, r.drive_power_w, r.dissipation_w, 100 * kEnergyBalanceWarn, why));
    return out;
}

} // namespace ms::run
