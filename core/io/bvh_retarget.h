// Retargeting BVH clips from foreign skeletons (CMU, Bandai Namco, Mixamo, generic rigs) onto the
// SMPL skeleton (DESIGN §4.7), so real captures can be viewed, compared and edited.
//
// Pipeline, in this order:
// 1. Mapping, by structure plus name keywords (case-insensitive; "mixamorig:" prefixes dropped;
//    left/right as words, l/r/L/R prefixes or suffixes, .L/_r, glued "lhand"). The pelvis is the
//    first joint with two leg branches (thigh/upleg/knee/shin/calf/leg/foot/ankle/toe words, no arm
//    or head words) and a branch holding the arms and the head, else (Character Creator's
//    CC_Base_Hip -> CC_Base_Pelvis -> thighs, CC_Base_Hip -> CC_Base_Waist -> spine) the first joint
//    with such a spine branch and a child without leg words of its own carrying the two legs; the chest is the common ancestor
//    of all arm joints (shoulder/collar/clavicle/arm/elbow/hand/wrist words); the head is the first
//    joint named head above it. The first two joints between pelvis and chest drive spine1 and
//    spine2; the neck is the joint whose bone ends at the head. Along each limb chain the knee
//    (knee/shin/calf/lowerleg or exactly "Leg") or elbow (forearm/lowerarm/elbow) is found by name
//    (else the foot/hand by name, else the two longest consecutive bones), and the neighbours by
//    position: hip/shoulder the joint before, ankle/wrist and toe/hand the ones after, the collar
//    the one before the shoulder. Zero-length segments are collapsed; the deepest joint of such a
//    group is the one whose rotation orients the next bone. Source joints between mapped ones
//    (CMU LHipJoint, Neck, finger bases) are folded: their rotations reach SMPL through the global
//    rotation of the next mapped joint. SMPL joints without a source joint: on the spine/neck
//    chain (spine1, spine2, neck) they take even slerp shares of the rotation between their mapped
//    neighbours, so a two-joint source spine bends over three SMPL joints and the chest keeps its
//    orientation; collars, hands and toes without a source get the identity. Skeletons without
//    hips, two legs, two arms or a head fail with an error naming what is missing.
//    Caveat: a single bone direction leaves the twist about the bone open; the shortest arc is
//    used, so limbs whose rest pose differs from SMPL's by a rotation not perpendicular to the
//    bone come back with a few degrees of twist (directions are exact).
// 2. Units: stature from bone lengths (leg + spine + neck chains, pose-independent) picks the unit
//    (m, cm, mm, inches or CMU's 1/0.45 inch) that gives the most plausible adult (~1.7 m).
// 3. Rest-pose correction. A reference pose is the file's rest pose (zero rotations) when that is
//    a standing figure (legs down, spine up), else frame 0 (Bandai-style rigs whose zero pose is
//    folded up); a warning says so. For every mapped SMPL joint j with source joint s, the
//    reference global rotation G_ref(j) is the parent's G_ref followed by the shortest-arc
//    rotation that turns the SMPL rest bone direction (to the next mapped joint) onto the source
//    bone direction in the reference pose; the pelvis and chest use full two-axis frames (up +
//    left-right). The trunk between and above them is not aimed bone by bone (rigs bend their
//    spine and neck joint curves differently; matching them turned that rest shape into spine
//    and head rotations): spine1/spine2 take 1/3 and 2/3 of the pelvis-to-chest rotation, the
//    neck and head the chest's, so the source trunk in its reference pose is our rest trunk.
//    The per-bone correction is C_j = Q_ref(s)^-1 * G_ref(j) (for a rest-pose
//    reference Q_ref = identity, so C_j rotates the SMPL rest direction onto the source rest
//    direction). Each frame: G(j) = W * Q(s) * C_j with Q the source global rotation by FK, then
//    SMPL locals = G(parent)^-1 * G(j).
// 4. World: up axis from the mean head-over-ankles vector over the clip (Z-up files are turned
//    with Rx(-90 deg), other axes by the matching proper rotation; never an axis swap), then a yaw
//    about +Y so that the figure faces +Z at frame 0 (forward = lateral x up, lateral = left minus
//    right hips plus shoulders). The SMPL skeleton is the default one scaled uniformly so its leg
//    length equals the source's; Pose.root puts the SMPL hip midpoint on the source's.
// 5. Floor and placement: the root is shifted horizontally so the pelvis starts above the origin,
//    and vertically so the lowest sole point is at y = 0 on the frame at the 5th percentile of
//    those heights over the clip (robust to a prepended reference pose at another height and to
//    brief toe dips). With groundFromSoles the soles are the body's own: the mannequin's foot
//    vertices near the floor at rest (heels, balls, toe tips), skinned each frame, so a kneel on a plantar-flexed foot or
//    a rig whose ankle sits higher or lower than SMPL's still lands on the floor. (The older
//    estimate, SMPL ankle/ball joints above their rest heights, missed the toe tips: 2-6 cm off on
//    the shared captures.) The report says how far that estimate would have been off. Finally the clip is
//    resampled by time to targetFps.
//
// Position channels are used from the file's root down to the pelvis only; on other joints they
// are ignored (bone lengths are fixed) with a warning.
#pragma once
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/io/bvh.h"
#include "core/motion/motion.h"
#include "core/util/result.h"

