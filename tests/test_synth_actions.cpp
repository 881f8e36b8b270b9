// The rebuilt procedural actions of issue 12 (stairs, floor work, dance, hop, strikes, bow, waves,
// jumps, side steps, kneeling), measured from joint positions the way the review measured the real
// clips. The figures case (skipped; run with --no-skip) prints them for the closing note.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/metrics/naturalness.h"
#include "core/motion/kinematics.h"
#include "core/plan/catalog.h"
#include "core/rig/anatomy.h"
#include "core/rig/foot_contact.h"
#include "core/rig/joint_rate.h"
#include "core/synth/synth.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::test;

namespace {

struct Figures {
    float pelvisMinY = 1e9f, pelvisMaxY = -1e9f, pelvisStartY = 0, pelvisEndY = 0;
    float pelvisMaxStepY = 0;    // largest one-frame pelvis height change (m)
    float pelvisTravel = 0;      // largest horizontal pelvis distance from frame 0 (m)
    float stanceDrift = 0;       // largest ankle move within one contact interval (m)
    float contactFrac = 0;       // frames with a foot in contact
    float footSpeed = 0;         // mean horizontal ankle speed over both feet (m/s)
    float footMaxY = 0;          // highest ankle above its rest height (m)
    float footPeakSpeed = 0;     // fastest ankle (m/s)
    int airFrames = 0;           // frames with both ankles > 4 cm above rest
    float shoulderYaw = 0, hipYaw = 0, twist = 0;  // ranges (deg)
    float trunkFwd = 0, trunkBack = 0;             // pelvis->neck tilt from vertical along facing, max (deg)
    float handsOverHead = -1e9f; // max over frames of min(wrist y) - head y (m)
    float handOverHead = -1e9f;  // the higher wrist
    float elbowAtTop = 0;        // mean elbow flexion on that frame (deg)
    float wristBehind = 0;       // furthest a wrist is behind the pelvis along the start facing (m)
    float pelvisBack = 0;        // furthest the pelvis moves backwards (m)
};

float yawOf(vec3 line) { return std::atan2(-line.z, line.x); }
float angleDeg(vec3 a, vec3 b) {
    return rad2deg(std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f)));
}

