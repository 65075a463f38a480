#pragma once
// A test-only reader of the .vtp files millsense writes (VtpBuilder: XML
// PolyData with a raw appended block), shared by the writer and run tests.
#include <cstdint>
#include <cstring>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ms::io::test {

/// Minimal reader of what VtpBuilder writes: enough of the VTK XML format to
/// check that every declared array has exactly its bytes in the appended block.
struct ParsedVtp {
    std::size_t points = 0, verts = 0, polys = 0;
    struct Array {
        std::string name, type;
        int components = 1;
        std::size_t offset = 0;
        std::string bytes;
    };
    std::vector<Array> arrays;
    const Array& get(const std::string& name) const {
        for (const auto& a : arrays)
            if (a.name == name) return a;
        throw std::runtime_error("no array " + name);
    }
};

/// The strings of FieldData array `name` (VTK's ascii form: each string's
/// character codes, then a 0); throws when the file has no such array.
inline std::vector<std::string> field_strings(const std::string& text, const std::string& name) {
    std::smatch m;
    const std::regex arr("<DataArray type=\"String\" Name=\"" + name +
                         "\" NumberOfTuples=\"(\\d+)\" format=\"ascii\">([^<]*)</DataArray>");
    const std::string xml = text.substr(0, text.find("<AppendedData"));
    if (!std::regex_search(xml, m, arr)) throw std::runtime_error("no FieldData string array " + name);
    std::vector<std::string> out(1);
    std::istringstream codes(m[2].str());
    for (unsigned c; codes >> c;)
        if (c == 0)
            out.emplace_back();
        else
            out.back() += static_cast<char>(c);
    out.pop_back(); // after the last 0
    EXPECT_EQ(out.size(), std::stoul(m[1])) << name;
    return out;
}

inline ParsedVtp parse_vtp(const std::string& text) {
    ParsedVtp p;
    const auto marker = text.find("<AppendedData encoding=\"raw\">");
    EXPECT_NE(marker, std::string::npos);
    const std::string xml = text.substr(0, marker);
    EXPECT_NE(xml.find("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                       "header_type=\"UInt64\">"),
              std::string::npos);
    std::smatch m;
    EXPECT_TRUE(std::regex_search(
        xml, m, std::regex(R"re(NumberOfPoints="(\d+)" NumberOfVerts="(\d+)".*NumberOfPolys="(\d+)")re")));
    p.points = std::stoul(m[1]), p.verts = std::stoul(m[2]), p.polys = std::stoul(m[3]);
    const std::size_t data_start = text.find('_', marker) + 1;
    const std::regex arr(
        R"re(<DataArray type="(\w+)"(?: Name="(\w+)")? NumberOfComponents="(\d+)" format="appended" offset="(\d+)"/>)re");
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), arr); it != std::sregex_iterator(); ++it) {
        ParsedVtp::Array a;
        a.type = (*it)[1], a.name = (*it)[2].matched ? (*it)[2].str() : "Points";
        a.components = std::stoi((*it)[3]), a.offset = std::stoul((*it)[4]);
        std::uint64_t n = 0;
        std::memcpy(&n, text.data() + data_start + a.offset, sizeof n);
        a.bytes = text.substr(data_start + a.offset + 8, n);
        EXPECT_EQ(a.bytes.size(), n) << a.name;
        p.arrays.push_back(a);
    }
    // the last array ends right before the closing newline of the block
    EXPECT_EQ(text.substr(text.size() - 30), std::string("\n  </AppendedData>\n</VTKFile>\n").substr(0, 30));
    return p;
}

inline std::size_t type_size(const std::string& t) {
    return t == "Float64" || t == "Int64" ? 8 : 4;
}

template <class T> std::vector<T> values(const ParsedVtp::Array& a) {
    std::vector<T> v(a.bytes.size() / sizeof(T));
    std::memcpy(v.data(), a.bytes.data(), a.bytes.size());
    return v;
}

} // namespace ms::io::test
