// Robust long runs (issue 6 items 1-3) on the millsense binary: a mill run
// stopped by SIGINT or killed with kill -9 and resumed writes the same
// signals.csv, byte for byte, as an uninterrupted run; a kill leaves only
// parsable files; a time step far too large stops the run with exit code 2,
// a diagnostic, the last good checkpoint and the signals before it.
//
// The case is cases/quick.toml cut short: 127 balls (mass_scale 0.1), settle
// and ramp 0.1 s, window from the first revolution boundary 0.2 s after the
// ramp, one revolution: 3.9 s simulated, 36,000 steps, a few seconds of wall.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/case_spec.hpp"
#include "io/csv_writer.hpp"
#include "io/file_util.hpp"
#include "quick_run.hpp"
#include "run/progress.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace ms;

namespace {

const std::vector<std::string> kShortCase{"--set",     "schedule.settle_s=0.1",
                                          "--set",     "schedule.ramp_s=0.1",
                                          "--set",     "schedule.steady_start_s=0.2",
                                          "--set",     "schedule.revolutions=1",
                                          "--set",     "operating.mass_scale=0.1",
                                          "--set",     "sensors.sample_rate_hz=2000",
                                          "--set",     "sensors.all_lifters=false",
                                          "--set",     "output.checkpoint_interval_s=0.5",
                                          "--threads", "2",
                                          "--quiet"};

std::string case_path() {
    return std::string(MILLSENSE_SOURCE_DIR) + "/cases/quick.toml";
}

struct Scratch {
    fs::path root;
    Scratch() {
        root = fs::temp_directory_path() / ("ms_mill_resume_" + std::to_string(::getpid()));
        fs::remove_all(root);
        fs::create_directories(root);
    }
    ~Scratch() { // at exit; kept for a look when a test failed
        if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(root);
    }
    std::string dir(const std::string& name) const { return (root / name).string(); }
};

/// Start millsense with args (stdout and stderr to log); returns the pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> all{e2e::binary()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("cannot start " + all[0]);
    return pid;
}

/// Exit code, or 128 + signal when killed.
int wait_for(pid_t pid) {
    int st = 0;
    ::waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

int run_to_end(const std::vector<std::string>& args, const std::string& log) {
    return wait_for(spawn(args, log));
}

std::vector<std::string> simulate_args(const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> a{"simulate", case_path(), "--out", out, "--force"};
    a.insert(a.end(), kShortCase.begin(), kShortCase.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

std::string text_of(const std::string& path) {
    return fs::exists(path) ? io::read_file(path) : std::string();
}

std::size_t count_lines(const std::string& path) {
    const std::string t = text_of(path);
    return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
}

/// A value of the checkpoint's text header ("time_s", "signal_rows"), -1 if none yet.
double checkpoint_value(const std::string& dir, const std::string& key) {
    std::istringstream in(text_of(dir + "/checkpoint.bin").substr(0, 400));
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key + " ", 0) == 0) return std::stod(line.substr(key.size() + 1));
    return -1;
}

/// Poll until cond() holds; false if the process ended or 120 s passed first.
bool wait_until(pid_t pid, const std::function<bool()>& cond) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
        if (cond()) return true;
        int st = 0;
        if (::waitpid(pid, &st, WNOHANG) == pid) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

/// summary.json values that must agree between an uninterrupted and a resumed
/// run: all but the wall-clock ones (times, speed, phase shares) and the resumed flag.
void expect_same_summary(const std::string& a, const std::string& b) {
    nlohmann::json ja = e2e::read_json(a), jb = e2e::read_json(b);
    for (const char* k : {"wall_s", "wall_s_this_sitting", "particle_steps_per_s", "phase_share",
                          "thread_governor", "resumed"})
        ja.erase(k), jb.erase(k);
    EXPECT_EQ(ja, jb) << "summary.json of the resumed run differs: " << ja.dump() << "\nvs\n" << jb.dump();
}

/// One folder for the whole test process (the reference run is shared).
const Scratch& scratch() {
    static const Scratch s;
    return s;
}

const std::string& reference_run(const Scratch& s) {
    static std::string dir; // one uninterrupted run per test process
    if (dir.empty()) {
        const std::string d = s.dir("reference");
        if (run_to_end(simulate_args(d), d + ".log") != 0) throw std::runtime_error("reference run failed");
        dir = d;
    }
    return dir;
}

} // namespace

