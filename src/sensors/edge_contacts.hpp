#pragma once
// How much of each lifter face's torque comes from contacts on an edge or a
// corner the face shares with another sheet (issue 18, item 4). A ball over
// a convex lifter edge (BF/TF, TF/FF) gets one contact, credited to one of
// the two sheets by the engine's rule (docs/walls.md, "Which group a contact
// on a shared edge goes to"); another code may split it or credit the other
// sheet. This meter, sampled over the analysis window, says how large that
// share is, so that a difference between codes in T_BF or T_TF can be told
// from a difference in physics.
#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/world.hpp"
#include "mill/mill_mesh.hpp"

namespace ms::sensors {

class EdgeContactMeter {
  public:
    /// ring_wall: the world's wall index of the mesh's ring (a mill: 0).
    EdgeContactMeter(const mill::MillMesh& mesh, std::uint16_t ring_wall);
    /// Adds the current step's ring contacts.
    void sample(const dem::World& w);
    /// Per face type, summed over all lifters: the mean resisting torque of the
    /// sampled steps ("t_nm"), the part of it from contacts on a shared sheet
    /// edge or corner ("t_edge_nm"), their ratio, and the same for the force
    /// magnitude ("edge_force_share").
    nlohmann::json to_json() const;
    std::vector<double> state() const;
    void set_state(const std::vector<double>& s);

    /// Bit k (k = 0..2): the triangle's edge from vertex k to vertex k + 1
    /// borders a triangle of another group; bit 3 + k: vertex k is shared with
    /// another group. For the tests.
    std::uint8_t shared_mask(std::size_t triangle) const { return mask_[triangle]; }

  private:
    std::uint16_t ring_wall_;
    std::vector<std::uint8_t> mask_;                        // per ring triangle
    std::vector<std::int8_t> face_of_;                      // per group id: mill::LifterFace index, or -1
    std::array<double, 4> t_{}, t_edge_{}, f_{}, f_edge_{}; // sums over samples (t: -tz, f: |F|)
    double samples_ = 0;
};

} // namespace ms::sensors
