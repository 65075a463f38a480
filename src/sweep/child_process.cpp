#include "sweep/child_process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::sweep {

std::string ChildExit::describe() const {
    if (signal > 0) return fmt::format("killed by signal {} ({})", signal, ::strsignal(signal));
    return fmt::format("exit code {}", exit_code);
}

ChildProcess ChildProcess::spawn(const std::vector<std::string>& args, const std::string& log_path,
                                 int keep_fd) {
    // Everything the child needs is prepared before fork: between fork and
    // exec only async-signal-safe calls are allowed (the parent may have
    // other threads, e.g. MPI's).
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (const auto& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // Children share the machine with each other (and with whatever else
    // runs): OpenMP threads that spin at barriers while another process holds
    // the core slow a case down by an order of magnitude, so unless the user
    // chose a policy, children wait passively.
    std::vector<char*> envp;
    static char passive[] = "OMP_WAIT_POLICY=PASSIVE";
    bool has_policy = false;
    for (char** e = environ; *e; ++e) {
        envp.push_back(*e);
        has_policy = has_policy || std::strncmp(*e, "OMP_WAIT_POLICY=", 16) == 0;
    }
    if (!has_policy) envp.push_back(passive);
    envp.push_back(nullptr);
    const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) throw Error(fmt::format("{}: cannot open: {}", log_path, std::strerror(errno)));
    const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int err = errno;
        ::close(log_fd);
        if (devnull >= 0) ::close(devnull);
        throw Error(fmt::format("cannot start a child process: {}", std::strerror(err)));
    }
    if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent) ::_exit(125); // the sweep died before prctl took effect
        if (keep_fd >= 0) ::fcntl(keep_fd, F_SETFD, 0);
        if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
        ::dup2(log_fd, STDOUT_FILENO);
        ::dup2(log_fd, STDERR_FILENO);
        ::execve("/proc/self/exe", argv.data(), envp.data());
        const char msg[] = "millsense sweep: exec of /proc/self/exe failed\n";
        [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
        ::_exit(127);
    }
    ::close(log_fd);
    if (devnull >= 0) ::close(devnull);
    ChildProcess c;
    c.pid_ = pid;
    return c;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
    if (this != &o) {
        this->~ChildProcess();
        pid_ = o.pid_;
        o.pid_ = -1;
    }
    return *this;
}

// A child still running when its owner goes (the sweep unwinding from an
// error) gets SIGTERM first: a simulate then writes its checkpoint and exits,
// so the next sweep continues it. SIGKILL only if it has not exited after a
// minute (a checkpoint of the largest SetupD100 case takes about a second).
ChildProcess::~ChildProcess() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int k = 0; k < 600; ++k) {
        const pid_t r = ::waitpid(pid_, &status, WNOHANG);
        if (r == pid_ || (r < 0 && errno != EINTR)) {
            pid_ = -1;
            return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::kill(pid_, SIGKILL);
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
}

void ChildProcess::signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
}

std::optional<ChildExit> ChildProcess::poll() {
    if (pid_ <= 0) return std::nullopt;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == 0 || (r < 0 && errno == EINTR)) return std::nullopt;
    ChildExit e;
    if (r < 0) {
        e.exit_code = 126; // lost (should not happen: only we reap our children)
    } else if (WIFEXITED(status)) {
        e.exit_code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        e.signal = WTERMSIG(status);
    }
    pid_ = -1;
    return e;
}

std::string command_text(const std::vector<std::string>& args) {
    std::string out;
    for (const auto& a : args) {
        if (!out.empty()) out += ' ';
        const bool plain =
            !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789-_./=:,+@%") == std::string::npos;
        if (plain) {
            out += a;
        } else {
            out += '\'';
            for (char ch : a)
                out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
            out += '\'';
        }
    }
    return out;
}

std::string file_tail(const std::string& path, int n_lines) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return "";
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    while (!s.empty() && s.back() == '\n')
        s.pop_back();
    std::size_t start = s.size();
    for (int i = 0; i < n_lines; ++i) {
        const auto nl = start == 0 ? std::string::npos : s.rfind('\n', start - 1);
        if (nl == std::string::npos) return s;
        start = nl;
    }
    return s.substr(start + 1);
}

} // namespace ms::sweep