TEST(MillResume, SigintCheckpointsAndResumeIsByteIdentical) {
    const Scratch& s = scratch();
    const std::string ref = reference_run(s), dir = s.dir("sigint");
    const pid_t pid = spawn(simulate_args(dir), dir + ".log");
    // 3000 rows at 2 kHz: t = 1.5 s, in the middle of the transient
    ASSERT_TRUE(wait_until(pid, [&] { return count_lines(dir + "/signals.csv") > 3000; }))
        << "the run ended before it could be interrupted";
    ::kill(pid, SIGINT);
    EXPECT_EQ(wait_for(pid), 128 + SIGINT);
    EXPECT_TRUE(fs::exists(dir + "/checkpoint.bin"));
    EXPECT_FALSE(fs::exists(dir + "/summary.json"));
    EXPECT_NE(text_of(dir + "/log.txt").find("stopped by signal 2"), std::string::npos);

    ASSERT_EQ(run_to_end({"simulate", "--resume", dir, "--threads", "2", "--quiet"}, dir + ".resume.log"), 0)
        << text_of(dir + ".resume.log");
    EXPECT_TRUE(text_of(ref + "/signals.csv") == text_of(dir + "/signals.csv"))
        << "signals.csv of the resumed run is not byte-identical to the uninterrupted run's";
    EXPECT_TRUE(text_of(ref + "/front_view.csv") == text_of(dir + "/front_view.csv"));
    expect_same_summary(ref + "/summary.json", dir + "/summary.json");

    // a complete run is not resumed a second time
    EXPECT_EQ(run_to_end({"simulate", "--resume", dir}, dir + ".again.log"), 1);
    EXPECT_NE(text_of(dir + ".again.log").find("the run is complete"), std::string::npos);
}

TEST(MillResume, KillNineLeavesParsableFilesAndResumeCompletesIt) {
    const Scratch& s = scratch();
    const std::string ref = reference_run(s), dir = s.dir("kill9");
    const pid_t pid = spawn(simulate_args(dir), dir + ".log");
    // inside the analysis window (from t = 2.04 s), with rows past the checkpoint
    ASSERT_TRUE(wait_until(pid, [&] {
        const double rows = checkpoint_value(dir, "signal_rows");
        return checkpoint_value(dir, "time_s") >= 2.5 &&
               static_cast<double>(count_lines(dir + "/signals.csv")) > rows + 100;
    })) << "the run ended before it could be killed";
    ::kill(pid, SIGKILL);
    EXPECT_EQ(wait_for(pid), 128 + SIGKILL);

    // everything on disk parses
    const io::CsvTable sig = io::read_csv(dir + "/signals.csv"); // throws on a malformed complete row
    EXPECT_GE(static_cast<double>(sig.rows()), checkpoint_value(dir, "signal_rows"));
    for (const auto& col : sig.data)
        ASSERT_EQ(col.size(), sig.rows());
    const std::string log = text_of(dir + "/log.txt");
    EXPECT_NE(log.find("millsense mill run"), std::string::npos);
    EXPECT_EQ(log.back(), '\n'); // whole lines only
    EXPECT_NO_THROW((void)io::load_case(dir + "/case.resolved.toml"));
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string p = e.path().string();
        if (e.path().extension() == ".json") {
            EXPECT_NO_THROW((void)e2e::read_json(p)) << p;
        } else if (e.path().extension() == ".csv") {
            EXPECT_NO_THROW((void)io::read_csv(p)) << p;
        }
    }
    EXPECT_FALSE(fs::exists(dir + "/summary.json")); // written only at the end, atomically

    ASSERT_EQ(run_to_end({"simulate", "--resume", dir, "--threads", "2", "--quiet"}, dir + ".resume.log"), 0)
        << text_of(dir + ".resume.log");
    EXPECT_TRUE(text_of(ref + "/signals.csv") == text_of(dir + "/signals.csv"))
        << "signals.csv after kill -9 and resume is not byte-identical to the uninterrupted run's";
    expect_same_summary(ref + "/summary.json", dir + "/summary.json");
}

