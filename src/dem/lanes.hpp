#pragma once
// The arithmetic the contact evaluators are written in, for one contact
// (double) or four at once (Pack: GCC/Clang vector extension, one AVX2
// register on this x86-64). The evaluators are templates over the lane type
// S, so a model is written once and runs scalar for wall contacts and four
// wide for particle pairs. Branches become selects: both sides are computed
// and each lane keeps its own, so the value a lane gets is the one the
// branchy scalar code would compute.
#include <cmath>
#include <cstdint>
#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace ms::dem {

inline constexpr int kLanes = 4;
using Pack = double __attribute__((vector_size(32)));
using PackMask = std::int64_t __attribute__((vector_size(32))); // lane: -1 true, 0 false

/// Mask type of a lane type: bool for one contact, PackMask for a pack.
template <class S> struct MaskOfT;
template <> struct MaskOfT<double> { using type = bool; };
template <> struct MaskOfT<Pack> { using type = PackMask; };
template <class S> using MaskOf = typename MaskOfT<S>::type;

// --- one contact ---
inline double lane_sqrt(double a) {
    return std::sqrt(a);
}
inline double select(bool m, double a, double b) {
    return m ? a : b;
}
inline bool mask_and(bool a, bool b) {
    return a && b;
}
inline bool mask_or(bool a, bool b) {
    return a || b;
}
inline bool mask_not(bool a) {
    return !a;
}

// --- four contacts ---
inline Pack lane_sqrt(Pack a) {
#if defined(__AVX__)
    return reinterpret_cast<Pack>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(a)));
#else
    Pack r;
    for (int l = 0; l < kLanes; ++l)
        r[l] = std::sqrt(a[l]);
    return r;
#endif
}
inline Pack select(PackMask m, Pack a, Pack b) {
    return m ? a : b;
}
inline PackMask mask_and(PackMask a, PackMask b) {
    return a & b;
}
inline PackMask mask_or(PackMask a, PackMask b) {
    return a | b;
}
inline PackMask mask_not(PackMask a) {
    return ~a;
}

// std::max / std::min semantics, lane by lane (max(a, b) is b only when a < b)
template <class S> inline S lane_max(S a, S b) {
    return select(a < b, b, a);
}
template <class S> inline S lane_min(S a, S b) {
    return select(b < a, b, a);
}

/// A 3-vector of lanes (Vec3's operations, in Vec3's order of evaluation).
template <class S> struct V3 { S x, y, z; };
template <class S> inline V3<S> operator+(const V3<S>& a, const V3<S>& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class S> inline V3<S> operator-(const V3<S>& a, const V3<S>& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class S> inline V3<S> operator-(const V3<S>& a) {
    return {-a.x, -a.y, -a.z};
}
template <class S> inline V3<S> operator*(const V3<S>& a, S s) {
    return {a.x * s, a.y * s, a.z * s};
}
template <class S> inline V3<S> operator/(const V3<S>& a, S s) {
    return {a.x / s, a.y / s, a.z / s};
}
template <class S> inline S dot(const V3<S>& a, const V3<S>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class S> inline S norm2(const V3<S>& a) {
    return dot(a, a);
}
template <class S> inline V3<S> cross(const V3<S>& a, const V3<S>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class S> inline V3<S> select(MaskOf<S> m, const V3<S>& a, const V3<S>& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

} // namespace ms::dem
