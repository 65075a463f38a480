// STL reading and writing: round trips, format detection and every bad-input message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "common/error.hpp"
#include "dem/stl.hpp"
#include "mesh_shapes.hpp"

namespace ms::dem {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class StlTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("ms_stl_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::string write(const std::string& name, const std::string& bytes) const {
        const std::string p = path(name);
        std::ofstream(p, std::ios::binary) << bytes;
        return p;
    }
    static std::string slurp(const std::string& p) {
        std::ifstream in(p, std::ios::binary);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }

    fs::path dir_;
};

std::string data_file(const std::string& name) {
    return std::string(MILLSENSE_SOURCE_DIR) + "/tests/dem/data/" + name;
}

// The message of the ms::Error thrown by read_stl (empty if none).
std::string read_error(const std::string& p) {
    try {
        read_stl(p, 0);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TriangleMesh two_group_mesh() {
    TriangleMesh m = test::fan_square(0.5, 0.25, 0);
    TriangleMesh side = test::cylinder(0.3, 0.2, 6, 1);
    m.append(side);
    return m;
}

void expect_same_triangles(const TriangleMesh& a, const TriangleMesh& b, double tol) {
    ASSERT_EQ(a.n_triangles(), b.n_triangles());
    for (std::size_t t = 0; t < a.n_triangles(); ++t)
        for (int k = 0; k < 3; ++k) {
            const Vec3 &u = a.vertices[a.triangles[t][k]], &v = b.vertices[b.triangles[t][k]];
            EXPECT_NEAR(u.x, v.x, tol);
            EXPECT_NEAR(u.y, v.y, tol);
            EXPECT_NEAR(u.z, v.z, tol);
        }
}

// Binary STL stores floats: coordinates of size <= 0.5 come back within
// 0.5 * 2^-24 * 0.5 (half a float ulp), checked with 3e-8.
TEST_F(StlTest, BinaryRoundTrip) {
    const TriangleMesh m = two_group_mesh();
    write_stl_binary(path("m.stl"), m, "drum");
    StlReadInfo info;
    const TriangleMesh back = read_stl(path("m.stl"), 7, 1.0, &info);
    EXPECT_TRUE(info.binary);
    EXPECT_EQ(info.triangles_in_file, m.n_triangles());
    EXPECT_EQ(info.degenerate_dropped, 0u);
    expect_same_triangles(m, back, 3e-8);
    for (GroupId g : back.triangle_group)
        EXPECT_EQ(g, 7);
    EXPECT_EQ(fs::file_size(path("m.stl")), 84 + 50 * m.n_triangles());
    EXPECT_NE(slurp(path("m.stl")).substr(0, 5), "solid"); // header must not look ASCII
}

// ASCII uses shortest round-trip decimal form: the doubles come back exactly.
TEST_F(StlTest, AsciiRoundTripIsExact) {
    const TriangleMesh m = two_group_mesh();
    write_stl_ascii(path("m.stl"), m, "drum");
    StlReadInfo info;
    const TriangleMesh back = read_stl(path("m.stl"), 0, 1.0, &info);
    EXPECT_FALSE(info.binary);
    EXPECT_EQ(info.solid_name, "drum");
    expect_same_triangles(m, back, 0.0);
}

TEST_F(StlTest, GroupFilterAndScale) {
    const TriangleMesh m = two_group_mesh();
    auto only_one = [](GroupId g, const void*) { return g == 1; };
    write_stl_binary(path("side.stl"), m, "side", only_one);
    const TriangleMesh side = read_stl(path("side.stl"), 0, 1e-3);
    ASSERT_EQ(side.n_triangles(), 12u); // 6 facets x 2 triangles
    // First triangle of the cylinder starts at (R, 0, 0) = (0.3, 0, 0), scaled by 1e-3.
    EXPECT_NEAR(side.vertices[0].x, 0.3e-3, 1e-10);
}

// Fixtures: an ASCII tetrahedron (upper-case keywords, two solids) and a
// binary one whose header starts with "solid" (detected by size, 84 + 50 n).
TEST_F(StlTest, FixturesAreDetectedByContent) {
    StlReadInfo info;
    const TriangleMesh a = read_stl(data_file("tetra_ascii.stl"), 0, 1.0, &info);
    EXPECT_FALSE(info.binary);
    EXPECT_EQ(a.n_triangles(), 4u);
    const TriangleMesh b = read_stl(data_file("tetra_binary_solid_header.stl"), 0, 1.0, &info);
    EXPECT_TRUE(info.binary);
    EXPECT_EQ(b.n_triangles(), 4u);
    expect_same_triangles(a, b, 0.0); // the fixture's vertices are exact in float
}

TEST_F(StlTest, DegenerateTrianglesAreDroppedAndCounted) {
    const std::string text =
        "solid d\n"
        "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n"
        " endloop\nendfacet\n"
        "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 2 0 0\n"
        " endloop\nendfacet\n"
        "endsolid d\n";
    StlReadInfo info;
    const TriangleMesh m = read_stl(write("d.stl", text), 0, 1.0, &info);
    EXPECT_EQ(m.n_triangles(), 1u);
    EXPECT_EQ(info.degenerate_dropped, 1u);
    EXPECT_EQ(info.first_degenerate, "line 9"); // the second facet's "facet" line
}

// --- bad input: each message names the file, and the line for ASCII ---

TEST_F(StlTest, MissingFile) {
    const std::string p = path("nope.stl");
    EXPECT_EQ(read_error(p), p + ": cannot open STL file: no such file");
}

TEST_F(StlTest, EmptyFile) {
    const std::string p = write("empty.stl", "");
    EXPECT_EQ(read_error(p), p + ": STL file is empty");
}

TEST_F(StlTest, TruncatedBinary) {
    write_stl_binary(path("full.stl"), two_group_mesh(), "x");
    const std::string full = slurp(path("full.stl"));
    const std::string p = write("cut.stl", full.substr(0, full.size() - 30));
    const std::string msg = read_error(p);
    EXPECT_EQ(msg.rfind(p + ": truncated binary STL: the header declares 20 triangles (1084 bytes)", 0), 0u)
        << msg;
    const std::string q = write("long.stl", full + "xx");
    EXPECT_NE(read_error(q).find(q + ": corrupt binary STL"), std::string::npos);
}

TEST_F(StlTest, TruncatedBinaryWithSolidHeaderHintsAtBinary) {
    const std::string full = slurp(data_file("tetra_binary_solid_header.stl"));
    const std::string p = write("cut.stl", full.substr(0, full.size() - 10));
    const std::string msg = read_error(p);
    EXPECT_NE(msg.find(p + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find("looks binary"), std::string::npos) << msg;
}

TEST_F(StlTest, TooShortAndNotAscii) {
    const std::string p = write("short.stl", "hello");
    EXPECT_NE(read_error(p).find(p + ": not an STL file"), std::string::npos);
}

TEST_F(StlTest, AsciiSyntaxErrorsNameTheLine) {
    const std::string head = "solid s\nfacet normal 0 0 1\n outer loop\n";
    struct Case {
        std::string body, expect;
    };
    const Case cases[] = {
        {head + "  vertex 0 0 0\n  vertex 1 0 0\n  vertx 0 1 0\n",
         ":6: ASCII STL: expected 'vertex', found 'vertx'"},
        {head + "  vertex 0 0 0\n  vertex 1 zero 0\n",
         ":5: ASCII STL: expected a vertex coordinate, found 'zero'"},
        {head + "  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 nan\n",
         ":6: ASCII STL: vertex coordinate nan is not finite"},
        {head + "  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 -inf\n",
         ":6: ASCII STL: vertex coordinate -inf is not finite"},
        {head + "  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 1e999\n",
         ":6: ASCII STL: vertex coordinate '1e999' is out of range"},
        {head + "  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n",
         ":8: ASCII STL: unexpected end of file: missing 'endsolid'"},
        {head + "  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\nfacets\n",
         ":9: ASCII STL: expected 'facet' or 'endsolid', found 'facets'"},
        {"solid empty\nendsolid empty\n", ": STL file contains no triangles"},
    };
    int k = 0;
    for (const Case& c : cases) {
        const std::string p = write("bad" + std::to_string(k++) + ".stl", c.body);
        EXPECT_EQ(read_error(p), p + c.expect);
    }
}

TEST_F(StlTest, BinaryNonFiniteVertexNamesTheTriangle) {
    write_stl_binary(path("m.stl"), test::fan_square(1.0), "x");
    std::string bytes = slurp(path("m.stl"));
    const float bad = NAN;
    // Triangle 2 (1-based), vertex 3, y: record at 84 + 50, vertex floats from +12.
    std::memcpy(bytes.data() + 84 + 50 + 12 + 2 * 12 + 4, &bad, 4);
    const std::string p = write("nan.stl", bytes);
    EXPECT_EQ(read_error(p).rfind(p + ": binary STL triangle 2 of 8: vertex 3 is not finite", 0), 0u)
        << read_error(p);
}

TEST_F(StlTest, AllDegenerateIsAnError) {
    const std::string p = write("flat.stl", "solid f\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n"
                                            "vertex 0 0 0\nvertex 0 0 0\nendloop\nendfacet\nendsolid f\n");
    EXPECT_EQ(read_error(p), p + ": all 1 triangles of the STL file are degenerate (zero area)");
}

TEST_F(StlTest, BadScale) {
    const std::string p = data_file("tetra_ascii.stl");
    EXPECT_THROW(read_stl(p, 0, 0.0), Error);
    EXPECT_THROW(read_stl(p, 0, -1.0), Error);
    EXPECT_THROW(read_stl(p, 0, NAN), Error);
}

TEST_F(StlTest, UnwritablePath) {
    EXPECT_THROW(write_stl_binary(path("no/such/dir/m.stl"), test::fan_square(1.0), "x"), Error);
}

} // namespace
} // namespace ms::dem
