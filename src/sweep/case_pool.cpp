#include "sweep/case_pool.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <list>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "io/case_spec.hpp"
#include "io/file_util.hpp"
#include "run/checkpoint.hpp"
#include "run/driver.hpp"
#include "run/progress.hpp"
#include "sweep/child_process.hpp"
#include "sweep/sweep_eta.hpp"
#include "sweep/sweep_state.hpp"

namespace fs = std::filesystem;

namespace ms::sweep {

namespace {
/// All of text to fd (O_APPEND), or ms::Error naming path and the reason.
void write_fully(int fd, const std::string& text, const std::string& path) {
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0)
            throw Error(fmt::format("{}: cannot write: {}", path, std::strerror(n < 0 ? errno : EIO)));
        done += static_cast<std::size_t>(n);
    }
}
} // namespace

SweepLog::SweepLog(const std::string& dir, std::string prefix)
    : prefix_(std::move(prefix)), path_((fs::path(dir) / "sweep.log").string()) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(fmt::format("{}: cannot open the sweep's log: {}", path_, std::strerror(errno)));
}

SweepLog::~SweepLog() {
    if (fd_ >= 0) ::close(fd_);
}

void SweepLog::line(const std::string& msg) {
    fmt::print(stderr, "{}sweep: {}\n", prefix_, msg);
    if (fd_ < 0) return;
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
    const std::string text = fmt::format("{} {}{}\n", stamp, prefix_, msg);
    // the sweep's record of what ran and failed: a line it does not take (a
    // full disk) stops the sweep, once; later lines go to stderr only
    try {
        write_fully(fd_, text, path_);
    } catch (const Error&) {
        ::close(fd_);
        fd_ = -1;
        throw;
    }
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// An exclusive lock on DIR/cases/<name>/.lock for as long as this process
/// runs the case: a second sweep started on the same folder skips the case
/// instead of writing into it at the same time.
class CaseLock {
  public:
    explicit CaseLock(const std::string& case_folder) {
        fd_ = ::open((case_folder + "/.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
            ::close(fd_);
            fd_ = -1;
            busy_ = true;
        }
    }
    ~CaseLock() {
        if (fd_ >= 0) ::close(fd_);
    }
    CaseLock(CaseLock&& o) noexcept : fd_(o.fd_), busy_(o.busy_) { o.fd_ = -1; }
    CaseLock(const CaseLock&) = delete;
    CaseLock& operator=(const CaseLock&) = delete;
    CaseLock& operator=(CaseLock&&) = delete;
    bool busy() const { return busy_; }
    int fd() const { return fd_; }

  private:
    int fd_ = -1;
    bool busy_ = false;
};

struct RunningCase {
    SweepCase c;
    CaseLock lock;
    ChildProcess proc;
    std::string step; // "simulate", "resume" (simulate --resume) or "analyze"
    Clock::time_point case_start, step_start;
    double simulate_wall_s = 0;
    double expected_cost = 0;  // ball-seconds (sweep_eta.hpp); 0: unknown
    double earlier_wall_s = 0; // wall time of earlier sittings (a resumed case's checkpoint)
};

std::vector<std::string> simulate_args(const SweepSpec& s, const SweepCase& c, const std::string& dir,
                                       int threads) {
    std::vector<std::string> a{"millsense",
                               "simulate",
                               s.base_case,
                               "--speed",
                               io::format_double(c.speed_frac),
                               "--fill",
                               io::format_double(c.fill_frac),
                               "--out",
                               dir,
                               "--threads",
                               std::to_string(threads),
                               "--quiet",
                               "--force"};
    for (const auto& kv : s.sets) {
        a.emplace_back("--set");
        a.push_back(kv);
    }
    return a;
}

/// The simulation's own wall time over all its sittings (summary.json
/// `wall_s`), for a DONE written without the sweep having timed the simulate
/// (an analysis-only retry, a reanalysis); 0 if unreadable.
double simulation_wall_s(const std::string& cdir) {
    try {
        return nlohmann::json::parse(io::read_file((fs::path(cdir) / "summary.json").string()))
            .value("wall_s", 0.0);
    } catch (const std::exception&) {
        return 0.0;
    }
}

std::vector<std::string> resume_args(const std::string& dir, int threads) {
    return {"millsense", "simulate", "--resume", dir, "--threads", std::to_string(threads), "--quiet"};
}

std::vector<std::string> analyze_args(const SweepSpec& s, const std::string& dir) {
    std::vector<std::string> a{"millsense", "analyze", dir};
    a.insert(a.end(), s.analyze_args.begin(), s.analyze_args.end());
    return a;
}

void append_to(const std::string& path, const std::string& text) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) throw Error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
    try {
        write_fully(fd, text, path);
    } catch (const Error&) {
        ::close(fd);
        throw;
    }
    if (::close(fd) != 0) throw Error(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
}

} // namespace

