#include "sensors/virtual_sensors.hpp"

#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/file_schema.hpp"
#include "mill/mill_measure.hpp"

namespace ms::sensors {

SensorLayout make_layout(const mill::MillMesh& mesh, const mill::MillGeometrySpec& geom,
                         const mill::SensorSpec& spec) {
    SensorLayout L;
    const int n = mesh.n_lifters;
    if (n <= 0) throw Error("the mill mesh has no lifters named lifter{i}_*: virtual sensors need them");
    const double pitch = 360.0 / n;
    auto add = [&](int lifter, double theta0) {
        SensorLayout::Sensor s;
        s.name = fmt::format("vs{}", L.sensors.size() + 1);
        s.lifter = lifter;
        s.theta0_deg = theta0;
        for (int f = 0; f < mill::kFacesPerLifter; ++f)
            s.sheets[f] = mesh.lifter_group(lifter, static_cast<mill::LifterFace>(f));
        s.geometry = mill::measure_sheets(mesh, lifter);
        L.sensors.push_back(s);
    };
    // Back-face angles at t = 0: the parametric drum's by construction, a user
    // mesh's measured from its lifter{i}_BF sheets.
    std::vector<double> bf(static_cast<std::size_t>(n));
    if (geom.user_stl.empty()) {
        for (int i = 0; i < n; ++i)
            bf[static_cast<std::size_t>(i)] = wrap_360(geom.first_lifter_back_face_deg + i * pitch);
    } else {
        bf = mill::back_face_angles_deg(mesh);
    }
    if (spec.all_lifters) {
        for (int i = 0; i < n; ++i)
            add(i, bf[static_cast<std::size_t>(i)]);
    } else {
        for (double th : spec.theta0_deg) {
            int best = -1;
            double best_gap = 0.5; // deg
            for (int i = 0; i < n; ++i) {
                const double gap = std::abs(std::remainder(th - bf[static_cast<std::size_t>(i)], 360.0));
                if (gap <= best_gap) best = i, best_gap = gap;
            }
            if (best < 0)
                throw Error(fmt::format(
                    "sensors.theta0_deg = {}: no lifter back face within 0.5 deg ({} lifters, "
                    "lifter 0 at {:.4g} deg{})",
                    th, n, bf[0], geom.user_stl.empty() ? fmt::format(", every {:.4g} deg", pitch) : ""));
            add(best, bf[static_cast<std::size_t>(best)]);
        }
    }
    for (std::size_t g = 0; g < mesh.group_names.size(); ++g)
        if (mesh.group_wall[g] == 0) L.ring_groups.push_back(static_cast<dem::GroupId>(mesh.first_group + g));
    L.cover1 = mesh.cover1_group();
    L.cover2 = mesh.cover2_group();
    return L;
}

SignalRecorder::SignalRecorder(SensorLayout layout, double interval_s, const dem::Kinematics& mill_motion)
    : layout_(std::move(layout)), interval_s_(interval_s), motion_(mill_motion) {
    acc_.assign(layout_.sensors.size() * 4 * kPerSheet + 3, 0.0);
}

std::vector<std::string> SignalRecorder::columns() const {
    std::vector<std::string> names;
    for (const auto& s : layout_.sensors)
        names.push_back(s.name);
    return schema::signals_columns(names); // sheet order of the accumulator: kSheetOrder
}

bool SignalRecorder::accumulate(const dem::World& w) {
    const double dt = w.dt();
    const auto& loads = w.group_loads();
    // the sheets turn with the mill about the z axis through the origin (mill frame)
    const double angle = motion_.angle_at(w.time()), ca = std::cos(angle), sa = std::sin(angle);
    std::size_t q = 0;
    for (const auto& s : layout_.sensors)
        for (std::size_t k = 0; k < s.sheets.size(); ++k) {
            const dem::GroupLoad& L = loads[s.sheets[k]];
            const Vec3& cb = s.geometry[k].centroid;
            const double cx = ca * cb.x - sa * cb.y, cy = sa * cb.x + ca * cb.y;
            acc_[q++] += L.force.x * dt;
            acc_[q++] += L.force.y * dt;
            acc_[q++] += L.force.z * dt;
            acc_[q++] += L.torque_axis * dt;
            acc_[q++] += (L.torque_axis - (cx * L.force.y - cy * L.force.x)) * dt;
        }
    acc_[q++] += ring_torque_nm(layout_, loads) * dt;
    acc_[q++] += loads[layout_.cover1].torque_axis * dt;
    acc_[q++] += loads[layout_.cover2].torque_axis * dt;
    t_acc_ += dt;
    // close the interval when the accumulated time reaches it (to half a step)
    if (t_acc_ + 0.5 * dt < interval_s_) return false;
    pending_ = SensorSample{};
    pending_.t_mid_s = t_start_ + 0.5 * t_acc_;
    pending_.mill_angle_rad = motion_.angle_at(pending_.t_mid_s);
    pending_.omega_rad_s = motion_.omega_at(pending_.t_mid_s);
    const std::size_t nsheet = layout_.sensors.size() * 4 * kPerSheet;
    pending_.sheet.resize(nsheet);
    for (std::size_t k = 0; k < nsheet; ++k)
        pending_.sheet[k] = acc_[k] / t_acc_;
    pending_.ring_tz_nm = acc_[nsheet] / t_acc_;
    pending_.cover1_tz_nm = acc_[nsheet + 1] / t_acc_;
    pending_.cover2_tz_nm = acc_[nsheet + 2] / t_acc_;
    std::fill(acc_.begin(), acc_.end(), 0.0);
    t_start_ = w.time();
    t_acc_ = 0;
    ready_ = true;
    return true;
}

SensorSample SignalRecorder::take() {
    ready_ = false;
    return std::move(pending_);
}

std::vector<double> SignalRecorder::state() const {
    std::vector<double> s{t_start_, t_acc_};
    s.insert(s.end(), acc_.begin(), acc_.end());
    return s;
}

void SignalRecorder::set_state(const std::vector<double>& s) {
    if (s.size() != acc_.size() + 2) throw Error("checkpoint sensor state does not match the sensor layout");
    t_start_ = s[0];
    t_acc_ = s[1];
    std::copy(s.begin() + 2, s.end(), acc_.begin());
}

std::string format_row(const SensorSample& s) {
    std::string r = fmt::format("{:.17g},{:.17g},{:.17g}", s.t_mid_s, s.mill_angle_rad, s.omega_rad_s);
    for (double v : s.sheet)
        r += fmt::format(",{:.10g}", v);
    r += fmt::format(",{:.10g},{:.10g},{:.10g}\n", s.ring_tz_nm, s.cover1_tz_nm, s.cover2_tz_nm);
    return r;
}

} // namespace ms::sensors
