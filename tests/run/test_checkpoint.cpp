// The one checkpoint container (run/checkpoint.hpp): a mill run's observers
// round-trip exactly, a continued World is bitwise the uninterrupted one, and
// a checkpoint of an older format, another version, physics, case or kind of
// scene, with a section missing, or cut, is refused with a message that says
// what to do.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/build_info.hpp"
#include "common/error.hpp"
#include "io/csv_writer.hpp"
#include "io/file_util.hpp"
#include "run/checkpoint.hpp"
#include "run/mill_job.hpp"
#include "run/mill_window.hpp"
#include "run/signals_csv.hpp"

namespace fs = std::filesystem;
using namespace ms;
using namespace ms::run;
using namespace ms::sensors;

namespace {

struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("ms_ckpt_" + std::to_string(::getpid()) + "_" +
                                            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string str() const { return path.string(); }
};

io::CaseSpec tiny_case() {
    const std::string src = MILLSENSE_SOURCE_DIR;
    return io::load_case(src + "/cases/quick.toml", {{"operating.mass_scale", "0.02"},
                                                     {"schedule.settle_s", "0.01"},
                                                     {"schedule.ramp_s", "0.01"},
                                                     {"schedule.steady_start_s", "0.001"}});
}

/// A set-up mill world of the tiny case with the mill run's observers, in
/// the driver's order, writing into its own folder.
struct TinyRun {
    io::CaseSpec spec = tiny_case();
    TempDir dir;
    dem::World w;
    mill::MillScene sc;
    io::RunLog log;
    std::vector<std::unique_ptr<Observer>> obs;
    MillPhases* phases = nullptr;
    std::unique_ptr<RunContext> ctx;
    explicit TinyRun(bool resumed = false) {
        sc = build_mill_world(spec, w);
        w.setup(mill_settings(spec));
        const auto& m = *spec.mill;
        const auto layout = make_layout(sc.mesh, m.geometry, m.sensors);
        auto ph = std::make_unique<MillPhases>(sc, m, layout);
        phases = ph.get();
        obs.push_back(std::make_unique<SignalsCsv>(layout, 1.0 / m.sensors.sample_rate_hz, sc.motion));
        obs.push_back(std::make_unique<FrontViewSampler>(*phases, 0.5 * m.geometry.diameter_m,
                                                         2 * sc.op.ball_radius_m, m.geometry.length_m));
        obs.push_back(std::move(ph));
        ctx = std::make_unique<RunContext>(RunContext{w, log, dir.str(), resumed, {}});
    }
    std::vector<Observer*> list() const {
        std::vector<Observer*> v;
        for (const auto& o : obs)
            v.push_back(o.get());
        return v;
    }
    void begin() {
        for (auto& o : obs)
            o->begin(*ctx);
    }
    void steps(int n) {
        for (int i = 0; i < n; ++i) {
            w.step();
            for (auto& o : obs)
                if (o->trigger().due(w.step_count())) o->after_step(*ctx);
        }
        for (auto& o : obs)
            o->commit(*ctx);
    }
    std::string state_bytes() const {
        std::ostringstream out(std::ios::binary);
        for (const auto& o : obs)
            o->save(out);
        return out.str();
    }
};

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

void replace_once(std::string& text, const std::string& what, const std::string& with) {
    const auto at = text.find(what);
    ASSERT_NE(at, std::string::npos) << what;
    text.replace(at, what.size(), with);
}

} // namespace

TEST(Checkpoint, ContinuedMillRunIsBitwiseTheUninterruptedOne) {
    TinyRun a;
    a.begin();
    // into the window (one revolution after the ramp), so that every
    // observer holds state: window sums, front view, a partial sample interval
    while (!a.phases->in_window() && a.w.time() < 3)
        a.steps(100);
    a.steps(333);
    ASSERT_TRUE(a.phases->in_window());
    write_checkpoint(a.dir.str(), {"mill", 42, 0}, a.w, a.list());

    TinyRun b(true);
    fs::copy_file(a.dir.path / "signals.csv", b.dir.path / "signals.csv");
    read_checkpoint(a.dir.str(), {"mill", 42, 0}, b.w, b.list());
    b.begin();
    EXPECT_EQ(b.w.step_count(), a.w.step_count());
    EXPECT_EQ(b.state_bytes(), a.state_bytes());
    a.steps(300);
    b.steps(300);
    ASSERT_EQ(a.w.particles.size(), b.w.particles.size());
    EXPECT_EQ(0, std::memcmp(a.w.particles.pos.data(), b.w.particles.pos.data(),
                             a.w.particles.size() * sizeof(Vec3)));
    EXPECT_EQ(a.state_bytes(), b.state_bytes());
    for (auto* r : {&a, &b})
        for (auto& o : r->obs)
            o->close(*r->ctx);
    EXPECT_EQ(io::read_file((a.dir.path / "signals.csv").string()),
              io::read_file((b.dir.path / "signals.csv").string()));
}

