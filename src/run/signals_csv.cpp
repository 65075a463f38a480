#include "run/signals_csv.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "run/binary_io.hpp"

namespace fs = std::filesystem;

namespace ms::run {
namespace {

bool finite_sample(const sensors::SensorSample& s) {
    bool ok = std::isfinite(s.ring_tz_nm) && std::isfinite(s.cover1_tz_nm) && std::isfinite(s.cover2_tz_nm);
    for (double v : s.sheet)
        ok = ok && std::isfinite(v);
    return ok;
}

dem::HealthReport non_finite_signal_report(const dem::World& w) {
    dem::HealthReport r;
    r.problem = dem::HealthProblem::NonFinite;
    r.step = w.step_count();
    r.time_s = w.time();
    r.what = "a virtual-sensor sample is not finite although every particle state is";
    r.likely_cause = dem::time_step_context(w);
    return r;
}

const std::vector<std::string> kComments{
    "millsense virtual-sensor signals. Forces: exerted BY the particles ON the sheet, N, global frame "
    "(z = drum axis, y up, gravity -y).",
    "*_tz_nm: z-torque about the drum axis of those contact forces (sum of r x F), N m.",
    "*_mc_nm: z-moment of those forces about the sheet's centroid (summary.json sensors[].sheets), N m: "
    "tz - (c x F)_z, c turned to the mill angle; its centre of pressure lies mc / F_N from the centroid.",
    "Each row is the mean over one sample interval; t_s is its midpoint, mill_angle_rad the drum angle there "
    "(angles from +x, counter-clockwise, growing with omega t)."};

} // namespace

SignalsCsv::SignalsCsv(sensors::SensorLayout layout, double interval_s, const dem::Kinematics& mill_motion)
    : rec_(std::move(layout), interval_s, mill_motion) {}

void SignalsCsv::begin(RunContext& ctx) {
    const std::string path = (fs::path(ctx.dir) / "signals.csv").string();
    if (ctx.resumed)
        csv_.reopen(path, rec_.columns(), restored_rows_);
    else
        csv_.create(path, kComments, rec_.columns());
}

void SignalsCsv::after_step(RunContext& ctx) {
    if (!rec_.accumulate(ctx.world)) return;
    const sensors::SensorSample s = rec_.take();
    if (!finite_sample(s)) {
        dem::HealthReport r = dem::check_health(ctx.world, ctx.limits);
        throw RunFailure(r.ok() ? non_finite_signal_report(ctx.world) : r);
    }
    row_.assign({s.t_mid_s, s.mill_angle_rad, s.omega_rad_s});
    row_.insert(row_.end(), s.sheet.begin(), s.sheet.end());
    row_.insert(row_.end(), {s.ring_tz_nm, s.cover1_tz_nm, s.cover2_tz_nm});
    csv_.hold(row_);
}

std::string SignalsCsv::discard(RunContext&) {
    const std::size_t dropped = csv_.discard();
    return fmt::format("{} signal rows ({} later rows dropped)", csv_.rows(), dropped);
}

void SignalsCsv::finish(RunContext&, nlohmann::json& summary) {
    csv_.commit();
    summary["signal_rows"] = csv_.rows();
}

void SignalsCsv::report(nlohmann::json& summary) const {
    summary["signal_rows"] = csv_.rows();
}

void SignalsCsv::save(std::ostream& o) const {
    put_vec(o, rec_.state());
    put<std::uint64_t>(o, csv_.rows());
}

void SignalsCsv::restore(std::istream& i) {
    rec_.set_state(get_vec(i));
    restored_rows_ = get<std::uint64_t>(i);
}

} // namespace ms::run
