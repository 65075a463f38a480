#include "dem/materials.hpp"

#include "common/error.hpp"

namespace ms::dem {

MaterialId MaterialTable::add(const Material& m) {
    for (std::size_t i = 0; i < materials_.size(); ++i)
        if (materials_[i].name == m.name) {
            materials_[i] = m;
            return static_cast<MaterialId>(i);
        }
    materials_.push_back(m);
    grow();
    return static_cast<MaterialId>(materials_.size() - 1);
}

void MaterialTable::grow() {
    const std::size_t n = materials_.size(), old = n - 1;
    std::vector<Interaction> t(n * n);
    for (std::size_t i = 0; i < old; ++i)
        for (std::size_t j = 0; j < old; ++j)
            t[i * n + j] = table_[i * old + j];
    table_ = std::move(t);
}

bool MaterialTable::has(const std::string& name) const {
    for (const auto& m : materials_)
        if (m.name == name) return true;
    return false;
}

MaterialId MaterialTable::id(const std::string& name) const {
    for (std::size_t i = 0; i < materials_.size(); ++i)
        if (materials_[i].name == name) return static_cast<MaterialId>(i);
    throw Error(fmt::format("unknown material '{}'", name));
}

void MaterialTable::set_interaction(MaterialId a, MaterialId b, const Interaction& in) {
    const std::size_t n = materials_.size();
    Interaction v = in;
    v.set = true;
    table_[a * n + b] = v;
    table_[b * n + a] = v;
}

bool MaterialTable::has_interaction(MaterialId a, MaterialId b) const {
    return table_[a * materials_.size() + b].set;
}

const Interaction& MaterialTable::interaction(MaterialId a, MaterialId b) const {
    const Interaction& v = table_[a * materials_.size() + b];
    if (!v.set)
        throw Error(fmt::format("no interaction given for materials '{}' and '{}'", materials_[a].name,
                                materials_[b].name));
    return v;
}

double effective_youngs(const Material& a, const Material& b) {
    return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_pa +
                  (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_pa);
}

double effective_shear(const Material& a, const Material& b) {
    return 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus_pa +
                  2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus_pa);
}

} // namespace ms::dem
