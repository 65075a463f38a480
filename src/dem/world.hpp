#pragma once
// The DEM world: particles, walls, materials and the step loop.
//
// Step (velocity Verlet, Box2D-style: one lean loop over flat arrays):
//   1. half kick v += F/m dt/2, w += T/I dt/2; drift x += v dt
//   2. if the two largest moves since the last build sum to the skin (or a
//      particle moved a whole skin in a moving wall's body frame): rebuild
//      pair and wall lists, carrying history
//   3. contacts: the touching pairs of the half list compacted and resolved
//      four at a time (pair_kernel.hpp), wall contacts per particle; each
//      contact writes its own result slot (no atomics)
//   4. gather: each particle sums its contact slots in a fixed order, so the
//      result is bitwise identical for any thread count
//   5. wall-group accounting from the per-particle wall slots, reduced in
//      fixed chunks (again thread-count independent); second half kick
#include <array>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "common/vec3.hpp"
#include "dem/contact_models.hpp"
#include "dem/huge_pages.hpp"
#include "dem/materials.hpp"
#include "dem/particles.hpp"
#include "dem/thread_governor.hpp"
#include "dem/walls.hpp"

namespace ms::dem {

enum class NormalModel { HertzMindlin, LinearHysteretic };
enum class RollingModel { None, ConstantTorque, EPSD };

struct EngineSettings {
    NormalModel normal = NormalModel::HertzMindlin;
    RollingModel rolling = RollingModel::None;
    Vec3 gravity{0, -9.81, 0};
    double dt_s = 0; // 0: automatic from the Rayleigh time
    double rayleigh_fraction = 0.2;
    double expected_impact_speed_m_s = 5; // for the Hertz contact-duration check
    double skin_fraction = 0.4;           // Verlet skin, fraction of the smallest radius
    int sort_every_rebuilds = 1;          // spatial sort: locality, and a half-shell list search
    double linear_stiffness_scale = 0;    // linear model: k_l = scale * 2R*; 0 -> E* (Rocky-like)
    double tangential_ratio = 1.0;        // linear model: k_t / k_n
    double rolling_damping_ratio = 0.3;   // EPSD
    Vec3 torque_axis_point{0, 0, 0};      // torques of wall groups are about this axis
    Vec3 torque_axis_dir{0, 0, 1};
    bool accumulate_triangle_forces = false;    // per-triangle force sums for VTK "nodal forces"
    bool uniform_hertz_damping_formula = false; // true: printed beta formula, no calibration
    // > 0: the domain repeats along z with this period (an axial slice of a
    // drum, dem/periodic.hpp); positions are kept in [origin, origin + length)
    double periodic_z_length_m = 0;
    double periodic_z_origin_m = 0;
};

/// What the particles did to one wall group during the last step.
struct GroupLoad {
    Vec3 force{};           // N, force exerted BY the particles ON the group
    Vec3 torque{};          // N m, about torque_axis_point: sum over contacts of (c - axis_point) x force
                            // plus the rolling couples the particles exert on the wall
    double torque_axis = 0; // N m, torque component along torque_axis_dir
    double power_w = 0;     // W, power the wall delivers to the particles through this group
    std::uint32_t contacts = 0;
    std::uint8_t pad_[4]{}; // explicit, so that the raw bytes checkpoints copy are all defined
};

/// One wall contact of a particle (at most kWallSlots per particle).
struct WallSlot {
    ContactHistory hist{};
    Vec3 normal_body{}; // contact normal in the wall's body frame (history matching)
    Vec3 force{};       // N, on the particle, this step
    Vec3 wall_torque{}; // N m, on the wall about the torque axis point: (x_c - a0) x (-force) - rolling
    std::uint32_t primitive = 0; // triangle (or plane) index within the wall
    std::uint16_t wall = 0;
    GroupId group = 0;
    std::uint8_t active = 0;
    std::uint8_t pad_a_[3]{}; // explicit padding (zero): the state digest and checkpoints copy raw bytes
    // a plane contact on a wall with a force map: the map triangle under the contact point (found in
    // the parallel particle pass, summed in the serial accounting); kNoMapTriangle otherwise
    std::uint32_t map_triangle = 0xffffffffu;
    double power_w = 0;      // F . v_wall + M_rolling . Omega_wall: what the wall delivers to the particle
    double dissipated_j = 0; // this step
    double overlap = 0;      // m
    std::uint8_t is_plane = 0;
    std::uint8_t pad_b_[7]{};
};
inline constexpr int kWallSlots = 6;

/// Contact work on one wall triangle, summed over steps (the wear measures of
/// EDEM's relative-wear model): shear = sum |F_t . v_t| dt, the friction work
/// that Archard's law turns into a wear volume (mu F_N times the sliding
/// distance for a sliding contact); impact = sum |F_n v_n| dt, the work of
/// the normal force on the approach and rebound of impacts. v is the
/// particle's contact point relative to the wall's surface.
struct TriangleWear {
    double shear_j = 0;
    double impact_j = 0;
};

/// Wall-clock seconds spent in each phase of step() since the last reset: one
/// steady_clock read per phase boundary (a few tens of ns against a step of
/// milliseconds), always on, so `bench` and a run's summary can say where
/// the time goes.
struct PhaseTimes {
    double integrate_s = 0;  // kick + drift + rebuild test (and the closing kick, fused into walls)
    double rebuild_s = 0;    // spatial sort, pair lists, wall candidates, history carry-over
    double pairs_s = 0;      // particle-particle contacts
    double walls_s = 0;      // gather of pair results, wall contacts, closing half kick
    double accounting_s = 0; // wall-group loads, dissipation, drive power
    std::uint64_t steps = 0;
    double total_s() const { return integrate_s + rebuild_s + pairs_s + walls_s + accounting_s; }
    /// The phases' names in outputs (`phase_share` in bench's JSON and summary.json) and their shares of the
    /// total.
    static constexpr std::array<const char*, 5> kNames{"integration", "list_rebuild", "pair_contacts",
                                                       "wall_contacts", "accounting"};
    std::array<double, 5> shares() const {
        const double t = total_s() > 0 ? total_s() : 1;
        return {integrate_s / t, rebuild_s / t, pairs_s / t, walls_s / t, accounting_s / t};
    }
};

struct EnergyReport {
    double kinetic_j = 0, potential_j = 0;
    double dissipated_j = 0;       // cumulative, all contacts
    double drive_work_j = 0;       // cumulative work done by moving walls
    double dissipation_rate_w = 0; // last step
    double drive_power_w = 0;      // last step
};

class World {
  public:
    World();
    ~World();
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    Particles particles;
    MaterialTable materials;
    std::vector<Wall> walls;
    std::vector<WallGroup> groups;

