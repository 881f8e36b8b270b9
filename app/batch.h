// Batch helpers shared by export, import and render: input lists, output naming, shards.
#pragma once
#include <filesystem>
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

}  // namespace mar::app