Figures figures(const Motion& m) {
    auto J = motionJointPositions(m);
    const int n = static_cast<int>(J.size());
    const float ankleRest = m.skeleton.restPositions()[LeftAnkle].y;
    std::vector<FootContact> c = m.hasContacts() ? m.contacts : rig::detectContacts(m);
    Figures g;
    g.pelvisStartY = J[0][Pelvis].y;
    g.pelvisEndY = J[n - 1][Pelvis].y;
    vec3 fwd0 = facing(J[0]);
    float shLo = 1e9f, shHi = -1e9f, hpLo = 1e9f, hpHi = -1e9f, twLo = 1e9f, twHi = -1e9f;
    double speed = 0;
    int contactN = 0;
    vec3 pin[2];
    bool in[2] = {false, false};
    for (int f = 0; f < n; ++f) {
        const auto& j = J[f];
        g.pelvisMinY = std::min(g.pelvisMinY, j[Pelvis].y);
        g.pelvisMaxY = std::max(g.pelvisMaxY, j[Pelvis].y);
        vec3 d = j[Pelvis] - J[0][Pelvis];
        g.pelvisTravel = std::max(g.pelvisTravel, std::hypot(d.x, d.z));
        g.pelvisBack = std::max(g.pelvisBack, -glm::dot(d, fwd0));
        if (f > 0) {
            g.pelvisMaxStepY = std::max(g.pelvisMaxStepY, std::fabs(j[Pelvis].y - J[f - 1][Pelvis].y));
            for (int a : {LeftAnkle, RightAnkle}) {
                vec3 v = (j[a] - J[f - 1][a]) * m.fps;
                speed += std::hypot(v.x, v.z) / (2.0 * (n - 1));
                g.footPeakSpeed = std::max(g.footPeakSpeed, glm::length(v));
            }
        }
        for (int s = 0; s < 2; ++s) {
            int a = s == 0 ? LeftAnkle : RightAnkle;
            if (c[f][s]) {
                if (!in[s]) pin[s] = j[a];
                in[s] = true;
                g.stanceDrift = std::max(g.stanceDrift, glm::length(j[a] - pin[s]));
            } else {
                in[s] = false;
            }
            g.footMaxY = std::max(g.footMaxY, j[a].y - ankleRest);
        }
        if (c[f][0] || c[f][1]) ++contactN;
        if (std::min(j[LeftAnkle].y, j[RightAnkle].y) - ankleRest > 0.04f) ++g.airFrames;
        float sh = rad2deg(yawOf(j[LeftShoulder] - j[RightShoulder])), hp = rad2deg(yawOf(j[LeftHip] - j[RightHip]));
        float tw = rad2deg(std::remainder(deg2rad(sh - hp), 2.0f * kPi));
        shLo = std::min(shLo, sh), shHi = std::max(shHi, sh), hpLo = std::min(hpLo, hp), hpHi = std::max(hpHi, hp);
        twLo = std::min(twLo, tw), twHi = std::max(twHi, tw);
        vec3 up = j[Neck] - j[Pelvis];
        vec3 fw = facing(j);
        float tilt = rad2deg(std::atan2(glm::dot(up, fw), up.y));
        g.trunkFwd = std::max(g.trunkFwd, tilt);
        g.trunkBack = std::max(g.trunkBack, -tilt);
        g.handOverHead = std::max(g.handOverHead, std::max(j[LeftWrist].y, j[RightWrist].y) - j[Head].y);
        float over = std::min(j[LeftWrist].y, j[RightWrist].y) - j[Head].y;
        if (over > g.handsOverHead) {
            g.handsOverHead = over;
            g.elbowAtTop = 0.5f * (180.0f - angleDeg(j[LeftShoulder] - j[LeftElbow], j[LeftWrist] - j[LeftElbow]) +
                                   180.0f - angleDeg(j[RightShoulder] - j[RightElbow], j[RightWrist] - j[RightElbow]));
        }
        for (int w : {LeftWrist, RightWrist}) g.wristBehind = std::max(g.wristBehind, -glm::dot(j[w] - j[Pelvis], fw));
    }
    g.shoulderYaw = shHi - shLo;
    g.hipYaw = hpHi - hpLo;
    g.twist = twHi - twLo;
    g.footSpeed = static_cast<float>(speed);
    g.contactFrac = static_cast<float>(contactN) / n;
    return g;
}

void print(const char* what, const Figures& g) {
    std::printf("%-22s pelvis y %.2f..%.2f (start %.2f end %.2f, max step %.3f) travel %.2f back %.2f | stance drift %.3f "
                "contact %.0f%% | feet %.2f m/s peak %.1f m/s high %.2f air %d | yaw sh %.0f hip %.0f twist %.0f | trunk fwd %.0f "
                "back %.0f | hands-head %.2f (one %.2f) elbow %.0f wrist behind %.2f\n",
                what, g.pelvisMinY, g.pelvisMaxY, g.pelvisStartY, g.pelvisEndY, g.pelvisMaxStepY, g.pelvisTravel, g.pelvisBack,
                g.stanceDrift, 100 * g.contactFrac, g.footSpeed, g.footPeakSpeed, g.footMaxY, g.airFrames, g.shoulderYaw,
                g.hipYaw, g.twist, g.trunkFwd, g.trunkBack, g.handsOverHead, g.handOverHead, g.elbowAtTop, g.wristBehind);
}

ActionSpec with(const std::string& id, void (*set)(ActionParams&)) {
    ActionSpec s = spec(id);
    set(s.params);
    return s;
}

Pose lastPoseOf(const ActionSpec& s) { return synthOrDie(s, 1).frames.back(); }

}  // namespace

