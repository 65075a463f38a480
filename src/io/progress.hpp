#pragma once
// Progress of a run. On a terminal: one line redrawn in place,
//   t = 0.512/2.000 s  37 %  ETA 1m12s  4.1 M particle-steps/s
// otherwise (a log file, CI): the same text as a log line every ~10 s.
#include <chrono>
#include <cstdint>
#include <string>

#include "io/run_folder.hpp"

namespace ms::io {

std::string format_duration(double seconds); // "1m12s", "2h03m", "8.2s"

class Progress {
  public:
    /// log may be null (progress then goes to stderr only).
    Progress(double t_start_s, double t_end_s, RunLog* log, bool force_plain = false);
    ~Progress();
    /// Cheap to call every step: reads the clock, prints only when due.
    void update(double t_s, std::uint64_t particle_steps);
    /// Final line (always printed).
    void finish(double t_s, std::uint64_t particle_steps);
    double elapsed_s() const;
    std::string line(double t_s, std::uint64_t particle_steps) const;
    static void clear_line(void* self);

  private:
    using Clock = std::chrono::steady_clock;
    double t_start_, t_end_;
    RunLog* log_;
    bool tty_;
    Clock::time_point start_, last_print_;
    bool line_shown_ = false;
    std::uint32_t calls_ = 0;
};

} // namespace ms::io
