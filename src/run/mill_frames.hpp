#pragma once
// The VTK series of a mill run, to watch the charge: at each frame the balls
// (vtk/particles_NNNNNN.vtp) and the drum turned to the mill angle of that
// frame (vtk/drum_NNNNNN.vtp: the ring and both covers' discs, each
// triangle's group and wall, the force on it in that step and its mean since
// the previous frame), listed in vtk/particles.pvd and vtk/drum.pvd. Frames
// come every output.vtk_interval_s, and over the first revolution of the
// analysis window output.vtk_window_frames_per_revolution of them (24: one
// revolution plays smoothly in ParaView or the report's animation). The
// per-frame means are differences of the engine's triangle sums, which are
// left alone (the window's mean force per triangle, vtk/<wall>_force_avg.vtp,
// is taken from them at the end).
#include <memory>
#include <vector>

#include "io/vtk_writer.hpp"
#include "run/mill_window.hpp"
#include "run/observer.hpp"

namespace ms::run {

class MillVtkFrames final : public Observer {
  public:
    struct Options {
        double interval_s = 0;          // sparse frames; 0: none
        int window_frames_per_rev = 24; // over the window's first revolution; 0: none
        bool particles = true, drum = true;
    };
    MillVtkFrames(Options o, const MillPhases& phases, double revolution_s, double dt_s)
        : opt_(o), phases_(phases), revolution_s_(revolution_s),
          sparse_(Trigger::sim_time(o.interval_s, dt_s)) {}
    std::string name() const override { return "vtk"; }
    void begin(RunContext& ctx) override;
    void after_step(RunContext& ctx) override;
    /// vtk/particles_final.vtp.
    void finish(RunContext& ctx, nlohmann::json& summary) override;
    void save(std::ostream& o) const override;
    void restore(std::istream& i) override;

  private:
    bool on() const { return sparse_.on() || opt_.window_frames_per_rev > 0; }
    void write_frame(RunContext& ctx);
    Options opt_;
    const MillPhases& phases_;
    double revolution_s_;
    Trigger sparse_;
    std::uint64_t frames_ = 0;         // frames written (the next one's number)
    std::int64_t window_frame_ = -1;   // last frame index k within the window's first revolution
    std::vector<Vec3> sums_at_frame_;  // triangle force sums at the last frame (all mesh walls in order)
    std::uint64_t steps_at_frame_ = 0; // and their step count
    std::unique_ptr<io::PvdSeries> pvd_particles_, pvd_drum_;
};

} // namespace ms::run