TEST_CASE("action figures (prints; run with --no-skip)" * doctest::skip()) {
    for (uint32_t seed = 1; seed <= 2; ++seed) {
        std::printf("-- seed %u\n", seed);
        print("climb_stairs", figures(synthOrDie(spec("climb_stairs"), seed)));
        print("climb_stairs down", figures(synthOrDie(with("climb_stairs", [](ActionParams& p) { p.direction = Direction::Down; }), seed)));
        print("sit floor", figures(synthOrDie(with("sit_down", [](ActionParams& p) { p.height = TargetHeight::Floor; }), seed)));
        print("lie_down", figures(synthOrDie(spec("lie_down"), seed)));
        print("get_up (lying)", figures(synthOrDie(spec("get_up"), seed, lastPoseOf(spec("lie_down")))));
        print("get_up (floor sit)", figures(synthOrDie(spec("get_up"), seed,
                                                       lastPoseOf(with("sit_down", [](ActionParams& p) { p.height = TargetHeight::Floor; })))));
        print("dance", figures(synthOrDie(spec("dance"), seed, std::nullopt, 6.0f)));
        print("hop", figures(synthOrDie(spec("hop"), seed)));
        print("punch", figures(synthOrDie(spec("punch"), seed)));
        print("kick", figures(synthOrDie(spec("kick"), seed)));
        print("bow", figures(synthOrDie(spec("bow"), seed)));
        print("wave both", figures(synthOrDie(with("wave", [](ActionParams& p) { p.side = Side::Both; }), seed)));
        print("wave overhead", figures(synthOrDie(with("wave", [](ActionParams& p) { p.height = TargetHeight::Overhead; }), seed)));
        print("jump forward", figures(synthOrDie(with("jump", [](ActionParams& p) { p.direction = Direction::Forward; }), seed)));
        print("jump", figures(synthOrDie(spec("jump"), seed)));
        print("side_step", figures(synthOrDie(spec("side_step"), seed)));
        print("kneel", figures(synthOrDie(spec("kneel"), seed)));
    }
}

// Largest sole drift over any contact interval: per interval, the stiller of heel and ball (a
// rolling foot pivots on one of them), from where the interval starts (m).
float stanceSoleDrift(const Motion& m) {
    float worst = 0.0f;
    for (int sd = 0; sd < 2; ++sd) {
        Side side = sd == 0 ? Side::Left : Side::Right;
        rig::SolePoints pin{};
        float heel = 0.0f, toe = 0.0f;
        for (int f = 0; f < m.numFrames(); ++f) {
            if (!m.contacts[f][sd]) {
                worst = std::max(worst, std::min(heel, toe));
                heel = toe = 0.0f;
                continue;
            }
            rig::SolePoints s = rig::solePoints(m.skeleton, m.frames[f], side);
            if (f == 0 || !m.contacts[f - 1][sd]) pin = s;
            heel = std::max(heel, glm::length(s.heel - pin.heel));
            toe = std::max(toe, glm::length(s.toe - pin.toe));
        }
        worst = std::max(worst, std::min(heel, toe));
    }
    return worst;
}

TEST_CASE("stairs: one 17 cm tread per step, the stance foot fixed on it, the pelvis rising once per step, no jump") {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        ActionSpec s = spec("climb_stairs");
        s.params.count = 4;
        Motion m = synthOrDie(s, seed);
        auto J = motionJointPositions(m);
        Figures g = figures(m);
        CHECK(g.pelvisMaxStepY < 0.03f);               // was a 38 cm jump in one frame
        CHECK(stanceSoleDrift(m) < 0.03f);
        CHECK(g.pelvisEndY - g.pelvisStartY == doctest::Approx(4 * 0.17f).epsilon(0.08));
        // Every contact starts on a tread: a whole number of 17 cm rises above the floor.
        int starts = 0;
        for (int f = 1; f < m.numFrames(); ++f)
            for (int sd = 0; sd < 2; ++sd)
                if (m.contacts[f][sd] && !m.contacts[f - 1][sd]) {
                    rig::SolePoints sp = rig::solePoints(m.skeleton, m.frames[f], sd == 0 ? Side::Left : Side::Right);
                    float h = std::min(sp.heel.y, sp.toe.y) / 0.17f;
                    CHECK(std::fabs(h - std::round(h)) < 0.2f);
                    ++starts;
                }
        CHECK(starts >= 4);
        // The pelvis climbs: it never drops more than 5 cm (the gait's knee bend) below the height reached.
        float top = J[0][Pelvis].y;
        for (const auto& j : J) {
            top = std::max(top, j[Pelvis].y);
            CHECK(j[Pelvis].y > top - 0.05f);
        }
        ActionSpec d = s;
        d.params.direction = Direction::Down;
        Figures gd = figures(synthOrDie(d, seed));
        CHECK(gd.pelvisStartY - gd.pelvisEndY == doctest::Approx(4 * 0.17f).epsilon(0.08));
        CHECK(gd.pelvisMaxStepY < 0.045f);
    }
}

