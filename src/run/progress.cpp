#include "run/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include <unistd.h>

#include <fmt/format.h>

#include "common/error.hpp"
#include "io/file_util.hpp"

namespace ms::run {

std::string format_duration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    if (s < 60) return fmt::format("{:.1f}s", s);
    const auto total = static_cast<long>(s + 0.5);
    if (total < 3600) return fmt::format("{}m{:02d}s", total / 60, total % 60);
    return fmt::format("{}h{:02d}m", total / 3600, (total % 3600) / 60);
}

Progress::Progress(double t_start_s, double t_end_s, RunLog* log, ProgressOptions opt)
    : t_start_(t_start_s), t_end_(t_end_s), log_(log), opt_(std::move(opt)),
      tty_(!opt_.force_plain && !opt_.quiet && ::isatty(STDERR_FILENO) == 1), start_(Clock::now()),
      last_line_(start_), last_file_(start_ - std::chrono::seconds(9)) { // the first progress.json after ~1 s
    if (log_ && tty_) log_->set_stderr_guard(&Progress::clear_line, this);
}

Progress::~Progress() {
    if (log_ && tty_) log_->set_stderr_guard(nullptr, nullptr);
    clear_line(this);
}

void Progress::clear_line(void* self) {
    auto* p = static_cast<Progress*>(self);
    if (p->line_shown_) {
        std::fputs("\r\033[K", stderr);
        p->line_shown_ = false;
    }
}

double Progress::elapsed_s() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

nlohmann::json Progress::status(double t_s, std::uint64_t particle_steps) const {
    const double el = elapsed_s();
    const double span = t_end_ - t_start_;
    const double here = std::clamp(span > 0 ? (t_s - t_start_) / span : 1.0, 0.0, 1.0);
    const double eta = here > 0 ? el * (1 - here) / here : NAN;
    const double rate = el > 0 ? static_cast<double>(particle_steps) / el : 0;
    nlohmann::json j = {{"t_s", t_s},
                        {"t_end_estimate_s", t_end_},
                        {"fraction", t_end_ > 0 ? std::clamp(t_s / t_end_, 0.0, 1.0) : 1.0},
                        {"eta_s", std::isfinite(eta) ? nlohmann::json(eta) : nlohmann::json()},
                        {"particle_steps_per_s", rate},
                        {"elapsed_this_sitting_s", el},
                        {"updated_unix_s", static_cast<double>(std::time(nullptr))}};
    if (note_) j["phase"] = note_();
    return j;
}

std::string Progress::line(double t_s, std::uint64_t particle_steps) const {
    const nlohmann::json j = status(t_s, particle_steps);
    const double eta = j["eta_s"].is_null() ? NAN : j["eta_s"].get<double>();
    std::string s = fmt::format("t = {:.3f}/{:.3f} s  {:3.0f} %  ETA {}  {:.2f} M particle-steps/s", t_s,
                                t_end_, 100 * j["fraction"].get<double>(), format_duration(eta),
                                j["particle_steps_per_s"].get<double>() * 1e-6);
    if (const std::string n = j.value("phase", std::string()); !n.empty()) s += "  " + n;
    return s;
}

void Progress::update(double t_s, std::uint64_t particle_steps) {
    if (++calls_ % 64 != 0) return; // the clock read is cheap, but not free
    const auto now = Clock::now();
    const double since_line = std::chrono::duration<double>(now - last_line_).count();
    const double since_file = std::chrono::duration<double>(now - last_file_).count();
    if (!opt_.json_path.empty() && since_file >= 10.0) {
        last_file_ = now;
        try {
            io::write_file_atomic(opt_.json_path, status(t_s, particle_steps).dump(2) + "\n");
        } catch (const Error&) {
            // progress is a courtesy: a full disk shows up where it matters (signals, checkpoints)
        }
    }
    if (since_line < (tty_ ? 0.5 : opt_.quiet ? 60.0 : 10.0)) return;
    last_line_ = now;
    if (tty_) {
        fmt::print(stderr, "\r\033[K{}", line(t_s, particle_steps));
        std::fflush(stderr);
        line_shown_ = true;
    } else if (log_) {
        log_->info(line(t_s, particle_steps));
    } else {
        fmt::print(stderr, "{}\n", line(t_s, particle_steps));
    }
}

void Progress::stop() {
    clear_line(this);
}

void Progress::finish(double t_s, std::uint64_t particle_steps) {
    clear_line(this);
    const std::string l =
        line(t_s, particle_steps) + fmt::format("  (wall {})", format_duration(elapsed_s()));
    if (log_)
        log_->info(l);
    else
        fmt::print(stderr, "{}\n", l);
}

std::string progress_path(const std::string& run_dir) {
    return (std::filesystem::path(run_dir) / "progress.json").string();
}

double progress_fraction(const std::string& run_dir) {
    try {
        const auto j = nlohmann::json::parse(io::read_file(progress_path(run_dir)));
        const double f = j.at("fraction").get<double>();
        return std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : -1;
    } catch (const std::exception&) {
        return -1;
    }
}

} // namespace ms::run
