#include "core/rig/joint_rate.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mar::rig {
namespace {

quat aligned(const quat& ref, const quat& q) { return glm::dot(ref, q) < 0.0f ? -q : q; }

// Rotation vector (axis * angle, radians) of the change a -> b, in a's frame.
vec3 delta(const quat& a, const quat& b) {
    quat d = glm::conjugate(a) * aligned(a, b);
    float s = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    if (s < 1e-9f) return vec3(0.0f);
    float ang = 2.0f * std::atan2(s, d.w);
    return vec3(d.x, d.y, d.z) * (ang / s);
}

float angleDeg(const quat& a, const quat& b) { return rad2deg(glm::length(delta(a, b))); }

}  // namespace

JointStep largestJointStep(const Motion& m) {
    JointStep best;
    const float scale = m.fps > 0.0f ? m.fps / 30.0f : 1.0f;
    for (int f = 1; f < m.numFrames(); ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            float d = angleDeg(m.frames[f - 1].rot[j], m.frames[f].rot[j]) * scale;
            if (best.joint < 0 || d > best.deg) best = {d, j, f};
        }
    return best;
}

int limitJointRates(Motion& m, const RateLimits& lim, const std::vector<FootContact>* planted) {
    const int n = m.numFrames();
    if (n < 3) return 0;
    const float r = m.fps > 0.0f ? 30.0f / m.fps : 1.0f;
    const float step = deg2rad(lim.stepDeg) * r, acc = deg2rad(lim.accelDeg) * r * r;
    std::vector<uint8_t> changed(n, 0);
    std::vector<quat> q(n), next(n);
    std::vector<vec3> w(n);
    std::vector<uint8_t> mark(n);
    for (int j = 0; j < kNumJoints; ++j) {
        Part part = partOfJoint(j);
        int leg = part == Part::LeftLeg ? 0 : part == Part::RightLeg ? 1 : -1;
        auto held = [&](int f) {
            return leg >= 0 && planted && static_cast<int>(planted->size()) == n && (*planted)[f][leg];
        };
        for (int f = 0; f < n; ++f) q[f] = f ? aligned(q[f - 1], m.frames[f].rot[j]) : m.frames[f].rot[j];
        bool touched = false;
        // w[f]: the change f-1 -> f. A pass changes only marked frames, so afterwards only the
        // changes next to them are recomputed (the others would come out the same).
        for (int f = 1; f < n; ++f) w[f] = delta(q[f - 1], q[f]);
        for (int pass = 0; pass < lim.maxPasses; ++pass) {
            // A frame is marked when a change next to it is too fast or the change of velocity
            // across it too large.
            std::fill(mark.begin(), mark.end(), 0);
            bool any = false;
            for (int f = 1; f + 1 < n; ++f) {
                bool fast = glm::length(w[f]) > step || glm::length(w[f + 1]) > step;
                // Velocity of f -> f+1 expressed in f-1's frame is close enough for small steps.
                bool jerk = glm::length(w[f + 1] - w[f]) > acc;
                if ((fast || jerk) && !held(f)) mark[f] = 1, any = true;
            }
            if (!any) break;
            touched = true;
            for (int f = 1; f + 1 < n; ++f) {
                if (!mark[f]) continue;
                quat a = q[f - 1], b = aligned(a, q[f]), c = aligned(a, q[f + 1]);
                next[f] = normalizeSafe(quat(a.w + 2 * b.w + c.w, a.x + 2 * b.x + c.x, a.y + 2 * b.y + c.y, a.z + 2 * b.z + c.z));
                next[f] = aligned(q[f], next[f]);
                changed[f] = 1;
            }
            for (int f = 1; f + 1 < n; ++f)
                if (mark[f]) q[f] = next[f];
            for (int f = 1; f + 1 < n; ++f)
                if (mark[f] || mark[f - 1]) w[f] = delta(q[f - 1], q[f]);
            if (mark[n - 2]) w[n - 1] = delta(q[n - 2], q[n - 1]);
        }
        if (touched)
            for (int f = 0; f < n; ++f) m.frames[f].rot[j] = q[f];
    }
    return static_cast<int>(std::count(changed.begin(), changed.end(), 1));
}

}  // namespace mar::rig