namespace mar {

struct RetargetOptions {
    float unitScale = 0.0f;       // file units per metre (100 = cm); 0 = detect from the stature
    float targetFps = kDefaultFps;  // resampled by time; 0 keeps the file's rate
    bool scaleSkeleton = true;    // scale the SMPL skeleton to the source's leg length (else default size)
    bool faceForward = true;      // yaw the clip so the figure faces +Z at frame 0
    bool centerRoot = true;       // pelvis starts at x = z = 0
    bool groundFeet = true;       // lowest sole at y = 0 on the 5th-percentile frame
    // Soles = the mannequin's sole vertices (heels, balls, toe tips); false: the SMPL ankle/ball joints
    // above their rest heights. Off by default until the CMU library is re-validated with it (its
    // dance and golf clips on pointed toes rise 6-7 cm); `marionette import` turns it on.
    bool groundFromSoles = false;
    int referenceFrame = -1;      // calibration pose: -1 = rest pose if standing, else frame 0; >= 0 = that frame
    Status validate() const;
};

struct RetargetReport {
    std::string skeletonKind;             // "cmu", "bandai", "mixamo", "cc" (Character Creator), "unreal", "rigify", "smpl" or "generic"
    std::map<int, std::string> mapping;   // SMPL joint index -> source joint name (mapped joints only)
    float unitScale = 1.0f;               // file units per metre used
    std::string upAxis;                   // source up axis: "Y", "Z", "-Z", "X", "-X" or "-Y"
    std::string forwardAxis;              // source axis the figure faced at frame 0 (nearest of +-X, +-Z, ...)
    float facingYawDeg = 0.0f;            // yaw applied about +Y after the up-axis rotation, degrees
    float statureM = 0.0f;                // stature of the source estimated from bone lengths, metres
    float skeletonScale = 1.0f;           // scale applied to the default SMPL skeleton
    std::string referencePose;            // "rest" or "frame N"
    std::string groundedFrom;             // "foot soles", "ankle joints" (no sole vertices), or "" (not grounded)
    float groundShiftM = 0.0f;            // vertical shift applied to put the soles on the floor, metres
    // How far the ankle-joint estimate (SMPL ankle/foot rest heights) would have left the soles off
    // the floor (+ = above, - = under): what grounding from the soles corrected.
    float groundCorrectionM = 0.0f;
    std::vector<std::string> warnings;    // things the user may want to know (ignored channels, guesses)
};
// One line for the import report: where the feet were grounded from and what that corrected.
std::string groundingSummary(const RetargetReport& r);

// Step 1 alone, for other rigs (a glTF character's skin): which source joint drives each SMPL joint
// (-1 = none), the skeleton kind as in the report, and the mapping's warnings. Offsets are rest
// offsets with zero rotations (world deltas), any unit. Errors as retargetBvh's "not humanoid".
struct HumanoidMapping {
    std::array<int, kNumJoints> src{};
    std::string kind;
    std::vector<std::string> warnings;
};
Result<HumanoidMapping> mapHumanoidSkeleton(const BvhSkeletonData& sk);

// Retargets any humanoid BVH clip onto the SMPL skeleton. Errors (one line): not humanoid
// (naming the missing part), no frames, invalid options.
Result<Motion> retargetBvh(const BvhClip& clip, const RetargetOptions& opt = {}, RetargetReport* report = nullptr);

// Reads a BVH file; a clip on Marionette's own SMPL skeleton goes through bvhToMotion (exact),
// anything else through retargetBvh. `report` (optional) says which path was taken
// (skeletonKind "smpl" for the direct one).
Result<Motion> importBvhFile(const std::filesystem::path& path, RetargetReport* report = nullptr,
                             const RetargetOptions& opt = {});

}  // namespace mar
