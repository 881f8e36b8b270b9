// The actions the last review of the procedural library named weak (issue 12): golf swing and
// throw measured against real CMU captures where the shared data has them, with the same
// figures for both; acrobatics, push-up and shrug checked for their defining body shape.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/io/asf_amc.h"
#include "core/motion/kinematics.h"
#include "core/plan/catalog.h"
#include "core/rig/foot_contact.h"
#include "core/rig/joint_rate.h"
#include "core/synth/pose_keys.h"
#include "synth_checks.h"
#include "support.h"

using namespace mar;
using namespace mar::test;

namespace {

// Signed horizontal yaw (degrees, + = turned left) of the line a->b against the same line at frame 0.
float lineYaw(const JointPositions& j, const JointPositions& j0, int a, int b) {
    vec3 u = j[a] - j[b], v = j0[a] - j0[b];
    float d = std::atan2(u.z, u.x) - std::atan2(v.z, v.x);
    while (d > kPi) d -= 2 * kPi;
    while (d < -kPi) d += 2 * kPi;
    return -rad2deg(d);
}

struct SwingFigures {
    int top = -1;                 // frame of the full shoulder turn in the backswing
    float shoulderTurn = 0.0f;    // shoulder-line turn at the top, degrees
    float hipTurn = 0.0f;         // hip-line turn at the top
    float handsAboveShoulder = 0; // mean wrist height over the mean shoulder height at the top, m
    float weightShift = 0.0f;     // pelvis travel along the target line (range), m
    float finishTurn = 0.0f;      // shoulder turn the other way after the top
    float finishHands = 0.0f;     // highest mean wrist over the shoulders after the impact, m
    float largestStep = 0.0f;     // largest one-frame change of the trunk, hip and knee joints (deg at 30 fps)
};

// The swing's figures, for either handedness: the backswing side is the sign of the first
// shoulder turn past 30 degrees; the top is its extreme before the shoulders turn back through square.
SwingFigures swingFigures(const Motion& m) {
    SwingFigures s;
    auto J = motionJointPositions(m);
    const auto& j0 = J[0];
    std::vector<float> yaw(J.size());
    for (size_t f = 0; f < J.size(); ++f) yaw[f] = lineYaw(J[f], j0, LeftShoulder, RightShoulder);
    size_t f = 0;
    while (f < J.size() && std::abs(yaw[f]) < 30.0f) ++f;
    if (f == J.size()) return s;
    float sg = yaw[f] > 0 ? 1.0f : -1.0f;
    size_t top = f;
    for (; f < J.size() && sg * yaw[f] > 0.0f; ++f)
        if (sg * yaw[f] > sg * yaw[top]) top = f;
    s.top = static_cast<int>(top);
    s.shoulderTurn = sg * yaw[top];
    s.hipTurn = sg * lineYaw(J[top], j0, LeftHip, RightHip);
    auto handsOver = [&](size_t g) { return 0.5f * (J[g][LeftWrist].y + J[g][RightWrist].y) - 0.5f * (J[g][LeftShoulder].y + J[g][RightShoulder].y); };
    s.handsAboveShoulder = handsOver(top);
    // Impact: the shoulders back through square; the finish is past it.
    size_t imp = top;
    while (imp + 1 < J.size() && sg * yaw[imp] > 0.0f) ++imp;
    for (size_t g = top; g < J.size(); ++g) s.finishTurn = std::max(s.finishTurn, -sg * yaw[g]);
    for (size_t g = imp; g < J.size(); ++g) s.finishHands = std::max(s.finishHands, handsOver(g));
    vec3 line = j0[LeftHip] - j0[RightHip];
    line.y = 0.0f;
    line = glm::normalize(line);
    float lo = 1e9f, hi = -1e9f;
    for (const auto& j : J) lo = std::min(lo, glm::dot(j[Pelvis], line)), hi = std::max(hi, glm::dot(j[Pelvis], line));
    s.weightShift = hi - lo;
    // Trunk and legs only: the captured wrists and feet flip in the retarget (hundreds of degrees).
    for (int g = 1; g < m.numFrames(); ++g)
        for (int jt : {Pelvis, Spine1, Spine2, Spine3, Neck, LeftHip, RightHip, LeftKnee, RightKnee, LeftShoulder, RightShoulder, LeftElbow, RightElbow}) {
            quat d = glm::inverse(m.frames[g - 1].rot[jt]) * m.frames[g].rot[jt];
            float ang = rad2deg(2.0f * std::acos(std::min(1.0f, std::abs(d.w)))) * 30.0f / m.fps;
            s.largestStep = std::max(s.largestStep, ang);
        }
    return s;
}

void print(const char* what, const SwingFigures& s) {
    std::printf("%-10s top f%d shoulders %.0f hips %.0f hands %+.2f m shift %.2f m finish turn %.0f hands %+.2f m step %.1f\n", what,
                s.top, s.shoulderTurn, s.hipTurn, s.handsAboveShoulder, s.weightShift, s.finishTurn, s.finishHands, s.largestStep);
}

}  // namespace

