// The arm solver's elbow search (core/synth/elbow_reach.h): the fast path, which skips the float
// evaluation at steps far from the closed-form answer, must give the plain bisection's flexion
// bit for bit, and the float reach must stay within the error bound the skipping relies on.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/skeleton/skeleton.h"
#include "core/synth/elbow_reach.h"
#include "core/motion/kinematics.h"
#include "core/rig/rig.h"
#include "core/synth/gesture_kit.h"

using namespace mar;
using mar::synth::gesture::ElbowReach;

namespace {
bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST_CASE("elbow reach: the float reach stays within the bound the fast search assumes") {
    const Skeleton& s = defaultSkeleton();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> pron(-120.0f, 120.0f), th(ElbowReach::kMinDeg, ElbowReach::kMaxDeg);
    double worst = 0.0;
    for (Side side : {Side::Left, Side::Right}) {
        for (int k = 0; k < 200; ++k) {
            ElbowReach r(s, side, k == 0 ? 0.0f : pron(rng));
            for (int i = 0; i < 200; ++i) {
                float t = th(rng);
                worst = std::max(worst, std::fabs(double(r.reach(t)) - r.model(t)));
            }
        }
    }
    // A quarter of the bound: the margin the search uses is four times what floats ever showed here.
    CHECK(worst < ElbowReach::kReachErr / 4.0);
}

TEST_CASE("elbow reach: the fast search equals the plain bisection over random distances") {
    const Skeleton& s = defaultSkeleton();
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> pron(-120.0f, 120.0f), u(0.0f, 1.0f);
    int n = 0, mismatches = 0;
    for (Side side : {Side::Left, Side::Right}) {
        for (int k = 0; k < 300; ++k) {
            ElbowReach r(s, side, k == 0 ? 0.0f : pron(rng));
            float dMin = r.reach(ElbowReach::kMaxDeg), dMax = r.reach(ElbowReach::kMinDeg);
            for (int i = 0; i < 100; ++i) {
                float D;
                switch (i % 5) {
                    case 0: D = 1.3f * dMax * u(rng); break;                              // anywhere, clamps included
                    case 1: D = dMin + (dMax - dMin) * u(rng); break;                     // reachable
                    case 2: D = std::nextafter(dMax, (i & 8) ? 0.0f : 1.0f); break;        // at the ends
                    case 3: D = std::nextafter(dMin, (i & 8) ? 0.0f : 1.0f); break;
                    default: D = r.reach(ElbowReach::kMinDeg + (ElbowReach::kMaxDeg - ElbowReach::kMinDeg) * u(rng));  // exactly a float reach
                }
                float fast = r.solve(D), plain = r.solve(D, true);
                ++n;
                if (!sameBits(fast, plain)) ++mismatches;
            }
        }
    }
    CHECK(n == 60000);
    CHECK(mismatches == 0);
}

TEST_CASE("elbow reach: solveArm reaches a reachable target and ignores invalid requests") {
    const Skeleton& s = defaultSkeleton();
    Pose p = rig::neutralStance(s);
    auto j = jointPositions(s, p);
    vec3 target = j[RightShoulder] + vec3(-0.2f, -0.25f, 0.3f);
    float err = synth::gesture::solveArm(s, p, Side::Right, target, vec3(0, -1, -1));
    CHECK(err < 0.01f);
    Pose q = p;
    CHECK(std::isinf(synth::gesture::solveArm(s, q, Side::Right, vec3(NAN), vec3(0, -1, 0))));
    CHECK(std::memcmp(&q, &p, sizeof(Pose)) == 0);
}
