// An allocator for the large pixel buffers (sheets, tile colour and depth): blocks of 256 KiB or
// more are 2 MiB aligned and marked for transparent huge pages. On this kind of VM a 4 KiB page
// fault costs ~14 us, so first-touching a 6 MiB sheet page by page was ~7 % of a contact sheet's
// CPU; with huge pages it is three faults. Small blocks use operator new as usual.
#pragma once
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>

namespace mar::render {

// Freed large blocks, kept for the next allocation of the same size. A batch renders one input
// after another in the same process, and each render's buffers were freed back to the kernel
// and faulted and zeroed again (clear_page was ~8 % of a 640x480 batch's CPU). A few blocks, up to
// kMaxBytes, are kept; the rest go back as before.
class HugeBlockCache {
public:
    static constexpr size_t kMaxBlocks = 8, kMaxBytes = size_t(48) << 20;
    void* take(size_t bytes) {
        std::lock_guard<std::mutex> lock(m_);
        for (size_t i = n_; i-- > 0;)  // the most recently freed first: its pages are the warmest
            if (blocks_[i].second == bytes) {
                void* p = blocks_[i].first;
                held_ -= bytes;
                blocks_[i] = blocks_[--n_];
                return p;
            }
        return nullptr;
    }
    bool keep(void* p, size_t bytes) {
        std::lock_guard<std::mutex> lock(m_);
        if (n_ == kMaxBlocks || held_ + bytes > kMaxBytes) return false;
        blocks_[n_++] = {p, bytes};
        held_ += bytes;
        return true;
    }
private:
    std::mutex m_;
    std::pair<void*, size_t> blocks_[kMaxBlocks];
    size_t n_ = 0, held_ = 0;
};
// Never destroyed: a static image freed during exit may still hand its block back.
inline HugeBlockCache& hugeBlockCache() {
    static HugeBlockCache* cache = new HugeBlockCache;
    return *cache;
}

template <class T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr size_t kHuge = size_t(2) << 20, kMin = size_t(256) << 10;  // a 480x270 tile's depth (506 KiB) was 127 faults per thread
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}
    T* allocate(size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes < kMin) return static_cast<T*>(::operator new(bytes));
        const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        if (void* p = hugeBlockCache().take(rounded)) return static_cast<T*>(p);
        void* p = std::aligned_alloc(kHuge, rounded);
        if (!p) throw std::bad_alloc();
        (void)madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP it is ordinary memory
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes < kMin) ::operator delete(p);
        else if (!hugeBlockCache().keep(p, (bytes + kHuge - 1) / kHuge * kHuge)) std::free(p);
    }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const { return true; }
};

}  // namespace mar::render
