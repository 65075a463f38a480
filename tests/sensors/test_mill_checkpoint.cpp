// Mill checkpoints: the state of every loop object round-trips exactly, a
// continued World is bitwise the uninterrupted one, and a checkpoint of
// another format, version or case (or a cut file) is refused with a message
// that says what to do.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/error.hpp"
#include "io/csv_writer.hpp"
#include "io/file_util.hpp"
#include "sensors/mill_checkpoint.hpp"
#include "sensors/mill_loop.hpp"

namespace fs = std::filesystem;
using namespace ms;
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

/// A set-up mill world of the tiny case with its loop.
struct TinyRun {
    io::CaseSpec spec = tiny_case();
    dem::World w;
    MillScene sc;
    std::unique_ptr<MillLoop> loop;
    TinyRun() {
        sc = build_mill_scene(spec, w);
        w.setup(sc.settings);
        loop = std::make_unique<MillLoop>(sc, *spec.mill, w);
    }
    void steps(int n) {
        for (int i = 0; i < n; ++i) {
            w.step();
            if (loop->rec.accumulate(w)) (void)loop->rec.take();
            loop->after_step();
        }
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

} // namespace

TEST(MillCheckpoint, ContinuedRunIsBitwiseTheUninterruptedOne) {
    TempDir dir;
    TinyRun a;
    // past the ramp (0.02 s) and into the window, so every loop object holds state
    a.steps(400);
    ASSERT_TRUE(a.loop->st.in_window || a.loop->st.rev_time_s > 0);
    write_mill_checkpoint(dir.str(), 42, a.loop->snapshot(7), a.w);

    TinyRun b;
    b.loop->restore(read_mill_checkpoint(dir.str(), 42, b.w));
    EXPECT_EQ(b.loop->st.signal_rows, 7u);
    EXPECT_EQ(b.w.step_count(), a.w.step_count());
    EXPECT_EQ(b.loop->rec.state(), a.loop->rec.state());
    EXPECT_EQ(b.loop->win.state(), a.loop->win.state());
    EXPECT_EQ(b.loop->front.state(), a.loop->front.state());
    EXPECT_EQ(b.loop->detector.state(), a.loop->detector.state());
    a.steps(300);
    b.steps(300);
    ASSERT_EQ(a.w.particles.size(), b.w.particles.size());
    EXPECT_EQ(0, std::memcmp(a.w.particles.pos.data(), b.w.particles.pos.data(),
                             a.w.particles.size() * sizeof(Vec3)));
    EXPECT_EQ(a.loop->win.state(), b.loop->win.state());
    EXPECT_EQ(a.loop->front.state(), b.loop->front.state());
    EXPECT_EQ(a.loop->st.next_boundary_s, b.loop->st.next_boundary_s);
}

TEST(MillCheckpoint, RefusesAbsentOtherCaseOtherVersionOtherFormatAndCutFiles) {
    TempDir dir;
    TinyRun a;
    a.steps(20);
    std::string msg = error_of([&] { (void)read_mill_checkpoint(dir.str(), 1, a.w); });
    EXPECT_NE(msg.find("no checkpoint.bin"), std::string::npos) << msg;

    write_mill_checkpoint(dir.str(), 1, a.loop->snapshot(0), a.w);
    const std::string path = checkpoint_path(dir.str()), good = io::read_file(path);
    TinyRun b;
    msg = error_of([&] { (void)read_mill_checkpoint(dir.str(), 2, b.w); });
    EXPECT_NE(msg.find("written for another case"), std::string::npos) << msg;

    std::string text = good;
    const std::string v = std::string("millsense_version ") + kMillsenseVersion;
    text.replace(text.find(v), v.size(), "millsense_version 0.0.9");
    io::write_file_atomic(path, text);
    msg = error_of([&] { (void)read_mill_checkpoint(dir.str(), 1, b.w); });
    EXPECT_NE(msg.find("written by millsense 0.0.9"), std::string::npos) << msg;

    io::write_file_atomic(path, "millsense-generic-checkpoint 1\n" + good.substr(good.find('\n') + 1));
    msg = error_of([&] { (void)read_mill_checkpoint(dir.str(), 1, b.w); });
    EXPECT_NE(msg.find("not a mill-run checkpoint"), std::string::npos) << msg;

    io::write_file_atomic(path, good.substr(0, good.size() / 2));
    msg = error_of([&] { (void)read_mill_checkpoint(dir.str(), 1, b.w); });
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

    io::write_file_atomic(path, good);
    EXPECT_NO_THROW((void)read_mill_checkpoint(dir.str(), 1, b.w));
}

// The wall time of earlier sittings rides in the text header, so a resumed
// run reports its whole cost; a header without the line (older checkpoints)
// reads as 0.
TEST(MillCheckpoint, CarriesTheWallTimeOfEarlierSittings) {
    TempDir dir;
    TinyRun a;
    a.steps(20);
    MillLoopState snap = a.loop->snapshot(0);
    snap.wall_s = 123.25;
    write_mill_checkpoint(dir.str(), 5, snap, a.w);
    TinyRun b;
    EXPECT_EQ(read_mill_checkpoint(dir.str(), 5, b.w).wall_s, 123.25);
    EXPECT_EQ(checkpoint_wall_s(dir.str()), 123.25); // the sweep's ETA reads the header alone

    std::string text = io::read_file(checkpoint_path(dir.str()));
    const auto at = text.find("wall_s 123.25\n");
    ASSERT_NE(at, std::string::npos);
    text.erase(at, std::string("wall_s 123.25\n").size());
    io::write_file_atomic(checkpoint_path(dir.str()), text);
    TinyRun c;
    EXPECT_EQ(read_mill_checkpoint(dir.str(), 5, c.w).wall_s, 0.0);
    EXPECT_EQ(checkpoint_wall_s(dir.str()), 0.0);
    EXPECT_EQ(checkpoint_wall_s(dir.str() + "/absent"), 0.0);
}

TEST(MillCheckpoint, LoopObjectStatesRoundTrip) {
    SteadyStateDetector d;
    d.add_revolution(1.0);
    d.add_revolution(2.0);
    SteadyStateDetector d2;
    d2.set_state(d.state());
    EXPECT_EQ(d2.means(), d.means());
    EXPECT_EQ(d2.forced(), d.forced());

    WindowSums ws;
    std::vector<double> s(12);
    for (std::size_t i = 0; i < s.size(); ++i)
        s[i] = 0.1 * static_cast<double>(i) + 1;
    s[10] = 3, s[11] = 600; // counts
    ws.set_state(s);
    EXPECT_EQ(ws.state(), s);
    EXPECT_THROW(ws.set_state({1.0}), Error);

    FrontViewGrid f(0.1, 0.02, 0.05), g(0.1, 0.02, 0.05), other(0.2, 0.02, 0.05);
    dem::Particles p;
    p.add({0.01, -0.03, 0}, {1, 2, 0}, {}, 0.01, 7850, 0);
    f.add(p);
    g.set_state(f.state());
    EXPECT_EQ(g.to_csv(), f.to_csv());
    EXPECT_THROW(other.set_state(f.state()), Error);
}

TEST(MillCheckpoint, TruncateCsvRowsKeepsHeaderAndExactlyNRows) {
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