TEST_CASE("floor: sitting on the floor puts the pelvis below 0.25 m; getting up uses the hands, the pelvis over the support") {
    ActionSpec sitFloor = spec("sit_down");
    sitFloor.params.height = TargetHeight::Floor;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion sit = synthOrDie(sitFloor, seed);
        CHECK(figures(sit).pelvisMinY < 0.25f);
        Motion up = synthOrDie(spec("get_up"), seed, sit.frames.back());
        auto J = motionJointPositions(up);
        CHECK(J.back()[Pelvis].y > 0.85f);
        float handLow = 1e9f;
        for (const auto& j : J) handLow = std::min(handLow, std::max(j[LeftHand].y, j[RightHand].y));
        CHECK(handLow < 0.12f);  // both hands on the floor at some point (the hand joint is ~5 cm above the palm)
        // Once the seat is off the floor (pelvis joint above 0.35 m: sitting pitched forward it is
        // up to ~0.32 m) and the pelvis still low, it is over the support:
        // along the facing, not behind the feet's heels and the hands on the floor.
        vec3 fw = facing(J[0]);
        for (size_t f = 0; f < J.size(); ++f) {
            const auto& j = J[f];
            if (j[Pelvis].y < 0.35f || j[Pelvis].y > 0.6f) continue;
            float back = 1e9f;
            for (int a : {LeftAnkle, RightAnkle}) back = std::min(back, glm::dot(j[a], fw) - 0.06f);
            for (int h : {LeftHand, RightHand})
                if (j[h].y < 0.12f) back = std::min(back, glm::dot(j[h], fw));
            CAPTURE(f);
            CHECK(glm::dot(j[Pelvis], fw) > back - 0.05f);
        }
    }
}

TEST_CASE("dance: steps that travel, weight over the stance foot, hips and shoulders twisting; seeds change the style") {
    std::vector<std::vector<vec3>> wrists;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion m = synthOrDie(spec("dance"), seed, std::nullopt, 6.0f);
        Figures g = figures(m);
        CHECK(g.footSpeed > 0.22f);   // was 0.19 m/s (step-touch in place); real 0.73-0.80
        CHECK(g.twist > 35.0f);       // was 13 deg; real ~60
        CHECK(g.footMaxY > 0.1f);     // knee lifts and kicks (was 0.07)
        CHECK(stanceSoleDrift(m) < 0.04f);  // planted feet; a turn pivots the foot about the ankle (ball moves <= 4 cm)
        // The arm figure, time-averaged wrist positions relative to the pelvis (not timing).
        auto J = motionJointPositions(m);
        std::vector<vec3> w(2, vec3(0.0f));
        for (const auto& j : J) {
            quat inv = glm::inverse(yawRotation(std::atan2(facing(j).x, facing(j).z)));
            w[0] += inv * (j[LeftWrist] - j[Pelvis]) / static_cast<float>(J.size());
            w[1] += inv * (j[RightWrist] - j[Pelvis]) / static_cast<float>(J.size());
        }
        wrists.push_back(w);
    }
    float best = 0.0f;
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
            best = std::max(best, glm::length(wrists[a][0] - wrists[b][0]) + glm::length(wrists[a][1] - wrists[b][1]));
    CHECK(best > 0.08f);
}

