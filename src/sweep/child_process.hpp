#pragma once
// Child processes of the sweep: the same executable (/proc/self/exe) run with
// other arguments, stdout and stderr appended to a log file. A crash of a
// child never touches the sweep. A dying sweep (even by kill -9) sends its
// children SIGTERM (PR_SET_PDEATHSIG): a mill run then writes a checkpoint
// and exits, so no orphan keeps writing into a case folder, and the next
// sweep continues the run from that checkpoint.
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace ms::sweep {

/// How a child ended.
struct ChildExit {
    int exit_code = -1; // >= 0: exited with this code
    int signal = 0;     // > 0: killed by this signal
    bool ok() const { return exit_code == 0; }
    std::string describe() const; // "exit code 1", "killed by signal 11 (Segmentation fault)"
};

class ChildProcess {
  public:
    /// Start /proc/self/exe with args (args[0] is the program name shown in
    /// ps). Must be called from the thread that lives as long as the child
    /// should (the sweep's main thread): the death signal follows that thread.
    /// keep_fd (if >= 0) stays open in the child (the case lock: held for as
    /// long as the child lives, even if the sweep dies first).
    /// Throws ms::Error if the log cannot be opened or fork fails.
    static ChildProcess spawn(const std::vector<std::string>& args, const std::string& log_path,
                              int keep_fd = -1);

    ChildProcess() = default;
    ChildProcess(ChildProcess&& o) noexcept : pid_(o.pid_) { o.pid_ = -1; }
    ChildProcess& operator=(ChildProcess&& o) noexcept;
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;
    ~ChildProcess(); // a child still running: SIGTERM (it checkpoints), SIGKILL after a minute; reaped

    /// Non-blocking: the exit status once the child has ended, else nullopt.
    std::optional<ChildExit> poll();
    pid_t pid() const { return pid_; }
    /// Send a signal (no-op once the child has been reaped).
    void signal(int sig) const;

  private:
    pid_t pid_ = -1;
};

/// The shell-quoted command line (for logs).
std::string command_text(const std::vector<std::string>& args);
/// Last n lines of a text file ("" if it cannot be read).
std::string file_tail(const std::string& path, int n_lines);

} // namespace ms::sweep
