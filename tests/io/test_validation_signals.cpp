// Input validation of signal files (issue 6, item 4): gaps, NaN, malformed
// rows, in the analysis reader (signals.csv, front views, measured data) and
// in io::read_csv (the simulation's own CSVs, read back on resume). Missing
// samples (empty field or nan) are legal and become NaN; everything that
// makes the time axis unusable is an error naming file, line and column;
// gaps and irregular sampling are warnings, since the angle binning copes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "analysis/csv_table.hpp"
#include "analysis/run_analysis.hpp"
#include "common/error.hpp"
#include "io/csv_writer.hpp"

using namespace ms;
namespace fs = std::filesystem;

namespace {

std::string parse_error(const std::string& text) {
    try {
        analysis::parse_csv(text, "signals.csv");
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

/// Time axis check of the first column; the error, or the warnings joined by " | ".
std::string time_axis(const std::string& text) {
    const analysis::CsvTable t = analysis::parse_csv(text, "signals.csv");
    std::vector<std::string> warnings;
    try {
        analysis::check_time_axis(t, t.data[0], warnings);
    } catch (const Error& e) {
        return std::string("error: ") + e.what();
    }
    std::string out;
    for (const auto& w : warnings)
        out += (out.empty() ? "" : " | ") + w;
    return out;
}

/// "t_s,f\n" and rows at the given times, f = 1.
std::string series(const std::vector<std::string>& times) {
    std::string s = "# signals\nt_s,f\n";
    for (const auto& t : times)
        s += t + ",1\n";
    return s;
}

std::string io_error(const std::string& bytes, const std::string& path) {
    std::ofstream(path, std::ios::binary) << bytes;
    try {
        io::read_csv(path);
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

} // namespace

TEST(ValidationSignals, MissingSamplesBecomeNaN) {
    const analysis::CsvTable t =
        analysis::parse_csv("t_s,fx,fy,fz\n0,,nan,NaN\n0.001,-nan,1,+2\n", "signals.csv");
    ASSERT_EQ(t.rows(), 2u);
    EXPECT_TRUE(std::isnan(t.col("fx")[0]));
    EXPECT_TRUE(std::isnan(t.col("fy")[0]));
    EXPECT_TRUE(std::isnan(t.col("fz")[0]));
    EXPECT_TRUE(std::isnan(t.col("fx")[1]));
    EXPECT_EQ(t.col("fz")[1], 2.0);
}

TEST(ValidationSignals, MalformedFilesNameLineAndColumn) {
    EXPECT_EQ(parse_error("t_s,fx\n0,1\n0.001,1.2.3\n"), "signals.csv:3: key 'fx': not a number: '1.2.3'");
    EXPECT_EQ(parse_error("t_s,fx\n0,1\n0.001\n"), "signals.csv:3: expected 2 fields, found 1");
    EXPECT_EQ(parse_error("t_s,fx\n0,1,2\n"), "signals.csv:2: expected 2 fields, found 3");
    EXPECT_EQ(parse_error(""), "signals.csv: no header row (file is empty or only comments)");
    EXPECT_EQ(parse_error("# only a comment\n\n"),
              "signals.csv: no header row (file is empty or only comments)");
    EXPECT_EQ(parse_error("t_s,fx,t_s\n"), "signals.csv:1: key 't_s': duplicate column name");
    EXPECT_EQ(parse_error("t_s,,fx\n"), "signals.csv:1: empty column name in header row");
    EXPECT_EQ(parse_error("t_s,fx\n0,1e999\n"), "signals.csv:2: key 'fx': not a number: '1e999'");
    EXPECT_EQ(parse_error("# ff_cal = 2.5\nt_s\n0\n"), "(no error)");
    try {
        analysis::parse_csv("# ff_cal = two\nt_s\n0\n", "signals.csv").meta_number("ff_cal", 1.0);
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "signals.csv: key 'ff_cal': header value 'two' is not a finite number");
    }
}

TEST(ValidationSignals, UnusableTimeAxisIsAnError) {
    EXPECT_EQ(time_axis(series({"0", "nan", "0.002", "0.003"})),
              "error: signals.csv:4: key 't_s': time is not a finite number");
    EXPECT_EQ(time_axis(series({"0", "", "0.002", "0.003"})),
              "error: signals.csv:4: key 't_s': time is not a finite number");
    EXPECT_EQ(time_axis(series({"0", "0.001", "0.001", "0.003"})),
              "error: signals.csv:5: key 't_s': time does not increase");
    EXPECT_EQ(time_axis(series({"0", "0.002", "0.001", "0.003"})),
              "error: signals.csv:5: key 't_s': time does not increase");
    EXPECT_EQ(time_axis(series({"0", "0.001", "0.002"})), "error: signals.csv: fewer than 4 samples");
}

// A gap (here 11 samples' worth missing at line 13) is reported with its
// line and length; the analysis then rejects the pulses across it if it is
// long in drum angle, and bridges it otherwise.
TEST(ValidationSignals, GapsAndIrregularSamplingAreWarnings) {
    std::vector<std::string> t;
    for (int i = 0; i < 10; ++i)
        t.push_back(std::to_string(i) + "e-3");
    for (int i = 20; i < 30; ++i)
        t.push_back(std::to_string(i) + "e-3");
    EXPECT_EQ(time_axis(series(t)), "signals.csv: non-uniform sampling (dt from 0.001 s to 0.011 s, median "
                                    "0.001 s); handled by binning in angle | signals.csv:13: time gap of "
                                    "0.011 s (11 median intervals): a pulse across it is rejected where the "
                                    "gap spans more than 3 bins or 4 median steps of drum angle, "
                                    "interpolated otherwise");
    std::vector<std::string> regular;
    for (int i = 0; i < 10; ++i)
        regular.push_back(std::to_string(i) + "e-3");
    EXPECT_EQ(time_axis(series(regular)), "");
}

TEST(ValidationSignals, SimulationCsvReader) {
    const std::string p =
        (fs::temp_directory_path() / ("ms_vsig_" + std::to_string(::getpid()) + ".csv")).string();
    // the same reader as the analysis' (common/csv_table.hpp), stricter: no empty field
    EXPECT_EQ(io_error("# c\nt_s,a\n0,1\n0.1,x\n", p), p + ":4: key 'a': not a number: 'x'");
    EXPECT_EQ(io_error("t_s,a\n0,1\n0.1,\n", p), p + ":3: key 'a': not a number: ''");
    EXPECT_EQ(io_error("t_s,a\n0,1\n0.1\n", p), p + ":3: expected 2 fields, found 1");
    EXPECT_EQ(io_error("", p), p + ": no header row (file is empty or only comments)");
    EXPECT_EQ(io_error("# only comments\n", p), p + ": no header row (file is empty or only comments)");
    // A run killed mid-write leaves a partial last line: not a row, flagged.
    std::ofstream(p, std::ios::binary) << "t_s,a\n0,1\n0.1,2\n0.2,3";
    const io::CsvTable t = io::read_csv(p);
    EXPECT_EQ(t.rows(), 2u);
    EXPECT_TRUE(t.had_partial_line);
    fs::remove(p);
    EXPECT_EQ(io_error("", (fs::temp_directory_path() / "no/such/dir/x.csv").string()),
              (fs::temp_directory_path() / "no/such/dir/x.csv").string() + ": cannot open file");
}

// Found by fuzz_io_csv: truncate_csv_after (resume) took a blank CRLF line
// for the header, so it kept rows read_csv does not see as rows.
TEST(ValidationSignals, TruncateAgreesWithReadCsvOnCrlf) {
    const std::string p =
        (fs::temp_directory_path() / ("ms_vtrunc_" + std::to_string(::getpid()) + ".csv")).string();
    std::ofstream(p, std::ios::binary) << "\r\n# c\r\nt_s,a\r\n0.1,1\r\n0.9,2\r\n";
    EXPECT_EQ(io::truncate_csv_after(p, 0.5), 1u);
    const io::CsvTable t = io::read_csv(p);
    ASSERT_EQ(t.rows(), 1u);
    EXPECT_EQ(t.data[0][0], 0.1);
    fs::remove(p);
}
