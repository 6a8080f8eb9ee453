// Transparent huge pages: an allocator for large tables read at random (an environment map's
// sampling table), memory aligned to 2 MiB and advised to the kernel as huge pages so that random
// reads do not miss in the TLB on every access; and the program's heap advised the same way.
#pragma once

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace iblab {

/// Advises the main heap, as it is and as far as the next 256 MiB it will grow, to the kernel as
/// transparent huge pages, with glibc's malloc kept from returning large blocks to the kernel or
/// taking them from mmap: every page a process touches first costs a fault (a 4 KiB page at a
/// time; far more on a virtual machine), and a small render's start-up (reading and converting
/// its map, building the map's sampling tables) was a third of it in faults. What glibc's
/// GLIBC_TUNABLES=glibc.malloc.hugetlb=1 does, for a program that cannot set its environment
/// before it starts. Call first in main; advice only (where the kernel says no, nothing changes).
void advise_heap_as_huge_pages();

template <typename T>
struct huge_page_allocator {
    using value_type = T;
    static constexpr size_t huge_page = size_t(2) << 20;

    huge_page_allocator() = default;
    template <typename U>
    huge_page_allocator(const huge_page_allocator<U>&) {}

    T* allocate(size_t n) {
        size_t bytes = (n * sizeof(T) + huge_page - 1) / huge_page * huge_page;
        void* p = std::aligned_alloc(huge_page, bytes);
        if (!p) throw std::bad_alloc();
        madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without it the table still works
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t) { std::free(p); }
    template <typename U>
    bool operator==(const huge_page_allocator<U>&) const {
        return true;
    }
};

}  // namespace iblab
