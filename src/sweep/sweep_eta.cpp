#include "sweep/sweep_eta.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "io/case_spec.hpp"
#include "io/file_util.hpp"
#include "mill/mill_scene.hpp"
#include "sweep/sweep_state.hpp"

namespace fs = std::filesystem;

namespace ms::sweep {

double expected_ball_seconds(int ball_count, double omega_rad_s, const mill::ScheduleSpec& schedule) {
    const double revolution_s = 2 * std::numbers::pi / omega_rad_s;
    const double transient_s =
        schedule.steady_start_s > 0 ? schedule.steady_start_s : kExpectedTransientRevolutions * revolution_s;
    // a window sized by its error runs at least min_revolutions (the running
    // case's own progress report corrects the estimate if it grows)
    const int revolutions = schedule.window_rel_stderr > 0 ? schedule.min_revolutions : schedule.revolutions;
    const double window_s = std::max(revolutions, 1) * revolution_s;
    return ball_count * (schedule.settle_s + schedule.ramp_s + transient_s + window_s);
}

std::vector<double> expected_case_costs(const SweepSpec& s, const std::vector<SweepCase>& cases) {
    std::vector<double> out;
    out.reserve(cases.size());
    for (const auto& c : cases) {
        const io::CaseSpec spec = load_sweep_case(s, c);
        if (!spec.mill) throw Error(fmt::format("{}: the base case has no [mill] table", s.base_case));
        // the scene's own route: a charge by size classes is a fraction of the built drum's
        // internal volume (resolving it without the volume threw, and the ETA was unknown)
        const mill::OperatingCondition op = mill::describe_mill_scene(*spec.mill).op;
        out.push_back(expected_ball_seconds(op.ball_count, op.omega_rad_s, spec.mill->schedule));
    }
    return out;
}

mill::ScheduleSpec sweep_schedule(const SweepSpec& s) {
    // the schedule does not depend on speed and fill: any condition of the grid tells it
    const std::vector<SweepCase> cases = sweep_cases(s);
    if (cases.empty()) return {};
    const io::CaseSpec spec = load_sweep_case(s, cases.front());
    if (!spec.mill) throw Error(fmt::format("{}: the base case has no [mill] table", s.base_case));
    return spec.mill->schedule;
}

void EtaModel::add(double expected_ball_seconds, double wall_s) {
    if (!(expected_ball_seconds > 0) || !(wall_s > 0)) return;
    cost_ += expected_ball_seconds;
    wall_ += wall_s;
    ++n_;
}

EtaModel EtaModel::choose(const EtaModel& earlier, const EtaModel& this_sitting) {
    if (this_sitting.n_ >= kMinCasesThisSitting) return this_sitting;
    EtaModel m = earlier;
    m.cost_ += this_sitting.cost_;
    m.wall_ += this_sitting.wall_;
    m.n_ += this_sitting.n_;
    return m;
}

double EtaModel::seconds_left(double left_cost, const std::vector<RunningCost>& running, int parallel) const {
    if (!known()) return -1;
    const double rate = wall_ / cost_; // wall seconds per expected ball-second
    double work = left_cost * rate;
    for (const auto& r : running)
        work += r.fraction >= 0 ? (1 - r.fraction) * r.cost * rate : std::max(0.0, r.cost * rate - r.spent_s);
    return work / std::max(1, parallel);
}

EtaModel eta_from_running(const std::vector<RunningCost>& running) {
    EtaModel m;
    for (const RunningCost& r : running)
        if (r.fraction >= kMinRunningFraction) m.add(r.fraction * r.cost, r.spent_s);
    return m;
}

EtaModel eta_from_finished(const std::string& sweep_dir, const mill::ScheduleSpec& schedule) {
    EtaModel m;
    const fs::path root = fs::path(sweep_dir) / "cases";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(root, ec)) {
        const std::string name = e.path().filename().string();
        if (!case_done(sweep_dir, name)) continue;
        try {
            const auto j = nlohmann::json::parse(io::read_file((e.path() / "summary.json").string()));
            m.add(expected_ball_seconds(j.at("ball_count").get<int>(), j.at("omega_rad_s").get<double>(),
                                        schedule),
                  j.at("wall_s").get<double>());
        } catch (const std::exception&) {
            // a summary without these keys (an older run) just does not count
        }
    }
    return m;
}

} // namespace ms::sweep
