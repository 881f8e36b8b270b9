// Pose and Motion (DESIGN §3): a pose is the pelvis' world position plus 24 local joint
// rotations in SMPL order; a motion is a sequence of poses at a fixed rate (30 fps by default)
// on one skeleton, with optional per-frame foot contacts.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/skeleton/skeleton.h"
#include "core/util/result.h"

namespace mar {

constexpr float kDefaultFps = 30.0f;

struct Pose {
    vec3 root{0.0f};                               // pelvis joint, world metres
    std::array<quat, kNumJoints> rot;              // local rotations, rot[0] = global pelvis orientation
    Pose() { rot.fill(quat(1, 0, 0, 0)); }
    static Pose rest(const Skeleton& s = defaultSkeleton());
};

// Foot contact flags per frame: [0] = left foot, [1] = right foot.
using FootContact = std::array<bool, 2>;

struct Motion {
    float fps = kDefaultFps;
    Skeleton skeleton = defaultSkeleton();
    std::vector<Pose> frames;
    std::vector<FootContact> contacts;             // empty, or one entry per frame

    int numFrames() const { return static_cast<int>(frames.size()); }
    float duration() const { return frames.empty() ? 0.0f : (numFrames() - 1) / fps; }
    bool hasContacts() const { return !contacts.empty() && contacts.size() == frames.size(); }

    // Pose at time t (seconds), clamped to the ends; slerp between neighbouring frames.
    Pose sample(float t) const;
    // Names what is wrong: no frames, bad fps, NaN or non-unit rotations, contact count mismatch.
    Status validate() const;
};

Pose lerpPose(const Pose& a, const Pose& b, float t);

// Resamples by time (slerp), never by integer stride. Keeps the duration: the new motion has
// round(duration * newFps) + 1 frames. Contacts are taken from the nearest source frame.
Result<Motion> resample(const Motion& m, float newFps);

// Normalises every rotation and fixes quaternion sign continuity along time, in place.
void sanitize(Motion& m);

}  // namespace mar
