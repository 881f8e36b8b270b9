// Helpers shared by the tests: where to write artefacts, where the shared data lives.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace mar::test {
// Directory for files a test writes (created on demand), inside the build tree.
std::filesystem::path outputDir();
// ../shared/data next to the source tree, when present; tests that need it skip with a message.
std::optional<std::filesystem::path> sharedDataDir();
std::filesystem::path sourceDir();
}  // namespace mar::test
