// Upper-body actions of the embedded motion model (core/synth/gen_upper_body.cpp): what a user
// would notice for each gesture (the hand is where it should be, on the side asked for, at the
// tempo of real captures) and plausibility for every action over several seeds and start poses.
#include <doctest/doctest.h>

#include <cmath>
#include <algorithm>
#include <set>

#include "core/motion/kinematics.h"
#include "core/rig/anatomy.h"
#include "core/plan/catalog.h"
#include "core/rig/foot_contact.h"
#include "core/synth/gesture_kit.h"
#include "core/synth/synth.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::synth;

namespace {

const std::vector<std::string>& upperIds() {
    static const std::vector<std::string> ids{
        "bend", "lean", "bow", "stretch", "twist", "raise_arm", "lower_arm", "wave", "clap", "point", "punch",
        "throw", "catch", "reach", "push", "pull", "carry", "look", "nod", "shake_head", "shrug", "salute",
        "cross_arms", "hands_on_hips", "scratch_head", "touch_face", "phone_call", "drink", "eat", "wipe",
        "swing_arms", "circle_arms", "shake_hands", "t_pose", "a_pose", "play_violin", "play_guitar",
        "golf_swing", "tennis_swing", "swim", "box", "stir", "knock", "hug"};
    return ids;
}

Result<SynthOutput> synthOne(const std::string& id, ActionParams params = {}, uint32_t seed = 1,
                          std::optional<Pose> start = std::nullopt) {
    SynthRequest r;
    r.spec.action = id;
    r.spec.params = params;
    r.seed = seed;
    r.start = start;
    return synthesize(r);
}

Motion gen(const std::string& id, ActionParams params = {}, uint32_t seed = 1, std::optional<Pose> start = std::nullopt) {
    auto r = synthOne(id, params, seed, start);
    REQUIRE_MESSAGE(r.isOk(), id << ": " << r.message());
    return r.value().motion;
}

ActionParams withSide(Side s) {
    ActionParams p;
    p.side = s;
    return p;
}
ActionParams withDir(Direction d, std::optional<Side> s = std::nullopt) {
    ActionParams p;
    p.direction = d;
    p.side = s;
    return p;
}

float distPointSegment(const vec3& p, const vec3& a, const vec3& b) {
    vec3 ab = b - a;
    float t = glm::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-9f), 0.0f, 1.0f);
    return glm::length(p - (a + t * ab));
}

float distSegments(const vec3& a0, const vec3& a1, const vec3& b0, const vec3& b1) {
    float best = 1e9f;
    for (int i = 0; i <= 40; ++i) {  // sampled: exact enough for a 1 cm tolerance on 25 cm bones
        float t = i / 40.0f;
        best = std::min(best, distPointSegment(glm::mix(a0, a1, t), b0, b1));
    }
    return best;
}

// Forward tilt of a joint's global frame (degrees between its up axis and vertical).
float tiltDeg(const quat& g) {
    vec3 up = g * vec3(0, 1, 0);
    return rad2deg(std::acos(glm::clamp(up.y, -1.0f, 1.0f)));
}

// Largest third finite difference of any joint position (m/s^3) at the motion's rate.
float maxJerk(const Motion& m) {
    auto J = motionJointPositions(m);
    float fps3 = m.fps * m.fps * m.fps, best = 0.0f;
    for (size_t f = 0; f + 3 < J.size(); ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            vec3 d = J[f + 3][j] - 3.0f * J[f + 2][j] + 3.0f * J[f + 1][j] - J[f][j];
            best = std::max(best, glm::length(d) * fps3);
        }
    return best;
}

// Distance of a wrist from the spine polyline pelvis-spine1-spine2-spine3-neck.
float wristToSpine(const JointPositions& j, int wrist) {
    const int chain[] = {Pelvis, Spine1, Spine2, Spine3, Neck};
    float best = 1e9f;
    for (int i = 0; i + 1 < 5; ++i) best = std::min(best, distPointSegment(j[wrist], j[chain[i]], j[chain[i + 1]]));
    return best;
}

