#include "io/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <unistd.h>

#include <fmt/format.h>

namespace ms::io {

std::string format_duration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    if (s < 60) return fmt::format("{:.1f}s", s);
    const auto total = static_cast<long>(s + 0.5);
    if (total < 3600) return fmt::format("{}m{:02d}s", total / 60, total % 60);
    return fmt::format("{}h{:02d}m", total / 3600, (total % 3600) / 60);
}

Progress::Progress(double t_start_s, double t_end_s, RunLog* log, bool force_plain)
    : t_start_(t_start_s), t_end_(t_end_s), log_(log), tty_(!force_plain && ::isatty(STDERR_FILENO) == 1),
      start_(Clock::now()), last_print_(start_) {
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

std::string Progress::line(double t_s, std::uint64_t particle_steps) const {
    const double el = elapsed_s();
    const double span = t_end_ - t_start_;
    const double frac = span > 0 ? std::clamp((t_s - t_start_) / span, 0.0, 1.0) : 1.0;
    const double eta = frac > 0 ? el * (1 - frac) / frac : NAN;
    const double rate = el > 0 ? static_cast<double>(particle_steps) / el : 0;
    return fmt::format("t = {:.3f}/{:.3f} s  {:.0f} %  ETA {}  {:.1f} M particle-steps/s", t_s, t_end_,
                       100 * frac, format_duration(eta), rate * 1e-6);
}

void Progress::update(double t_s, std::uint64_t particle_steps) {
    if (++calls_ % 64 != 0) return; // the clock read is cheap, but not free
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_print_).count();
    if (tty_ && since >= 0.5) {
        fmt::print(stderr, "\r\033[K{}", line(t_s, particle_steps));
        std::fflush(stderr);
        line_shown_ = true;
        last_print_ = now;
    } else if (!tty_ && since >= 10.0) {
        if (log_)
            log_->info(line(t_s, particle_steps));
        else
            fmt::print(stderr, "{}\n", line(t_s, particle_steps));
        last_print_ = now;
    }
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

} // namespace ms::io
