// Shared machinery of the upper-body actions (gen_upper_body.cpp): keyframe tracks with
// overshoot-free cubic interpolation, a hinge-correct arm solver, torso/head layering on top of
// the start pose, and a per-frame runner that blends in from the start and keeps every joint it
// writes inside anat::limits.
//
// Arm targets are written in CHEST-LOCAL "outward" coordinates: the chest (spine3) frame, metres,
// with x measured away from the body's midline on the arm's own side (so one set of numbers
// serves both arms), y up, z forward. An "arm vector" is such a point minus the shoulder's rest
// position in that frame. Following the chest means trunk rotation adds to the hand's motion.
#pragma once
#include <array>
#include <vector>

#include "core/rig/anatomy.h"
#include "core/synth/synth.h"

namespace mar::synth::gesture {

// Cubic through (time, value) keys. Slopes are zero at the ends and at local extrema of each
// component (Fritsch–Carlson limited elsewhere), so the curve never overshoots its keys; a segment
// with zero slope at both ends uses minimum-jerk timing. Keys must be added in time order;
// equal times make a step. Outside the keys the first/last value holds.
class VTrack {
public:
    VTrack& key(float t, const vec3& v);
    vec3 at(float t) const;
    bool empty() const { return t_.empty(); }

private:
    std::vector<float> t_;
    std::vector<vec3> v_;
};

class FTrack {
public:
    FTrack& key(float t, float v) {
        tr_.key(t, vec3(v, 0.0f, 0.0f));
        return *this;
    }
    float at(float t) const { return tr_.empty() ? 0.0f : tr_.at(t).x; }
    bool empty() const { return tr_.empty(); }

private:
    VTrack tr_;
};

// Mirrors a chest-local outward point/direction onto the body side `s` (x * sideSign).
inline vec3 outward(Side s, const vec3& v) { return {v.x * sideSign(s), v.y, v.z}; }

// Places the wrist at `target` (world) with a pure-hinge elbow bending so that the elbow points
// towards `pole` (world direction). The shoulder is solved in closed form (upper-arm direction +
// elbow plane), so the result never depends on the previous arm pose, unlike a swing/twist IK.
// `pronationDeg` turns the forearm about its axis (anat Rotation of the elbow). Unreachable
// targets leave the arm almost straight towards them. Returns the remaining wrist error (m).
float solveArm(const Skeleton& s, Pose& p, Side side, const vec3& target, const vec3& pole, float pronationDeg = 0.0f);

// Turns the forearm about its axis by `weight` of the angle that makes the palm face `normal`
// (world). The palm faces -Y in the T-pose.
void aimPalm(const Skeleton& s, Pose& p, Side side, const vec3& normal, float weight = 1.0f);

using anat::clampToLimits;
// anat::clampToLimits (default inset) with the same result, skipping the Euler decomposition
// when the rotation is too small to reach any of the joint's limits.
quat clampToLimitsQuick(int joint, const quat& q);

// A path of arm vectors: direction and length interpolate separately (so a sweep from the side
// to overhead swings round instead of folding the elbow through the shoulder); poles likewise.
class ArmPath {
public:
    ArmPath& key(float t, const vec3& armVec, const vec3& pole);
    void at(float t, vec3& armVec, vec3& pole) const;
    bool empty() const { return len_.empty(); }

private:
    VTrack dir_, pole_;
    FTrack len_;
};

// Spherical blend of two arm vectors (direction slerp, length lerp), w in [0,1]; directions
// more than ~90 degrees apart bulge out and forward (outward coordinates) on the way.
vec3 sweep(const vec3& a, const vec3& b, float w);
vec3 mixDir(const vec3& a, const vec3& b, float w);

class Kit;

// One frame being built: starts as the start pose; helpers layer the action on top.
class Body {
public:
    Body(const Kit& k, Pose& p, float t) : k_(k), p_(p), t_(t) {}
    Pose& pose() { return p_; }
    float time() const { return t_; }
    // Trunk: degrees in total over spine1..spine3 (flexion weighted towards spine1), added to
    // the start pose's spine. + flex = forward, + lat = towards the left, + rot = to the left.
    void spine(float flexDeg, float latDeg = 0.0f, float rotDeg = 0.0f);
    // Neck + head in total, added to the start pose's.
    void head(float flexDeg, float latDeg = 0.0f, float rotDeg = 0.0f);
    // Collar: elevation (shrug) and protraction (forward), degrees.
    void collar(Side s, float elevDeg, float protractDeg = 0.0f);
    // Solve an arm for an arm vector / pole in chest-local outward coordinates. Early on, the
    // request is swept in from where the start pose held that arm (Kit::startVec), over a time
    // that grows with the distance, so actions begin from wherever the hands were.
    void arm(Side s, const vec3& armVec, const vec3& pole, float pronationDeg = 0.0f);
    // World <-> chest-local outward conversions.
    vec3 chestPoint(Side s, const vec3& local) const;
    vec3 chestDir(Side s, const vec3& local) const;
    // Arm vector reaching a point given in the head frame (outward x, y up, z forward, metres from
    // the head joint) or the pelvis frame.
    vec3 armVecToHead(Side s, const vec3& headLocal) const;
    vec3 armVecToPelvis(Side s, const vec3& pelvisLocal) const;
    vec3 armVecToWorld(Side s, const vec3& world) const;
    // Palm normal in chest-local outward coordinates (e.g. {0,0,1} = palm forward).
    void palm(Side s, const vec3& chestLocalNormal, float weight = 1.0f);
    // Wrist flexion (+ palm side) and deviation, degrees (replaces the wrist rotation).
    void wrist(Side s, float flexDeg, float devDeg = 0.0f);

private:
    const Kit& k_;
    Pose& p_;
    float t_;
};

// Everything an upper-body generator needs besides its own numbers.
class Kit {
public:
    explicit Kit(GenContext& c);
    GenContext& c;
    Side side;                      // requested side, or the catalog's default
    float amp = 1.0f;               // seeded variation x amplitude parameter
    float tempo = 1.0f;             // seeded variation x speed parameter
    float T = 0.0f;                 // duration, s
    float settle = 0.0f;            // final held stillness, s
    vec3 shoulder{0.0f};            // rest shoulder, chest-local outward
    std::array<vec3, 2> restVec{};  // relaxed hanging arm (index: 0 left, 1 right)
    std::array<vec3, 2> restPole{};
    std::array<vec3, 2> startVec{}, startPole{};  // the start pose's arms, same coordinates
    std::array<float, 2> startBlend{};            // seconds to sweep away from them

