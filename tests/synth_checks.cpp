#include "synth_checks.h"

#include <cfloat>

#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "core/body/mannequin.h"
#include "core/rig/anatomy.h"
#include "core/plan/catalog.h"
#include "core/rig/foot_contact.h"

namespace mar::test {

Plausibility checkPlausibility(const Motion& m) {
    Plausibility p;
    p.footSlide = rig::meanFootSlide(m);
    p.penetration = rig::maxPenetration(m);
    for (const Pose& pose : m.frames) {
        for (int j = 1; j < kNumJoints && p.limit.empty(); ++j) p.limit = anat::limitViolation(j, pose.rot[j]);
        if (!p.limit.empty()) break;
    }
    auto pos = motionJointPositions(m);
    float dt = 1.0f / m.fps;
    for (size_t f = 3; f < pos.size(); ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            vec3 jerk = (pos[f][j] - 3.0f * pos[f - 1][j] + 3.0f * pos[f - 2][j] - pos[f - 3][j]) / (dt * dt * dt);
            p.maxJerk = std::max(p.maxJerk, glm::length(jerk));
        }
    return p;
}

void checkWave(const Motion& m, Side side) {
    CAPTURE(static_cast<int>(side));
    const int wr = side == Side::Left ? LeftWrist : RightWrist, sh = wr - 4, el = wr - 2;
    const int ow = side == Side::Left ? RightWrist : LeftWrist;
    auto J = motionJointPositions(m);
    int up = 0;
    float otherHandMove = 0.0f;
    std::vector<float> lat;  // lateral wrist position (from the elbow) while the hand is up
    for (const auto& j : J) {
        if (j[wr].y > j[sh].y + 0.05f) {
            ++up;
            lat.push_back(j[wr].x - j[el].x);
        }
        otherHandMove = std::max(otherHandMove, glm::length(j[ow] - J[0][ow]));
    }
    CHECK(up > static_cast<int>(J.size()) / 2);
    // The other hand reacts (weight shift, sway) but stays low: real waves move it 3-16 cm.
    CHECK(otherHandMove > 0.02f);
    CHECK(otherHandMove < 0.16f);
    std::vector<int> peaks;  // lateral velocity + -> -
    for (size_t i = 2; i < lat.size(); ++i) {
        float v0 = lat[i - 1] - lat[i - 2], v1 = lat[i] - lat[i - 1];
        if (v0 > 0 && v1 <= 0) peaks.push_back(static_cast<int>(i));
    }
    REQUIRE(peaks.size() >= 3);
    std::vector<int> gaps;
    for (size_t i = 1; i < peaks.size(); ++i) gaps.push_back(peaks[i] - peaks[i - 1]);
    std::sort(gaps.begin(), gaps.end());
    const float hz = m.fps / static_cast<float>(gaps[gaps.size() / 2]);
    CHECK(hz > 1.5f);
    CHECK(hz < 3.0f);
}

ActionSpec spec(const std::string& action) {
    ActionSpec s;
    s.action = action;
    return s;
}

Motion synthOrDie(const ActionSpec& sp, uint32_t seed, const std::optional<Pose>& start, std::optional<float> duration) {
    synth::SynthRequest r;
    r.spec = sp;
    r.seed = seed;
    r.start = start;
    r.duration = duration;
    auto out = synth::synthesize(r);
    REQUIRE_MESSAGE(out, out.message());
    return out->motion;
}

float maxJointDifference(const Motion& a, const Motion& b) {
    if (a.numFrames() != b.numFrames()) return INFINITY;
    float d = 0;
    auto pa = motionJointPositions(a), pb = motionJointPositions(b);
    for (size_t f = 0; f < pa.size(); ++f)
        for (int j = 0; j < kNumJoints; ++j) d = std::max(d, glm::length(pa[f][j] - pb[f][j]));
    return d;
}

float soleHeight(const Motion& m, const JointPositions& p) {
    auto r = m.skeleton.restPositions();
    float lo = FLT_MAX;
    for (int j : {LeftAnkle, RightAnkle, LeftFoot, RightFoot}) lo = std::min(lo, p[j].y - r[j].y);
    return lo;
}

std::vector<float> meshLows(const Motion& m, int step) {
    const BodyMesh body = buildMannequin(m.skeleton);
    std::vector<float> lows;
    std::vector<vec3> pos;
    for (int f = 0; f < m.numFrames(); f += step) {
        skinCPU(body, skinningMatrices(m.skeleton, m.frames[f]), pos);
        float lo = FLT_MAX;
        for (const vec3& v : pos) lo = std::min(lo, v.y);
        lows.push_back(lo);
    }
    return lows;
}

vec3 facing(const JointPositions& p) {
    vec3 lat = (p[LeftHip] - p[RightHip]) + (p[LeftShoulder] - p[RightShoulder]);
    lat.y = 0.0f;
    return glm::normalize(glm::cross(lat, vec3(0, 1, 0)));
}

}  // namespace mar::test
