// Writers: VTK XML PolyData parsed back (header, counts, appended block sizes,
// values), PVD index, CSV appender robustness (partial lines, kill -9), atomic files.
#include "io_test_util.hpp"
#include "vtp_test_reader.hpp"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/file_schema.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/error.hpp"
#include "io/csv_writer.hpp"
#include "io/file_util.hpp"
#include "io/run_folder.hpp"
#include "io/vtk_writer.hpp"

using namespace ms;
using namespace ms::io;
namespace fs = std::filesystem;

namespace {

using ms::io::test::temp_dir;
using namespace ms::io::test;

} // namespace

TEST(VtkWriter, ParticlesParseBack) {
    dem::Particles p;
    for (int i = 0; i < 7; ++i)
        p.add({0.1 * i, 0.2, -0.3 * i}, {1.0 * i, 0, 0}, {0, 0, 2.0 * i}, 0.01 + 0.001 * i, 7800, 0);
    p.force = p.vel;
    const fs::path d = temp_dir("vtp");
    const std::string path = (d / "p.vtp").string();
    write_particles_vtp(path, p, {"steel_11mm", "rock"});
    const ParsedVtp v = parse_vtp(read_file(path));
    // materials by name: ParaView reads the FieldData string array
    EXPECT_EQ(field_strings(read_file(path), "material_names"),
              (std::vector<std::string>{"steel_11mm", "rock"}));
    EXPECT_EQ(v.points, 7u);
    EXPECT_EQ(v.verts, 7u);
    EXPECT_EQ(v.polys, 0u);
    for (const auto& a : v.arrays) {
        const std::size_t cells = (a.name == "connectivity" || a.name == "offsets") ? v.verts : v.points;
        EXPECT_EQ(a.bytes.size(), cells * a.components * type_size(a.type)) << a.name;
    }
    for (const char* name : {"id", "radius", "material", "velocity", "angular_velocity", "force", "Points"})
        EXPECT_NO_THROW(v.get(name)) << name;
    const auto pts = values<double>(v.get("Points"));
    EXPECT_EQ(pts[3 * 4 + 2], p.pos[4].z); // raw binary: bit-exact
    EXPECT_EQ(values<double>(v.get("radius"))[6], p.radius[6]);
    EXPECT_EQ(values<std::int64_t>(v.get("offsets")).back(), 7);
    EXPECT_EQ(values<double>(v.get("angular_velocity"))[3 * 5 + 2], 10.0);
}

TEST(VtkWriter, MeshParseBack) {
    MeshFrame m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    m.triangles = {{0, 1, 2}, {1, 3, 2}};
    m.force = {{1, 2, 3}, {4, 5, 6}};
    m.group = {0, 1};
    m.wall = {0, 0};
    m.force_time_avg = {{0.5, 0, 0}, {0, 0.5, 0}};
    m.group_names = {"FF", "BF"};
    m.wall_names = {"ring"};
    const fs::path d = temp_dir("mesh");
    write_mesh_vtp((d / "m.vtp").string(), m);
    const ParsedVtp v = parse_vtp(read_file((d / "m.vtp").string()));
    EXPECT_EQ(v.points, 4u);
    EXPECT_EQ(v.polys, 2u);
    EXPECT_EQ(values<std::int64_t>(v.get("connectivity")), (std::vector<std::int64_t>{0, 1, 2, 1, 3, 2}));
    EXPECT_EQ(values<std::int64_t>(v.get("offsets")), (std::vector<std::int64_t>{3, 6}));
    EXPECT_EQ(values<double>(v.get("force"))[5], 6.0);
    EXPECT_EQ(values<std::int32_t>(v.get("group"))[1], 1);
    EXPECT_EQ(values<double>(v.get("force_time_avg")).size(), 6u);
    const std::string text = read_file((d / "m.vtp").string());
    EXPECT_EQ(field_strings(text, "group_names"), (std::vector<std::string>{"FF", "BF"}));
    EXPECT_EQ(field_strings(text, "wall_names"), (std::vector<std::string>{"ring"}));
    // without names, no FieldData
    m.group_names.clear();
    m.wall_names.clear();
    write_mesh_vtp((d / "m2.vtp").string(), m);
    EXPECT_EQ(read_file((d / "m2.vtp").string()).find("FieldData"), std::string::npos);
}

