// Batch helpers shared by export, import and render: input lists, output naming, shards.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/util/result.h"

namespace mar::app {

struct Shard {
    int index = 1, count = 1;  // k/n, 1-based
    bool contains(size_t i) const { return static_cast<int>(i % static_cast<size_t>(count)) == index - 1; }
};
// "k/n" with 1 <= k <= n <= 100000.
Result<Shard> parseShard(const std::string& s);

// Where input `in` goes: `out` itself for a single input whose `out` has an extension, else
// out/<stem>.<ext>. Fails when several inputs would be written to one file.
Result<std::filesystem::path> outputFor(const std::filesystem::path& in, const std::filesystem::path& out,
                                        const std::string& ext, size_t inputs);

// Runs fn(0..n-1) on `jobs` threads (0 = one per core, at most n); each index exactly once. Work is
// handed out one index at a time, so a slow item does not hold back the others.
void parallelFor(size_t n, int jobs, const std::function<void(size_t)>& fn);
// How much a batch's items overlapped: spans are (start, end) seconds of each item. peak = most
// items running at once; severalSecs = time with two or more running. Printed by export and
// render batches, so a run on a loaded machine still shows whether the workers ran side by side.
struct Concurrency {
    int peak = 0;
    double severalSecs = 0;
};
Concurrency concurrency(const std::vector<std::pair<double, double>>& spans);
// The worker count --jobs asks for: "" = one per core; else 1..256.
Result<int> parseJobs(const std::string& s);

}  // namespace mar::app
