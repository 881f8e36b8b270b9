// Leftovers of the issue 12 action rebuild: kneeling without a pelvis bob, strikes with their own
// joint-rate bound (kick foot speed), the punch's stance when the legs are free, dance foot speed.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/metrics/metrics.h"
#include "core/motion/kinematics.h"
#include "core/plan/catalog.h"
#include "core/rig/foot_contact.h"
#include "core/rig/joint_rate.h"
#include "core/synth/pose_keys.h"
#include "core/synth/synth.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::test;

TEST_CASE("kneel on both knees: the pelvis does not bob up as the second knee goes down, a knee or foot always on the floor") {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        ActionSpec s = spec("kneel");
        s.params.side = Side::Both;
        Motion m = synthOrDie(s, seed);
        auto J = motionJointPositions(m);
        // The descent ends when both knees are down (knee joints within 12 cm of the floor).
        int bottom = 0;
        while (bottom + 1 < m.numFrames() && std::max(J[bottom][LeftKnee].y, J[bottom][RightKnee].y) > 0.12f) ++bottom;
        CHECK(bottom + 1 < m.numFrames());
        float lowest = J[0][Pelvis].y, rise = 0.0f, floating = 0.0f;
        for (int f = 0; f <= bottom; ++f) {
            lowest = std::min(lowest, J[f][Pelvis].y);
            rise = std::max(rise, J[f][Pelvis].y - lowest);  // was 15 cm (0.57 -> 0.73 m)
        }
        for (const Pose& p : m.frames) floating = std::max(floating, synth::keys::lowestBodyPoint(m.skeleton, p));
        CHECK(rise < 0.03f);
        CHECK(floating < 0.03f);  // was both feet and the knee off the floor
    }
}

namespace {
// Fastest joint (m/s) among `joints` over the clip.
float peakSpeed(const Motion& m, std::initializer_list<int> joints) {
    auto J = motionJointPositions(m);
    float v = 0.0f;
    for (size_t f = 1; f < J.size(); ++f)
        for (int j : joints) v = std::max(v, glm::length(J[f][j] - J[f - 1][j]) * m.fps);
    return v;
}
}  // namespace

TEST_CASE("strikes turn joints faster than the general bound, within their own; metrics flag against the action's bound") {
    const ActionInfo* kick = actionCatalog().find("kick");
    const ActionInfo* punch = actionCatalog().find("punch");
    REQUIRE(kick);
    REQUIRE(punch);
    CHECK(kick->jointRateDeg > rig::kMaxJointStepDeg);  // from a real kick's knee, 39.2 deg/frame
    CHECK(punch->jointRateDeg > rig::kMaxJointStepDeg); // from a real jab's elbow, 51.6 deg/frame
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion k = synthOrDie(spec("kick"), seed), p = synthOrDie(spec("punch"), seed);
        std::printf("seed %u kick foot %.2f m/s step %.1f | punch wrist %.2f m/s step %.1f\n", seed,
                    peakSpeed(k, {LeftAnkle, RightAnkle}), rig::largestJointStep(k).deg, peakSpeed(p, {LeftWrist, RightWrist}),
                    rig::largestJointStep(p).deg);
        CHECK(peakSpeed(k, {LeftAnkle, RightAnkle}) > 6.0f);  // was 5.0 m/s under the general bound; real ~8
        CHECK(rig::largestJointStep(k).deg <= rig::jointStepFlagDeg(kick->jointRateDeg));
        CHECK(rig::largestJointStep(p).deg <= rig::jointStepFlagDeg(punch->jointRateDeg));
        CHECK(rig::largestJointStep(k).deg > rig::kMaxJointStepDeg);
        metrics::MetricsOptions general, own;
        own.jointStepBoundDeg = rig::jointStepFlagDeg(kick->jointRateDeg);
        CHECK(metrics::computeMetrics(k, general).value().jointStepFlagged);
        CHECK_FALSE(metrics::computeMetrics(k, own).value().jointStepFlagged);
    }
}