TEST(VtkWriter, PvdSeriesIsRewrittenAndReloaded) {
    const fs::path d = temp_dir("pvd");
    const std::string path = (d / "s.pvd").string();
    {
        PvdSeries s(path);
        s.add(0.0, "f_000000.vtp");
        s.add(0.01, "f_000001.vtp");
        s.add(0.02, "f_000002.vtp");
    }
    const std::string text = read_file(path);
    EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
    EXPECT_NE(text.find("timestep=\"0.01\" group=\"\" part=\"0\" file=\"f_000001.vtp\""), std::string::npos);
    PvdSeries again(path);
    again.load_existing(0.015); // resume at t = 0.015: the last frame is dropped
    EXPECT_EQ(again.size(), 2u);
    EXPECT_EQ(read_file(path).find("f_000002"), std::string::npos);
}

TEST(FileUtil, AtomicWriteLeavesNoTemporary) {
    const fs::path d = temp_dir("atomic");
    const std::string path = (d / "a.json").string();
    write_file_atomic(path, "{\"x\": 1}\n");
    write_file_atomic(path, "{\"x\": 2}\n");
    EXPECT_EQ(read_file(path), "{\"x\": 2}\n");
    EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
    EXPECT_THROW(write_file_atomic((d / "no/such/dir/x").string(), "x"), Error);
}

TEST(CsvWriter, RowsRoundTripExactly) {
    const fs::path d = temp_dir("csv");
    const std::string path = (d / "s.csv").string();
    const std::vector<double> r1{0.001, 1.0 / 3.0, -2.5e-17}, r2{0.002, 1e300, 0};
    {
        CsvAppender csv(path, {"force exerted by the particles on the wall, N"}, {"t_s", "a", "b"},
                        CsvAppender::Mode::Create);
        csv.row(r1);
        csv.row(r2);
        EXPECT_THROW(csv.row(std::vector<double>{1.0}), Error);
    }
    const CsvTable t = read_csv(path);
    EXPECT_EQ(t.comments.at(0), "force exerted by the particles on the wall, N");
    EXPECT_EQ(t.columns, (std::vector<std::string>{"t_s", "a", "b"}));
    ASSERT_EQ(t.rows(), 2u);
    EXPECT_EQ(t.row(0), r1); // shortest round-trip text reads back bit-exact
    EXPECT_EQ(t.row(1), r2);
}

TEST(CsvWriter, PartialLineIsIgnoredAndCutOnAppend) {
    const fs::path d = temp_dir("partial");
    const std::string path = (d / "s.csv").string();
    {
        CsvAppender csv(path, {}, {"t_s", "v"}, CsvAppender::Mode::Create);
        csv.row(std::vector<double>{0.1, 1});
    }
    { std::ofstream(path, std::ios::app) << "0.2,4"; } // a crash mid-row
    const CsvTable t = read_csv(path);
    EXPECT_TRUE(t.had_partial_line);
    EXPECT_EQ(t.rows(), 1u);
    {
        CsvAppender csv(path, {}, {"t_s", "v"}, CsvAppender::Mode::Append);
        csv.row(std::vector<double>{0.2, 2});
    }
    EXPECT_EQ(read_file(path), "t_s,v\n0.1,1\n0.2,2\n");
    EXPECT_THROW(CsvAppender(path, {}, {"t_s", "w"}, CsvAppender::Mode::Append), Error);
    EXPECT_EQ(truncate_csv_after(path, 0.15), 1u);
    EXPECT_EQ(read_file(path), "t_s,v\n0.1,1\n");
    { std::ofstream(path, std::ios::app) << "0.3,x\n"; }
    try {
        read_csv(path);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("s.csv:3: key 'v': not a number: 'x'"), std::string::npos)
            << e.what();
    }
}

