// Sweep files, case names, shards, manifest and the summary table: no
// simulation, only files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "io/file_util.hpp"
#include "sweep/child_process.hpp"
#include "sweep/sweep_eta.hpp"
#include "sweep/sweep_spec.hpp"
#include "sweep/sweep_state.hpp"
#include "sweep/sweep_summary.hpp"

namespace fs = std::filesystem;
using namespace ms::sweep;

namespace {

const std::string kSrc = MILLSENSE_SOURCE_DIR;

struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("millsense-sweep-unit-" + std::to_string(::getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
};

SweepSpec parse(const std::string& body) {
    return parse_sweep("[sweep]\nbase_case = \"" + kSrc + "/cases/tiny.toml\"\n" + body,
                       kSrc + "/cases/x.toml");
}

std::string error_of(const std::string& body) {
    try {
        parse(body);
    } catch (const ms::Error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(SweepSpec, DefaultGridIsTable1) {
    const SweepSpec s = parse("");
    ASSERT_EQ(s.speeds_frac.size(), 9u);
    ASSERT_EQ(s.fills_frac.size(), 9u);
    EXPECT_DOUBLE_EQ(s.speeds_frac.front(), 0.55);
    EXPECT_DOUBLE_EQ(s.speeds_frac[2], 0.65); // rounded, not 0.55 + 2 * 0.05 in binary
    EXPECT_DOUBLE_EQ(s.speeds_frac.back(), 0.95);
    EXPECT_DOUBLE_EQ(s.fills_frac[1], 0.275);
    EXPECT_DOUBLE_EQ(s.fills_frac.back(), 0.45);
    const auto cases = sweep_cases(s);
    ASSERT_EQ(cases.size(), 81u);
    EXPECT_EQ(cases[0].name, "c55-j25");
    EXPECT_EQ(cases[1].name, "c55-j27.5");
    EXPECT_EQ(cases[80].name, "c95-j45");
    for (int i = 0; i < 81; ++i)
        EXPECT_EQ(cases[i].index, i);
}

TEST(SweepSpec, ListsRangesAndOverrides) {
    const SweepSpec s =
        parse("speed_frac = [0.65, 0.725]\nfill_frac = { from = 0.30, to = 0.40, step = 0.05 }\n"
              "set = [\"schedule.revolutions=4\"]\nanalyze_args = [\"--bin\", \"1.0\"]\n");
    EXPECT_EQ(s.speeds_frac, (std::vector<double>{0.65, 0.725}));
    EXPECT_EQ(s.fills_frac, (std::vector<double>{0.3, 0.35, 0.4}));
    EXPECT_EQ(s.sets, std::vector<std::string>{"schedule.revolutions=4"});
    EXPECT_EQ(s.analyze_args.size(), 2u);
    EXPECT_EQ(sweep_cases(s)[3].name, "c72.5-j30");
    EXPECT_EQ(s.base_case, fs::weakly_canonical(kSrc + "/cases/tiny.toml").string());
}

TEST(SweepSpec, AnExplicitListOfConditions) {
    const SweepSpec s = parse("conditions = [[0.55, 0.30], [0.75, 0.30], [0.95, 0.45]]\n");
    const auto cases = sweep_cases(s);
    ASSERT_EQ(cases.size(), 3u);
    EXPECT_EQ(cases[0].name, "c55-j30");
    EXPECT_EQ(cases[2].name, "c95-j45");
    EXPECT_EQ(cases[2].index, 2);
    EXPECT_DOUBLE_EQ(cases[1].speed_frac, 0.75);
    EXPECT_DOUBLE_EQ(cases[2].fill_frac, 0.45);
    EXPECT_EQ(s.speeds_frac, (std::vector<double>{0.55, 0.75, 0.95})); // the distinct values
    EXPECT_EQ(s.fills_frac, (std::vector<double>{0.3, 0.45}));
    EXPECT_EQ(run_order(s, cases)[1].name, "c75-j30"); // its own order
    EXPECT_NE(error_of("conditions = [[0.55, 0.30]]\nspeed_frac = [0.7]\n").find("not both"),
              std::string::npos);
    EXPECT_NE(error_of("conditions = [[0.55]]\n").find("element 1 is not a [speed_frac, fill_frac] pair"),
              std::string::npos);
    EXPECT_NE(error_of("conditions = []\n").find("non-empty"), std::string::npos);
    EXPECT_NE(error_of("conditions = [[0.55, 0.3], [0.55, 0.30]]\n").find("share the case name"),
              std::string::npos);
    EXPECT_NE(error_of("conditions = [[0.55, 1.3]]\n").find("not a fill fraction"), std::string::npos);
    EXPECT_NE(error_of("conditions = [[0.55, 0.3]]\norder = \"coarse_first\"\n").find("refines a grid"),
              std::string::npos);
}

TEST(SweepSpec, BadInputNamesTheKey) {
    EXPECT_NE(error_of("speed_fac = [0.7]\n").find("did you mean 'speed_frac'"), std::string::npos);
    EXPECT_NE(error_of("fill_frac = [1.2]\n").find("fill_frac"), std::string::npos);
    EXPECT_NE(error_of("speed_frac = []\n").find("at least one"), std::string::npos);
    EXPECT_NE(error_of("set = [\"operating.fill_frac=0.3\"]\n").find("the grid sets"), std::string::npos);
    EXPECT_NE(error_of("set = [\"novalue\"]\n").find("KEY=VALUE"), std::string::npos);
    EXPECT_NE(error_of("speed_frac = [0.7, 0.7]\n").find("share the case name"), std::string::npos);
    EXPECT_NE(error_of("fill_frac = { from = 0.3, to = 0.2, step = 0.05 }\n").find("'sweep.fill_frac.to'"),
              std::string::npos);
    try {
        parse_sweep("[sweep]\nbase_case = \"nowhere.toml\"\n", kSrc + "/cases/x.toml");
        FAIL() << "missing base case accepted";
    } catch (const ms::Error& e) {
        EXPECT_NE(std::string(e.what()).find("relative to the sweep file"), std::string::npos) << e.what();
    }
}

TEST(SweepSpec, PresetsParse) {
    const SweepSpec full = load_sweep(kSrc + "/cases/setupd100-sweep.toml");
    EXPECT_EQ(sweep_cases(full).size(), 81u);
    EXPECT_EQ(fs::path(full.base_case).filename(), "setupd100.toml");
    const SweepSpec quick = load_sweep(kSrc + "/cases/quick-sweep.toml");
    EXPECT_EQ(sweep_cases(quick).size(), 6u);
    EXPECT_EQ(fs::path(quick.base_case).filename(), "quick.toml");
    // the replicates: the study's set lines and another seed, on its 3 x 3 grid
    for (const char* seed : {"2", "3"}) {
        const SweepSpec rep = load_sweep(kSrc + "/cases/setupd100-replicates" +
                                         (std::string(seed) == "2" ? "" : "-seed3") + ".toml");
        EXPECT_EQ(sweep_cases(rep).size(), 9u);
        EXPECT_EQ(fs::path(rep.base_case).filename(), "setupd100.toml");
        std::vector<std::string> study_sets = full.sets;
        study_sets.push_back(std::string("schedule.seed=") + seed);
        EXPECT_EQ(rep.sets, study_sets);
    }
    // the study sizes its windows by their error
    EXPECT_EQ(load_sweep_case(full, sweep_cases(full)[0]).mill->schedule.window_rel_stderr, 0.01);
    // the stiffness and contact-model sensitivity: its three conditions, each variant's case resolves
    for (const char* v : {"e1e8", "e1e9", "linear"}) {
        const SweepSpec sens = load_sweep(kSrc + "/cases/setupd100-sensitivity-" + v + ".toml");
        ASSERT_EQ(sweep_cases(sens).size(), 3u) << v;
        const ms::io::CaseSpec c = load_sweep_case(sens, sweep_cases(sens)[2]);
        EXPECT_EQ(c.mill->operating.speed_frac, 0.95) << v;
        EXPECT_EQ(c.mill->schedule.window_rel_stderr, 0.01) << v;
        const bool stiff = std::string(v) == "e1e9";
        for (const auto& m : c.materials)
            EXPECT_EQ(m.youngs_modulus_pa, stiff ? 1e9 : 1e8) << v << " " << m.name;
        EXPECT_EQ(c.simulation.engine.normal == ms::dem::NormalModel::LinearHysteretic,
                  std::string(v) == "linear");
    }
    // every sweep file in cases/ loads (the liner pair of docs/compare.md too)
    int sweeps = 0;
    for (const auto& e : fs::directory_iterator(kSrc + "/cases")) {
        if (e.path().extension() != ".toml") continue;
        const std::string text = ms::io::read_file(e.path().string());
        if (text.rfind("[sweep]", 0) != 0 && text.find("\n[sweep]") == std::string::npos) continue;
        SCOPED_TRACE(e.path().string());
        EXPECT_FALSE(sweep_cases(load_sweep(e.path().string())).empty());
        ++sweeps;
    }
    EXPECT_GE(sweeps, 5);
}

TEST(SweepSpec, CoarseFirstOrderRefinesTheGrid) {
    EXPECT_EQ(bisection_levels(9), (std::vector<int>{0, 3, 2, 3, 1, 3, 2, 3, 0}));
    EXPECT_EQ(bisection_levels(2), (std::vector<int>{0, 0}));
    EXPECT_EQ(bisection_levels(1), (std::vector<int>{0}));
    EXPECT_EQ(parse("").order, "grid");
    EXPECT_NE(error_of("order = \"random\"\n").find("sweep.order"), std::string::npos);

    const SweepSpec s = parse("order = \"coarse_first\"\n"); // Table 1: 9 x 9
    const std::vector<SweepCase> all = sweep_cases(s), ordered = run_order(s, all);
    ASSERT_EQ(ordered.size(), 81u);
    std::set<int> seen;
    for (const auto& c : ordered)
        seen.insert(c.index);
    EXPECT_EQ(seen.size(), 81u); // a permutation
    // the first 4 are the corners, the first 9 the 3 x 3 grid of 55/75/95 % x 25/35/45 %,
    // the first 25 the 5 x 5 grid (every other Table 1 value)
    const auto on = [](double v, std::initializer_list<double> vals) {
        for (double x : vals)
            if (std::abs(v - x) < 1e-9) return true;
        return false;
    };
    for (std::size_t k = 0; k < 25; ++k) {
        const SweepCase& c = ordered[k];
        if (k < 4) {
            EXPECT_TRUE(on(c.speed_frac, {0.55, 0.95}) && on(c.fill_frac, {0.25, 0.45})) << c.name;
        }
        if (k < 9) {
            EXPECT_TRUE(on(c.speed_frac, {0.55, 0.75, 0.95}) && on(c.fill_frac, {0.25, 0.35, 0.45}))
                << c.name;
        }
        EXPECT_TRUE(on(c.speed_frac, {0.55, 0.65, 0.75, 0.85, 0.95}) &&
                    on(c.fill_frac, {0.25, 0.30, 0.35, 0.40, 0.45}))
            << c.name;
    }
    // then the other four speeds at those 5 fills (the speed curves completed, the
    // extreme fills 25 and 45 % first, then 35 %), then the 4 new fills, at 55 and
    // 95 % first
    for (std::size_t k = 25; k < 81; ++k) {
        const SweepCase& c = ordered[k];
        const bool coarse_fill = on(c.fill_frac, {0.25, 0.30, 0.35, 0.40, 0.45});
        EXPECT_EQ(coarse_fill, k < 45) << k << " " << c.name;
        if (k < 45) {
            EXPECT_TRUE(on(c.speed_frac, {0.60, 0.70, 0.80, 0.90})) << c.name;
        }
        if (k < 33) {
            EXPECT_TRUE(on(c.fill_frac, {0.25, 0.45})) << c.name;
        } else if (k < 37) {
            EXPECT_TRUE(on(c.fill_frac, {0.35})) << c.name;
        } else if (k >= 45 && k < 53) {
            EXPECT_TRUE(on(c.speed_frac, {0.55, 0.95})) << c.name;
        }
    }
    EXPECT_EQ(run_order(parse(""), all)[10].index, 10); // "grid" keeps the index order
}

TEST(SweepSpec, ShardsCoverEveryCaseOnce) {
    EXPECT_EQ(parse_shard("2/5").index, 2);
    EXPECT_EQ(parse_shard("2/5").count, 5);
    for (const char* bad : {"5/5", "-1/3", "1", "a/b", "1/0", "1/2x"})
        EXPECT_THROW(parse_shard(bad), ms::Error) << bad;
    for (int n = 1; n <= 4; ++n)
        for (int c = 0; c < 81; ++c) {
            int owners = 0;
            for (int i = 0; i < n; ++i)
                owners += in_shard(c, {i, n});
            EXPECT_EQ(owners, 1);
        }
}

TEST(SweepState, ManifestRefusesADifferentGrid) {
    TempDir t;
    const SweepSpec a = parse("speed_frac = [0.7]\nfill_frac = [0.3]\n");
    const SweepSpec b = parse("speed_frac = [0.8]\nfill_frac = [0.3]\n");
    write_or_check_manifest(t.path.string(), manifest_json(a, sweep_cases(a)));
    EXPECT_NO_THROW(write_or_check_manifest(t.path.string(), manifest_json(a, sweep_cases(a))));
    EXPECT_THROW(write_or_check_manifest(t.path.string(), manifest_json(b, sweep_cases(b))), ms::Error);
    const auto cases = manifest_cases(read_manifest(t.path.string()));
    ASSERT_EQ(cases.size(), 1u);
    EXPECT_EQ(cases[0].name, "c70-j30");
}

// A study runs on one base case: an edit between sittings is refused (the
// digest in sweep.json), and a manifest written before digests adopts the
// file as it is.
TEST(SweepState, ManifestRefusesAnEditedBaseCase) {
    TempDir t;
    const fs::path base = t.path / "base.toml", sweep = t.path / "sweep.toml";
    fs::copy_file(kSrc + "/cases/tiny.toml", base);
    ms::io::write_file_atomic(sweep.string(), "[sweep]\nbase_case = \"base.toml\"\nspeed_frac = [0.7]\n"
                                              "fill_frac = [0.3]\n");
    const std::string dir = (t.path / "run").string();
    const SweepSpec a = load_sweep(sweep.string());
    EXPECT_EQ(a.base_case_digest.size(), 16u);
    write_or_check_manifest(dir, manifest_json(a, sweep_cases(a)));
    EXPECT_NO_THROW(write_or_check_manifest(dir, manifest_json(a, sweep_cases(a))));
    { std::ofstream(base, std::ios::app) << "# edited\n"; }
    const SweepSpec b = load_sweep(sweep.string());
    EXPECT_NE(b.base_case_digest, a.base_case_digest);
    try {
        write_or_check_manifest(dir, manifest_json(b, sweep_cases(b)));
        FAIL() << "edited base case accepted";
    } catch (const ms::Error& e) {
        EXPECT_NE(std::string(e.what()).find("has changed since this sweep started"), std::string::npos)
            << e.what();
    }
    // legacy manifest (no digest): accepted, and the digest is recorded
    nlohmann::json legacy = read_manifest(dir);
    legacy.erase("base_case_fnv1a64");
    ms::io::write_file_atomic(manifest_path(dir), legacy.dump());
    EXPECT_NO_THROW(write_or_check_manifest(dir, manifest_json(b, sweep_cases(b))));
    EXPECT_EQ(read_manifest(dir).value("base_case_fnv1a64", ""), b.base_case_digest);
}

TEST(SweepState, FileTail) {
    TempDir t;
    const std::string p = (t.path / "log").string();
    ms::io::write_file_atomic(p, "a\nb\nc\n");
    EXPECT_EQ(file_tail(p, 2), "b\nc");
    EXPECT_EQ(file_tail(p, 5), "a\nb\nc");
    EXPECT_EQ(file_tail((t.path / "none").string(), 3), "");
    EXPECT_EQ(command_text({"millsense", "--set", "a=\"x y\""}), "millsense --set 'a=\"x y\"'");
}

// The summary table from hand-written case files: the exact column list of
// issue 5, values taken from the right file, NaN for values a run could not
// compute (null in its JSON), and
// failed / unfinished cases listed instead of silently dropped.
TEST(SweepSummary, ColumnsAndSources) {
    TempDir t;
    const std::string dir = t.path.string();
    const SweepSpec s = parse("speed_frac = [0.7, 0.8]\nfill_frac = [0.3, 0.4]\n");
    const auto cases = sweep_cases(s);
    auto write_case = [&](const SweepCase& c, bool with_toe) {
        fs::create_directories(case_dir(dir, c.name) + "/analysis");
        nlohmann::json run{{"speed_frac", c.speed_frac},
                           {"omega_rad_s", 3.2},
                           {"fill_frac", c.fill_frac},
                           {"load_mass_kg", 55.5},
                           {"ball_count", 1268},
                           {"p_dem_ring_w", 190.5},
                           {"p_dem_covers_w", 140.25},
                           {"p_dem_mill_w", 330.75},
                           {"energy_balance_rel_err", -0.002},
                           {"wall_s", 61.5},
                           {"p_dem_ring_stderr_w", 1.25},
                           {"p_dem_mill_stderr_w", nullptr},
                           {"p_forces_w", -1.0}}; // p_forces_w must come from analysis
        nlohmann::json ana{{"p_forces_w", 180.0},
                           {"diff_forces_dem_pct", 5.5},
                           {"t_ff_nm", 91.0},
                           {"t_al_nm", -1.0},
                           {"t_bf_nm", -47.0},
                           {"t_tf_nm", 9.0},
                           {"shoulder_deg", 60.5},
                           {"diff_forces_exact_dem_pct", 1.25},
                           {"p_forces_stderr_w", 4.5},
                           {"impact_deg", nullptr},
                           {"gap_frame_pct", 0.0},
                           {"gap_centre_of_pressure_pct", 1.5},
                           {"gap_window_pulse_pct", -0.5},
                           {"gap_paper_frame_pct", nullptr},
                           {"revolutions", 3.0},
                           {"p_morrell_net_w", 250.5},
                           {"p_bond_pinion_w", nullptr}};
        // null: what the analysis writes when it could not place the toe
        ana["toe_deg"] = with_toe ? nlohmann::json(238.5) : nlohmann::json(nullptr);
        ms::io::write_file_atomic(case_dir(dir, c.name) + "/summary.json", run.dump());
        ms::io::write_file_atomic(case_dir(dir, c.name) + "/analysis/analysis.json", ana.dump());
        record_done(dir, c, 60, 1);
    };
    write_case(cases[0], true);
    write_case(cases[3], false);
    fs::create_directories(case_dir(dir, cases[1].name));
    record_failure(dir, {cases[1].name, "simulate", "exit code 1", "error: boom"});
    fs::create_directories(case_dir(dir, cases[2].name)); // started, never finished: no DONE

    const SweepSummary sum = collect_summary(dir, cases);
    ASSERT_EQ(sum.rows.size(), 2u);
    ASSERT_EQ(sum.failed.size(), 1u);
    EXPECT_EQ(sum.failed[0].log_tail, "error: boom");
    EXPECT_EQ(sum.missing, std::vector<std::string>{cases[2].name});
    EXPECT_FALSE(sum.complete());
    write_summary(dir, sum, s.base_case);

    std::ifstream csv(t.path / "summary.csv");
    std::string header, row0, row1, extra;
    std::getline(csv, header);
    std::getline(csv, row0);
    std::getline(csv, row1);
    EXPECT_FALSE(std::getline(csv, extra));
    EXPECT_EQ(
        header,
        "speed_frac,omega_rad_s,fill_frac,load_mass_kg,ball_count,p_dem_ring_w,p_dem_covers_w,"
        "p_dem_mill_w,p_forces_w,diff_forces_dem_pct,t_ff_nm,t_al_nm,t_bf_nm,t_tf_nm,toe_deg,"
        "shoulder_deg,energy_balance_rel_err,wall_s,diff_forces_exact_dem_pct,p_forces_stderr_w,impact_deg,"
        "gap_frame_pct,gap_centre_of_pressure_pct,gap_window_pulse_pct,gap_paper_frame_pct,revolutions,"
        "p_dem_ring_stderr_w,p_dem_mill_stderr_w,p_morrell_net_w,p_bond_pinion_w");
    EXPECT_EQ(row0, "0.7,3.2,0.3,55.5,1268,190.5,140.25,330.75,180,5.5,91,-1,-47,9,238.5,60.5,-0.002,61.5,"
                    "1.25,4.5,nan,0,1.5,-0.5,nan,3,1.25,nan,250.5,nan");
    EXPECT_EQ(row1, "0.8,3.2,0.4,55.5,1268,190.5,140.25,330.75,180,5.5,91,-1,-47,9,nan,60.5,-0.002,61.5,"
                    "1.25,4.5,nan,0,1.5,-0.5,nan,3,1.25,nan,250.5,nan");

    const auto j = nlohmann::json::parse(ms::io::read_file((t.path / "summary.json").string()));
    EXPECT_EQ(j["rows"].size(), 2u);
    EXPECT_EQ(j["rows"][0]["name"], "c70-j30");
    EXPECT_DOUBLE_EQ(j["rows"][0]["t_bf_nm"].get<double>(), -47.0);
    EXPECT_TRUE(j["rows"][1]["toe_deg"].is_null());
    EXPECT_EQ(j["failed"][0]["name"], cases[1].name);
    EXPECT_EQ(j["missing"][0], cases[2].name);
    EXPECT_FALSE(j["complete"].get<bool>());
}

// A key missing from a finished case's JSON (renamed, or written by another
// build) is not a NaN in the table: the case is listed as failed, with the
// file, the key and what to do.
TEST(SweepSummary, MissingKeyIsAFailureNotANaN) {
    TempDir t;
    const std::string dir = t.path.string();
    const SweepSpec s = parse("speed_frac = [0.7]\nfill_frac = [0.3]\n");
    const auto cases = sweep_cases(s);
    fs::create_directories(case_dir(dir, cases[0].name) + "/analysis");
    nlohmann::json run{
        {"speed_frac", 0.7},    {"omega_rad_s", 3.2},       {"fill_frac", 0.3},
        {"load_mass_kg", 55.5}, {"ball_count", 1268},       {"p_dem_ring_w", 190.5},
        {"p_dem_covers_w", 1},  {"p_dem_mill_w", 191.5},    {"energy_balance_rel_err", nullptr},
        {"wall_s", 1},          {"p_dem_ring_stderr_w", 1}, {"p_dem_mill_stderr_w", 1}};
    nlohmann::json ana{{"p_forces_w", 180.0},
                       {"diff_forces_dem_pct", 5.5},
                       {"t_ff_nm", 91.0},
                       {"t_al_nm", -1.0},
                       {"t_bf_nm", -47.0},
                       {"t_tf_nm", 9.0},
                       {"toe_deg", 230},
                       {"shoulder_deg", 60.5},
                       {"p_forces_stderr_w", 4.5},
                       {"impact_deg", 1},
                       {"gap_frame_pct", 0},
                       {"gap_centre_of_pressure_pct", 0},
                       {"gap_window_pulse_pct", 0},
                       {"gap_paper_frame_pct", 0},
                       {"revolutions", 3},
                       {"p_morrell_net_w", nullptr},
                       {"p_bond_pinion_w", nullptr}}; // no diff_forces_exact_dem_pct
    ms::io::write_file_atomic(case_dir(dir, cases[0].name) + "/summary.json", run.dump());
    ms::io::write_file_atomic(case_dir(dir, cases[0].name) + "/analysis/analysis.json", ana.dump());
    record_done(dir, cases[0], 60, 1);
    const SweepSummary sum = collect_summary(dir, cases);
    EXPECT_TRUE(sum.rows.empty());
    ASSERT_EQ(sum.failed.size(), 1u);
    const std::string why = sum.failed[0].log_tail + " " + sum.failed[0].status;
    EXPECT_NE(why.find("has no 'diff_forces_exact_dem_pct'"), std::string::npos) << why;
    EXPECT_NE(why.find("--reanalyze"), std::string::npos) << why;
    EXPECT_NE(why.find("analysis.json"), std::string::npos) << why;
    // null stays a value the run could not compute (the energy balance here)
    ana["diff_forces_exact_dem_pct"] = 1.0;
    ms::io::write_file_atomic(case_dir(dir, cases[0].name) + "/analysis/analysis.json", ana.dump());
    const SweepSummary ok = collect_summary(dir, cases);
    ASSERT_EQ(ok.rows.size(), 1u);
    EXPECT_TRUE(std::isnan(ok.rows[0].values[16])); // energy_balance_rel_err
}

// The ETA weighs each case by balls x expected simulated time:
// settle + ramp + 3 revolutions of transient + the window's revolutions.
TEST(SweepEta, ExpectedCostIsBallsTimesScheduledTime) {
    ms::mill::ScheduleSpec sch;
    sch.settle_s = 0.5;
    sch.ramp_s = 0.5;
    sch.revolutions = 3;
    const double one_rev_per_s = 2 * M_PI;
    EXPECT_DOUBLE_EQ(expected_ball_seconds(1000, one_rev_per_s, sch), 1000 * (1.0 + 3 + 3));
    sch.steady_start_s = 2; // a fixed window start replaces the detected transient
    EXPECT_DOUBLE_EQ(expected_ball_seconds(1000, one_rev_per_s, sch), 1000 * (1.0 + 2 + 3));
    sch.window_rel_stderr = 0.01; // a sized window: at least min_revolutions
    sch.min_revolutions = 6;
    EXPECT_DOUBLE_EQ(expected_ball_seconds(1000, one_rev_per_s, sch), 1000 * (1.0 + 2 + 6));

    // SetupD100: 45 % fill at 55 % of critical costs about 3 times 25 % at 95 %
    // (15,215 against 8,454 balls; revolutions 95/55 = 1.73 times as long)
    const SweepSpec s = load_sweep(kSrc + "/cases/setupd100-sweep.toml");
    const std::vector<double> c =
        expected_case_costs(s, {{0, "c55-j45", 0.55, 0.45}, {1, "c95-j25", 0.95, 0.25}});
    ASSERT_EQ(c.size(), 2u);
    EXPECT_GT(c[0] / c[1], 2.5);
    EXPECT_LT(c[0] / c[1], 3.5);
}

// An industrial study's charge is by size classes, a fraction of the drum's
// internal volume: its costs resolve too (they threw, and its sweeps had no ETA
// until a case finished). Same speed, so the ratio is the balls' (the study's
// runs: 17,777 balls at 32 %, 13,891 at 25 %).
TEST(SweepEta, ExpectedCostOfAChargeBySizeClasses) {
    const SweepSpec s = load_sweep(kSrc + "/cases/ball-mill-study.toml");
    const std::vector<double> c =
        expected_case_costs(s, {{0, "c65-j25", 0.65, 0.25}, {1, "c65-j32", 0.65, 0.32}});
    ASSERT_EQ(c.size(), 2u);
    EXPECT_NEAR(c[1] / c[0], 17777.0 / 13891.0, 1e-12);
}

TEST(SweepEta, SecondsLeftFromFinishedCasesRate) {
    EtaModel m;
    EXPECT_EQ(m.seconds_left(100, {}, 1), -1); // nothing finished yet
    m.add(100, 50);                            // 0.5 wall s per ball-second
    m.add(0, 10);                              // unknown cost: ignored
    EXPECT_DOUBLE_EQ(m.seconds_left(200, {}, 1), 100);
    // a running case of cost 100 that has taken 20 s has 30 s left; one over its estimate, none
    EXPECT_DOUBLE_EQ(m.seconds_left(200, {{100, 20}, {100, 80}}, 1), 130);
    EXPECT_DOUBLE_EQ(m.seconds_left(200, {{100, 20}}, 2), 65);
    // with a progress report the fraction decides: 40 % done leaves 60 % of 50 s
    EXPECT_DOUBLE_EQ(m.seconds_left(0, {{100, 80, 0.4}}, 1), 30);
}

// A first sitting has no finished case: the running ones set the pace once
// they are 2 % in (40 % of a 100 ball-second case in 80 s: 2 s per ball-second).
TEST(SweepEta, BeforeAnyCaseFinishesTheRunningCasesSetThePace) {
    const EtaModel m = eta_from_running({{100, 80, 0.4}, {100, 5, 0.01}, {100, 3, -1}});
    ASSERT_TRUE(m.known());
    EXPECT_DOUBLE_EQ(m.seconds_left(100, {{100, 80, 0.4}}, 1), 100 * 2 + 0.6 * 100 * 2);
    EXPECT_FALSE(eta_from_running({{100, 5, 0.01}, {100, 3, -1}}).known());
}

// Until this sitting has finished 3 cases its rate is pooled with the earlier
// ones: one slow first case must not double the ETA; from 3 on, this sitting's.
TEST(SweepEta, ThisSittingsRateOnceItHasThreeCases) {
    EtaModel earlier, now;
    for (int k = 0; k < 20; ++k)
        earlier.add(100, 50); // 0.5 wall s per ball-second
    now.add(100, 100);        // 1.0
    const EtaModel pooled = EtaModel::choose(earlier, now);
    EXPECT_EQ(pooled.cases(), 21);
    EXPECT_DOUBLE_EQ(pooled.seconds_left(100, {}, 1), 100 * (20 * 50.0 + 100) / 2100);
    now.add(100, 100);
    now.add(100, 100);
    EXPECT_DOUBLE_EQ(EtaModel::choose(earlier, now).seconds_left(100, {}, 1), 100);
    EXPECT_FALSE(EtaModel::choose(EtaModel{}, EtaModel{}).known());
}

// eta_from_finished reads the finished cases' summary.json (balls, omega, wall
// time of all sittings); unfinished or unreadable ones do not count.
TEST(SweepEta, SeededFromTheFinishedCasesOfTheFolder) {
    TempDir t;
    ms::mill::ScheduleSpec sch;
    sch.settle_s = 0.5;
    sch.ramp_s = 0.5;
    sch.revolutions = 3;
    auto write_case = [&](const std::string& name, bool done, const std::string& summary) {
        fs::create_directories(t.path / "cases" / name);
        std::ofstream(t.path / "cases" / name / "summary.json") << summary;
        if (done) std::ofstream(t.path / "cases" / name / "DONE") << "{}";
    };
    write_case("a", true, R"({"ball_count": 1000, "omega_rad_s": 6.283185307179586, "wall_s": 700})");
    write_case("b", false, R"({"ball_count": 1000, "omega_rad_s": 6.283185307179586, "wall_s": 5})");
    write_case("c", true, R"({"status": "completed"})");
    const EtaModel m = eta_from_finished(t.path.string(), sch);
    ASSERT_TRUE(m.known());
    EXPECT_DOUBLE_EQ(m.seconds_left(7000, {}, 1), 700); // case a: 700 s for 7000 ball-seconds
}