/// Every condition must be a valid case before anything starts: a fill
/// outside the mass table fails here in a second, not after hours.
void validate_cases(const SweepSpec& s, const std::vector<SweepCase>& cases) {
    for (const auto& c : cases) {
        try {
            const io::CaseSpec spec = load_sweep_case(s, c);
            if (!spec.mill)
                throw Error("the base case has no [mill] table: a sweep varies mill speed and fill");
        } catch (const Error& e) {
            throw Error(fmt::format("{}: condition {} (speed {}, fill {}): {}", s.source_path, c.name,
                                    c.speed_frac, c.fill_frac, e.what()));
        }
    }
}

namespace {

/// The pool: up to `jobs` cases at a time, each one simulate (or resume) then analyze.
class CasePool {
  public:
    CasePool(const SweepSpec& s, std::string dir, int jobs, int threads, bool reanalyze, SweepLog& log)
        : spec_(s), dir_(std::move(dir)), jobs_(jobs), threads_(threads), reanalyze_(reanalyze), log_(log) {}

    PoolResult run(const std::vector<SweepCase>& todo) {
        total_ = static_cast<int>(todo.size());
        start_ = Clock::now();
        prepare_eta(todo);
        auto last_report = start_;
        while ((next_ < todo.size() && !stop_) || !running_.empty()) {
            if (!stop_ && StopSignals::received()) {
                stop_ = StopSignals::received();
                log_.line(
                    fmt::format("signal {}: stopping; the running cases checkpoint and are continued by "
                                "the next sweep on this folder",
                                stop_));
                for (const auto& r : running_)
                    r.proc.signal(SIGTERM);
            }
            while (!stop_ && !base_changed_ && static_cast<int>(running_.size()) < jobs_ &&
                   next_ < todo.size()) {
                if (base_case_edited()) break;
                const std::size_t k = next_++;
                start(todo[k], k < costs_.size() ? costs_[k] : 0);
            }
            if (base_changed_ && running_.empty()) break;
            bool changed = false;
            for (auto it = running_.begin(); it != running_.end();) {
                if (auto e = it->proc.poll()) {
                    changed = true;
                    if (finish_step(*it, *e)) {
                        it = running_.erase(it);
                        continue;
                    }
                }
                ++it;
            }
            if (changed) {
                last_report = Clock::now();
            } else {
                if (seconds_since(last_report) > 60) {
                    log_.line(status());
                    last_report = Clock::now();
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
        }
        return {done_, failed_, busy_, stop_, base_changed_};
    }

  private:
    const SweepSpec& spec_;
    std::string dir_;
    int jobs_, threads_;
    bool reanalyze_; // --reanalyze: finished cases, analyze only
    SweepLog& log_;
    std::list<RunningCase> running_; // list: erasing never moves a running case
    int total_ = 0, done_ = 0, failed_ = 0, busy_ = 0;
    int stop_ = 0;      // signal that stopped the pool
    int finishing_ = 0; // 1 while the case being finished is still in running_
    struct Finishing {
        int& n;
        explicit Finishing(int& count) : n(count) { ++n; }
        ~Finishing() { --n; }
    };
    double done_wall_s_ = 0;
    Clock::time_point start_;
    std::size_t next_ = 0;           // next case of todo to start
    std::vector<double> costs_;      // expected cost of each todo case (empty: unknown, count cases)
    std::vector<double> left_after_; // left_after_[k]: sum of costs_[k..]
    EtaModel eta_before_, eta_now_;  // cases finished in earlier sittings / in this one
    bool base_changed_ = false;

    // Every case of a study must run on the same base case: an edit made
    // while the sweep runs stops new cases (the running ones finish).
    bool base_case_edited() {
        std::string now;
        try {
            now = file_digest(spec_.base_case);
        } catch (const std::exception&) {
            now = "unreadable";
        }
        if (now == spec_.base_case_digest) return false;
        base_changed_ = true;
        log_.line(fmt::format("the base case {} has changed since this sweep started: no new case is started "
                              "(the running ones finish). Restore the file and run the same command, or "
                              "start another --out",
                              spec_.base_case));
        return true;
    }

    /// Costs of the cases to run and the rate of those already finished: the
    /// ETA weighs each case by its balls and revolutions. Without them (a
    /// case that does not resolve here fails later with its own message) the
    /// ETA counts cases.
    void prepare_eta(const std::vector<SweepCase>& todo) {
        // a reanalysis costs seconds per case, unrelated to the simulate cost
        // model: its ETA is the mean time of the cases analysed so far
        costs_.clear();
        try {
            if (!reanalyze_) {
                costs_ = expected_case_costs(spec_, todo);
                eta_before_ = eta_from_finished(dir_, sweep_schedule(spec_));
            }
        } catch (const std::exception&) {
            costs_.clear();
        }
        left_after_.assign(costs_.size() + 1, 0.0);
        for (std::size_t k = costs_.size(); k-- > 0;)
            left_after_[k] = left_after_[k + 1] + costs_[k];
    }

    void start(const SweepCase& c, double expected_cost) {
        const std::string cdir = case_dir(dir_, c.name);
        try {
            fs::create_directories(cdir);
            CaseLock lock(cdir);
            if (lock.busy()) {
                ++busy_;
                log_.line(fmt::format("{} skipped: another sweep is running it right now", c.name));
                return;
            }
            // --reanalyze: the case loses its DONE while analyze rewrites
            // analysis/ (never a DONE beside a half-written analysis) and then
            // takes the analysis-only path below; stopped or failed, it is a
            // completed simulation without DONE, which the next sweep or the
            // same --reanalyze analyses again. The simulate wall time of DONE is kept.
            double kept_simulate_wall_s = -1;
            if (reanalyze_) {
                if (!simulation_completed(cdir)) { // changed since the list was made
                    ++busy_;
                    log_.line(fmt::format("{} not analysed again: its simulation is not complete", c.name));
                    return;
                }
                kept_simulate_wall_s = done_simulate_wall_s(c.name);
                fs::remove(done_path(dir_, c.name));
            }
            if (case_done(dir_, c.name)) { // finished by another process since the list was made
                ++done_;
                return;
            }
            fs::remove(failed_path(dir_, c.name));
            RunningCase r{c, std::move(lock), {}, "simulate", Clock::now(), Clock::now(),
                          0, expected_cost,   0};
            // A completed simulation whose analyze did not finish (the sweep was
            // stopped during it, or it failed) is only analysed again: its
            // checkpoint is gone, and "simulate --force" would redo hours.
            // An interrupted run with a checkpoint continues from it; anything
            // else starts afresh.
            if (simulation_completed(cdir)) {
                r.simulate_wall_s =
                    kept_simulate_wall_s >= 0 ? kept_simulate_wall_s : simulation_wall_s(cdir);
                launch(r, analyze_args(spec_, cdir));
            } else if (fs::exists(run::checkpoint_path(cdir))) {
                r.earlier_wall_s = run::checkpoint_wall_s(cdir);
                launch(r, resume_args(cdir, threads_));
            } else {
                io::write_file_atomic(case_log_path(dir_, c.name), "");
                launch(r, simulate_args(spec_, c, cdir, threads_));
            }
            running_.push_back(std::move(r));
        } catch (const std::exception&
                     e) { // ms::Error, and filesystem or JSON errors: this case fails, not the sweep
            fail({c.name, "start", "could not start", e.what()});
        }
    }

    /// DONE's simulate wall time, -1 without a readable DONE.
    double done_simulate_wall_s(const std::string& name) const {
        if (!case_done(dir_, name)) return -1;
        try {
            return nlohmann::json::parse(io::read_file(done_path(dir_, name))).value("simulate_wall_s", -1.0);
        } catch (const std::exception&) {
            return -1; // an unreadable DONE still marked a finished case: summary.json's time stands
        }
    }

    void launch(RunningCase& r, const std::vector<std::string>& args) {
        const std::string log_path = case_log_path(dir_, r.c.name);
        append_to(log_path, fmt::format("== millsense sweep: {}\n", command_text(args)));
        r.step = args[1] == "simulate" && args[2] == "--resume" ? "resume" : args[1];
        r.step_start = Clock::now();
        r.proc = ChildProcess::spawn(args, log_path, r.lock.fd());
    }

    /// True when the case is over (finished or failed).
    bool finish_step(RunningCase& r, const ChildExit& e) {
        const Finishing guard(finishing_);
        const std::string log_path = case_log_path(dir_, r.c.name);
        if (!e.ok() && stop_) { // interrupted on purpose: not a failure, the next sweep continues it
            log_.line(fmt::format("{} interrupted in {} ({})", r.c.name, r.step, e.describe()));
            return true;
        }
        try {
            // a resume that stopped on an instability would stop there again
            // from the start (the physics is deterministic): that is a failure
            if (!e.ok() && r.step == "resume" && e.exit_code != run::kExitUnstable) {
                log_.line(fmt::format("{}: resume failed ({}), running the case again from the start; log {}",
                                      r.c.name, e.describe(), log_path));
                launch(r, simulate_args(spec_, r.c, case_dir(dir_, r.c.name), threads_));
                return false;
            }
            if (!e.ok()) {
                fail({r.c.name, r.step, e.describe(), file_tail(log_path, 30)});
                return true;
            }
            if (r.step == "simulate" || r.step == "resume") {
                r.simulate_wall_s = seconds_since(r.step_start);
                launch(r, analyze_args(spec_, case_dir(dir_, r.c.name)));
                return false;
            }
            record_done(dir_, r.c, r.simulate_wall_s, seconds_since(r.step_start));
        } catch (const std::exception& ex) {
            fail({r.c.name, r.step, "could not continue", ex.what()});
            return true;
        }
        ++done_;
        const double wall = seconds_since(r.case_start);
        done_wall_s_ += wall;
        eta_now_.add(r.expected_cost, r.earlier_wall_s + wall);
        log_.line(fmt::format("{} done in {}  {}", r.c.name, run::format_duration(wall), status()));
        return true;
    }

    void fail(const CaseFailure& f) {
        ++failed_;
        try {
            record_failure(dir_, f);
        } catch (const std::exception& e) {
            log_.line(fmt::format("cannot record the failure of {}: {}", f.name, e.what()));
        }
        std::string tail;
        for (const auto& ln : split_last_lines(f.log_tail, 10))
            tail += "\n    | " + ln;
        log_.line(fmt::format("{} FAILED in {} ({})  {}; log {}:{}", f.name, f.step, f.status, status(),
                              case_log_path(dir_, f.name), tail));
    }

    static std::vector<std::string> split_last_lines(const std::string& s, std::size_t n) {
        std::vector<std::string> lines;
        std::size_t pos = 0;
        while (pos <= s.size() && !s.empty()) {
            const auto nl = s.find('\n', pos);
            lines.push_back(s.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos));
            if (nl == std::string::npos) break;
            pos = nl + 1;
        }
        if (lines.size() > n) lines.erase(lines.begin(), lines.end() - static_cast<long>(n));
        return lines;
    }

    /// Fraction of a running case's simulation done (its progress.json; -1
    /// before the first report); 1 once it has reached analyze.
    double fraction_done(const RunningCase& r) const {
        if (reanalyze_) return -1; // an analysis reports no progress: no "100 %" while it runs
        return r.step == "analyze" ? 1.0 : run::progress_fraction(case_dir(dir_, r.c.name));
    }

    double eta_s() const {
        const int left = total_ - done_ - failed_ - busy_;
        if (left == 0) return 0;
        const int par = std::max(1, std::min(jobs_, left));
        std::vector<RunningCost> running;
        for (const auto& r : running_)
            if (r.proc.pid() > 0)
                running.push_back(
                    {r.expected_cost, r.earlier_wall_s + seconds_since(r.case_start), fraction_done(r)});
        EtaModel m = EtaModel::choose(eta_before_, eta_now_);
        if (!m.known()) m = eta_from_running(running); // a first sitting: nothing has finished yet
        if (!costs_.empty() && m.known())
            return m.seconds_left(left_after_[std::min(next_, costs_.size())], running, par);
        if (done_ == 0) return -1; // unknown until a case has finished
        double running_s = 0;
        for (const auto& r : running_)
            if (r.proc.pid() > 0) running_s += seconds_since(r.case_start); // not the one finishing
        return std::max(0.0, (done_wall_s_ / done_ * left - running_s) / par);
    }

    std::string status() const {
        // each running case with how far it is ("c65-j35 76 %"), from its progress.json
        std::string which;
        for (const auto& r : running_) {
            if (r.proc.pid() <= 0) continue;
            const double f = fraction_done(r);
            which += fmt::format("{}{}", which.empty() ? ": " : ", ", r.c.name);
            if (f >= 0) which += fmt::format(" {:.0f} %", 100 * f);
        }
        return fmt::format("[{}/{} done, {} failed, {} running{}, elapsed {}, ETA {}]", done_, total_,
                           failed_, running_.size() - static_cast<std::size_t>(finishing_), which,
                           run::format_duration(seconds_since(start_)), run::format_duration(eta_s()));
    }
};

} // namespace

PoolResult run_cases(const SweepSpec& spec, const std::string& sweep_dir, const std::vector<SweepCase>& todo,
                     int jobs, int threads, SweepLog& log, bool reanalyze) {
    CasePool pool(spec, sweep_dir, jobs, threads, reanalyze, log);
    return pool.run(todo);
}

} // namespace ms::sweep
