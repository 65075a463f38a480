// Input validation of STL walls as a user meets it (issue 6, item 4): a case
// file names an STL that is missing, empty, truncated, not STL, has NaN or
// infinite vertices, or overflows when scaled. The parser catches a missing
// file; the scene builder reads the file and must stop with a message that
// names it and says what is wrong. The reader's own unit tests are in
// tests/dem/test_stl.cpp; the topology check (holes) in test_validation_mesh.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "common/error.hpp"
#include "dem/stl.hpp"
#include "dem/world.hpp"
#include "io/case_spec.hpp"
#include "run/scene_builder.hpp"

using namespace ms;
using namespace ms::io;
using namespace ms::run;
namespace fs = std::filesystem;

namespace {

const std::string kCase = R"([simulation]
end_time_s = 0.1

[[materials]]
name = "steel"
density_kg_m3 = 7800
youngs_modulus_pa = 1e8

[[interactions]]
materials = ["steel", "steel"]
restitution = 0.9
mu_static = 0.4

[[particles]]
position_m = [0.2, 0.2, 0.2]
radius_m = 0.01
material = "steel"

[[walls]]
name = "drum"
type = "stl"
material = "steel"
file = "wall.stl"
scale = SCALE
)";

class ValidationStl : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("ms_vstl_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string stl_path() const { return (dir_ / "wall.stl").string(); }
    void write_stl(const std::string& bytes) const { std::ofstream(stl_path(), std::ios::binary) << bytes; }

    /// The error of loading the case and building its world ("(no error)" if none).
    std::string case_error(const std::string& scale = "1.0") const {
        std::string text = kCase;
        text.replace(text.find("SCALE"), 5, scale);
        const std::string case_path = (dir_ / "case.toml").string();
        std::ofstream(case_path) << text;
        try {
            const CaseSpec c = load_case(case_path);
            dem::World w;
            build_world(c, w);
        } catch (const Error& e) {
            return e.what();
        }
        return "(no error)";
    }

    fs::path dir_;
};

// One tetrahedron far from the particle, as ASCII STL with a placeholder for
// the last coordinate so a test can put NaN or Inf there.
std::string ascii_tetra(const std::string& last = "1") {
    return "solid t\n"
           "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
           "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
           "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
           "facet normal 0 0 0\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 " +
           last + "\nendloop\nendfacet\nendsolid t\n";
}

std::string binary_of(const std::string& ascii, const std::string& scratch) {
    { std::ofstream(scratch, std::ios::binary) << ascii; }
    const dem::TriangleMesh m = dem::read_stl(scratch, 0);
    dem::write_stl_binary(scratch, m, "t");
    std::ifstream in(scratch, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace

TEST_F(ValidationStl, ValidFileBuilds) {
    write_stl(ascii_tetra());
    EXPECT_EQ(case_error(), "(no error)");
}

TEST_F(ValidationStl, MissingFileIsReportedByTheParserWithTheKey) {
    EXPECT_EQ(case_error(),
              (dir_ / "case.toml").string() + ":23: key 'walls[0].file': STL file not found: " + stl_path());
}

TEST_F(ValidationStl, EmptyFile) {
    write_stl("");
    EXPECT_EQ(case_error(), stl_path() + ": STL file is empty");
}

TEST_F(ValidationStl, TruncatedBinary) {
    const std::string bin = binary_of(ascii_tetra(), (dir_ / "scratch.stl").string());
    ASSERT_EQ(bin.size(), 84u + 4 * 50);
    write_stl(bin.substr(0, bin.size() - 30));
    EXPECT_EQ(case_error(), stl_path() +
                                ": truncated binary STL: the header declares 4 triangles (284 bytes) "
                                "but the file has 254 bytes");
}

TEST_F(ValidationStl, TruncatedAscii) {
    const std::string text = ascii_tetra();
    write_stl(text.substr(0, text.find("vertex 0 0 1\nendloop"))); // ends after line 12
    EXPECT_EQ(case_error(), stl_path() + ":12: ASCII STL: unexpected end of file, expected 'vertex'");
}

TEST_F(ValidationStl, NotAnStlFile) {
    write_stl("<html>404</html>\n");
    EXPECT_EQ(case_error(), stl_path() + ": not an STL file: 17 bytes is too short for binary STL (84-byte "
                                         "minimum) and the text does not start with 'solid'");
}

TEST_F(ValidationStl, NaNAndInfVerticesAscii) {
    write_stl(ascii_tetra("nan"));
    EXPECT_EQ(case_error(), stl_path() + ":27: ASCII STL: vertex coordinate nan is not finite");
    write_stl(ascii_tetra("inf"));
    EXPECT_EQ(case_error(), stl_path() + ":27: ASCII STL: vertex coordinate inf is not finite");
}

TEST_F(ValidationStl, NaNVertexBinary) {
    std::string bin = binary_of(ascii_tetra(), (dir_ / "scratch.stl").string());
    const float nan = std::nanf("");
    std::memcpy(bin.data() + 84 + 3 * 50 + 12 + 2 * 12 + 8, &nan, 4); // triangle 4, vertex 3, z
    write_stl(bin);
    EXPECT_EQ(case_error(), stl_path() + ": binary STL triangle 4 of 4: vertex 3 is not finite (0, 0, nan)");
}

// Finite coordinates times a finite scale can still overflow to Inf; that is
// a bad scale, not a degenerate triangle.
TEST_F(ValidationStl, ScaleThatOverflowsTheCoordinates) {
    write_stl(ascii_tetra("1e300"));
    // The line is the facet's (line 23), as for degenerate triangles.
    EXPECT_EQ(case_error("1e10"),
              stl_path() + ":23: STL vertex (0, 0, 1e+300) times scale 10000000000 is not finite");
}