TEST(MillHealth, TooLargeTimeStepStopsWithDiagnosticExitTwoAndKeepsTheGoodCheckpoint) {
    // dt = 5e-4 s is 0.94 of the Rayleigh time (the automatic step is 0.2 of
    // it): Hertz impacts last two steps and gain energy until the state is not
    // finite, about 1.5 s into the run
    const Scratch& s = scratch();
    const std::string dir = s.dir("unstable");
    const std::vector<std::string> bad{"--set", "simulation.dt_s=5e-4", "--set", "operating.mass_scale=0.05"};
    // an older run's results in the folder: --force removes them (a crash of
    // the new run must not leave them beside its signals), a sweep's file stays
    fs::create_directories(dir + "/analysis");
    io::write_file_atomic(dir + "/analysis/analysis.json", "{}");
    io::write_file_atomic(dir + "/front_view.csv", "x\n");
    io::write_file_atomic(dir + "/summary.json", R"({"status": "completed"})");
    io::write_file_atomic(dir + "/sweep.log", "kept\n");
    ASSERT_EQ(run_to_end(simulate_args(dir, bad), dir + ".log"), 2) << text_of(dir + ".log");
    EXPECT_FALSE(fs::exists(dir + "/analysis"));
    EXPECT_EQ(text_of(dir + "/sweep.log"), "kept\n");
    const nlohmann::json j = e2e::read_json(dir + "/summary.json");
    EXPECT_EQ(j["status"], "failed");
    const nlohmann::json& d = j["diagnostic"];
    EXPECT_GT(d["step"].get<std::uint64_t>(), 0u);
    EXPECT_LT(d["particle_id"].get<std::uint64_t>(), j["ball_count"].get<std::uint64_t>());
    const std::string msg = d["message"];
    EXPECT_NE(msg.find("particle " + std::to_string(d["particle_id"].get<std::uint64_t>())),
              std::string::npos);
    EXPECT_NE(msg.find("time step too large for the stiffness"), std::string::npos) << msg;
    EXPECT_NE(text_of(dir + "/log.txt").find("instability at step"), std::string::npos);
    // the last good checkpoint and the signals up to the last passed check are kept, nothing else
    ASSERT_FALSE(j["last_checkpoint_s"].is_null());
    EXPECT_LT(j["last_checkpoint_s"].get<double>(), d["time_s"].get<double>());
    EXPECT_DOUBLE_EQ(checkpoint_value(dir, "time_s"), j["last_checkpoint_s"].get<double>());
    const io::CsvTable sig = io::read_csv(dir + "/signals.csv");
    EXPECT_EQ(sig.rows(), j["signal_rows"].get<std::size_t>());
    for (const auto& col : sig.data)
        for (double v : col)
            ASSERT_TRUE(std::isfinite(v));
    EXPECT_FALSE(fs::exists(dir + "/front_view.csv"));

    // the kept checkpoint is sound: resuming reaches the same instability, deterministically
    ASSERT_EQ(run_to_end({"simulate", "--resume", dir, "--quiet"}, dir + ".resume.log"), 2);
    EXPECT_EQ(e2e::read_json(dir + "/summary.json")["diagnostic"]["step"], d["step"]);

    // a checkpoint is refused for an edited case
    std::string toml = text_of(dir + "/case.resolved.toml");
    const std::string seed = "seed = 12345";
    ASSERT_NE(toml.find(seed), std::string::npos);
    toml.replace(toml.find(seed), seed.size(), "seed = 54321");
    io::write_file_atomic(dir + "/case.resolved.toml", toml);
    EXPECT_EQ(run_to_end({"simulate", "--resume", dir}, dir + ".edited.log"), 1);
    EXPECT_NE(text_of(dir + ".edited.log").find("written for another case"), std::string::npos)
        << text_of(dir + ".edited.log");
}

// bench --from times a run's own state: the interrupted run's checkpoint is
// loaded (same case fingerprint), stepped, and reported; --skin rebuilds the
// lists for the new skin first. A folder without a checkpoint is refused.
TEST(MillBench, FromRunFolderTimesItsCheckpointState) {
    const Scratch& s = scratch();
    const std::string dir = s.dir("bench_from");
    const pid_t pid = spawn(simulate_args(dir), dir + ".log");
    ASSERT_TRUE(wait_until(pid, [&] { return checkpoint_value(dir, "time_s") >= 1.0; }))
        << "the run ended before it wrote a checkpoint";
    ::kill(pid, SIGINT);
    wait_for(pid);
    const double t_checkpoint = checkpoint_value(dir, "time_s");

    for (const std::string skin : {"", "1.0"}) {
        std::vector<std::string> args{"bench", "--from", dir, "--steps", "200", "--threads", "1", "--json"};
        if (!skin.empty()) args.insert(args.end(), {"--skin", skin});
        const std::string log = dir + ".bench" + skin + ".json";
        ASSERT_EQ(run_to_end(args, log), 0) << text_of(log);
        const nlohmann::json j = nlohmann::json::parse(text_of(log));
        EXPECT_NE(j["state"].get<std::string>().find(dir), std::string::npos);
        EXPECT_NE(j["state"].get<std::string>().find(fmt::format("t = {:.3f} s", t_checkpoint)),
                  std::string::npos)
            << j["state"];
        const auto& r = j["runs"][0];
        EXPECT_EQ(r["particles"].get<int>(), 127); // quick.toml at mass_scale 0.1
        EXPECT_EQ(r["steps"].get<int>(), 200);
        EXPECT_GT(r["particle_steps_per_s"].get<double>(), 0);
        EXPECT_GT(r["contacts_per_particle"].get<double>(),
                  0); // settled: the filling lattice at t = 0 has none
    }

    // the reference run is complete: its checkpoint is gone, and bench says so
    const std::string ref = reference_run(s);
    EXPECT_EQ(run_to_end({"bench", "--from", ref, "--steps", "10"}, ref + ".bench.log"), 1);
    EXPECT_NE(text_of(ref + ".bench.log").find("checkpoint"), std::string::npos)
        << text_of(ref + ".bench.log");
}