// Seated start: hips and knees near 90 degrees, feet on the floor, arms relaxed.
Pose sittingStart() {
    const Skeleton& s = defaultSkeleton();
    Pose p = neutralStance(s);
    for (Side sd : {Side::Left, Side::Right}) {
        int hip = sideJoint(sd, LeftHip);
        p.rot[hip] = anat::joint3(hip, 88.0f, 6.0f, 0.0f);
        p.rot[hip + 3] = anat::rot(hip + 3, anat::Dof::Flexion, 88.0f);
        p.rot[hip + 6] = quat(1, 0, 0, 0);
    }
    p.root.y -= lowestSole(s, p);
    p.root += vec3(0.4f, 0.0f, -0.3f);
    p.rot[0] = yawRotation(0.8f);  // also not at the origin, not facing +Z
    return p;
}

// Standing with both arms raised overhead and the trunk turned a little.
Pose armsUpStart() {
    Pose p = neutralStance(defaultSkeleton());
    for (Side sd : {Side::Left, Side::Right}) {
        int sh = sideJoint(sd, LeftShoulder);
        p.rot[sh] = anat::joint3(sh, 20.0f, 80.0f, 0.0f);
        p.rot[sh + 2] = anat::rot(sh + 2, anat::Dof::Flexion, 20.0f);
    }
    p.rot[Spine2] = anat::rot(Spine2, anat::Dof::Rotation, 12.0f);
    return p;
}

}  // namespace

TEST_CASE("upper body: invalid input is rejected or harmless") {
    auto r = synthOne("wave_with_three_hands");
    CHECK_FALSE(r.isOk());
    SynthRequest bad;
    bad.spec.action = "wave";
    bad.duration = 0.0f;
    CHECK_FALSE(synthesize(bad).isOk());
    bad.duration = NAN;
    CHECK_FALSE(synthesize(bad).isOk());
    Pose nanStart = neutralStance(defaultSkeleton());
    nanStart.rot[RightShoulder] = quat(NAN, 0, 0, 0);
    CHECK_FALSE(synthOne("clap", {}, 1, nanStart).isOk());

    // Absurd parameters are clamped, never propagated as NaN or explosions.
    ActionParams wild;
    wild.count = 100000;
    wild.speed = 1e9f;
    wild.amplitude = -5.0f;
    for (const char* id : {"wave", "clap", "nod", "punch", "swim"}) {
        Motion m = gen(id, wild);
        CHECK(m.validate().isOk());
    }

    // Kit pieces: degenerate input leaves the pose alone.
    const Skeleton& s = defaultSkeleton();
    Pose p = neutralStance(s);
    Pose before = p;
    CHECK(std::isinf(gesture::solveArm(s, p, Side::Both, vec3(0, 1, 0), vec3(0, -1, 0))));
    CHECK(std::isinf(gesture::solveArm(s, p, Side::Left, vec3(NAN, 1, 0), vec3(0, -1, 0))));
    for (int j = 0; j < kNumJoints; ++j) CHECK(p.rot[j] == before.rot[j]);
    gesture::VTrack empty;
    CHECK(empty.at(1.0f) == vec3(0.0f));
    quat q = anat::rot(LeftKnee, anat::Dof::Flexion, 200.0f);
    CHECK(gesture::clampToLimits(99, q) == q);
    CHECK(anat::limitViolation(LeftKnee, gesture::clampToLimits(LeftKnee, anat::rot(LeftKnee, anat::Dof::Flexion, -40.0f))).empty());
}

TEST_CASE("upper body: every owned catalog id has a generator") {
    for (const auto& id : upperIds()) {
        CHECK_MESSAGE(findGenerator(id) != nullptr, id);
        CHECK_MESSAGE(actionCatalog().find(id) != nullptr, id);
    }
}

