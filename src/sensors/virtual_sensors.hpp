#pragma once
// Virtual sensors (paper §4.1): per-sheet force signals of selected lifters
// and the axial torques on the ring and the covers. They read the engine's
// per-group loads after every step and integrate them over the sample
// interval, so each sample is the interval's mean force: impulse preserving,
// short impacts are neither lost nor aliased.
#include <array>
#include <string>
#include <vector>

#include "dem/world.hpp"
#include "mill/mill_measure.hpp"
#include "mill/mill_mesh.hpp"
#include "mill/mill_spec.hpp"

namespace ms::sensors {

/// Which groups a run records. Sheet order within a sensor: FF, BF, TF, AL
/// (the order of mill::LifterFace).
struct SensorLayout {
    struct Sensor {
        std::string name;      // "vs1", ...
        int lifter = 0;        // lifter index in the mesh
        double theta0_deg = 0; // back-face angle at t = 0
        std::array<dem::GroupId, 4> sheets{};
        /// Each sheet's centroid and mean normal, measured from the mesh (body
        /// frame, t = 0): the point the sheet's moment is recorded about, and
        /// the analysis's face frames and lever arms (`--frames mesh`).
        std::array<mill::SheetGeometry, 4> geometry{};
    };
    std::vector<Sensor> sensors;
    std::vector<dem::GroupId> ring_groups; // every group of the ring wall
    dem::GroupId cover1 = 0, cover2 = 0;
};

/// Axial torque on the whole ring (sum over its groups, in layout order), N m.
inline double ring_torque_nm(const SensorLayout& layout, const std::vector<dem::GroupLoad>& loads) {
    double ring = 0;
    for (dem::GroupId g : layout.ring_groups)
        ring += loads[g].torque_axis;
    return ring;
}

/// Sensors at the lifters whose back faces start at spec.theta0_deg (each must
/// be within 0.5 deg of a lifter's back face), or every lifter when
/// spec.all_lifters. Throws ms::Error otherwise.
SensorLayout make_layout(const mill::MillMesh& mesh, const mill::MillGeometrySpec& geom,
                         const mill::SensorSpec& spec);

/// Recorded quantities per sheet, in signals.csv order (schema::kSheetComponents):
/// the force (x, y, z), its z-torque about the drum axis, and its z-moment
/// about the sheet's centroid (tz - (c x F)_z with the centroid c turned to
/// the mill angle of the step): a sheet's centre of pressure.
inline constexpr std::size_t kPerSheet = 5;

/// One sample: means over [t_start, t_end).
struct SensorSample {
    double t_mid_s = 0, mill_angle_rad = 0, omega_rad_s = 0;
    std::vector<double> sheet; // per sensor, per sheet: fx, fy, fz, tz, mc (N, N m)
    double ring_tz_nm = 0, cover1_tz_nm = 0, cover2_tz_nm = 0;
};

class SignalRecorder {
  public:
    SignalRecorder(SensorLayout layout, double interval_s, const dem::Kinematics& mill_motion);
    /// Column names of signals.csv, in row order.
    std::vector<std::string> columns() const;
    /// Add the last step's group loads (weight dt). Returns true when a sample
    /// interval has completed; then take() gives it.
    bool accumulate(const dem::World& w);
    SensorSample take();
    const SensorLayout& layout() const { return layout_; }
    /// Accumulator state for checkpoints (exact continuation of a partial interval).
    std::vector<double> state() const;
    void set_state(const std::vector<double>& s);

  private:
    SensorLayout layout_;
    double interval_s_;
    dem::Kinematics motion_;
    double t_start_ = 0, t_acc_ = 0;
    std::vector<double> acc_; // impulse sums
    bool ready_ = false;
    SensorSample pending_;
};

/// Format a sample as one CSV row (full precision, round-trips exactly).
std::string format_row(const SensorSample& s);

} // namespace ms::sensors
