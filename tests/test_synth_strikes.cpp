// Leftovers of the issue 12 action rebuild: kneeling without a pelvis bob, strikes with their own
// joint-rate bound (kick foot speed), the punch's stance when the legs are free, dance foot speed.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/motion/kinematics.h"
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