TEST_CASE("kit: the arm solver reaches targets with a hinge elbow pointing at the pole") {
    const Skeleton& s = defaultSkeleton();
    for (Side sd : {Side::Left, Side::Right}) {
        float sg = sideSign(sd);
        Pose p = neutralStance(s);
        vec3 target(sg * 0.35f, 1.2f, 0.3f);
        float err = gesture::solveArm(s, p, sd, target, vec3(sg * 0.3f, -1.0f, 0.0f));
        CHECK(err < 0.005f);
        auto j = jointPositions(s, p);
        int sh = sideJoint(sd, LeftShoulder);
        vec3 mid = 0.5f * (j[sh] + j[sh + 4]);
        CHECK((j[sh + 2] - mid).y < -0.02f);  // elbow below the shoulder-wrist line
        anat::Angles el = anat::decompose(sh + 2, p.rot[sh + 2]);
        CHECK(std::fabs(el.abd) < 0.5f);  // pure hinge
        CHECK(el.flex > 20.0f);
    }
}

TEST_CASE("wave with the right hand: wrist above the shoulder, 1.5-3 Hz, left arm quiet") {
    for (uint32_t seed : {1u, 2u, 3u}) {
        Motion m = gen("wave", withSide(Side::Right), seed);
        test::checkWave(m, Side::Right);
        // The palm faces forward while waving.
        Pose mid = m.frames[m.numFrames() / 2];
        auto g = globalRotations(mid);
        vec3 palm = g[RightWrist] * vec3(0, -1, 0);
        CHECK(palm.z > 0.5f);
    }
}

TEST_CASE("wave with the left hand mirrors the right") {
    Motion r = gen("wave", withSide(Side::Right), 7);
    Motion l = gen("wave", withSide(Side::Left), 7);
    REQUIRE(r.numFrames() == l.numFrames());
    auto JR = motionJointPositions(r), JL = motionJointPositions(l);
    float worst = 0.0f;
    for (size_t f = 0; f < JR.size(); ++f) {
        vec3 mr = JR[f][RightWrist];
        mr.x = -mr.x;
        worst = std::max(worst, glm::length(mr - JL[f][LeftWrist]));
    }
    CHECK(worst < 0.01f);
    int above = 0;
    for (const auto& j : JL) above += j[LeftWrist].y > j[LeftShoulder].y + 0.05f;
    CHECK(above > static_cast<int>(JL.size()) / 2);
}

TEST_CASE("clap brings the wrists together count times, in front of the chest") {
    for (int count : {3, 5}) {
        ActionParams p;
        p.count = count;
        Motion m = gen("clap", p, 4);
        auto J = motionJointPositions(m);
        int claps = 0;
        bool together = false;
        float closest = 1e9f;
        for (const auto& j : J) {
            float d = glm::length(j[LeftWrist] - j[RightWrist]);
            closest = std::min(closest, d);
            if (!together && d < 0.08f) {
                ++claps;
                CHECK(j[LeftWrist].z > j[Spine3].z + 0.2f);
                CHECK(j[LeftWrist].y > j[Spine3].y - 0.15f);
            }
            if (d < 0.08f) together = true;
            if (d > 0.14f) together = false;
        }
        CHECK(claps == count);
        CHECK(closest < 0.065f);
    }
}

TEST_CASE("raise arm up puts the wrist well above the shoulder and holds it") {
    for (Side sd : {Side::Right, Side::Left}) {
        Motion m = gen("raise_arm", withDir(Direction::Up, sd), 3);
        auto J = motionJointPositions(m);
        int w = sideJoint(sd, LeftWrist), sh = sideJoint(sd, LeftShoulder);
        CHECK(J.back()[w].y > J.back()[sh].y + 0.3f);
        CHECK(glm::length(J.back()[w] - J[J.size() - 5][w]) < 0.01f);
    }
    Motion f = gen("raise_arm", withDir(Direction::Forward, Side::Right), 3);
    auto j = motionJointPositions(f).back();
    CHECK(j[RightWrist].z > j[RightShoulder].z + 0.4f);
    CHECK(std::fabs(j[RightWrist].y - j[RightShoulder].y) < 0.12f);
}

