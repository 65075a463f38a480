#pragma once
// Raw little helpers for checkpoint sections: values as their bytes (the
// reader is the same build, see run/checkpoint.hpp), arrays with their size.
// A read past the end throws ms::Error; the checkpoint reader adds the file
// and the section to the message.
#include <cstdint>
#include <istream>
#include <ostream>
#include <type_traits>
#include <vector>

#include "common/error.hpp"

namespace ms::run {

template <class T> void put(std::ostream& o, const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T> T get(std::istream& i) {
    static_assert(std::is_trivially_copyable_v<T>);
    T v{};
    if (!i.read(reinterpret_cast<char*>(&v), sizeof(T))) throw Error("truncated");
    return v;
}
inline void put_vec(std::ostream& o, const std::vector<double>& v) {
    put<std::uint64_t>(o, v.size());
    o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
}
inline std::vector<double> get_vec(std::istream& i) {
    const auto n = get<std::uint64_t>(i);
    if (n > (1ull << 32)) throw Error("corrupt (an array of " + std::to_string(n) + " values)");
    std::vector<double> v(n);
    if (n && !i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(double))))
        throw Error("truncated");
    return v;
}

} // namespace ms::run
