#include "core/rig/blend.h"

namespace mar::rig {
namespace {

quat mixRot(const quat& a, const quat& b, float w) { return w >= 1.0f ? b : w <= 0.0f ? a : slerpShortest(a, b, w); }

}  // namespace

JointWeights JointWeights::of(PartSet parts, float w) {
    JointWeights jw;
    for (int i = 0; i < kNumParts; ++i) {
        Part part = static_cast<Part>(i);
        if (!(parts & partBit(part))) continue;
        for (int j : partJoints(part)) jw.rot[j] = w;
        if (part == Part::Root) jw.root = w;
    }
    return jw;
}

Pose blendPoses(const Pose& a, const Pose& b, const JointWeights& w) {
    Pose p = a;
    blendInto(p, b, w);
    return p;
}

void blendInto(Pose& dst, const Pose& b, const JointWeights& w) {
    for (int j = 0; j < kNumJoints; ++j)
        if (w.rot[j] > 0.0f) dst.rot[j] = mixRot(dst.rot[j], b.rot[j], w.rot[j]);
    if (w.root >= 1.0f) dst.root = b.root;
    else if (w.root > 0.0f) dst.root = glm::mix(dst.root, b.root, w.root);
}

}  // namespace mar::rig