TEST_CASE("golf swing: ~90 degree shoulder turn over a ~45 degree hip turn, hands up at the top, weight shift, high finish") {
    // The real swings (CMU subject 64) measured with the same figures; printed beside ours.
    if (auto dir = sharedDataDir()) {
        for (const char* clip : {"64_01", "64_02", "64_05", "64_07"}) {
            auto r = importAsfAmc(*dir / "cmu" / "064" / (std::string(clip) + ".amc"));
            if (!r.isOk()) continue;
            print(clip, swingFigures(r.value()));
        }
    } else {
        MESSAGE("shared data absent: real golf swings not measured");
    }
    const ActionInfo* info = actionCatalog().find("golf_swing");
    REQUIRE(info);
    std::vector<Motion> seeds;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion m = synthOrDie(spec("golf_swing"), seed);
        SwingFigures s = swingFigures(m);
        print(("seed " + std::to_string(seed)).c_str(), s);
        REQUIRE(s.top >= 0);
        CHECK(s.shoulderTurn > 75.0f);   // was 55: a flat arm swing with the chest only
        CHECK(s.shoulderTurn < 110.0f);
        CHECK(s.hipTurn > 30.0f);        // was 0: the hips never turned
        CHECK(s.hipTurn < 0.7f * s.shoulderTurn);
        CHECK(s.handsAboveShoulder > 0.05f);  // was below the shoulders (flat backswing)
        CHECK(s.weightShift > 0.08f);
        CHECK(s.finishTurn > 60.0f);
        CHECK(s.finishHands > 0.05f);
        CHECK(rig::largestJointStep(m).deg <= rig::jointStepFlagDeg(info->jointRateDeg));
        CHECK(rig::meanFootSlide(m) < kMaxFootSlide);
        CHECK(rig::maxPenetration(m) < kMaxPenetration);
        seeds.push_back(std::move(m));
    }
    CHECK(maxJointDifference(seeds[0], seeds[1]) > 0.05f);
    CHECK(maxJointDifference(seeds[1], seeds[2]) > 0.05f);
}

