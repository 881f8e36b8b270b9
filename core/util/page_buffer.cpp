#include "core/util/page_buffer.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <cstdint>
#include <new>

namespace mar {

std::shared_ptr<char[]> allocatePageBuffer(size_t n) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // Below a huge page, malloc's own pages are as good.
    constexpr size_t kHuge = size_t{2} << 20;
    if (n >= kHuge) {
        // One huge page more than asked, so that the buffer can start on a huge-page boundary
        // (an unaligned head and tail would fault page by page).
        const size_t len = n + kHuge;
        void* p = mmap(nullptr, len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p != MAP_FAILED) {
            char* base = static_cast<char*>(p);
            char* at = base + (kHuge - reinterpret_cast<uintptr_t>(base) % kHuge) % kHuge;
            madvise(at, n, MADV_HUGEPAGE);  // advice only: without it the pages are plain ones
            return std::shared_ptr<char[]>(at, [base, len](char*) { munmap(base, len); });
        }
    }
#endif
    return std::shared_ptr<char[]>(new (std::nothrow) char[n > 0 ? n : 1]);
}

}  // namespace mar