    std::size_t add_wall(Wall w);
    GroupId add_group(const std::string& name, std::uint16_t wall);
    GroupId group_id(const std::string& name) const; // throws ms::Error if absent

    /// Precompute pair constants, choose dt, build neighbour lists. Call after
    /// particles, walls and materials are in place and before step().
    void setup(const EngineSettings& s);
    /// Rebuild the neighbour and wall-candidate lists from the current
    /// positions now (contact histories kept, no re-sort): for a state loaded
    /// with load_state under another skin, whose saved lists are too short.
    void rebuild_neighbor_lists();
    void step();
    void run_steps(std::uint64_t n);

    double time() const { return time_; }
    double dt() const { return dt_; }
    std::uint64_t step_count() const { return step_; }
    const EngineSettings& settings() const { return settings_; }
    /// Warnings raised at set-up (time step too large for the contact duration, ...).
    const std::vector<std::string>& warnings() const { return warnings_; }

    const std::vector<GroupLoad>& group_loads() const { return group_loads_; }
    /// Sum of per-triangle force (on the wall) over steps since the last reset, per wall.
    /// Per wall, per output triangle (Wall::output_triangles: the mesh's, then the plane map's), the
    /// sum over steps of the force the particles exert on it.
    const std::vector<std::vector<Vec3>>& triangle_force_sums() const { return tri_force_sum_; }
    /// The plane-map triangle (index within Wall::plane_map) under a particle at x (world frame, this
    /// step's pose), or -1.
    std::int64_t plane_map_triangle(std::size_t wall, const Vec3& x_world) const;
    std::uint64_t triangle_force_steps() const { return tri_force_steps_; }
    /// Per wall, per output triangle: the contact work on it since the last
    /// reset (TriangleWear), summed with the forces (accumulate_triangle_forces).
    const std::vector<std::vector<TriangleWear>>& triangle_wear_sums() const { return tri_wear_sum_; }
    void reset_triangle_force_sums(); // and the wear sums

