#include "synth_checks.h"

#include <doctest/doctest.h>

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

}  // namespace mar::test
