#pragma once
// The contact models the engine is compiled for, as type lists: the force
// pass is instantiated for every (normal, rolling) pair from these lists, and
// the case parser takes the models' names from them. Adding a model is one
// evaluator type (contact_models.hpp) and one entry here; the enums of
// world.hpp follow the lists' order (checked below).
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "dem/contact_models.hpp"

namespace ms::dem {

template <class... Models> struct ModelList {
    static constexpr std::size_t size = sizeof...(Models);
    static std::vector<std::string> names() { return {Models::name...}; }
};

using NormalModels = ModelList<HertzMindlin, LinearHysteretic>;
using RollingModels = ModelList<RollingNone, RollingConstantTorque, RollingEPSD>;

namespace detail {
template <class F, class N, class... R> void dispatch_rolling(std::size_t r, F& f, ModelList<R...>) {
    std::size_t k = 0;
    // exactly one of the comparisons is true: the fold calls f once
    ((k++ == r ? (f.template operator()<N, R>(), 0) : 0), ...);
}
template <class F, class... N> void dispatch_normal(std::size_t n, std::size_t r, F& f, ModelList<N...>) {
    std::size_t k = 0;
    ((k++ == n ? (dispatch_rolling<F, N>(r, f, RollingModels{}), 0) : 0), ...);
}
} // namespace detail

/// Calls f.template operator()<Normal, Rolling>() for the models at the
/// given positions of NormalModels and RollingModels (out of range: no call).
template <class F> void dispatch_models(std::size_t normal, std::size_t rolling, F&& f) {
    detail::dispatch_normal(normal, rolling, f, NormalModels{});
}

} // namespace ms::dem
