// The composer's persistent workers: every item runs once, whichever thread takes it; a call from
// inside an item (the workers busy) still runs all of its items; an item's exception reaches the
// caller after the other items finished.
#include <doctest/doctest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "core/compose/workers.h"

using namespace mar;

TEST_CASE("workers: each item runs exactly once, also for calls made from inside an item") {
    for (int n : {0, 1, 2, 4, 9}) {
        std::vector<std::atomic<int>> ran(static_cast<size_t>(n));
        for (int rep = 0; rep < 20; ++rep) (void)compose::runParallel(n, [&](int i) { ran[i].fetch_add(1); });
        for (int i = 0; i < n; ++i) CHECK(ran[i].load() == 20);
    }
    std::vector<std::atomic<int>> inner(12);
    (void)compose::runParallel(3, [&](int i) {
        (void)compose::runParallel(4, [&](int k) { inner[i * 4 + k].fetch_add(1); });
    });
    for (auto& v : inner) CHECK(v.load() == 1);
}

TEST_CASE("workers: an item's exception is rethrown after every other item ran") {
    std::atomic<int> done{0};
    CHECK_THROWS_AS(compose::runParallel(4,
                                         [&](int i) {
                                             if (i == 2) throw std::runtime_error("item 2");
                                             done.fetch_add(1);
                                         }),
                    std::runtime_error);
    CHECK(done.load() == 3);
    // The workers serve the next call.
    std::atomic<int> again{0};
    (void)compose::runParallel(4, [&](int) { again.fetch_add(1); });
    CHECK(again.load() == 4);
}
