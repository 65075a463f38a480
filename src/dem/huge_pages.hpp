#pragma once
// The engine's large per-contact arrays (wall slots, pair histories and
// results: 2-11 MB for 10,000 balls) on 2 MB pages where the kernel offers
// them (transparent huge pages, "madvise" mode on Debian). The particle pass
// reads a wall-contact particle's slots far from the last one's: with 4 kB
// pages every such read missed the TLB, which on a virtual machine costs a
// two-level page walk (docs/performance.md: 1-30 % of the step, median 7 %).
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include <sys/mman.h>

namespace ms::dem {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// std::allocator for small arrays; arrays of 1 MB and more on 2 MB-aligned
/// memory advised as huge pages (a hint: without transparent huge pages they
/// are ordinary pages).
template <class T> struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U> HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

    static bool huge(std::size_t n) { return n * sizeof(T) >= kHugePageBytes / 2; }
    T* allocate(std::size_t n) {
        if (!huge(n)) return std::allocator<T>{}.allocate(n);
        const std::size_t bytes = (n * sizeof(T) + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
        void* p = std::aligned_alloc(kHugePageBytes, bytes);
        if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
        (void)madvise(p, bytes, MADV_HUGEPAGE);
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (!huge(n)) return std::allocator<T>{}.deallocate(p, n);
        std::free(p);
    }
    friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) {
        return true;
    }
};

template <class T> using HugeVector = std::vector<T, HugePageAllocator<T>>;

} // namespace ms::dem
