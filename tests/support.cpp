#include "support.h"

namespace mar::test {
std::filesystem::path outputDir() {
    std::filesystem::path p = MARIONETTE_TEST_OUTPUT;
    std::filesystem::create_directories(p);
    return p;
}
std::filesystem::path sourceDir() { return MARIONETTE_SOURCE_DIR; }
std::optional<std::filesystem::path> sharedDataDir() {
    std::filesystem::path p = sourceDir() / ".." / "shared" / "data";
    if (std::filesystem::is_directory(p)) return std::filesystem::canonical(p);
    return std::nullopt;
}
}  // namespace mar::test