TEST(CsvWriter, KillNineLeavesCompleteRows) {
    const fs::path d = temp_dir("kill");
    const std::string path = (d / "s.csv").string();
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        CsvAppender csv(path, {"child"}, {"t_s", "a", "b", "c"}, CsvAppender::Mode::Create);
        for (long i = 0;; ++i) {
            csv.row(
                std::vector<double>{static_cast<double>(i) * 1e-3, 1.0 / 3.0, -static_cast<double>(i), 42.0});
            if (i % 7 == 0) csv.flush(); // a batch of rows
        }
    }
    // let it write for a while, then kill it without warning
    for (int k = 0; k < 200 && (!fs::exists(path) || fs::file_size(path) < 200000); ++k)
        ::usleep(5000);
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const CsvTable t = read_csv(path); // throws if any complete row is malformed
    ASSERT_GT(t.rows(), 10u);
    for (std::size_t i = 0; i < t.rows(); ++i)
        ASSERT_EQ(t.data[2][i], -static_cast<double>(i));
}

// RFC 4180 for text that reaches a CSV: quoted when it holds a separator, a
// quote or a line break (quotes doubled), and never a spreadsheet formula.
TEST(CsvWriter, TextFieldsAreQuotedAndNeverFormulas) {
    EXPECT_EQ(csv_field("steel"), "steel");
    EXPECT_EQ(csv_field("fl,oor"), "\"fl,oor\"");
    EXPECT_EQ(csv_field("a\"b"), "\"a\"\"b\"");
    EXPECT_EQ(csv_field("x\ny"), "\"x\ny\"");
    EXPECT_EQ(csv_field("x\r\ny"), "\"x\r\ny\"");
    EXPECT_EQ(csv_field("=HYPERLINK(\"http://x\")"), "\"'=HYPERLINK(\"\"http://x\"\")\"");
    EXPECT_EQ(csv_field("=1+1"), "'=1+1");
    for (const char* f : {"+1", "-1", "@SUM(A1)", "\tx"})
        EXPECT_EQ(csv_field(f).substr(0, 1), "'") << f;
    EXPECT_EQ(csv_field(""), "");

    // a material name the engine was given by a program (case files refuse
    // these): the particles file keeps 15 fields per row
    const auto dir = temp_dir("csvquote");
    dem::MaterialTable m;
    m.add({"=st,eel", 7800, 2e11, 0.3});
    dem::Particles p;
    p.add({0, 0, 0}, {}, {}, 0.01, 7800, 0);
    const std::string path = (dir / "particles.csv").string();
    write_particles_csv(path, p, m, 0.0);
    const std::string text = read_file(path);
    const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
    EXPECT_NE(last.find(",\"'=st,eel\"\n"), std::string::npos) << last;
    EXPECT_EQ(std::count(last.begin(), last.end(), ','), 15); // 14 separators + the one inside quotes
}

// A full file system: /dev/full takes the open and fails every write with
// ENOSPC. The log and the CSV writers stop with the file and the reason.
TEST(WriteErrors, FullDiskStopsTheLogAndTheCsvWriters) {
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
    RunLog log("/dev/full");
    try {
        log.info("first line");
        ADD_FAILURE() << "a log line on a full disk must throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
    }
    EXPECT_TRUE(log.failed());
    EXPECT_NO_THROW(log.info("the error's own message")); // stderr only now
    try {
        CsvAppender csv("/dev/full", {"comment"}, {"t_s", "x"}, CsvAppender::Mode::Create);
        ADD_FAILURE() << "the CSV header on a full disk must throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
    }
}

