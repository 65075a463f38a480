#include "sensors/mill_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "common/error.hpp"
#include "io/csv_writer.hpp"
#include "io/file_util.hpp"
#include "io/vtk_writer.hpp"

namespace fs = std::filesystem;

namespace ms::sensors {

void WindowSums::begin(const dem::World& w) {
    *this = WindowSums{};
    t0_ = w.time();
    const dem::EnergyReport e = w.energy();
    drive0_ = e.drive_work_j;
    diss0_ = e.dissipated_j;
    mech0_ = e.kinetic_j + e.potential_j;
}

void WindowSums::add_step(const dem::World& w, const SensorLayout& layout, double dt) {
    const auto& L = w.group_loads();
    ring_ += ring_torque_nm(layout, L) * dt;
    c1_ += L[layout.cover1].torque_axis * dt;
    c2_ += L[layout.cover2].torque_axis * dt;
    time_ += dt;
    if (++steps_ % 200 == 0) {
        const dem::World::OverlapStats o = w.overlap_stats();
        overlap_sum_ += o.mean_ratio;
        overlap_max_ = std::max(overlap_max_, o.max_ratio());
        ++overlap_n_;
    }
}

WindowResult WindowSums::result(const dem::World& w, double omega) const {
    WindowResult r;
    if (time_ <= 0) return r;
    r.p_ring_w = -ring_ / time_ * omega;
    r.p_cover1_w = -c1_ / time_ * omega;
    r.p_cover2_w = -c2_ / time_ * omega;
    const dem::EnergyReport e = w.energy();
    const double span = w.time() - t0_;
    r.drive_power_w = (e.drive_work_j - drive0_) / span;
    r.dissipation_w = (e.dissipated_j - diss0_) / span;
    r.energy_change_w = (e.kinetic_j + e.potential_j - mech0_) / span;
    const dem::World::OverlapStats o = w.overlap_stats();
    r.mean_overlap_ratio = overlap_n_ ? overlap_sum_ / static_cast<double>(overlap_n_) : o.mean_ratio;
    r.max_overlap_ratio = std::max(overlap_max_, o.max_ratio());
    return r;
}

std::vector<double> WindowSums::state() const {
    return {t0_,
            time_,
            ring_,
            c1_,
            c2_,
            drive0_,
            diss0_,
            mech0_,
            overlap_sum_,
            overlap_max_,
            static_cast<double>(overlap_n_),
            static_cast<double>(steps_)};
}

void WindowSums::set_state(const std::vector<double>& s) {
    if (s.size() != 12) throw Error("checkpoint window sums have the wrong size");
    t0_ = s[0], time_ = s[1], ring_ = s[2], c1_ = s[3], c2_ = s[4];
    drive0_ = s[5], diss0_ = s[6], mech0_ = s[7], overlap_sum_ = s[8], overlap_max_ = s[9];
    overlap_n_ = static_cast<std::size_t>(s[10]);
    steps_ = static_cast<std::size_t>(s[11]);
}

MillRunFolder::MillRunFolder(const std::string& dir, bool force, bool resume) : dir_(dir) {
    if (!resume) {
        for (const char* f : {"summary.json", "signals.csv", "case.resolved.toml", "checkpoint.bin"})
            if (fs::exists(fs::path(dir) / f) && !force)
                throw Error(fmt::format(
                    "{} already holds a run ({} exists): choose another --out or pass --force", dir, f));
        // A forced new run removes what the old run wrote and this one writes
        // only later (its checkpoint, which could be resumed; its results,
        // which a crash of this run would leave beside the new signals).
        // Other files (a sweep's sweep.log and lock) are not the run's.
        for (const char* f : {"checkpoint.bin", "summary.json", "progress.json", "front_view.csv"})
            fs::remove(fs::path(dir) / f);
        for (const char* d : {"analysis", "vtk", "report"})
            fs::remove_all(fs::path(dir) / d);
    }
    fs::create_directories(fs::path(dir) / "vtk");
    log_.open((fs::path(dir) / "log.txt").string(), resume);
}

void MillRunFolder::log(const std::string& line) {
    log_.info(line);
}

void MillRunFolder::write_case(const std::string& toml) {
    io::write_file_atomic((fs::path(dir_) / "case.resolved.toml").string(), toml);
}

void MillRunFolder::write_geometry(const mill::MillMesh& mesh) {
    mill::export_stl(mesh, (fs::path(dir_) / "geometry").string(), false);
}

void MillRunFolder::open_signals(const std::vector<std::string>& columns) {
    const std::vector<std::string> comments{
        "millsense virtual-sensor signals. Forces: exerted BY the particles ON the sheet, N, global frame "
        "(z = drum axis, y up, gravity -y).",
        "*_tz_nm: z-torque about the drum axis of those contact forces (sum of r x F), N m.",
        "Each row is the mean over one sample interval; t_s is its midpoint, mill_angle_rad the drum angle "
        "there "
        "(angles from +x, counter-clockwise, growing with omega t)."};
    signals_ = std::make_unique<io::CsvAppender>((fs::path(dir_) / "signals.csv").string(), comments, columns,
                                                 io::CsvAppender::Mode::Create);
}

void MillRunFolder::reopen_signals(const std::vector<std::string>& columns, std::uint64_t rows) {
    const std::string path = (fs::path(dir_) / "signals.csv").string();
    io::truncate_csv_rows(path, rows);
    signals_ = std::make_unique<io::CsvAppender>(path, std::vector<std::string>{}, columns,
                                                 io::CsvAppender::Mode::Append);
    signal_rows_ = rows;
}

void MillRunFolder::commit_signals() {
    if (!signals_ || held_rows_ == 0) return;
    const std::size_t n = signals_->columns();
    for (std::size_t r = 0; r < held_rows_; ++r)
        signals_->row(std::span<const double>(held_.data() + r * n, n));
    signals_->flush();
    signal_rows_ += held_rows_;
    held_.clear();
    held_rows_ = 0;
}

std::size_t MillRunFolder::discard_signals() {
    const std::size_t n = held_rows_;
    held_.clear();
    held_rows_ = 0;
    return n;
}

void MillRunFolder::append_signal(const SensorSample& s) {
    held_.insert(held_.end(), {s.t_mid_s, s.mill_angle_rad, s.omega_rad_s});
    held_.insert(held_.end(), s.sheet.begin(), s.sheet.end());
    held_.insert(held_.end(), {s.ring_tz_nm, s.cover1_tz_nm, s.cover2_tz_nm});
    ++held_rows_;
}

void MillRunFolder::close_signals() {
    commit_signals();
    signals_.reset();
}

void MillRunFolder::write_front_view(const std::string& csv) {
    io::write_file_atomic((fs::path(dir_) / "front_view.csv").string(), csv);
}

void MillRunFolder::write_mesh_average(const dem::World& w, const mill::MillMesh&) {
    const double n = static_cast<double>(std::max<std::uint64_t>(w.triangle_force_steps(), 1));
    for (std::size_t wi = 0; wi < w.walls.size(); ++wi) {
        const dem::Wall& wall = w.walls[wi];
        if (wall.mesh.triangles.empty()) continue; // plane walls (covers) have no triangles
        const dem::WallPose pose = wall.pose_at(w.time());
        io::MeshFrame f;
        for (const Vec3& v : wall.mesh.vertices)
            f.points.push_back(pose.to_world(v));
        f.triangles = wall.mesh.triangles;
        f.force.assign(wall.mesh.n_triangles(), Vec3{});
        f.force_time_avg = w.triangle_force_sums()[wi];
        for (auto& x : f.force_time_avg)
            x = x / n;
        for (dem::GroupId g : wall.mesh.triangle_group)
            f.group.push_back(g);
        f.wall.assign(wall.mesh.n_triangles(), static_cast<std::int32_t>(wi));
        io::write_mesh_vtp((fs::path(dir_) / "vtk" / fmt::format("{}_force_avg.vtp", wall.name)).string(), f);
    }
}

void MillRunFolder::write_particles_vtk(const dem::World& w) {
    io::write_particles_vtp((fs::path(dir_) / "vtk" / "particles_final.vtp").string(), w.particles);
}

void MillRunFolder::write_particles_frame(const dem::World& w, std::uint64_t index, bool resumed) {
    if (!pvd_particles_) {
        pvd_particles_ = std::make_unique<io::PvdSeries>((fs::path(dir_) / "vtk" / "particles.pvd").string());
        if (resumed) pvd_particles_->load_existing(w.time());
    }
    const std::string name = fmt::format("particles_{:06d}.vtp", index);
    io::write_particles_vtp((fs::path(dir_) / "vtk" / name).string(), w.particles);
    pvd_particles_->add(w.time(), name);
}

void MillRunFolder::write_summary(const std::string& json) {
    io::write_file_atomic((fs::path(dir_) / "summary.json").string(), json + "\n");
}

} // namespace ms::sensors
