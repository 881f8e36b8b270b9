#include "core/motion/motion.h"

#include <cmath>

namespace mar {

Pose Pose::rest(const Skeleton& s) {
    Pose p;
    p.root = s.offsets[0];
    return p;
}

Pose lerpPose(const Pose& a, const Pose& b, float t) {
    Pose p;
    p.root = glm::mix(a.root, b.root, t);
    for (int j = 0; j < kNumJoints; ++j) p.rot[j] = slerpShortest(a.rot[j], b.rot[j], t);
    return p;
}

Pose Motion::sample(float t) const {
    if (frames.empty()) return Pose::rest(skeleton);
    float f = std::isfinite(t) ? t * fps : 0.0f;
    if (f <= 0.0f) return frames.front();
    if (f >= numFrames() - 1) return frames.back();
    int i = static_cast<int>(std::floor(f));
    return lerpPose(frames[i], frames[i + 1], f - i);
}

Status Motion::validate() const {
    if (!(fps > 0.0f) || !std::isfinite(fps) || fps > 1000.0f)
        return Status::error(Code::OutOfRange, "frame rate must be in (0, 1000] fps, got " + std::to_string(fps));
    if (frames.empty()) return Status::error(Code::InvalidArgument, "motion has no frames");
    if (!contacts.empty() && contacts.size() != frames.size())
        return Status::error(Code::InvalidArgument, "motion has " + std::to_string(contacts.size()) + " contact flags for " +
                             std::to_string(frames.size()) + " frames");
    for (size_t f = 0; f < frames.size(); ++f) {
        if (!isFinite(frames[f].root)) return Status::error(Code::InvalidArgument, "frame " + std::to_string(f) + ": root translation is not finite");
        for (int j = 0; j < kNumJoints; ++j) {
            const quat& q = frames[f].rot[j];
            if (!isFinite(q))
                return Status::error(Code::InvalidArgument, "frame " + std::to_string(f) + ", joint " + jointName(j) + ": rotation is not finite");
            float n = std::sqrt(glm::dot(q, q));
            if (std::fabs(n - 1.0f) > 1e-3f)
                return Status::error(Code::InvalidArgument, "frame " + std::to_string(f) + ", joint " + jointName(j) +
                                     ": rotation is not a unit quaternion (norm " + std::to_string(n) + ")");
        }
    }
    return Status::ok();
}

Result<Motion> resample(const Motion& m, float newFps) {
    if (!(newFps > 0.0f) || !std::isfinite(newFps) || newFps > 1000.0f)
        return Result<Motion>::error(Code::InvalidArgument, "target frame rate must be in (0, 1000] fps");
    if (Status s = m.validate(); !s) return s;
    Motion out;
    out.fps = newFps;
    out.skeleton = m.skeleton;
    int n = static_cast<int>(std::lround(m.duration() * newFps)) + 1;
    out.frames.reserve(n);
    for (int i = 0; i < n; ++i) out.frames.push_back(m.sample(i / newFps));
    if (m.hasContacts()) {
        out.contacts.resize(n);
        for (int i = 0; i < n; ++i) {
            int src = static_cast<int>(std::lround(i / newFps * m.fps));
            out.contacts[i] = m.contacts[std::min(src, m.numFrames() - 1)];
        }
    }
    sanitize(out);
    return out;
}

void sanitize(Motion& m) {
    for (size_t f = 0; f < m.frames.size(); ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            quat q = normalizeSafe(m.frames[f].rot[j]);
            if (f > 0) q = alignSign(q, m.frames[f - 1].rot[j]);
            m.frames[f].rot[j] = q;
        }
}

}  // namespace mar