// The dance against CMU 05_02/05_05/05_06 the way `bench --naturalness` measures it (6 s, seeds
// 1-3), on every seed: the real range widened by 15 % of its centre. A 6 s dance plays ~6 beats,
// so a seed used to get its turning (and arm speed) from whichever figure came first: pelvis yaw
// 177 / 66 / 93 deg (real 93-118), a ball-change step too low for the step detector (cadence 55).
TEST_CASE("dance: comparable turning, every step seen, arms sweeping at speed, on every seed") {
    using metrics::Figure;
    float yawLo = 1e9f, yawHi = -1e9f;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion m = synthOrDie(spec("dance"), seed, std::nullopt, 6.0f);
        metrics::Figures f = metrics::measureNaturalness(m);
        auto at = [&](Figure k) { return f[static_cast<int>(k)]; };
        CHECK(at(Figure::PelvisYaw) > 77.0f);     // real 93-118
        CHECK(at(Figure::PelvisYaw) < 134.0f);
        CHECK(at(Figure::ShoulderYaw) > 73.0f);   // real 88-106
        CHECK(at(Figure::ShoulderYaw) < 120.0f);
        CHECK(at(Figure::Cadence) > 57.0f);       // real 67-71 steps/min
        CHECK(at(Figure::Cadence) < 81.0f);
        CHECK(at(Figure::StepLength) > 0.33f);    // real 0.38-0.39 m
        CHECK(at(Figure::StepLength) < 0.44f);
        CHECK(at(Figure::ArmSwing) > 0.77f);      // real 0.91-0.94 m
        CHECK(at(Figure::FootClearance) > 0.092f);  // real 0.11-0.13 m
        CHECK(at(Figure::FootClearance) < 0.148f);
        CHECK(at(Figure::AngularSpeedP99) > 452.0f);  // real 595-1304 deg/s
        yawLo = std::min(yawLo, at(Figure::PelvisYaw));
        yawHi = std::max(yawHi, at(Figure::PelvisYaw));
        // A step on every beat, each one seen by the step detector: no gap between detected steps
        // is much longer than the mean one (a missed step doubles a gap).
        std::vector<int> st = metrics::stepFrames(m, motionJointPositions(m));
        REQUIRE(st.size() >= 5);
        std::vector<int> gaps;
        for (size_t k = 1; k < st.size(); ++k) gaps.push_back(st[k] - st[k - 1]);
        float mean = static_cast<float>(st.back() - st.front()) / static_cast<float>(gaps.size());
        CHECK(static_cast<float>(*std::max_element(gaps.begin(), gaps.end())) < 1.5f * mean);
    }
    CHECK(yawHi - yawLo < 25.0f);  // the seeds turn alike (was 66-177 deg)
}

TEST_CASE("hop: a clear flight each hop (~25 cm foot clearance), the stance knee absorbing the landing") {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        ActionSpec s = spec("hop");
        s.params.count = 3;
        Motion m = synthOrDie(s, seed);
        auto J = motionJointPositions(m);
        const float ankleRest = m.skeleton.restPositions()[LeftAnkle].y;
        // Flights: both feet off the floor (> 4 cm), counted as separate runs of frames.
        int flights = 0, run = 0, longest = 0;
        float clear = 0.0f, kneeMax = 0.0f;
        for (const auto& j : J) {
            float low = std::min(j[LeftAnkle].y, j[RightAnkle].y) - ankleRest;
            if (low > 0.04f) {
                if (run++ == 0) ++flights;
                longest = std::max(longest, run);
            } else {
                run = 0;
            }
            clear = std::max(clear, j[RightAnkle].y - ankleRest);
            vec3 a = j[RightHip] - j[RightKnee], b = j[RightAnkle] - j[RightKnee];
            if (low < 0.02f) kneeMax = std::max(kneeMax, 180.0f - angleDeg(a, b));
        }
        CHECK(flights == 3);           // was 5 airborne frames in all
        CHECK(longest >= 5);
        CHECK(clear > 0.2f);           // was 6 cm
        CHECK(kneeMax > 30.0f);        // the stance knee bends on the ground
    }
}