namespace {

struct ThrowFigures {
    float cockElbowOverShoulder = -1;  // throwing elbow height over its shoulder when cocked, m
    float cockHandOverShoulder = -1;   // the hand over the shoulder then, m
    float cockHandBehindHead = -1;     // how far behind the head the hand is then (along the throw), m
    float stride = 0.0f;               // forward travel of the glove-side ankle, m
    float shoulderRange = 0.0f;        // range of the shoulder-line yaw, degrees
    bool releaseInFront = false;       // the hand passes 0.2 m in front of the head, above it
    bool acrossBody = false;           // after that, below the chest on the far side of the midline
};

// Right-handed throw towards the facing direction at the first frame.
ThrowFigures throwFigures(const Motion& m) {
    ThrowFigures r;
    auto J = motionJointPositions(m);
    vec3 fwd = facing(J[0]), left = glm::cross(vec3(0, 1, 0), fwd);
    // Cocked: the highest hand while it is still behind the shoulder.
    int cock = -1;
    float high = -1e9f;
    for (size_t f = 0; f < J.size(); ++f) {
        const auto& j = J[f];
        float z = glm::dot(j[RightWrist] - j[RightShoulder], fwd), y = j[RightWrist].y - j[RightShoulder].y;
        if (z < 0.0f && y > high) high = y, cock = static_cast<int>(f);
    }
    if (cock >= 0) {
        const auto& j = J[cock];
        r.cockElbowOverShoulder = j[RightElbow].y - j[RightShoulder].y;
        r.cockHandOverShoulder = j[RightWrist].y - j[RightShoulder].y;
        r.cockHandBehindHead = glm::dot(j[Head] - j[RightWrist], fwd);
        for (size_t f = cock; f < J.size(); ++f) {
            const auto& q = J[f];
            if (!r.releaseInFront && glm::dot(q[RightWrist] - q[Head], fwd) > 0.2f && q[RightWrist].y > q[Head].y) r.releaseInFront = true;
            float mid = glm::dot(q[RightWrist] - 0.5f * (q[LeftHip] + q[RightHip]), left);
            if (r.releaseInFront && mid > 0.0f && q[RightWrist].y < q[Spine3].y) r.acrossBody = true;
        }
    }
    float lo = 1e9f, hi = -1e9f;
    for (const auto& j : J) {
        float y = lineYaw(j, J[0], LeftShoulder, RightShoulder);
        lo = std::min(lo, y), hi = std::max(hi, y);
        r.stride = std::max(r.stride, glm::dot(j[LeftAnkle] - J[0][LeftAnkle], fwd));
    }
    r.shoulderRange = hi - lo;
    return r;
}

void print(const char* what, const ThrowFigures& t) {
    std::printf("%-10s cock: elbow %+.2f hand %+.2f over the shoulder, %.2f behind the head; stride %.2f m; shoulders %.0f deg; release %d across %d\n",
                what, t.cockElbowOverShoulder, t.cockHandOverShoulder, t.cockHandBehindHead, t.stride, t.shoulderRange,
                t.releaseInFront, t.acrossBody);
}

}  // namespace

TEST_CASE("throw: elbow up and back behind the head, stride with the opposite foot, trunk turn, release in front, across the body") {
    if (auto dir = sharedDataDir()) {
        auto r = importAsfAmc(*dir / "cmu" / "124" / "124_01.amc");  // a baseball pitch
        if (r.isOk()) print("124_01", throwFigures(r.value()));
    } else {
        MESSAGE("shared data absent: the real pitch not measured");
    }
    const ActionInfo* info = actionCatalog().find("throw");
    REQUIRE(info);
    std::vector<Motion> seeds;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        ActionSpec s = spec("throw");
        s.params.side = Side::Right;
        Motion m = synthOrDie(s, seed);
        ThrowFigures t = throwFigures(m);
        print(("seed " + std::to_string(seed)).c_str(), t);
        CHECK(t.cockElbowOverShoulder > -0.08f);  // the elbow up near shoulder height
        CHECK(t.cockHandOverShoulder > 0.12f);
        CHECK(t.cockHandBehindHead > 0.0f);       // was a sideways wind-up beside the body
        CHECK(t.stride > 0.3f);                   // was no step
        CHECK(t.shoulderRange > 50.0f);
        CHECK(t.releaseInFront);
        CHECK(t.acrossBody);
        // The trail foot pivots on its ball: the toe stays put.
        auto J = motionJointPositions(m);
        float toe = 0.0f;
        for (const auto& j : J) toe = std::max(toe, glm::length(vec2(j[RightFoot].x - J[0][RightFoot].x, j[RightFoot].z - J[0][RightFoot].z)));
        CHECK(toe < 0.06f);
        CHECK(rig::largestJointStep(m).deg <= rig::jointStepFlagDeg(info->jointRateDeg));
        CHECK(rig::maxPenetration(m) < kMaxPenetration);
        seeds.push_back(std::move(m));
    }
    CHECK(maxJointDifference(seeds[0], seeds[1]) > 0.05f);
    CHECK(maxJointDifference(seeds[1], seeds[2]) > 0.05f);
}

