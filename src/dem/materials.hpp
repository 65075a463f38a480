#pragma once
// Materials by name and the pairwise interaction table (Table 2 of the paper
// uses restitution, static/dynamic friction and rolling resistance per pair).
#include <cstdint>
#include <string>
#include <vector>

namespace ms::dem {

struct Material {
    std::string name;
    double density_kg_m3 = 7800;
    double youngs_modulus_pa = 1e8;
    double poisson_ratio = 0.3;
};

/// What a pair of materials does on contact. Values are per pair, never mixed
/// from per-material values, so particle-particle and particle-wall contacts
/// read the same table (LAMMPS issue 4141).
struct Interaction {
    double restitution = 0.5; ///< e in (0, 1]
    double mu_static = 0.5;   ///< Coulomb limit while sticking
    double mu_dynamic = 0.4;  ///< Coulomb limit while sliding
    double mu_rolling = 0.0;  ///< rolling resistance coefficient (dimensionless)
    bool set = false;
};

using MaterialId = std::uint16_t;

class MaterialTable {
  public:
    MaterialId add(const Material& m);
    /// Id of a named material; throws ms::Error naming the material if absent.
    MaterialId id(const std::string& name) const;
    bool has(const std::string& name) const;
    const Material& operator[](MaterialId i) const { return materials_[i]; }
    std::size_t size() const { return materials_.size(); }

    void set_interaction(MaterialId a, MaterialId b, const Interaction& in);
    /// Throws ms::Error when the pair was never given: a silent default would
    /// hide a missing row of Table 2.
    const Interaction& interaction(MaterialId a, MaterialId b) const;
    bool has_interaction(MaterialId a, MaterialId b) const;

  private:
    std::vector<Material> materials_;
    std::vector<Interaction> table_; // size n*n, symmetric
    void grow();
};

/// Effective Young's modulus E* = 1 / ((1-v1^2)/E1 + (1-v2^2)/E2).
double effective_youngs(const Material& a, const Material& b);
/// Effective shear modulus G* = 1 / (2(2-v1)(1+v1)/E1 + 2(2-v2)(1+v2)/E2).
double effective_shear(const Material& a, const Material& b);

} // namespace ms::dem