TEST_CASE("point left / right puts the wrist on that side of the body") {
    for (Side sd : {Side::Right, Side::Left}) {
        int w = sideJoint(sd, LeftWrist), sh = sideJoint(sd, LeftShoulder);
        auto peak = [&](Direction d) {
            Motion m = gen("point", withDir(d, sd), 2);
            return motionJointPositions(m)[m.numFrames() / 2];
        };
        auto L = peak(Direction::Left), R = peak(Direction::Right), U = peak(Direction::Up), F = peak(Direction::Forward);
        CHECK(L[w].x > 0.1f);
        CHECK(L[w].x > L[sh].x + 0.2f);
        CHECK(R[w].x < -0.1f);
        CHECK(R[w].x < R[sh].x - 0.2f);
        CHECK(U[w].y > U[sh].y + 0.35f);
        CHECK(F[w].z > F[sh].z + 0.4f);
        // The hand continues the line of the arm (an index point, not a bent wrist).
        int hd = sideJoint(sd, LeftHand), el = sideJoint(sd, LeftElbow);
        vec3 arm = glm::normalize(F[w] - F[el]), hand = glm::normalize(F[hd] - F[w]);
        CHECK(glm::dot(arm, hand) > 0.9f);
    }
}

TEST_CASE("look left turns the head towards +X, right towards -X, up and down pitch it") {
    auto headAt = [](Direction d) {
        Motion m = gen("look", withDir(d), 5);
        return globalRotations(m.frames[m.numFrames() / 2]);
    };
    CHECK(headingOf(headAt(Direction::Left)[Head]) > deg2rad(40.0f));
    CHECK(headingOf(headAt(Direction::Right)[Head]) < -deg2rad(40.0f));
    CHECK((headAt(Direction::Up)[Head] * vec3(0, 0, 1)).y > 0.3f);
    CHECK((headAt(Direction::Down)[Head] * vec3(0, 0, 1)).y < -0.3f);
    // "look around" visits both sides.
    Motion a = gen("look", withDir(Direction::Around), 5);
    float lo = 0, hi = 0;
    for (const Pose& p : a.frames) {
        float h = headingOf(globalRotations(p)[Head]);
        lo = std::min(lo, h);
        hi = std::max(hi, h);
    }
    CHECK(hi > deg2rad(40.0f));
    CHECK(lo < -deg2rad(40.0f));
}

TEST_CASE("lean moves the neck the way it is asked; bow and bend flex the spine") {
    auto neckShift = [](Direction d) {
        Motion m = gen("lean", withDir(d), 6);
        auto J = motionJointPositions(m);
        return J[J.size() / 2][Neck] - J[0][Neck];
    };
    CHECK(neckShift(Direction::Forward).z > 0.1f);
    CHECK(neckShift(Direction::Backward).z < -0.08f);
    CHECK(neckShift(Direction::Left).x > 0.1f);
    CHECK(neckShift(Direction::Right).x < -0.1f);

    for (const char* id : {"bow", "bend"}) {
        Motion m = gen(id, {}, 6);
        float most = 0.0f;
        for (const Pose& p : m.frames) most = std::max(most, tiltDeg(globalRotations(p)[Spine3]));
        CHECK_MESSAGE(most > (std::string(id) == "bow" ? 30.0f : 55.0f), id);
        // ...and come back up at the end.
        CHECK(tiltDeg(globalRotations(m.frames.back())[Spine3]) < 8.0f);
        // Flexion is spread with more at spine1 than spine3.
        Pose deep = m.frames[m.numFrames() / 2];
        CHECK(anat::decompose(Spine1, deep.rot[Spine1]).flex > anat::decompose(Spine3, deep.rot[Spine3]).flex);
    }
}

