#include "core/huge_pages.h"

#include <malloc.h>
#include <unistd.h>

#include <cstdint>

namespace iblab {

void advise_heap_as_huge_pages() {
    constexpr size_t reach = size_t(256) << 20, huge_page = huge_page_allocator<char>::huge_page;
    // large blocks from the heap (not each its own mmap, faulted afresh), and kept there once freed
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    // the heap grows by the reach at once (address space only: nothing is touched), so that one
    // madvise covers what a command allocates
    mallopt(M_TOP_PAD, int(reach));
    struct mallinfo2 heap = mallinfo2();
    const uintptr_t heap_begin = uintptr_t(sbrk(0)) - heap.arena;
    void* block = std::malloc(heap.fordblks + (size_t(1) << 20));  // more than it has free: it grows
    if (!block) return;
    uintptr_t begin = (heap_begin + huge_page - 1) / huge_page * huge_page;
    uintptr_t end = uintptr_t(sbrk(0)) / huge_page * huge_page;
    std::free(block);
    // another allocator (a sanitizer's) has memory of its own: then the heap has not grown
    if (end > begin && end - begin <= size_t(4) << 30)
        madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace iblab
