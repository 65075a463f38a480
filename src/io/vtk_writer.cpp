#include "io/vtk_writer.hpp"

#include <bit>
#include <cstring>
#include <filesystem>
#include <regex>

#include <fmt/format.h>

#include "common/error.hpp"
#include "io/file_util.hpp"

namespace ms::io {

static_assert(std::endian::native == std::endian::little, "the VTK writer declares byte_order=LittleEndian");

namespace {

template <class T> std::string raw_bytes(const T* data, std::size_t n) {
    return std::string(reinterpret_cast<const char*>(data), n * sizeof(T));
}
std::string vec_bytes(const std::vector<Vec3>& v) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
    return raw_bytes(reinterpret_cast<const double*>(v.data()), 3 * v.size());
}

} // namespace

void VtpBuilder::points(const std::vector<Vec3>& xyz) {
    n_points_ = xyz.size();
    points_ = {"Points", "Float64", 3, vec_bytes(xyz)};
}

void VtpBuilder::verts_for_all_points() {
    std::vector<std::int64_t> conn(n_points_), off(n_points_);
    for (std::size_t i = 0; i < n_points_; ++i)
        conn[i] = static_cast<std::int64_t>(i), off[i] = conn[i] + 1;
    n_verts_ = n_points_;
    verts_ = {{"connectivity", "Int64", 1, raw_bytes(conn.data(), conn.size())},
              {"offsets", "Int64", 1, raw_bytes(off.data(), off.size())}};
}

void VtpBuilder::polys(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
    std::vector<std::int64_t> conn, off;
    conn.reserve(3 * triangles.size());
    for (const auto& t : triangles) {
        for (std::uint32_t v : t)
            conn.push_back(v);
        off.push_back(static_cast<std::int64_t>(conn.size())); // end of each cell (XML format 1.0)
    }
    n_polys_ = triangles.size();
    polys_ = {{"connectivity", "Int64", 1, raw_bytes(conn.data(), conn.size())},
              {"offsets", "Int64", 1, raw_bytes(off.data(), off.size())}};
}

void VtpBuilder::point_array(const std::string& name, const std::vector<double>& v) {
    point_data_.push_back({name, "Float64", 1, raw_bytes(v.data(), v.size())});
}
void VtpBuilder::point_array(const std::string& name, const std::vector<Vec3>& v) {
    point_data_.push_back({name, "Float64", 3, vec_bytes(v)});
}
void VtpBuilder::point_array(const std::string& name, const std::vector<std::int32_t>& v) {
    point_data_.push_back({name, "Int32", 1, raw_bytes(v.data(), v.size())});
}
void VtpBuilder::cell_array(const std::string& name, const std::vector<double>& v) {
    cell_data_.push_back({name, "Float64", 1, raw_bytes(v.data(), v.size())});
}
void VtpBuilder::cell_array(const std::string& name, const std::vector<Vec3>& v) {
    cell_data_.push_back({name, "Float64", 3, vec_bytes(v)});
}
void VtpBuilder::cell_array(const std::string& name, const std::vector<std::int32_t>& v) {
    cell_data_.push_back({name, "Int32", 1, raw_bytes(v.data(), v.size())});
}

void VtpBuilder::field_strings(const std::string& name, const std::vector<std::string>& values) {
    field_strings_.emplace_back(name, values);
}

