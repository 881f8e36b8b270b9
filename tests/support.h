// Helpers shared by the tests: where to write artefacts, where the shared data lives.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace mar {
struct Motion;
}

namespace mar::test {
// Directory for files a test writes (created on demand), inside the build tree.
std::filesystem::path outputDir();
// ../shared/data next to the source tree, when present; tests that need it skip with a message.
std::optional<std::filesystem::path> sharedDataDir();
std::filesystem::path sourceDir();
// The largest one-frame move of any joint (metres) over frames [a, b) (a clamped to >= 1): the
// "pop" measure of the hold tests, compared against a clip's own largest move.
float largestJointStep(const Motion& m, int a, int b);
}  // namespace mar::test