    EnergyReport energy() const;
    /// Per particle: active wall contacts (read-only view, slot-indexed).
    const WallSlot* wall_slots(std::size_t particle) const { return &wall_slots_[particle * kWallSlots]; }
    std::size_t pair_contact_count() const; // pairs whose contact force is not zero
    /// Listed pairs that overlapped at the last force pass (a damped contact
    /// parting may carry no force: it counts here, not in pair_contact_count).
    std::size_t overlapping_listed_pairs() const;
    std::size_t wall_contact_count() const;
    /// Listed pairs (within the skin) and wall-candidate triangles, now.
    std::size_t pair_list_size() const;
    std::size_t wall_candidate_count() const;
    std::uint64_t rebuild_count() const { return rebuilds_; }
    const PhaseTimes& phase_times() const { return phase_times_; }
    void reset_phase_times() { phase_times_ = PhaseTimes{}; }
    /// The parallel regions use up to omp_get_max_threads() threads; with
    /// adaptive (the default) the governor picks the fastest team size from
    /// measured step times (thread_governor.hpp), otherwise all of them.
    void set_adaptive_threads(bool adaptive);
    /// Threads of the next step's parallel regions.
    int team() const { return governor_.team(); }
    const ThreadGovernor& thread_governor() const { return governor_; }
    /// Wall contacts dropped because a particle had more than kWallSlots at once.
    std::uint64_t slot_overflows() const { return slot_overflows_; }
    /// The deepest current contact, for diagnostics.
    struct DeepestContact {
        double overlap_ratio = 0;  // overlap / min radius (pair) or / radius (wall)
        std::size_t particle = 0;  // slot
        std::int64_t partner = -1; // partner slot; -1: a wall contact
        std::uint16_t wall = 0;    // the wall, when partner == -1
    };
    /// Overlap / radius over the current contacts (pairs and walls), in one scan.
    struct OverlapStats {
        DeepestContact deepest; // deepest.overlap_ratio is the maximum
        double mean_ratio = 0;
        std::size_t contacts = 0;
        double max_ratio() const { return deepest.overlap_ratio; }
    };
    OverlapStats overlap_stats() const;
    double max_overlap_ratio() const { return overlap_stats().max_ratio(); }
    double mean_overlap_ratio() const { return overlap_stats().mean_ratio; }
    DeepestContact deepest_contact() const { return overlap_stats().deepest; }
    /// Constants of a material pair, valid after setup() (defined in dem/health.cpp).
    const PairConstants& pair_constants(MaterialId a, MaterialId b) const;

    /// Exact, binary state for checkpoint/resume: particles, histories, time,
    /// energy counters, list reference positions. Same build + same state =>
    /// bitwise identical continuation.
    void save_state(std::ostream& out) const;
    void load_state(std::istream& in);

    struct Impl;

  private:
    void check_loaded_sizes() const; // after load_state (world_state.cpp)
    EngineSettings settings_;
    double dt_ = 0, time_ = 0;
    std::uint64_t step_ = 0, rebuilds_ = 0;
    std::vector<std::string> warnings_;
    HugeVector<WallSlot> wall_slots_;
    std::vector<GroupLoad> group_loads_;
    std::vector<std::vector<Vec3>> tri_force_sum_;
    std::vector<std::vector<TriangleWear>> tri_wear_sum_;
    // per wall slot, this step's contact work (written by the particle pass,
    // summed into tri_wear_sum_ by the accounting): scratch, not state
    std::vector<TriangleWear> slot_wear_;
    std::uint64_t tri_force_steps_ = 0;
    std::uint64_t slot_overflows_ = 0;
    PhaseTimes phase_times_;
    ThreadGovernor governor_;
    bool adaptive_threads_ = true;
    std::unique_ptr<Impl> impl_;
    void compute_forces(bool in_step); // in a step: also the accounting and the closing half kick
    template <class N, class R> void force_pass(bool in_step); // one parallel region for the passes below
    template <class N, class R> void pair_pass();
    template <class N, class R> long particle_pass(bool kick);
    void place_planes(); // Impl::planes_world for this step's poses
    void prepare_accounting();
    void account_step();      // work-shared over the threads of the region
    void finish_accounting(); // the ordered reduction over chunks, one thread
    bool kick_drift();        // opening half kick + drift; true when the lists must be rebuilt
    friend struct Impl;
};

/// Time step from the Rayleigh time of the smallest/softest particle.
double rayleigh_time_step(const Particles& p, const MaterialTable& m, double fraction);

} // namespace ms::dem
