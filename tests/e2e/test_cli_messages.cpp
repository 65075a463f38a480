// What the command line answers to bad values (issue 20, item 4): the
// option, what it wants and what it got; never the double maximum.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "quick_run.hpp"

namespace {

struct Answer {
    int code;
    std::string text; // stdout and stderr
};

Answer millsense(const std::string& args) {
    const std::string log = ::testing::TempDir() + "/cli_messages.log";
    const int code = e2e::run(e2e::binary() + " " + args, log);
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    return {code, s.str()};
}

const std::string kQuick = std::string(MILLSENSE_SOURCE_DIR) + "/cases/quick.toml";

TEST(CliMessages, BadNumbersSayWhatIsWanted) {
    const Answer speed = millsense("simulate " + kQuick + " --speed -1 --dry-run");
    EXPECT_NE(speed.code, 0);
    EXPECT_NE(speed.text.find("--speed: must be > 0, got -1"), std::string::npos) << speed.text;
    EXPECT_EQ(speed.text.find("179769"), std::string::npos) << speed.text;
    const Answer threads = millsense("simulate " + kQuick + " --threads abc --dry-run");
    EXPECT_NE(threads.code, 0);
    EXPECT_NE(threads.text.find("'abc' is not a whole number"), std::string::npos) << threads.text;
    const Answer steps = millsense("bench --steps 0");
    EXPECT_NE(steps.code, 0);
    EXPECT_NE(steps.text.find("must be >= 1, got 0"), std::string::npos) << steps.text;
    const Answer fill = millsense("bench --fill 0.9");
    EXPECT_NE(fill.text.find("must be in [0.25, 0.45], got 0.9"), std::string::npos) << fill.text;
}

TEST(CliMessages, UsageSaysMillsenseAndMissingFilesSayWhy) {
    const Answer help = millsense("simulate --help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.text.find("Usage: millsense simulate"), std::string::npos) << help.text.substr(0, 200);
    EXPECT_NE(help.text.find("0.55-0.95"), std::string::npos); // --speed says its range
    const Answer missing = millsense("simulate /nonexistent/case.toml --dry-run");
    EXPECT_EQ(missing.code, 1);
    EXPECT_NE(missing.text.find("cannot open case file: No such file or directory"), std::string::npos)
        << missing.text;
}

TEST(CliMessages, MillDryRunIsReadableWithoutJson) {
    const Answer text = millsense("simulate " + kQuick + " --dry-run 2>/dev/null");
    EXPECT_EQ(text.code, 0);
    EXPECT_NE(text.text.find("[operating]"), std::string::npos); // the resolved case
    EXPECT_NE(text.text.find("# dry run: 1268 balls of 22.0 mm"), std::string::npos) << text.text;
    const Answer json = millsense("simulate " + kQuick + " --dry-run --json 2>/dev/null");
    EXPECT_EQ(json.text.rfind("{", 0), 0u); // one JSON object
}

// Twice the critical speed is refused (the analysis assumes a tumbling
// charge) unless the case allows it; then it runs and is said twice: at the
// start and at the end (the energy balance of the window, 29 % here, and
// why). The shipped quick case says nothing at all. About 8 s.
TEST(CliMessages, CentrifugingRunIsRefusedOrWarned) {
    const std::string out = ::testing::TempDir() + "/tiny-speed2";
    const std::string cmd = "simulate " + std::string(MILLSENSE_SOURCE_DIR) +
                            "/cases/tiny.toml --speed 2.0 --out " + out + " --force --quiet";
    const Answer refused = millsense(cmd);
    EXPECT_EQ(refused.code, 1) << refused.text;
    EXPECT_NE(refused.text.find("operating.allow_supercritical = true"), std::string::npos) << refused.text;
    const Answer run = millsense(cmd + " --set operating.allow_supercritical=true");
    ASSERT_EQ(run.code, 0) << run.text;
    const auto s = e2e::read_json(out + "/summary.json");
    std::string all;
    for (const auto& w : s["warnings"])
        all += w.get<std::string>() + "\n";
    EXPECT_NE(all.find("above the critical speed"), std::string::npos) << all;
    EXPECT_NE(all.find("energy balance"), std::string::npos) << all;
    EXPECT_NE(run.text.find("warning: energy balance"), std::string::npos); // and on the terminal
    const auto quick = e2e::read_json(e2e::quick_run_dir() + "/summary.json");
    EXPECT_TRUE(quick["warnings"].empty()) << quick["warnings"].dump();
}

} // namespace