// A running mill run keeps RUN_DIR/progress.json (first after about a second,
// then every 10 s): simulated time, fraction, ETA and rate of this sitting.
// The sweep's status line reads the fraction; a completed run removes it.
TEST(MillProgress, ProgressJsonWhileRunningGoneWhenComplete) {
    const Scratch& s = scratch();
    const std::string dir = s.dir("progress");
    const pid_t pid = spawn(simulate_args(dir, {"--set", "schedule.revolutions=4"}), dir + ".log");
    ASSERT_TRUE(wait_until(pid, [&] { return fs::exists(dir + "/progress.json"); }))
        << "the run ended before its first progress report";
    const nlohmann::json j = nlohmann::json::parse(text_of(dir + "/progress.json"));
    EXPECT_GT(j["t_s"].get<double>(), 0);
    EXPECT_GT(j["fraction"].get<double>(), 0);
    EXPECT_LT(j["fraction"].get<double>(), 1);
    EXPECT_GE(j["eta_s"].get<double>(), 0);
    EXPECT_GT(j["particle_steps_per_s"].get<double>(), 0);
    const double f = run::progress_fraction(dir);
    EXPECT_GT(f, 0);
    EXPECT_LE(f, 1);
    EXPECT_EQ(run::progress_fraction(dir + "/absent"), -1);
    ASSERT_EQ(wait_for(pid), 0) << text_of(dir + ".log");
    EXPECT_FALSE(fs::exists(dir + "/progress.json"));
    EXPECT_TRUE(fs::exists(dir + "/summary.json"));
}

// bench makes the study state once and keeps it as a run folder named by the
// physics digest; a second call times the very same state (the same digest
// of the final state), and 1 and 2 threads agree to the bit. A 30 mm ball
// charge and a tenth of a revolution keep it to a second or two.
TEST(BenchState, MadeOnceKeptAndReused) {
    Scratch s;
    const std::string states = s.dir("bench_states");
    const std::vector<std::string> args{"bench", "--ball-diameter", "0.03", "--revolutions", "0.1", "--steps",
                                        "30",    "--state",         states, "--json"};
    auto json_of = [](const std::string& log) {
        std::istringstream in(text_of(log));
        std::string line, last;
        while (std::getline(in, line))
            if (!line.empty() && line[0] == '{') last = line;
        return nlohmann::json::parse(last);
    };
    ASSERT_EQ(run_to_end(args, states + ".1.log"), 0) << text_of(states + ".1.log");
    const auto first = json_of(states + ".1.log");
    std::vector<fs::path> kept;
    for (const auto& e : fs::directory_iterator(states))
        kept.push_back(e.path());
    ASSERT_EQ(kept.size(), 1u) << "one state folder, no temporary left";
    EXPECT_TRUE(fs::exists(kept[0] / "checkpoint.bin"));
    EXPECT_TRUE(fs::exists(kept[0] / "case.resolved.toml"));
    EXPECT_NE(kept[0].filename().string().find(first["physics_digest"].get<std::string>()),
              std::string::npos);
    const auto mtime = fs::last_write_time(kept[0] / "checkpoint.bin");

    ASSERT_EQ(run_to_end(args, states + ".2.log"), 0) << text_of(states + ".2.log");
    const auto second = json_of(states + ".2.log");
    EXPECT_EQ(fs::last_write_time(kept[0] / "checkpoint.bin"), mtime) << "the kept state was made again";
    ASSERT_EQ(first["runs"].size(), 2u);
    const std::string digest = first["runs"][0]["state_digest"];
    for (const auto* j : {&first, &second})
        for (const auto& r : (*j)["runs"]) {
            EXPECT_EQ(r["state_digest"], digest) << "threads " << r["threads"];
            EXPECT_GE(r["rebuilds_per_step"].get<double>(), 0.0);
            double sum = 0;
            for (const auto& [name, share] : r["phase_share"].items()) {
                EXPECT_GE(share.get<double>(), 0.0) << name;
                sum += share.get<double>();
            }
            EXPECT_EQ(r["phase_share"].size(), 5u);
            EXPECT_NEAR(sum, 1.0, 1e-9);
        }
}
