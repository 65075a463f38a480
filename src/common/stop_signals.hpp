#pragma once
// SIGINT/SIGTERM as a request to stop cleanly. A run (simulate, generic or
// mill) and the sweep install this for as long as their loop runs: the handler
// only records the signal, and the loop reads it after each step, writes its
// checkpoint and exits 128 + signal. The previous handlers come back when the
// guard goes out of scope. One guard at a time per process (the handler is
// process-wide, as signals are).
#include <csignal>

namespace ms {

namespace detail {
inline volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" inline void ms_on_stop_signal(int sig) {
    g_stop_signal = sig;
}
} // namespace detail

class StopSignals {
  public:
    StopSignals() {
        detail::g_stop_signal = 0;
        old_int_ = std::signal(SIGINT, detail::ms_on_stop_signal);
        old_term_ = std::signal(SIGTERM, detail::ms_on_stop_signal);
    }
    ~StopSignals() {
        std::signal(SIGINT, old_int_);
        std::signal(SIGTERM, old_term_);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;
    /// The signal received since the guard was installed, 0 if none.
    static int received() { return detail::g_stop_signal; }

  private:
    void (*old_int_)(int) = SIG_DFL;
    void (*old_term_)(int) = SIG_DFL;
};

} // namespace ms
