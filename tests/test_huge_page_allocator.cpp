// render/huge_page_allocator: large blocks freed by one render are reused by the next of the same
// size (no new page faults), small blocks and a full cache go back as before.
#include <doctest/doctest.h>

#include <vector>

#include "render/huge_page_allocator.h"

using namespace mar::render;

TEST_CASE("a freed large block is handed to the next allocation of the same size") {
    HugePageAllocator<float> alloc;
    const size_t n = (size_t(3) << 20) / sizeof(float);  // 3 MiB: rounded to 4 MiB
    float* a = alloc.allocate(n);
    REQUIRE(a != nullptr);
    CHECK(reinterpret_cast<uintptr_t>(a) % HugePageAllocator<float>::kHuge == 0);
    a[0] = 1.0f, a[n - 1] = 2.0f;  // touched: it must stay writable after coming back
    alloc.deallocate(a, n);
    float* b = alloc.allocate(n - 1000);  // same rounded size
    CHECK(b == a);
    b[n - 1001] = 3.0f;
    float* c = alloc.allocate(n);  // the cached block is in use: a new one
    CHECK(c != b);
    alloc.deallocate(b, n - 1000);
    alloc.deallocate(c, n);
}

TEST_CASE("the block cache keeps a bounded number of bytes") {
    HugeBlockCache cache;
    std::vector<int> dummy(HugeBlockCache::kMaxBlocks + 2);
    size_t kept = 0;
    for (auto& d : dummy) kept += cache.keep(&d, size_t(2) << 20);
    CHECK(kept == HugeBlockCache::kMaxBlocks);
    CHECK(cache.take(size_t(4) << 20) == nullptr);  // no block of that size
    CHECK(cache.take(size_t(2) << 20) != nullptr);
    CHECK_FALSE(cache.keep(&dummy[0], HugeBlockCache::kMaxBytes));  // over the byte budget
    while (cache.take(size_t(2) << 20)) {}  // the dummies are not heap blocks: empty it here
}

TEST_CASE("vectors on the allocator reuse blocks and read back what they hold") {
    using Vec = std::vector<float, HugePageAllocator<float>>;
    const float* first;
    {
        Vec v(size_t(1) << 19, 0.5f);  // 2 MiB
        first = v.data();
    }
    Vec w(size_t(1) << 19, 0.25f);
    CHECK(w.data() == first);
    CHECK(w.front() == 0.25f);
    CHECK(w.back() == 0.25f);
}
