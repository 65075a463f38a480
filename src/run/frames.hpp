#pragma once
// Frame series of a run, each frame numbered by its trigger's crossing (k at
// t = k * interval), so a resumed run writes the same names:
//   VtkFrames: vtk/particles_NNNNNN.vtp and vtk/mesh_NNNNNN.vtp, listed in
//     vtk/particles.pvd and vtk/mesh.pvd (ParaView opens the series);
//   ParticleCsvFrames: particles/particles_NNNNNN.csv.
#include <memory>

#include "io/vtk_writer.hpp"
#include "run/observer.hpp"

namespace ms::run {

class VtkFrames final : public Observer {
  public:
    struct Options {
        double interval_s = 0; // 0: no series
        bool particles = true;
        /// Mesh walls with the force per triangle, and its mean since the
        /// previous frame (the frame resets the engine's triangle sums: off
        /// where another output owns those sums, the mill's window average).
        bool meshes = false;
    };
    VtkFrames(Options o, double dt_s) : opt_(o), due_(Trigger::sim_time(o.interval_s, dt_s)) {}
    std::string name() const override { return "vtk"; }
    Trigger trigger() const override { return due_; }
    void begin(RunContext& ctx) override;
    void after_step(RunContext& ctx) override { write_frame(ctx, due_.index(ctx.world.step_count())); }

  private:
    void write_frame(RunContext& ctx, std::uint64_t index);
    Options opt_;
    Trigger due_;
    bool meshes_ = false;
    std::unique_ptr<io::PvdSeries> pvd_particles_, pvd_mesh_;
};

class ParticleCsvFrames final : public Observer {
  public:
    ParticleCsvFrames(double interval_s, double dt_s) : due_(Trigger::sim_time(interval_s, dt_s)) {}
    std::string name() const override { return "particle_csv"; }
    Trigger trigger() const override { return due_; }
    void begin(RunContext& ctx) override;
    void after_step(RunContext& ctx) override { write_frame(ctx, due_.index(ctx.world.step_count())); }

  private:
    void write_frame(RunContext& ctx, std::uint64_t index);
    Trigger due_;
};

} // namespace ms::run
