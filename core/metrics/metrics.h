// Motion metrics: the figures a viewer notices and the papers report, computed in one pass over
// a motion — transition distance at blend boundaries (DESIGN §4.3, before and after the blend),
// foot slide and ground penetration, peak joint acceleration and jerk (whole motion and around
// each boundary), joint-limit violations (DESIGN §5 ranges via anat::limitViolation), per-part
// activity (DESIGN §4.2 parts) and the root's path. Used by `marionette metrics`, the timeline
// composer's reports and tests.
//
// Conventions: metres, seconds, degrees; Y up; heading 0 = facing +Z, positive = turned to the
// character's left (towards +X). Frame f of a boundary is the FIRST frame of the next action, so
// the boundary lies between frames f-1 and f.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/motion/motion.h"
#include "core/rig/foot_contact.h"
#include "core/rig/joint_rate.h"

namespace mar::metrics {

// TEACH's published transition distances (DESIGN §4.3), printed next to ours.
constexpr float kTeachTransitionDistance = 0.107f;        // TEACH with alignment, m
constexpr float kTeachIndependentDistance = 0.151f;       // independent generation + alignment, m

struct MetricsOptions {
    // First frame of each next action (blend / transition boundaries); each in [1, frames-1].
    // Reported sorted, duplicates dropped.
    std::vector<int> boundaries;
    int window = 8;                      // frames either side of a boundary for local peaks, [0, 1000]
    // The same motion before the transition blend (same frame count), for the "before" distance.
    const Motion* unblended = nullptr;
    int maxLimitMessages = 5;            // how many violation messages to keep, >= 0
    // Used only when the motion carries no contact flags. The speed limit is looser than the
    // generators' (0.30 m/s) so that a foot sliding faster than 1 cm/frame still counts as
    // planted and shows up as slide instead of silently becoming "not in contact".
    rig::ContactOptions contact{0.035f, 0.75f, 3};
    // Flag bound of the largest one-frame joint change; a strike's own is higher
    // (rig::jointStepFlagDeg of the catalog's joint_rate_deg).
    float jointStepBoundDeg = rig::kMaxJointStepDeg;
};

// The largest value of a per-joint quantity and where it occurs.
struct Peak {
    float value = 0.0f;
    int joint = -1;                      // SMPL index, -1 when nothing was measured
    int frame = -1;
};

struct BoundaryMetrics {
    int frame = 0;
    // Mean joint-position distance between frames frame-1 and frame (m): in the motion given
    // (after the blend) and, when known, in the unblended motion. Callers that know the
    // "before" figure otherwise (compose::AppendReport) may fill it themselves.
    float transitionDistanceAfter = 0.0f;
    std::optional<float> transitionDistanceBefore;
    Peak accel, jerk;                    // within [frame - window, frame + window]
};

struct FootMetrics {
    bool detected = false;               // true: contacts detected from the motion; false: its own flags
    std::array<float, 2> contactRatio{}; // share of frames in contact, [0] left, [1] right
    float slidePerFrame = 0.0f;          // mean horizontal sole slide while in contact, m/frame
    float slidePerSecond = 0.0f;         // the same, m/s
    float maxPenetration = 0.0f;         // deepest sole point below y = 0, m (>= 0)
    int framesBelowFloor = 0;            // frames with a sole point below -1 cm
};

struct LimitMetrics {
    int violations = 0;                  // (frame, joint) pairs outside range by more than 5 deg
    int frames = 0;                      // frames with at least one violation
    std::vector<std::string> messages;   // the first few, "frame 12: left_knee flexion -20 deg outside [0, 135]"
};

struct RootMetrics {
    float pathLength = 0.0f;             // horizontal path of the pelvis, m
    float meanSpeed = 0.0f;              // horizontal, path / duration, m/s
    float maxSpeed = 0.0f;               // horizontal, central differences, m/s
    // Median horizontal speed over one-second windows where it exceeds 0.1 m/s (m/s; 0 when
    // never moving or shorter than a second): the walking speed without start and stop.
    float cruiseSpeed = 0.0f;
    float netDisplacement = 0.0f;        // horizontal distance start -> end, m
    vec3 displacement{0.0f};             // end - start, m
    float headingStart = 0.0f;           // degrees in (-180, 180]
    float headingEnd = 0.0f;
    float headingChange = 0.0f;          // unwrapped sum of per-frame changes, degrees (+ = left)
    float heightMin = 0.0f, heightMax = 0.0f;  // pelvis height, m
};

struct MotionMetrics {
    int frames = 0;
    float fps = 0.0f;
    float duration = 0.0f;               // (frames - 1) / fps, s
    RootMetrics root;
    FootMetrics feet;
    Peak peakAccel;                      // joint acceleration over the whole motion, m/s^2
    Peak peakJerk;                       // joint jerk over the whole motion, m/s^3
    // Largest one-frame change of a local joint rotation, degrees per frame at 30 fps (a pop);
    // flagged above MetricsOptions::jointStepBoundDeg (real walking stays within ~20 degrees per frame).
    Peak maxJointStep;
    bool jointStepFlagged = false;
    float jointStepBoundDeg = rig::kMaxJointStepDeg;  // the bound it was flagged against
    LimitMetrics limits;
    std::array<float, kNumParts> partAngularSpeed{};  // mean local angular speed per part, deg/s
    float rootLinearSpeed = 0.0f;        // mean 3D pelvis speed, m/s
    int window = 0;
    std::vector<BoundaryMetrics> boundaries;
};

// Finite differences of joint world positions: acceleration at frame f uses f-1, f, f+1;
// jerk at frame f uses f-2 .. f+1 (centred between f-1 and f, like a boundary), scaled by fps.
// Errors: the motion or the unblended motion fails validate(), lengths differ, a boundary is
// out of range, or window / maxLimitMessages are out of range. A single frame is valid (all
// rates zero).
Result<MotionMetrics> computeMetrics(const Motion& m, const MetricsOptions& opt = {});

// Mean joint-position distance between frames b-1 and b (m); 0 when b is not in [1, frames-1].
float transitionDistanceAt(const Motion& m, int b);

// One JSON object. Keys: frames, fps, duration_s;
// root {path_length_m, mean_speed_mps, max_speed_mps, cruise_speed_mps, net_displacement_m, displacement_m [x,y,z],
//       heading_start_deg, heading_end_deg, heading_change_deg, pelvis_height_min_m, pelvis_height_max_m};
// feet {contacts ("motion"|"detected"), contact_ratio {left, right}, slide_m_per_frame, slide_m_per_s,
//       max_penetration_m, frames_below_1cm};
// dynamics {peak_accel_mps2, peak_jerk_mps3, max_joint_step_deg} each {value, joint, frame},
//       joint_step_bound_deg, joint_step_flagged;
// limits {violations, frames, messages []};
// activity {parts_deg_per_s {root, spine, head, left_arm, right_arm, left_leg, right_leg}, root_linear_speed_mps};
// transitions {window, reference {teach_m, independent_aligned_m}, mean_distance_after_m,
//       mean_distance_before_m (null when unknown), boundaries [{frame, distance_after_m,
//       distance_before_m (or null), peak_accel_mps2, peak_jerk_mps3}]}.
std::string metricsToJson(const MotionMetrics& m);
// Human-readable aligned table, with TEACH's reference distances next to ours.
std::string metricsToText(const MotionMetrics& m);

}  // namespace mar::metrics
