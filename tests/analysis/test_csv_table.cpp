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
