#pragma once
// Shared by the libFuzzer targets. A reader may reject its input only with
// ms::Error (the CLI prints it as a user error); any other exception escaping
// it would reach the user as "internal error", so the targets abort on it and
// libFuzzer keeps the input as a crash.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <typeinfo>

#include <unistd.h>

#include "common/error.hpp"

namespace ms::fuzz {

template <class Fn> void expect_only_ms_errors(Fn&& fn) {
    try {
        fn();
    } catch (const ms::Error&) {
        // rejected with a message: the expected outcome for most inputs
    } catch (const std::exception& e) {
        std::fprintf(stderr, "non-ms::Error exception %s: %s\n", typeid(e).name(), e.what());
        std::abort();
    }
}

/// A per-process scratch file, for readers that take a path.
inline const std::string& scratch_path(const char* ext) {
    static const std::string p = "/tmp/millsense_fuzz_" + std::to_string(::getpid()) + ext;
    return p;
}

inline void write_bytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

} // namespace ms::fuzz
