#include "core/compose/teach.h"

#include <algorithm>

#include "core/motion/kinematics.h"

namespace mar::compose {

Motion alignTo(const Pose& prevLast, const Motion& next) {
    Motion out = next;
    if (next.frames.empty()) return out;
    const Pose& first = next.frames.front();
    float dh = headingOf(prevLast.rot[0]) - headingOf(first.rot[0]);
    quat r = yawRotation(dh);
    vec3 pivot(first.root.x, 0.0f, first.root.z);
    vec3 target(prevLast.root.x, 0.0f, prevLast.root.z);
    for (Pose& p : out.frames) {
        p.root = r * (p.root - pivot) + target;
        p.rot[0] = normalizeSafe(r * p.rot[0]);
    }
    return out;
}

void slerpTransition(const Pose& prevLast, Motion& next, int frames) {
    int n = next.numFrames();
    frames = std::min(frames, n - 1);
    if (frames <= 0) return;
    const Pose target = next.frames[frames];
    for (int i = 0; i < frames; ++i) {
        float w = static_cast<float>(i + 1) / static_cast<float>(frames + 1);
        next.frames[i] = lerpPose(prevLast, target, w);
    }
    sanitize(next);
}

float transitionDistance(const Skeleton& s, const Pose& a, const Pose& b) {
    auto pa = jointPositions(s, a), pb = jointPositions(s, b);
    float sum = 0;
    for (int j = 0; j < kNumJoints; ++j) sum += glm::length(pa[j] - pb[j]);
    return sum / kNumJoints;
}

AppendReport appendTeach(Motion& seq, const Motion& nextIn, int transitionFrames, bool align) {
    AppendReport rep;
    rep.boundaryFrame = seq.numFrames();
    if (nextIn.frames.empty()) return rep;
    if (seq.frames.empty()) {
        seq = nextIn;
        return rep;
    }
    const Pose last = seq.frames.back();
    Motion next = align ? alignTo(last, nextIn) : nextIn;
    rep.distanceBefore = transitionDistance(seq.skeleton, last, next.frames.front());
    slerpTransition(last, next, transitionFrames);
    rep.distanceAfter = transitionDistance(seq.skeleton, last, next.frames.front());
    bool contacts = seq.hasContacts() && next.hasContacts();
    seq.frames.insert(seq.frames.end(), next.frames.begin(), next.frames.end());
    if (contacts) seq.contacts.insert(seq.contacts.end(), next.contacts.begin(), next.contacts.end());
    else seq.contacts.clear();
    sanitize(seq);
    return rep;
}

}  // namespace mar::compose