TEST_CASE("shrug: both shoulders rise 3-6 cm together, the head stays level, the free parts breathe") {
    std::vector<Motion> seeds;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion m = synthOrDie(spec("shrug"), seed);
        auto J = motionJointPositions(m);
        float riseL = 0.0f, riseR = 0.0f, tilt = 0.0f, pelvis = 0.0f;
        for (size_t f = 0; f < J.size(); ++f) {
            const auto& j = J[f];
            riseL = std::max(riseL, j[LeftShoulder].y - J[0][LeftShoulder].y);
            riseR = std::max(riseR, j[RightShoulder].y - J[0][RightShoulder].y);
            // Head roll: the head's up axis leaning sideways (against the body's left).
            vec3 up = globalRotations(m.frames[f])[Head] * vec3(0, 1, 0);
            vec3 left = glm::cross(vec3(0, 1, 0), facing(j));
            tilt = std::max(tilt, std::abs(rad2deg(std::asin(std::clamp(glm::dot(up, left), -1.0f, 1.0f)))));
            pelvis = std::max(pelvis, glm::length(j[Pelvis] - J[0][Pelvis]));
        }
        std::printf("shrug seed %u: shoulders +%.3f / +%.3f m, head roll %.1f deg, pelvis moves %.3f m\n", seed, riseL, riseR, tilt, pelvis);
        CHECK(riseL > 0.03f);
        CHECK(riseL < 0.065f);
        CHECK(riseR > 0.03f);
        CHECK(riseR < 0.065f);
        CHECK(std::abs(riseL - riseR) < 0.015f);
        CHECK(tilt < 6.0f);         // was up to 10 degrees of seeded head tilt
        CHECK(pelvis > 0.002f);     // not frozen: breathing / sway on the free parts
        CHECK(rig::largestJointStep(m).deg <= rig::kMaxJointStepDeg);
        seeds.push_back(std::move(m));
    }
    CHECK(maxJointDifference(seeds[0], seeds[1]) > 0.03f);
    CHECK(maxJointDifference(seeds[1], seeds[2]) > 0.03f);
}

namespace {
// Angle (degrees) between the shoulder->hip and hip->ankle lines: 0 = a straight body line.
float bodyLineBend(const JointPositions& j) {
    vec3 sh = 0.5f * (j[LeftShoulder] + j[RightShoulder]), hip = 0.5f * (j[LeftHip] + j[RightHip]), an = 0.5f * (j[LeftAnkle] + j[RightAnkle]);
    return rad2deg(std::acos(std::clamp(glm::dot(glm::normalize(hip - sh), glm::normalize(an - hip)), -1.0f, 1.0f)));
}
// The trunk's angle from vertical-inverted (0 = pelvis straight above the shoulders).
float fromInverted(const JointPositions& j) {
    vec3 sh = 0.5f * (j[LeftShoulder] + j[RightShoulder]), hip = 0.5f * (j[LeftHip] + j[RightHip]);
    return rad2deg(std::acos(std::clamp(glm::normalize(hip - sh).y, -1.0f, 1.0f)));
}
}  // namespace

