#include "run/mill_frames.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "io/world_frames.hpp"
#include "run/binary_io.hpp"

namespace fs = std::filesystem;

namespace ms::run {
namespace {

std::vector<Vec3> flat_sums(const dem::World& w) {
    std::vector<Vec3> out;
    for (const auto& per_wall : w.triangle_force_sums())
        out.insert(out.end(), per_wall.begin(), per_wall.end());
    return out;
}

} // namespace

void MillVtkFrames::begin(RunContext& ctx) {
    const fs::path dir = fs::path(ctx.dir) / "vtk";
    fs::create_directories(dir);
    if (!on()) return;
    if (opt_.particles) pvd_particles_ = std::make_unique<io::PvdSeries>((dir / "particles.pvd").string());
    if (opt_.drum) pvd_drum_ = std::make_unique<io::PvdSeries>((dir / "drum.pvd").string());
    if (ctx.resumed) {
        // frames after the checkpoint are written again: drop them from the index
        const double t_max = ctx.world.time() + 0.5 * ctx.world.dt();
        if (pvd_particles_) pvd_particles_->load_existing(t_max);
        if (pvd_drum_) pvd_drum_->load_existing(t_max);
    } else {
        write_frame(ctx); // the charge as filled
    }
}

void MillVtkFrames::after_step(RunContext& ctx) {
    if (!on()) return;
    bool due = sparse_.due(ctx.world.step_count());
    if (opt_.window_frames_per_rev > 0 && phases_.in_window()) {
        // frame k of the window's first revolution at t = start + k rev / n,
        // k = 0..n, and no other frame then, so that the revolution plays evenly
        // (half a step early counts: the window ends on the step nearest its last boundary)
        const double since = ctx.world.time() + 0.5 * ctx.world.dt() - phases_.window_start_s();
        const auto k =
            static_cast<std::int64_t>(std::floor(since / revolution_s_ * opt_.window_frames_per_rev));
        if (k <= opt_.window_frames_per_rev) {
            due = k > window_frame_;
            window_frame_ = std::max(window_frame_, k);
        }
    }
    if (due) write_frame(ctx);
}

void MillVtkFrames::write_frame(RunContext& ctx) {
    const dem::World& w = ctx.world;
    const fs::path dir = fs::path(ctx.dir) / "vtk";
    const std::string name = fmt::format("{:06d}", frames_++);
    if (pvd_particles_) {
        io::write_particles_vtp((dir / ("particles_" + name + ".vtp")).string(), w.particles,
                                io::material_names(w));
        pvd_particles_->add(w.time(), "particles_" + name + ".vtp");
    }
    if (pvd_drum_) {
        io::MeshFrame f = io::capture_mesh_frame(w); // turned to the mill angle, this step's forces
        const std::vector<Vec3> sums = flat_sums(w);
        const std::uint64_t steps = w.triangle_force_steps();
        if (sums.size() == f.triangles.size()) {
            // the mean since the previous frame; the window's start resets the
            // engine's sums, and a frame right after it has only this step's force
            const bool continued = steps > steps_at_frame_ && sums_at_frame_.size() == sums.size();
            f.force_time_avg = f.force;
            if (continued) {
                const double inv = 1.0 / static_cast<double>(steps - steps_at_frame_);
                for (std::size_t t = 0; t < sums.size(); ++t)
                    f.force_time_avg[t] = (sums[t] - sums_at_frame_[t]) * inv;
            }
        }
        sums_at_frame_ = sums;
        steps_at_frame_ = steps;
        io::write_mesh_vtp((dir / ("drum_" + name + ".vtp")).string(), f);
        pvd_drum_->add(w.time(), "drum_" + name + ".vtp");
    }
}

void MillVtkFrames::finish(RunContext& ctx, nlohmann::json&) {
    io::write_particles_vtp((fs::path(ctx.dir) / "vtk" / "particles_final.vtp").string(), ctx.world.particles,
                            io::material_names(ctx.world));
}

void MillVtkFrames::save(std::ostream& o) const {
    put<std::uint64_t>(o, frames_);
    put<std::int64_t>(o, window_frame_);
    put<std::uint64_t>(o, steps_at_frame_);
    put<std::uint64_t>(o, sums_at_frame_.size());
    o.write(reinterpret_cast<const char*>(sums_at_frame_.data()),
            static_cast<std::streamsize>(sums_at_frame_.size() * sizeof(Vec3)));
}

void MillVtkFrames::restore(std::istream& i) {
    frames_ = get<std::uint64_t>(i);
    window_frame_ = get<std::int64_t>(i);
    steps_at_frame_ = get<std::uint64_t>(i);
    const auto n = get<std::uint64_t>(i);
    if (n > (1ull << 28)) throw Error("corrupt (a triangle sum array of " + std::to_string(n) + ")");
    sums_at_frame_.resize(n);
    if (n && !i.read(reinterpret_cast<char*>(sums_at_frame_.data()),
                     static_cast<std::streamsize>(n * sizeof(Vec3))))
        throw Error("truncated");
}

} // namespace ms::run
