// Shared pieces of the editing operators (private to core/edit).
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "core/edit/cycles.h"
#include "core/edit/operators.h"
#include "core/motion/kinematics.h"

namespace mar::edit::detail {

// The clip being edited plus, per frame, the parts an operator changed (drives the strength
// blend and the post-process; untouched frames/parts are never rewritten).
struct Work {
    Motion m;
    std::vector<PartSet> touched;
    int n() const { return m.numFrames(); }
};

struct Env {
    const EditContext& ctx;
    PartSet active = 0;      // parts the clip moves (ctx.sourceParts or measured)
    float strength = 1.0f;   // for timing operators (applied at the scaled size)
};

// The edit context's model makes `spec` from `start` for `duration` seconds (AddAction, Direction).
Result<model::StepMotion> synthesizeStep(const Env& env, const ActionSpec& spec, float duration, const Pose& start);

// An operator returns what it did (for EditResult::applied) or why it could not apply.
using OpResult = Result<std::string>;
using OpFn = OpResult (*)(Work&, const EditOperator&, const Env&);

// What an operator reports: printf-style with every argument passed as a double
// ("%.2fx" for 1.5f), so callers need not cast.
template <class... A>
std::string fmt(const char* f, A... a) {
    char buf[256];
    std::snprintf(buf, sizeof buf, f, static_cast<double>(a)...);
    return buf;
}

constexpr PartSet kArms = partBit(Part::LeftArm) | partBit(Part::RightArm);
constexpr PartSet kLegs = partBit(Part::LeftLeg) | partBit(Part::RightLeg);

// ---- magnitudes ----
// Relative amount r >= 0 (factor-1 or 1/factor-1): "a bit" 0.2, default 0.4, "much" 0.8.
float relAmount(const Magnitude& m);
// r / 0.4 clamped to [0.25, 2.5]: 1 for the default amount.
float intensity(const Magnitude& m);
// Factor >= 1 when `up`, <= 1 otherwise, from the magnitude regardless of how it was written.
float directedFactor(const Magnitude& m, bool up);

// ---- windows ----
struct Range {
    int a = 0, b = 0;  // inclusive frames
    int len() const { return b - a + 1; }
};
Range windowFrames(const Motion& m, const TimeWindow& w);
// Where action `id` begins in the clip (-1: not found) and where it has settled after `onset`.
int actionOnset(const Motion& m, const std::string& id);
int actionEnd(const Motion& m, int onset);
// Fade-in/out weight inside the window (1 in the middle; no fade at the clip's ends).
std::vector<float> windowWeights(int n, const Range& r, int maxRamp = 8);

// ---- parts ----
PartSet measuredActiveParts(const Motion& m);
std::vector<int> jointsOf(PartSet parts);   // joint indices (pelvis rotation for Root)
PartSet mirrorParts(PartSet p);

// ---- rotations ----
// a * (a^-1 b)^t, t any real (t > 1 extrapolates); shortest path.
quat slerpExt(const quat& a, const quat& b, float t);
// Sign-aligned normalised mean of a rotation sequence.
quat meanRotation(const std::vector<quat>& qs);
// Keeps q within the joint's range (shoulders judged as anat::limitViolation does): returns q
// when it is already inside (2 deg margin), else the nearest rotation towards `ref` that is.
quat keepInRange(int joint, const quat& q, const quat& ref);

// ---- limbs (world targets; elbow/knee direction and hand/foot world orientation kept) ----
void placeWrist(const Skeleton& s, Pose& p, Side side, const vec3& target);
void placeAnkle(const Skeleton& s, Pose& p, Side side, const vec3& target);

// ---- frames ----
// Pose at fractional frame x (exact copy when x is integral).
Pose sampleAt(const Motion& m, double x);
// Rebuilds the clip from fractional source positions (monotone not required); integral
// positions copy the frame and its touched flags, fractional ones are marked all-touched.
void retime(Work& w, const std::vector<double>& pos);
// Marks parts touched on frame f when the pose differs from `before` on them.
void touchDiff(Work& w, int f, const Pose& before, PartSet candidates);

// ---- operators (op_*.cpp) ----
OpResult opSpeed(Work&, const EditOperator&, const Env&);
OpResult opTiming(Work&, const EditOperator&, const Env&);
OpResult opRepetitions(Work&, const EditOperator&, const Env&);
OpResult opMirror(Work&, const EditOperator&, const Env&);
OpResult opSideSwap(Work&, const EditOperator&, const Env&);
OpResult opDirection(Work&, const EditOperator&, const Env&);
OpResult opTurnScale(Work&, const EditOperator&, const Env&);
OpResult opAmplitude(Work&, const EditOperator&, const Env&);
OpResult opHeight(Work&, const EditOperator&, const Env&);
OpResult opPosture(Work&, const EditOperator&, const Env&);
OpResult opSuppress(Work&, const EditOperator&, const Env&);
OpResult opFilter(Work&, const EditOperator&, const Env&);   // Style smoother / sharper
OpResult opStride(Work&, const EditOperator&, const Env&);
OpResult opAddAction(Work&, const EditOperator&, const Env&);

}  // namespace mar::edit::detail
