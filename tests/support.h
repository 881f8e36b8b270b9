// Helpers shared by the tests: where to write artefacts, where the shared data lives.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace mar {
struct Motion;
struct Pose;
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
// The posed mannequin of the renderer golden image (arms, a bent knee, a turned chest), and a
// one-frame motion of a pose: the GL and the CPU renderer tests draw the same scene.
Pose goldenPose();
Motion oneFrame(const Pose& p);
}  // namespace mar::test