// A disk that fills up while a file is replaced: the file-size limit
// (RLIMIT_FSIZE, no privileges needed) makes the write fail part way. The
// good file stays as it was and no temporary is left. In a child process,
// so the limit does not reach the other tests.
TEST(WriteErrors, AtomicWriteOnAFullDiskKeepsTheOldFile) {
    const auto dir = temp_dir("fulldisk");
    const std::string path = (dir / "summary.json").string();
    const std::string good = "{\"p_dem_mill_w\": 330.75}\n";
    write_file_atomic(path, good);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        std::signal(SIGXFSZ, SIG_IGN); // a write past the limit then fails with EFBIG
        const rlimit lim{4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &lim);
        int code = 1;
        try {
            write_file_atomic(path, std::string(100000, 'x'));
        } catch (const Error& e) {
            code = std::string(e.what()).find(std::strerror(EFBIG)) != std::string::npos ? 0 : 2;
        }
        ::_exit(code);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "1: no error thrown, 2: the error does not give the reason";
    EXPECT_EQ(read_file(path), good);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// --force on a folder whose old outputs cannot be removed stops before the
// run starts, naming what could not go. In a child that is not root (root
// removes files from a read-only folder): as root it becomes nobody.
TEST(WriteErrors, ForceStopsWhenTheOldRunCannotBeRemoved) {
    const fs::path dir = fs::temp_directory_path() / ("ms_io_forcero_" + std::to_string(::getpid()));
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(3);
        int code = 1;
        try {
            fs::create_directories(dir / "vtk");
            write_file_atomic((dir / "summary.json").string(), "{}");
            write_file_atomic((dir / "vtk" / "a.vtp").string(), "x");
            fs::permissions(dir / "vtk", fs::perms::owner_read | fs::perms::owner_exec);
            try {
                prepare_run_folder(dir.string(), true);
            } catch (const Error& e) {
                code = std::string(e.what()).find("cannot remove") != std::string::npos ? 0 : 2;
            }
            fs::permissions(dir / "vtk", fs::perms::owner_all);
            fs::remove_all(dir);
        } catch (const std::exception&) {
            code = 4;
        }
        ::_exit(code);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    if (WEXITSTATUS(status) == 3) GTEST_SKIP() << "cannot drop root";
    EXPECT_EQ(WEXITSTATUS(status), 0)
        << "1: --force went on, 2: the message does not say why, 4: set-up failed";
}

// The one schema of the files: signals.csv columns in sheet order (FF, BF,
// TF, AL, as the wall groups), the paper's order for results, and the JSON
// the report reads them from.
TEST(FileSchema, SignalsColumnsFollowTheSheetOrderAndTheJsonSaysSo) {
    const auto c = ms::schema::signals_columns({"vs1", "vs2"});
    ASSERT_EQ(c.size(), 3u + 2 * 20 + 3); // five quantities per sheet
    EXPECT_EQ(c[3], "vs1_FF_fx_n");
    EXPECT_EQ(c[6], "vs1_FF_tz_nm");
    EXPECT_EQ(c[7], "vs1_FF_mc_nm");
    EXPECT_EQ(c[8], "vs1_BF_fx_n");
    EXPECT_EQ(c[13], "vs1_TF_fx_n");
    EXPECT_EQ(c[18], "vs1_AL_fx_n");
    EXPECT_EQ(c[23], "vs2_FF_fx_n");
    EXPECT_EQ(c.back(), "cover2_tz_nm");
    EXPECT_EQ(
        ms::schema::groups_columns({"floor"}),
        (std::vector<std::string>{"t_s", "floor_fx_N", "floor_fy_N", "floor_fz_N", "floor_torque_axis_Nm"}));
    const nlohmann::json j = ms::schema::schema_json();
    EXPECT_EQ(j["faces"][3]["name"], "AL");
    EXPECT_EQ(j["faces_paper_order"], (nlohmann::json{"FF", "AL", "BF", "TF"}));
    EXPECT_EQ(j["sweep_summary"]["columns"].size(), ms::schema::kSummaryColumns.size());
    EXPECT_EQ(j["signals"]["sheet_column"], "{sensor}_{face}_{component}");
}