TEST_CASE("punch: fast extension to the front at shoulder height, count punches") {
    ActionParams p;
    p.count = 3;
    p.side = Side::Right;
    Motion m = gen("punch", p, 2);
    auto J = motionJointPositions(m);
    int punches = 0;
    bool out = false;
    int lastGuard = -100;
    for (size_t f = 0; f < J.size(); ++f) {
        float fwd = J[f][RightWrist].z - J[f][RightShoulder].z;
        if (fwd < 0.32f) lastGuard = static_cast<int>(f);
        if (!out && fwd > 0.42f) {
            ++punches;
            // Guard -> full extension fast (within the engine's joint speed bound, ~6 frames).
            CHECK((static_cast<int>(f) - lastGuard) / m.fps < 0.25f);
            CHECK(std::fabs(J[f][RightWrist].y - J[f][RightShoulder].y) < 0.12f);
        }
        if (fwd > 0.42f) out = true;
        if (fwd < 0.3f) out = false;
    }
    CHECK(punches == 3);
    // The trunk turns into the punch: right-hand punches rotate the chest to the left.
    float most = 0.0f;
    for (const Pose& q : m.frames) most = std::max(most, anat::decompose(Spine3, q.rot[Spine3]).rot);
    CHECK(most > 2.0f);
}

TEST_CASE("throw: wind-up behind, release in front above the head, follow-through across the body") {
    Motion m = gen("throw", withSide(Side::Right), 3);
    auto J = motionJointPositions(m);
    int fBack = -1, fRel = -1, fAcross = -1;
    for (size_t f = 0; f < J.size(); ++f) {
        const auto& j = J[f];
        if (fBack < 0 && j[RightWrist].z < j[RightShoulder].z - 0.1f && j[RightWrist].y > j[RightShoulder].y) fBack = static_cast<int>(f);
        if (fBack >= 0 && fRel < 0 && j[RightWrist].z > j[Head].z + 0.2f && j[RightWrist].y > j[Head].y) fRel = static_cast<int>(f);
        if (fRel >= 0 && fAcross < 0 && j[RightWrist].x > 0.0f && j[RightWrist].y < j[Spine3].y) fAcross = static_cast<int>(f);
    }
    CHECK(fBack >= 0);
    CHECK(fRel > fBack);
    CHECK(fAcross > fRel);
    CHECK((fAcross - fBack) / m.fps < 0.9f);  // the throw itself is quick
}

TEST_CASE("hand-to-head gestures reach the right spot") {
    struct Case {
        const char* id;
        vec3 headLocal;  // expected wrist neighbourhood (x towards the hand's side)
        float tol;
    };
    for (Case c : {Case{"salute", {0.15f, 0.06f, 0.05f}, 0.08f}, Case{"phone_call", {0.09f, -0.05f, 0.07f}, 0.08f},
                   Case{"drink", {0.05f, -0.08f, 0.16f}, 0.08f}, Case{"scratch_head", {0.14f, 0.14f, 0.0f}, 0.08f},
                   Case{"touch_face", {0.07f, -0.1f, 0.15f}, 0.08f}}) {
        for (Side sd : {Side::Right, Side::Left}) {
            Motion m = gen(c.id, withSide(sd), 8);
            Pose p = m.frames[m.numFrames() / 2];
            auto G = forwardKinematics(defaultSkeleton(), p);
            vec3 want(G[Head] * vec4(c.headLocal.x * sideSign(sd), c.headLocal.y, c.headLocal.z, 1.0f));
            vec3 got(G[sideJoint(sd, LeftWrist)][3]);
            CHECK_MESSAGE(glm::length(got - want) < c.tol, c.id << " " << sideName(sd));
        }
    }
    Motion e = gen("eat", {}, 8);
    float best = 1e9f;
    for (const Pose& p : e.frames) {
        auto G = forwardKinematics(defaultSkeleton(), p);
        vec3 mouth(G[Head] * vec4(0.0f, 0.0f, 0.1f, 1.0f));
        best = std::min(best, glm::length(vec3(G[RightWrist][3]) - mouth));
    }
    CHECK(best < 0.14f);
}