TEST(Checkpoint, RefusesAbsentOldFormatOtherVersionPhysicsCaseKindMissingSectionAndCutFiles) {
    TinyRun a;
    a.begin();
    a.steps(20);
    const CheckpointIdentity id{"mill", 1, 0};
    std::string msg = error_of([&] { (void)read_checkpoint(a.dir.str(), id, a.w, a.list()); });
    EXPECT_NE(msg.find("no checkpoint.bin"), std::string::npos) << msg;

    write_checkpoint(a.dir.str(), id, a.w, a.list());
    const std::string path = checkpoint_path(a.dir.str()), good = io::read_file(path);
    EXPECT_EQ(good.rfind(kCheckpointFormat, 0), 0u);
    auto refused = [&](const std::string& text, const CheckpointIdentity& expect) {
        io::write_file_atomic(path, text);
        TinyRun b(true);
        return error_of([&] { (void)read_checkpoint(a.dir.str(), expect, b.w, b.list()); });
    };
    msg = refused(good, {"mill", 2, 0});
    EXPECT_NE(msg.find("written for another case"), std::string::npos) << msg;
    msg = refused(good, {"generic", 1, 0});
    EXPECT_NE(msg.find("a checkpoint of a mill run, and this case is a generic run"), std::string::npos)
        << msg;

    std::string text = good;
    replace_once(text, std::string("millsense_version ") + kMillsenseVersion, "millsense_version 0.0.9");
    msg = refused(text, id);
    EXPECT_NE(msg.find("written by millsense 0.0.9"), std::string::npos) << msg;

    text = good;
    replace_once(text, std::string("physics ") + millsense_physics_digest(), "physics 0123abcd");
    msg = refused(text, id);
    EXPECT_NE(msg.find("physics digest 0123abcd"), std::string::npos) << msg;

    for (const char* old : {"millsense-mill-checkpoint 1", "millsense-generic-checkpoint 1"}) {
        msg = refused(old + good.substr(good.find('\n')), id);
        EXPECT_NE(msg.find(std::string("older format '") + old + "'"), std::string::npos) << msg;
    }

    // a run with other observers than the one that wrote it
    {
        TinyRun fewer;
        fewer.obs.pop_back();
        write_checkpoint(a.dir.str(), id, a.w, fewer.list());
        TinyRun b(true);
        msg = error_of([&] { (void)read_checkpoint(a.dir.str(), id, b.w, b.list()); });
        EXPECT_NE(msg.find("2 observer sections, this run has 3"), std::string::npos) << msg;
    }

    msg = refused(good.substr(0, good.size() - 4), id);
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
    msg = refused(good.substr(0, good.size() / 2), id);
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

    io::write_file_atomic(path, good);
    TinyRun b(true);
    EXPECT_NO_THROW((void)read_checkpoint(a.dir.str(), id, b.w, b.list()));
}

// The wall time of earlier sittings rides in the text header, so a resumed
// run reports its whole cost, and the sweep's ETA reads it without the rest.
TEST(Checkpoint, CarriesTheWallTimeOfEarlierSittings) {
    TinyRun a;
    a.begin();
    a.steps(20);
    write_checkpoint(a.dir.str(), {"mill", 5, 123.25}, a.w, a.list());
    TinyRun b(true);
    EXPECT_EQ(read_checkpoint(a.dir.str(), {"mill", 5, 0}, b.w, b.list()), 123.25);
    EXPECT_EQ(checkpoint_wall_s(a.dir.str()), 123.25);
    EXPECT_EQ(checkpoint_wall_s(a.dir.str() + "/absent"), 0.0);
}

