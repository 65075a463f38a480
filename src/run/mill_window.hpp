#pragma once
// The phases of a mill run after the build: settle under gravity, ramp the
// drive, wait for a steady state on whole revolutions, then the analysis
// window of schedule.revolutions revolutions (or, sized by its error, as many
// as the batch-means standard errors of P_DEM,Ring and P_DEM,Mill need:
// schedule.window_rel_stderr), over which the power meter
// (sensors/power_meter.hpp) and the front view are summed. MillPhases says
// when the run is done; FrontViewSampler samples the load only in the window.
#include <string>
#include <vector>

#include "mill/mill_scene.hpp"
#include "run/observer.hpp"
#include "sensors/edge_contacts.hpp"
#include "sensors/front_view.hpp"
#include "sensors/power_meter.hpp"
#include "sensors/steady_state.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::run {

class MillPhases final : public Observer {
  public:
    MillPhases(const mill::MillScene& scene, const mill::MillCaseSpec& mill, sensors::SensorLayout layout);
    std::string name() const override { return "mill_phases"; }
    /// Revolution bookkeeping after one step; logs the start of the window.
    void after_step(RunContext& ctx) override;
    /// The window's powers, energy balance and how the window was chosen into
    /// summary.json; the ring's mean force per triangle (vtk/<wall>_force_avg.vtp).
    void finish(RunContext& ctx, nlohmann::json& summary) override;
    void save(std::ostream& o) const override;
    void restore(std::istream& i) override;

    bool done() const { return done_; }
    bool in_window() const { return in_window_; }
    double window_start_s() const { return window_start_s_; }
    /// Simulated time the run is expected to end at: the window starts at the
    /// earliest revolution boundary the steady-state rule allows from here, so
    /// the estimate does not jump when the steady state is found on time.
    double end_estimate_s() const;
    /// What the run is doing at time t, for the progress line ("ramp to
    /// speed", "window revolution 2/5, P_DEM,Mill 331.9 W").
    std::string phase(double t_s) const;

  private:
    const mill::MillScene& sc_;
    const mill::MillCaseSpec& m_;
    sensors::SensorLayout layout_;
    sensors::SteadyStateDetector detector_;
    sensors::WindowSums win_;
    bool sized() const { return m_.schedule.window_rel_stderr > 0; }
    int revs_; // revolutions in the window (a sized window: planned so far)
    sensors::WindowVerdict verdict_ = sensors::WindowVerdict::Continue;
    double next_boundary_s_;    // next whole-revolution boundary after the ramp
    double rev_torque_nms_ = 0; // integral of the ring torque over the current revolution, N m s
    double rev_time_s_ = 0;     // time integrated into rev_torque_nms_
    bool in_window_ = false, done_ = false;
    double window_start_s_ = 0, window_end_s_ = 0;
    // end_estimate_s runs every step; a sized window's forecast changes only when a batch closes
    mutable std::size_t forecast_batches_ = 0;
    mutable int forecast_revs_ = 0;
};

/// The time-averaged front view of the load over the analysis window
/// (front_view.csv), sampled every 20 steps. Runs before MillPhases, so it
/// sees the window as it was during the step.
class FrontViewSampler final : public Observer {
  public:
    FrontViewSampler(const MillPhases& phases, double half_width_m, double cell_m, double length_m)
        : phases_(phases), grid_(half_width_m, cell_m, length_m) {}
    std::string name() const override { return "front_view"; }
    Trigger trigger() const override { return Trigger::every_n_steps(20); }
    void after_step(RunContext& ctx) override {
        if (phases_.in_window()) grid_.add(ctx.world.particles);
    }
    void finish(RunContext& ctx, nlohmann::json& summary) override;
    void save(std::ostream& o) const override;
    void restore(std::istream& i) override;

  private:
    const MillPhases& phases_;
    sensors::FrontViewGrid grid_;
};

/// The share of each face's torque from contacts on a sheet edge or corner
/// (sensors/edge_contacts.hpp), sampled every 20 steps over the analysis
/// window into summary.json's edge_contacts.
class EdgeContactSampler final : public Observer {
  public:
    EdgeContactSampler(const MillPhases& phases, const mill::MillMesh& mesh)
        : phases_(phases), meter_(mesh, 0) {}
    std::string name() const override { return "edge_contacts"; }
    Trigger trigger() const override { return Trigger::every_n_steps(20); }
    void after_step(RunContext& ctx) override {
        if (phases_.in_window()) meter_.sample(ctx.world);
    }
    void finish(RunContext&, nlohmann::json& summary) override {
        summary["edge_contacts"] = meter_.to_json();
    }
    void save(std::ostream& o) const override;
    void restore(std::istream& i) override;

  private:
    const MillPhases& phases_;
    sensors::EdgeContactMeter meter_;
};

/// What only the finished analysis window can tell: an energy balance that
/// does not close, or none at all.
std::vector<std::string> window_warnings(const sensors::WindowResult& r);

} // namespace ms::run