std::string VtpBuilder::str() const {
    std::string xml, appended;
    auto array_tag = [&](const Array& a, bool named) {
        xml += fmt::format("        <DataArray type=\"{}\"{} NumberOfComponents=\"{}\" format=\"appended\" "
                           "offset=\"{}\"/>\n",
                           a.type, named ? " Name=\"" + a.name + "\"" : std::string(), a.components,
                           appended.size());
        const std::uint64_t nbytes = a.bytes.size();
        appended.append(reinterpret_cast<const char*>(&nbytes), sizeof nbytes);
        appended += a.bytes;
    };
    xml += "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
           "  <PolyData>\n";
    if (!field_strings_.empty()) {
        // VTK's XML form of a string array: each string's character codes, then a 0
        xml += "    <FieldData>\n";
        for (const auto& [name, values] : field_strings_) {
            xml += fmt::format("      <DataArray type=\"String\" Name=\"{}\" NumberOfTuples=\"{}\" "
                               "format=\"ascii\">\n       ",
                               name, values.size());
            for (const std::string& v : values) {
                for (const char ch : v)
                    xml += fmt::format(" {}", static_cast<unsigned>(static_cast<unsigned char>(ch)));
                xml += " 0";
            }
            xml += "\n      </DataArray>\n";
        }
        xml += "    </FieldData>\n";
    }
    xml += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
                       n_points_, n_verts_, n_polys_);
    auto section = [&](const char* tag, const std::vector<Array>& arrays, bool named) {
        xml += fmt::format("      <{}>\n", tag);
        for (const auto& a : arrays)
            array_tag(a, named);
        xml += fmt::format("      </{}>\n", tag);
    };
    section("PointData", point_data_, true);
    section("CellData", cell_data_, true);
    xml += "      <Points>\n";
    array_tag(points_, false);
    xml += "      </Points>\n";
    section("Verts", verts_, true);
    section("Polys", polys_, true);
    xml += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
    xml += appended;
    xml += "\n  </AppendedData>\n</VTKFile>\n";
    return xml;
}

void write_particles_vtp(const std::string& path, const dem::Particles& p,
                         const std::vector<std::string>& material_names) {
    VtpBuilder b;
    b.points(p.pos);
    b.verts_for_all_points();
    std::vector<std::int32_t> id(p.size()), material(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        id[i] = static_cast<std::int32_t>(p.id[i]);
        material[i] = p.material[i];
    }
    b.point_array("id", id);
    b.point_array("radius", p.radius);
    b.point_array("material", material);
    b.point_array("velocity", p.vel);
    b.point_array("angular_velocity", p.omega);
    b.point_array("force", p.force);
    if (!material_names.empty()) b.field_strings("material_names", material_names);
    write_file_atomic(path, b.str());
}

void write_mesh_vtp(const std::string& path, const MeshFrame& m) {
    VtpBuilder b;
    b.points(m.points);
    b.polys(m.triangles);
    b.cell_array("force", m.force);
    b.cell_array("group", m.group);
    b.cell_array("wall", m.wall);
    if (!m.force_time_avg.empty()) b.cell_array("force_time_avg", m.force_time_avg);
    if (!m.wear_shear_j.empty()) b.cell_array("wear_shear_j", m.wear_shear_j);
    if (!m.wear_impact_j.empty()) b.cell_array("wear_impact_j", m.wear_impact_j);
    if (!m.wear_shear_w_m2.empty()) b.cell_array("wear_shear_w_m2", m.wear_shear_w_m2);
    if (!m.wear_impact_w_m2.empty()) b.cell_array("wear_impact_w_m2", m.wear_impact_w_m2);
    if (!m.group_names.empty()) b.field_strings("group_names", m.group_names);
    if (!m.wall_names.empty()) b.field_strings("wall_names", m.wall_names);
    write_file_atomic(path, b.str());
}

void PvdSeries::load_existing(double t_max) {
    entries_.clear();
    if (!std::filesystem::exists(path_)) return;
    const std::string text = read_file(path_);
    static const std::regex dataset(R"re(<DataSet\s+timestep="([^"]*)"[^>]*file="([^"]*)")re");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset); it != std::sregex_iterator();
         ++it) {
        const double t = std::stod((*it)[1].str());
        if (t <= t_max) entries_.emplace_back(t, (*it)[2].str());
    }
    write();
}

void PvdSeries::add(double time_s, const std::string& file) {
    entries_.emplace_back(time_s, file);
    write();
}

void PvdSeries::write() const {
    std::string s = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                    "  <Collection>\n";
    for (const auto& [t, f] : entries_)
        s += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, f);
    s += "  </Collection>\n</VTKFile>\n";
    write_file_atomic(path_, s);
}

} // namespace ms::io