// A checkpoint belongs to a case, whichever file it was read from: the
// fingerprint ignores the source path and changes with any value.
TEST(Checkpoint, CaseFingerprintNamesTheValuesNotTheFile) {
    const std::string text = "[mill]\n[operating]\nspeed_frac = 0.75\n";
    const auto fp = case_fingerprint(io::parse_case(text, "a/case.toml"));
    EXPECT_EQ(case_fingerprint(io::parse_case(text, "b/case.resolved.toml")), fp);
    EXPECT_NE(case_fingerprint(io::parse_case("[mill]\n[operating]\nspeed_frac = 0.76\n", "a/case.toml")),
              fp);
    EXPECT_NE(
        case_fingerprint(io::parse_case(text + "[output]\ncheckpoint_interval_wall_s = 60\n", "a.toml")), fp);
}

TEST(Checkpoint, SensorStatesRoundTrip) {
    SteadyStateDetector d;
    d.add_revolution(1.0);
    d.add_revolution(2.0);
    SteadyStateDetector d2;
    d2.set_state(d.state());
    EXPECT_EQ(d2.means(), d.means());
    EXPECT_EQ(d2.forced(), d.forced());

    WindowSums ws;
    std::vector<double> s(16 + 2 * 2); // the sums, the last batch's end, 2 batches of ring and mill power
    for (std::size_t i = 0; i < s.size(); ++i)
        s[i] = 0.1 * static_cast<double>(i) + 1;
    s[10] = 3, s[11] = 600, s[15] = 2; // counts
    ws.set_state(s);
    EXPECT_EQ(ws.state(), s);
    EXPECT_EQ(ws.batch_ring_w(), (std::vector<double>{s[16], s[17]}));
    EXPECT_EQ(ws.batch_mill_w(), (std::vector<double>{s[18], s[19]}));
    EXPECT_THROW(ws.set_state({1.0}), Error);
    s[15] = 3; // a batch count the sizes do not hold
    EXPECT_THROW(ws.set_state(s), Error);

    FrontViewGrid f(0.1, 0.02, 0.05), g(0.1, 0.02, 0.05), other(0.2, 0.02, 0.05);
    dem::Particles p;
    p.add({0.01, -0.03, 0}, {1, 2, 0}, {}, 0.01, 7850, 0);
    f.add(p);
    g.set_state(f.state());
    EXPECT_EQ(g.to_csv(), f.to_csv());
    EXPECT_THROW(other.set_state(f.state()), Error);
}

TEST(Checkpoint, TruncateCsvRowsKeepsHeaderAndExactlyNRows) {
    TempDir dir;
    const std::string path = (dir.path / "s.csv").string();
    io::write_file_atomic(path, "# a comment\n# another\nt_s,x\n1,2\n3,4\n5,6\n7,");
    io::truncate_csv_rows(path, 2);
    EXPECT_EQ(io::read_file(path), "# a comment\n# another\nt_s,x\n1,2\n3,4\n");
    io::truncate_csv_rows(path, 0);
    EXPECT_EQ(io::read_file(path), "# a comment\n# another\nt_s,x\n");
    const std::string msg = error_of([&] { io::truncate_csv_rows(path, 1); });
    EXPECT_NE(msg.find("0 complete rows, the checkpoint was taken after 1"), std::string::npos) << msg;
}

// The progress line's end estimate does not jump when the window starts on
// time: before it, the estimate is the earliest boundary the steady-state
// rule allows plus the window; the phase names what the run is doing.
TEST(MillPhases, EndEstimateHoldsWhenTheWindowStartsAndThePhaseIsNamed) {
    TinyRun a;
    a.begin();
    const double before = a.phases->end_estimate_s();
    EXPECT_EQ(a.phases->phase(0.0), "settling");
    EXPECT_EQ(a.phases->phase(0.015), "ramp to speed");
    EXPECT_EQ(a.phases->phase(0.5), "before the window");
    while (!a.phases->in_window() && a.w.time() < 3)
        a.steps(100);
    ASSERT_TRUE(a.phases->in_window());
    EXPECT_NEAR(a.phases->end_estimate_s(), before,
                100 * a.w.dt()); // the window starts within the last 100 steps
    EXPECT_EQ(a.phases->phase(a.w.time()).rfind("window revolution 1/", 0), 0u)
        << a.phases->phase(a.w.time());
}
