// gesture::clampToLimitsQuick (core/synth/gesture_kit.h) must return exactly what
// anat::clampToLimits returns; it skips the decomposition for rotations smaller than any limit,
// which relies on no Euler angle exceeding the rotation angle (checked here too).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/rig/anatomy.h"
#include "core/synth/gesture_kit.h"

using namespace mar;

namespace {
quat randomRotation(std::mt19937& rng, float maxDeg) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    vec3 ax(n(rng), n(rng), n(rng));
    if (glm::length(ax) < 1e-3f) ax = vec3(0, 1, 0);
    // Angles crowd towards the top of the range, where a wrong bound would show.
    float deg = maxDeg * std::sqrt(u(rng));
    return glm::angleAxis(deg2rad(deg), glm::normalize(ax));
}
}  // namespace

TEST_CASE("clamp quick: no Euler angle of decompose exceeds the rotation angle") {
    std::mt19937 rng(3);
    float worst = 0.0f;
    for (int j = 1; j < kNumJoints; ++j) {
        for (int i = 0; i < 4000; ++i) {
            quat q = randomRotation(rng, 60.0f);  // above every quick threshold (<= 38 degrees)
            float ang = rad2deg(2.0f * std::acos(std::min(1.0f, std::fabs(q.w))));
            anat::Angles a = anat::decompose(j, q);
            float mx = std::max({std::fabs(a.flex), std::fabs(a.abd), std::fabs(a.rot)});
            if (ang > 1.0f) worst = std::max(worst, mx - ang);
        }
    }
    CHECK(worst < 0.01f);  // float noise only, far below the 1 degree the quick path keeps spare
}

TEST_CASE("clamp quick: the same rotation as clampToLimits, bit for bit") {
    std::mt19937 rng(5);
    int n = 0, differ = 0;
    for (int j = 0; j < kNumJoints; ++j) {
        for (float maxDeg : {10.0f, 20.0f, 35.0f, 60.0f, 180.0f}) {
            for (int i = 0; i < 1500; ++i) {
                quat q = randomRotation(rng, maxDeg);
                if (i % 3 == 1) q = -q;                      // the other cover
                if (i % 7 == 2) q = q * 1.0001f;             // not quite unit
                quat a = anat::clampToLimits(j, q), b = synth::gesture::clampToLimitsQuick(j, q);
                ++n;
                if (std::memcmp(&a, &b, sizeof a) != 0) ++differ;
            }
        }
    }
    quat bad(NAN, 0, 0, 0);
    quat a = anat::clampToLimits(Spine2, bad), b = synth::gesture::clampToLimitsQuick(Spine2, bad);
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
    CHECK(n == kNumJoints * 5 * 1500);
    CHECK(differ == 0);
}
