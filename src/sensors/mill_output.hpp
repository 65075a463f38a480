#pragma once
// The run folder of a mill job and the window sums behind summary.json.
#include <memory>
#include <string>
#include <vector>

#include "dem/world.hpp"
#include "io/csv_writer.hpp"
#include "io/run_folder.hpp"
#include "io/vtk_writer.hpp"
#include "mill/mill_mesh.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::sensors {

struct WindowResult {
    double p_ring_w = 0, p_cover1_w = 0, p_cover2_w = 0; // -mean(tz) * omega
    double drive_power_w = 0;                            // mean power delivered by the walls (engine counter)
    double dissipation_w = 0;                            // mean power dissipated in contacts
    double energy_change_w = 0; // d(kinetic + potential)/dt over the window (~0 in steady state)
    double mean_overlap_ratio = 0, max_overlap_ratio = 0;
};

/// Sums over the analysis window: torques (for P_DEM, eqs. 4-7), energy
/// counters and overlap statistics.
class WindowSums {
  public:
    void begin(const dem::World& w);
    void add_step(const dem::World& w, const SensorLayout& layout, double dt);
    WindowResult result(const dem::World& w, double omega_rad_s) const;
    /// Every sum, exactly (checkpoints); counts are stored as doubles (exact below 2^53).
    std::vector<double> state() const;
    void set_state(const std::vector<double>& s);

  private:
    double t0_ = 0, time_ = 0, ring_ = 0, c1_ = 0, c2_ = 0;
    double drive0_ = 0, diss0_ = 0, mech0_ = 0;
    double overlap_sum_ = 0, overlap_max_ = 0;
    std::size_t overlap_n_ = 0, steps_ = 0;
};

/// Run folder: refuses to write into a folder that holds a run unless forced;
/// the log and signals are appended and flushed as they grow, everything else
/// is written to a temporary name and renamed.
class MillRunFolder {
  public:
    /// resume: continue the run in dir (no marker check, the log is appended to).
    MillRunFolder(const std::string& dir, bool force, bool resume = false);
    const std::string& dir() const { return dir_; }
    void log(const std::string& line);
    /// The log itself (timestamped lines in log.txt, echoed to stderr; the progress line clears first).
    io::RunLog& run_log() { return log_; }
    void write_case(const std::string& toml);
    void write_geometry(const mill::MillMesh& mesh);
    void open_signals(const std::vector<std::string>& columns);
    /// Resume: cut signals.csv back to its first `rows` data rows (rows written
    /// after the checkpoint, and a partial last line, go) and append from there.
    void reopen_signals(const std::vector<std::string>& columns, std::uint64_t rows);
    /// Rows are held back until commit_signals(): the run commits after each
    /// passed health check, so signals.csv only ever holds rows of a state
    /// known to be sound, and a failed run drops the rest (discard_signals).
    void append_signal(const SensorSample& s);
    /// Write the held rows with one write() (whole lines: a kill -9 leaves complete rows).
    void commit_signals();
    /// Drop the held rows; returns how many.
    std::size_t discard_signals();
    /// Rows in signals.csv (committed).
    std::uint64_t signal_rows() const { return signal_rows_; }
    /// Commit and close.
    void close_signals();
    void write_front_view(const std::string& csv);
    /// Time-averaged force per triangle over the window (Fig. 4b "nodal forces").
    void write_mesh_average(const dem::World& w, const mill::MillMesh& mesh);
    void write_particles_vtk(const dem::World& w);
    /// One frame of the particle series vtk/particles_NNNNNN.vtp, listed in
    /// vtk/particles.pvd (rewritten atomically; on resume frames after the
    /// checkpoint time are dropped from the index first).
    void write_particles_frame(const dem::World& w, std::uint64_t index, bool resumed);
    void write_summary(const std::string& json);

  private:
    std::string dir_;
    io::RunLog log_;
    std::unique_ptr<io::CsvAppender> signals_;
    std::unique_ptr<io::PvdSeries> pvd_particles_;
    std::vector<double> held_; // rows not yet committed, flattened
    std::size_t held_rows_ = 0;
    std::uint64_t signal_rows_ = 0;
};

} // namespace ms::sensors
