#include "core/rig/ground_frame.h"

namespace mar::rig {

GroundFrame GroundFrame::of(const Pose& p) { return {headingOf(p.rot[0]), vec3(p.root.x, 0.0f, p.root.z)}; }

GroundFrame GroundFrame::aligning(const Pose& local, const Pose& target) {
    GroundFrame g;
    g.heading = headingOf(target.rot[0]) - headingOf(local.rot[0]);
    vec3 r = yawRotation(g.heading) * local.root;
    g.origin = vec3(target.root.x - r.x, 0.0f, target.root.z - r.z);
    return g;
}

Pose GroundFrame::toLocal(const Pose& w) const {
    Pose c = w;
    quat inv = yawRotation(-heading);
    c.root = inv * (w.root - vec3(origin.x, 0.0f, origin.z));
    c.rot[0] = normalizeSafe(inv * w.rot[0]);
    return c;
}

Pose GroundFrame::toWorld(const Pose& c) const {
    Pose w = c;
    quat r = yawRotation(heading);
    w.root = r * c.root + vec3(origin.x, 0.0f, origin.z);
    w.rot[0] = normalizeSafe(r * c.rot[0]);
    return w;
}

Pose canonicalPose(const Pose& w) {
    Pose c = GroundFrame::of(w).toLocal(w);
    c.root.y = w.root.y;
    return c;
}

}  // namespace mar::rig
