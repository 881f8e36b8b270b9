// Naturalness figures: what distinguishes captured human motion from keyframed motion, measured
// the same way on real clips and on ours (`marionette bench --naturalness`). Gait figures (speed
// variation within a stride, cadence, step length, pelvis bob and yaw, shoulder-line yaw, arm
// swing, knee flexion, foot clearance), the motion of body parts the action does not drive, joint
// angular speed, the largest one-frame knee change, foot slide and penetration.
//
// Conventions as in metrics.h: metres, seconds, degrees, Y up, 30 fps SMPL motion. A figure that
// does not apply (no steps, no free parts) is NaN.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/motion/kinematics.h"
#include "core/motion/motion.h"

namespace mar::metrics {

enum class Figure : int {
    Speed = 0,        // horizontal root path / duration, m/s
    SpeedVariation,   // +-% of the root speed around its stride average (half the 5-95% range)
    Cadence,          // steps/min (swing peaks of either ankle)
    StepLength,       // m: speed / step rate
    PelvisBob,        // pelvis vertical range (5-95%, 1 s trend removed), cm
    PelvisYaw,        // pelvis heading around the travel heading, 5-95% range, deg
    ShoulderYaw,      // shoulder line heading around the travel heading, 5-95% range, deg
    ArmSwing,         // wrist fore-aft range in the travel frame relative to the pelvis (larger side), m
    KneePeak,         // knee flexion, 99th percentile of both knees, deg
    FootClearance,    // median ankle height of the swing peaks above the stance level, m
    FreeMotion,       // largest 5-95% path extent of a free part's end joint relative to the pelvis, cm
    AngularSpeedP99,  // 99th percentile of local joint angular speed (all joints and frames), deg/s
    KneeStepMax,      // largest one-frame change of knee flexion, deg
    FootSlide,        // mean horizontal sole slide in (detected) contact, cm/frame
    Penetration,      // deepest sole point below the floor, cm
    // Gestures (the bench prints them for wave, bow, raise_arm): the parts around the working arm.
    FreeWrist,        // largest 5-95% path extent of a free arm's wrist relative to the pelvis, cm
    HeadTravel,       // 5-95% path extent of the head relative to the pelvis, cm
    PelvisSway,       // 5-95% horizontal extent of the pelvis in the world (weight shift, sway), cm
    Count
};
constexpr int kNumFigures = static_cast<int>(Figure::Count);

const char* figureName(Figure f);   // "speed", "speed_var", ... (stable, for tables and JSON)
const char* figureUnit(Figure f);   // "m/s", "%", ...
// Figures a viewer judges only "the less the better" (one-frame knee change, slide, penetration):
// ours is fine at or below the real maximum (or the absolute bound), not only inside the range.
bool figureIsUpperBound(Figure f);

using Figures = std::array<float, kNumFigures>;

// `freeParts`: parts the action does not drive (bit i = Part(i)); 0 = FreeMotion is NaN, and
// FreeWrist is NaN without a free arm.
// Foot contacts are always detected from the motion (ignoring its flags), so real clips and ours
// are judged alike. An empty or one-frame motion gives all NaN.
// `steadyGait` (walks, runs, jogs): SpeedVariation only where the stride-average speed is within
// 15% of its median, so a start from standing or a stop is not counted as variation within a stride.
Figures measureNaturalness(const Motion& m, PartSet freeParts = 0, bool steadyGait = false);

// Building blocks shared with the reference figures of `bench --mocap`.
// Percentile q in [0, 1] by linear interpolation; NaN for an empty vector.
float percentile(std::vector<float> v, float q);
// Centred moving average over `w` frames (odd), clamped at the ends.
std::vector<float> movingAverage(const std::vector<float>& v, int w);
// Frames of swing peaks of an ankle height curve: local maxima at least `minRise` above the
// stance level (lowest height within `window` frames either side, so drifting floors do not hide
// steps), separated by a return below half that rise.
std::vector<int> swingPeaks(const std::vector<float>& h, float minRise, int window);
// Sorted swing-peak frames of both ankles (4 cm rise, 0.75 s window, lightly smoothed); peaks
// within 0.15 s of each other (both feet leaving together: a jump) count once.
std::vector<int> stepFrames(const Motion& m, const std::vector<JointPositions>& P);

// The real range of a figure over reference clips, and whether ours lies inside.
struct FigureRange {
    float lo = NAN, hi = NAN;   // min and max over the clips measured (NaN when none)
    int clips = 0;
};
// `margin`: the range is widened on both sides by margin * |centre| (stated in the table).
// Upper-bound figures are in when ours <= max(hi widened, absoluteBound(f)). NaN ours: false.
bool figureInRange(Figure f, float ours, const FigureRange& r, float margin);
// The absolute bound of an upper-bound figure (knee change 20 deg/frame, slide 0.5 cm/frame,
// penetration 1 cm); NaN for range figures.
float absoluteBound(Figure f);

}  // namespace mar::metrics