    const vec3& rest(Side s) const { return restVec[s == Side::Right]; }
    const vec3& restP(Side s) const { return restPole[s == Side::Right]; }
    // Arm vector of a chest-local outward point.
    vec3 pt(const vec3& chestLocal) const { return chestLocal - shoulder; }
    // Arms the side names (both for Side::Both).
    std::vector<Side> arms() const;
    std::vector<Side> arms(Side s) const;
    std::optional<Direction> direction() const { return c.spec.params.direction; }
    std::optional<TargetHeight> height() const { return c.spec.params.height; }
    // Repetitions: the count parameter, or round(window * hz); at least `minReps`.
    int reps(float window, float hz, int minReps = 1) const;
    // End of motion (return finished) = T - settle.
    float end() const { return T - settle; }

    // Runs fn(Body&, t) for every frame, then keeps written joints in range and blends in from
    // the start pose over the first 0.3 s.
    template <class F>
    void run(Motion& m, F&& fn) const {
        m.frames.reserve(m.frames.size() + static_cast<size_t>(c.frames));
        for (int f = 0; f < c.frames; ++f) {
            Pose p = c.start;
            Body b(*this, p, c.t(f));
            fn(b, c.t(f));
            finish(p, c.t(f));
            m.frames.push_back(p);
        }
    }

    // The chest (spine3) frame of a pose, matrix and world rotation, cached against what it
    // depends on (root, pelvis and spine rotations): Body asks for it several times a frame, and
    // many actions keep the trunk still for many frames.
    struct Chest {
        bool valid = false;
        vec3 root{0.0f};
        quat rot[4];
        mat4 m{1.0f};
        quat g{1, 0, 0, 0};
    };
    const Chest& chest(const Pose& p) const;

private:
    void finish(Pose& p, float t) const;
    mutable Chest chest_;
    std::array<quat, kNumJoints> startClamped_{};  // finish()'s result for joints still at the start pose
};

}  // namespace mar::synth::gesture
