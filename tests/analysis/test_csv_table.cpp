#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "analysis/csv_table.hpp"
#include "common/error.hpp"
#include "fixture.hpp"

using namespace ms::analysis;

TEST(CsvTable, ParsesCommentsMetadataAndMissingValues) {
    const CsvTable t = parse_csv(
        "# made by hand\n# ff_cal = 2.5  # N per unit\n\nt_s, a ,b\n0,1,\n1,+2,nan\r\n2,3e1,-4\n", "x.csv");
    ASSERT_EQ(t.columns, (std::vector<std::string>{"t_s", "a", "b"}));
    ASSERT_EQ(t.rows(), 3u);
    EXPECT_DOUBLE_EQ(t.col("a")[1], 2.0);
    EXPECT_DOUBLE_EQ(t.col("a")[2], 30.0);
    EXPECT_TRUE(std::isnan(t.col("b")[0]));
    EXPECT_TRUE(std::isnan(t.col("b")[1]));
    EXPECT_EQ(t.row_line[0], 5);
    EXPECT_DOUBLE_EQ(t.meta_number("ff_cal", 0), 2.5);
    EXPECT_DOUBLE_EQ(t.meta_number("absent", 7), 7);
}

TEST(CsvTable, ErrorsSayFileLineAndColumn) {
    try {
        parse_csv("a,b\n1,2\n3,x\n", "bad.csv");
        FAIL();
    } catch (const ms::Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.csv:3: key 'b'"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parse_csv("a,b\n1,2,3\n", "f.csv"), ms::Error);
    EXPECT_THROW(parse_csv("# only comments\n", "f.csv"), ms::Error);
    EXPECT_THROW(parse_csv("a,a\n1,2\n", "f.csv"), ms::Error);
    const CsvTable t = parse_csv("a\n1\n", "f.csv");
    EXPECT_THROW(t.col("b"), ms::Error);
    EXPECT_THROW(parse_csv("# k = abc\na\n1\n", "f.csv").meta_number("k", 0), ms::Error);
}

TEST(CsvTable, AtomicWriteLeavesNoTemporary) {
    const auto dir = ms::analysis::testing::fresh_dir("csv");
    const std::vector<double> x{1, 2.5, NAN};
    write_text_atomic(dir / "o.csv", format_csv({"x"}, {&x}));
    EXPECT_FALSE(std::filesystem::exists(dir / "o.csv.tmp"));
    const CsvTable t = read_csv(dir / "o.csv");
    ASSERT_EQ(t.rows(), 3u);
    EXPECT_DOUBLE_EQ(t.col("x")[1], 2.5);
    EXPECT_TRUE(std::isnan(t.col("x")[2]));
}

// One reader serves both kinds of file; the options say where they differ.
TEST(CsvTable, HandSavedAndOwnFilesDifferOnlyInTheLastLineAndEmptyFields) {
    const std::string text = "# c1\n#c2 = 3\nt_s,a\n0,1\n0.1,\n0.2,3";
    const CsvTable hand = parse_csv(text, "h.csv");
    EXPECT_EQ(hand.rows(), 3u); // a last line without '\n' is a row
    EXPECT_FALSE(hand.had_partial_line);
    EXPECT_TRUE(std::isnan(hand.col("a")[1]));
    EXPECT_EQ(hand.comments, (std::vector<std::string>{"c1", "c2 = 3"}));
    EXPECT_DOUBLE_EQ(hand.meta_number("c2", 0), 3);
    EXPECT_EQ(hand.header_line, 3);

    const ms::CsvOptions own{.last_line_needs_newline = true, .empty_is_nan = false};
    try {
        parse_csv(text, "o.csv", own);
        FAIL() << "an empty field in an own file is an error";
    } catch (const ms::Error& e) {
        EXPECT_STREQ(e.what(), "o.csv:5: key 'a': not a number: ''");
    }
    const CsvTable cut = parse_csv("t_s,a\n0,1\n0.1,2\n0.2,3", "o.csv", own);
    EXPECT_EQ(cut.rows(), 2u); // killed mid-write: the last line is not a row
    EXPECT_TRUE(cut.had_partial_line);
    EXPECT_EQ(cut.row(1), (std::vector<double>{0.1, 2}));

    ms::CsvOptions first = own;
    first.max_rows = 1; // a resume reads no further than it keeps
    const CsvTable one = parse_csv("t_s,a\n0,1\n0.1,x\n", "o.csv", first);
    EXPECT_EQ(one.rows(), 1u);
    EXPECT_EQ(ms::end_of_line("t_s,a\n0,1\n0.1,x\n", one.row_line.back()), 10u);
}