TEST_CASE("cross arms: forearms crossed in front of the chest without touching through") {
    for (uint32_t seed : {1u, 2u, 3u}) {
        Motion m = gen("cross_arms", {}, seed);
        auto j = motionJointPositions(m).back();
        CHECK(j[LeftWrist].x < 0.0f);
        CHECK(j[RightWrist].x > 0.0f);
        CHECK(distSegments(j[LeftElbow], j[LeftWrist], j[RightElbow], j[RightWrist]) > 0.055f);
        for (int w : {LeftWrist, RightWrist}) CHECK(j[w].z > j[Spine3].z + 0.15f);
    }
}

TEST_CASE("hands on hips and carry place the hands where they belong") {
    Motion m = gen("hands_on_hips", {}, 2);
    auto j = motionJointPositions(m).back();
    for (Side sd : {Side::Left, Side::Right}) {
        vec3 w = j[sideJoint(sd, LeftWrist)];
        CHECK(w.x * sideSign(sd) > 0.14f);
        CHECK(w.x * sideSign(sd) < 0.26f);
        CHECK(w.y > j[Pelvis].y - 0.02f);
        CHECK(w.y < j[Pelvis].y + 0.18f);
    }
    Motion c = gen("carry", {}, 2);
    auto k = motionJointPositions(c).back();
    CHECK(k[LeftWrist].z > k[Spine3].z + 0.2f);
    CHECK(std::fabs(k[LeftWrist].y - k[RightWrist].y) < 0.03f);
}

TEST_CASE("t-pose and a-pose end in the exact canonical poses; lower arm returns to the sides") {
    Motion t = gen("t_pose", {}, 3);
    const Pose& e = t.frames.back();
    for (int j : {LeftCollar, LeftShoulder, LeftElbow, LeftWrist, RightCollar, RightShoulder, RightElbow, RightWrist})
        CHECK(glm::angle(e.rot[j]) < deg2rad(1.0f));
    Motion a = gen("a_pose", {}, 3);
    auto ja = motionJointPositions(a).back();
    for (Side sd : {Side::Left, Side::Right}) {
        int sh = sideJoint(sd, LeftShoulder), w = sh + 4;
        vec3 d = glm::normalize(ja[w] - ja[sh]);
        CHECK(rad2deg(std::asin(-d.y)) == doctest::Approx(45.0f).epsilon(0.05));
    }
    Motion l = gen("lower_arm", {}, 3, armsUpStart());
    auto J = motionJointPositions(l);
    CHECK(J.front()[LeftWrist].y > J.front()[LeftShoulder].y);
    for (int w : {LeftWrist, RightWrist}) CHECK(J.back()[w].y < J.back()[Pelvis].y + 0.05f);
}

TEST_CASE("nod and head shake repeat count times") {
    for (int count : {2, 4}) {
        ActionParams p;
        p.count = count;
        Motion n = gen("nod", p, 1);
        int downs = 0;
        bool down = false;
        for (const Pose& q : n.frames) {
            float pitch = -(globalRotations(q)[Head] * vec3(0, 0, 1)).y;
            if (!down && pitch > 0.18f) ++downs, down = true;
            if (pitch < 0.1f) down = false;
        }
        CHECK(downs == count);
        Motion s = gen("shake_head", p, 1);
        int turns = 0, sgn = 0;
        for (const Pose& q : s.frames) {
            float h = headingOf(globalRotations(q)[Head]);
            int now = h > deg2rad(10.0f) ? 1 : (h < -deg2rad(10.0f) ? -1 : 0);
            if (now != 0 && now != sgn) ++turns, sgn = now;
        }
        CHECK(turns >= 2 * count - 1);
        CHECK(turns <= 2 * count);
    }
}

