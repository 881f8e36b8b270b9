#include "support.h"

#include <algorithm>

#include "core/motion/kinematics.h"

namespace mar::test {
Pose goldenPose() {
    Pose p = Pose::rest();
    p.rot[LeftShoulder] = axisAngle(vec3(0, 0, 1), deg2rad(-70)) * axisAngle(vec3(0, 1, 0), deg2rad(-30));
    p.rot[RightShoulder] = axisAngle(vec3(0, 0, 1), deg2rad(40));
    p.rot[RightElbow] = axisAngle(vec3(0, 1, 0), deg2rad(80));
    p.rot[LeftHip] = axisAngle(vec3(1, 0, 0), deg2rad(-50));
    p.rot[LeftKnee] = axisAngle(vec3(1, 0, 0), deg2rad(70));
    p.rot[Spine2] = axisAngle(vec3(0, 1, 0), deg2rad(15));
    p.rot[Head] = axisAngle(vec3(1, 0, 0), deg2rad(10));
    p.root = defaultSkeleton().offsets[0];
    return p;
}

Motion oneFrame(const Pose& p) {
    Motion m;
    m.frames.push_back(p);
    return m;
}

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
float largestJointStep(const Motion& m, int a, int b) {
    float best = 0;
    a = std::max(a, 1);
    b = std::min(b, m.numFrames());
    if (a >= b) return 0;
    auto prev = jointPositions(m.skeleton, m.frames[a - 1]);
    for (int f = a; f < b; ++f) {
        auto cur = jointPositions(m.skeleton, m.frames[f]);
        for (size_t j = 0; j < cur.size(); ++j) best = std::max(best, glm::length(cur[j] - prev[j]));
        prev = cur;
    }
    return best;
}
}  // namespace mar::test