TEST_CASE("strikes, bow, waves, jumps: the reviewed figures") {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Figures kick = figures(synthOrDie(spec("kick"), seed));
        CHECK(kick.footMaxY > 0.9f);     // was 0.78 m; real ~1.0
        CHECK(kick.trunkBack > 22.0f);   // was 14 deg; real ~33
        CHECK(kick.twist > 25.0f);       // was none; real ~44
        Figures bow = figures(synthOrDie(spec("bow"), seed));
        CHECK(bow.trunkFwd > 30.0f);     // real ~34
        CHECK(bow.pelvisBack > 0.03f);   // the pelvis shifts back
        CHECK(bow.wristBehind < 0.1f);   // the arms no longer stick out backwards with the chest
        Figures punch = figures(synthOrDie(spec("punch"), seed));
        CHECK(punch.shoulderYaw > 20.0f);  // real ~30
        ActionSpec both = spec("wave");
        both.params.side = Side::Both;
        Figures wave = figures(synthOrDie(both, seed));
        CHECK(wave.handsOverHead > 0.0f);  // both hands at or above the head
        CHECK(wave.elbowAtTop > 30.0f);    // with bent elbows
        ActionSpec fwd = spec("jump");
        fwd.params.direction = Direction::Forward;
        Figures jf = figures(synthOrDie(fwd, seed)), jp = figures(synthOrDie(spec("jump"), seed));
        CHECK(jf.pelvisStartY - jf.pelvisMinY > 0.2f);  // absorbing landing (was 12 cm)
        CHECK(jf.pelvisTravel > 0.5f);
        CHECK(jf.trunkFwd > jp.trunkFwd + 3.0f);         // take-off lean, not the in-place jump shifted
    }
}

TEST_CASE("two-hand waves are not mirrored: the arms differ in phase and height") {
    ActionSpec both = spec("wave");
    both.params.side = Side::Both;
    Motion m = synthOrDie(both, 2);
    auto J = motionJointPositions(m);
    float diff = 0.0f;
    for (const auto& j : J) {
        vec3 l = j[LeftWrist] - j[Pelvis], r = j[RightWrist] - j[Pelvis];
        r.x = -r.x;  // mirror the right hand onto the left side
        diff = std::max(diff, glm::length(l - r));
    }
    CHECK(diff > 0.05f);
}

TEST_CASE("no one-frame joint change above the bound in the rebuilt variants x 3 seeds (stairs down, floor, jump forward, two-hand wave)") {
    ActionSpec down = spec("climb_stairs"), floorSit = spec("sit_down"), jf = spec("jump"), both = spec("wave"), over = spec("wave");
    down.params.direction = Direction::Down;
    floorSit.params.height = TargetHeight::Floor;
    jf.params.direction = Direction::Forward;
    both.params.side = Side::Both;
    over.params.height = TargetHeight::Overhead;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion sit = synthOrDie(floorSit, seed);
        for (const Motion& m : {synthOrDie(down, seed), sit, synthOrDie(spec("get_up"), seed, sit.frames.back()),
                                synthOrDie(jf, seed), synthOrDie(both, seed), synthOrDie(over, seed)}) {
            rig::JointStep s = rig::largestJointStep(m);
            CAPTURE(s.joint);
            CHECK(s.deg <= rig::kMaxJointStepDeg);
        }
    }
}

TEST_CASE("punch alone steps into a staggered stance: feet apart front to back, the pelvis travels, hips turn") {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion m = synthOrDie(spec("punch"), seed);
        Figures g = figures(m);
        auto J = motionJointPositions(m);
        vec3 fwd0 = facing(J[0]);
        float stagger = 0.0f, knee = 0.0f;
        for (const auto& j : J) {
            stagger = std::max(stagger, std::fabs(glm::dot(j[LeftAnkle] - j[RightAnkle], fwd0)));
            for (int s = 0; s < 2; ++s) {
                int h = s ? RightHip : LeftHip, k = s ? RightKnee : LeftKnee, a = s ? RightAnkle : LeftAnkle;
                knee = std::max(knee, 180.0f - angleDeg(j[h] - j[k], j[a] - j[k]));
            }
        }
        CHECK(stagger > 0.22f);            // was 0: a square parallel stance
        CHECK(g.pelvisTravel > 0.14f);     // real ~20 cm; was 4 cm
        CHECK(g.hipYaw > 30.0f);           // real 35-54 deg; was 0
        CHECK(g.shoulderYaw > g.hipYaw);   // the shoulders turn further than the hips
        CHECK(knee > 35.0f);               // bent knees (real peak 54-84)
        CHECK(stanceSoleDrift(m) < 0.04f); // the feet do not slide
    }
    // The catalog keeps the legs optional: composition still sees an upper-body action.
    const ActionInfo* info = actionCatalog().find("punch");
    REQUIRE(info);
    CHECK((actionCatalog().partsFor(*info, std::nullopt) & kLegsAndRoot) == 0u);
    CHECK((info->optionalParts & kLegsAndRoot) == kLegsAndRoot);
}