TEST_CASE("plausibility of every upper-body action over three seeds") {
    // m/s^3 (third differences at 30 fps). A min-jerk punch of 0.3 m in 0.15 s peaks near 5300;
    // a one-frame pop of 8 cm already gives 6500. The overhand throw is ballistic (release hand
    // speeds of 10-15 m/s are what real throws reach) and gets a bound of its own.
    const float kJerkBound = 6500.0f, kThrowJerkBound = 20000.0f;
    for (const auto& id : upperIds()) {
        for (uint32_t seed : {1u, 2u, 3u}) {
            CAPTURE(id);
            CAPTURE(seed);
            Motion m = gen(id, {}, seed);
            REQUIRE(m.validate().isOk());
            std::set<std::string> bad;
            for (const Pose& p : m.frames)
                for (int j = 1; j < kNumJoints; ++j)
                    if (auto v = anat::limitViolation(j, p.rot[j], 5.0f); !v.empty()) bad.insert(v.substr(0, v.find(' ')));
            for (const auto& b : bad) FAIL_CHECK(id << " breaks the range of " << b);
            CHECK(meanFootSlide(m) < 0.01f);
            CHECK(maxPenetration(m) < 0.01f);
            CHECK(maxJerk(m) < (id == "throw" ? kThrowJerkBound : kJerkBound));
            auto J = motionJointPositions(m);
            float nearest = 1e9f;
            for (const auto& j : J) nearest = std::min({nearest, wristToSpine(j, LeftWrist), wristToSpine(j, RightWrist)});
            CHECK(nearest > 0.1f);
            // Ends held: the last frames barely move, so the next clip can continue.
            float endMove = 0.0f;
            for (int j = 0; j < kNumJoints; ++j) endMove = std::max(endMove, glm::length(J.back()[j] - J[J.size() - 3][j]));
            CHECK(endMove < 0.01f);
            if (seed == 1) {
                Motion again = gen(id, {}, seed);
                bool same = true;
                for (int f = 0; f < m.numFrames(); ++f)
                    for (int j = 0; j < kNumJoints; ++j) same = same && again.frames[f].rot[j] == m.frames[f].rot[j];
                CHECK(same);
                Motion other = gen(id, {}, 99);
                auto K = motionJointPositions(other);
                float diff = 0.0f;
                for (size_t f = 0; f < std::min(J.size(), K.size()); ++f)
                    for (int j = 0; j < kNumJoints; ++j) diff = std::max(diff, glm::length(J[f][j] - K[f][j]));
                CHECK(diff > 0.02f);
            }
        }
    }
}

TEST_CASE("every upper-body action starts from sitting or arms-raised poses without explosions") {
    for (const Pose& start : {sittingStart(), armsUpStart()}) {
        for (const auto& id : upperIds()) {
            CAPTURE(id);
            Motion m = gen(id, {}, 5, start);
            REQUIRE(m.validate().isOk());
            auto J = motionJointPositions(m);
            auto J0 = jointPositions(defaultSkeleton(), start);
            float first = 0.0f;
            for (int j = 0; j < kNumJoints; ++j) first = std::max(first, glm::length(J[0][j] - J0[j]));
            CHECK(first < 0.03f);  // begins where the body is
            float step = 0.0f;
            for (size_t f = 1; f < J.size(); ++f)
                for (int j = 0; j < kNumJoints; ++j) step = std::max(step, glm::length(J[f][j] - J[f - 1][j]));
            // No frame-to-frame pops: 0.25 m/frame = 7.5 m/s, beyond a fast punch; a throw's
            // release reaches ~15 m/s.
            CHECK(step < (id == "throw" ? 0.6f : 0.25f));
            for (const Pose& p : m.frames)
                for (int j : {Spine1, Spine2, Spine3, Neck, Head, LeftShoulder, RightShoulder, LeftElbow, RightElbow})
                    CHECK(anat::limitViolation(j, p.rot[j], 5.0f).empty());
        }
    }
}
