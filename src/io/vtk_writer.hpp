#pragma once
// ParaView output: VTK XML PolyData (.vtp) with raw appended binary data
// (header_type UInt64, native little-endian), and the .pvd series index.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/vec3.hpp"
#include "dem/particles.hpp"

namespace ms::io {

/// Builds one .vtp file. Arrays are copied in; str() lays out the XML and the
/// appended block (offsets are relative to the byte after the '_' marker).
class VtpBuilder {
  public:
    void points(const std::vector<Vec3>& xyz);
    /// One vertex cell per point (how ParaView shows a particle cloud).
    void verts_for_all_points();
    void polys(const std::vector<std::array<std::uint32_t, 3>>& triangles);
    void point_array(const std::string& name, const std::vector<double>& v);
    void point_array(const std::string& name, const std::vector<Vec3>& v);
    void point_array(const std::string& name, const std::vector<std::int32_t>& v);
    void cell_array(const std::string& name, const std::vector<double>& v);
    void cell_array(const std::string& name, const std::vector<Vec3>& v);
    void cell_array(const std::string& name, const std::vector<std::int32_t>& v);
    /// A string array of the whole data set (FieldData): names of the ids an
    /// integer array holds, so that ParaView shows "steel" where the cells say 0.
    void field_strings(const std::string& name, const std::vector<std::string>& values);
    std::string str() const;

  private:
    struct Array {
        std::string name, type;
        int components = 1;
        std::string bytes;
    };
    std::size_t n_points_ = 0, n_verts_ = 0, n_polys_ = 0;
    Array points_;
    std::vector<Array> verts_, polys_, point_data_, cell_data_;
    std::vector<std::pair<std::string, std::vector<std::string>>> field_strings_;
};

/// Particles: points = centres; arrays id, radius, material, velocity,
/// angular_velocity, force; material_names (FieldData, by material id) when given.
void write_particles_vtp(const std::string& path, const dem::Particles& p,
                         const std::vector<std::string>& material_names = {});

/// A triangle mesh in the world frame with per-triangle data.
struct MeshFrame {
    std::vector<Vec3> points;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<Vec3> force;          // N, exerted by the particles on each triangle this step
    std::vector<std::int32_t> group;  // wall group id
    std::vector<std::int32_t> wall;   // wall index
    std::vector<Vec3> force_time_avg; // N, mean over the averaging window (empty: not written)
    // contact work on each triangle since the window began (dem::TriangleWear; empty: not written):
    // J, and W/m^2 over the window's duration (the wear intensity)
    std::vector<double> wear_shear_j, wear_impact_j, wear_shear_w_m2, wear_impact_w_m2;
    std::vector<std::string> group_names; // by group id (FieldData group_names; empty: not written)
    std::vector<std::string> wall_names;  // by wall index (FieldData wall_names; empty: not written)
};
void write_mesh_vtp(const std::string& path, const MeshFrame& m);

/// The .pvd collection ParaView opens as a time series. Every add() rewrites
/// the index atomically, so it always lists only frames that exist.
class PvdSeries {
  public:
    explicit PvdSeries(std::string path) : path_(std::move(path)) {}
    /// Read an existing index (resume), keeping entries with time <= t_max.
    void load_existing(double t_max);
    /// file: relative to the .pvd's directory.
    void add(double time_s, const std::string& file);
    std::size_t size() const { return entries_.size(); }

  private:
    std::string path_;
    std::vector<std::pair<double, std::string>> entries_;
    void write() const;
};

} // namespace ms::io