TEST_CASE("push-up: a straight body line, the chest near the floor at the bottom, hands under the shoulders") {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion m = synthOrDie(spec("push_up"), seed);
        auto J = motionJointPositions(m);
        // Bottom: the lowest chest while both hands are on the floor and the body is horizontal.
        int bottom = -1;
        for (size_t f = 0; f < J.size(); ++f) {
            const auto& j = J[f];
            bool plank = std::max(j[LeftWrist].y, j[RightWrist].y) < 0.12f && std::abs(j[Spine3].y - j[Pelvis].y) < 0.25f &&
                         std::max(j[LeftKnee].y, j[RightKnee].y) > 0.1f;
            if (plank && (bottom < 0 || j[Spine3].y < J[bottom][Spine3].y)) bottom = static_cast<int>(f);
        }
        REQUIRE(bottom >= 0);
        const auto& j = J[bottom];
        vec3 sh = 0.5f * (j[LeftShoulder] + j[RightShoulder]), wr = 0.5f * (j[LeftWrist] + j[RightWrist]);
        float under = glm::length(vec2(sh.x - wr.x, sh.z - wr.z));
        float bend = 0.0f;
        // The body line over the plank frames: hands down, both legs back and straight.
        auto straight = [](const JointPositions& q, int h, int k, int a) {
            return glm::length(q[h] - q[a]) > 0.97f * (glm::length(q[h] - q[k]) + glm::length(q[k] - q[a]));
        };
        for (const auto& q : J)
            if (std::max(q[LeftWrist].y, q[RightWrist].y) < 0.12f && std::max(q[LeftKnee].y, q[RightKnee].y) > 0.1f &&
                straight(q, LeftHip, LeftKnee, LeftAnkle) && straight(q, RightHip, RightKnee, RightAnkle))
                bend = std::max(bend, bodyLineBend(q));
        std::printf("push-up seed %u: chest %.2f m at the bottom, hands %.2f m from under the shoulders, body line bend %.0f deg\n", seed,
                    j[Spine3].y, under, bend);
        CHECK(j[Spine3].y < 0.28f);  // was 0.32 m (elbows 95 deg, the body still tilted)
        CHECK(under < 0.15f);
        CHECK(bend < 20.0f);
        CHECK(rig::maxPenetration(m) < kMaxPenetration);
        CHECK(rig::largestJointStep(m).deg <= rig::kMaxJointStepDeg);
    }
}

TEST_CASE("handstand and cartwheel: hands on the floor while inverted, the body through the vertical, nothing under the floor") {
    for (const char* id : {"handstand", "cartwheel"}) {
        std::vector<Motion> seeds;
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            CAPTURE(id);
            CAPTURE(seed);
            Motion m = synthOrDie(spec(id), seed);
            auto J = motionJointPositions(m);
            float best = 180.0f, handsWhenInverted = 0.0f, head = 0.0f;
            int inverted = 0;
            for (const auto& j : J) {
                float a = fromInverted(j);
                if (a < best) head = j[Head].y;
                best = std::min(best, a);
                if (a < 30.0f) {
                    ++inverted;
                    handsWhenInverted = std::max(handsWhenInverted, std::min(j[LeftWrist].y, j[RightWrist].y));
                }
            }
            float lowest = 1e9f;
            for (const Pose& p : m.frames) lowest = std::min(lowest, synth::keys::lowestBodyPoint(m.skeleton, p));
            std::printf("%s seed %u: closest to inverted %.0f deg (head %.2f m up), %d frames within 30 deg, supporting hand up to %.3f m, lowest point %.3f m\n",
                        id, seed, best, head, inverted, handsWhenInverted, lowest);
            CHECK(head > 0.15f);  // the arms hold the head off the floor
            CHECK(best < 15.0f);
            CHECK(inverted >= 3);
            CHECK(handsWhenInverted < 0.1f);  // a hand holds the body up whenever it is upside down
            CHECK(lowest > -0.02f);
            seeds.push_back(std::move(m));
        }
        CHECK(maxJointDifference(seeds[0], seeds[1]) > 0.03f);
    }
}
