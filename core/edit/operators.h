// Motion-editing operators (DESIGN §4.6, TMED / MotionFix): apply an EditProgram (what the edit
// grammar understood from a text such as "faster, and higher") to a clip. The result follows the
// text and stays close to the source: every operator changes only what it names, and frames /
// parts it does not touch come back bit for bit.
//
// Conventions shared by all operators
// - Direction comes from the operator's `detail`, size from its magnitude: a factor below 1 with
//   "faster" (or above 1 with "slower", "less", "lower", ...) is read as its reciprocal, so both
//   "slower ×0.7" and "slower ×1.4" slow down. relative amount r = factor-1 (or 1/factor-1):
//   "a bit" 0.2, default 0.4, "much" 0.8, "twice" 1. Operators that need an absolute size derive
//   it from r (documented per operator) unless meters/degrees are given.
// - Windows: TimeWindow from/to are fractions of the clip; Occurrence = the n-th detected
//   repetition (cycles.h), During "jump"/"flight" = the flight phases, "turn"/"turning" = where
//   the heading changes. Spatial operators fade in and out over up to 8 frames INSIDE the window,
//   so frames outside it are unchanged bit for bit.
// - parts = 0 means "whatever the clip does": ctx.sourceParts when known, else the parts that
//   move (rotation > 8° from the first frame, or the root travelling > 5 cm).
//
// Operators (EditOp, see core/plan/edit_program.h for the detail strings)
// - Speed: time warp, slerp resampling. Whole clip: duration / factor (within one frame). In a
//   window only that segment is resampled; frames before it are kept, frames after it shifted.
// - Amplitude: rotations of the parts' joints scaled around the window's first pose
//   (slerp/extrapolation from it by the factor), so the clip still starts where it did; a joint
//   held far from that pose through the middle of the window (a wave's raised arm) scales its
//   movement around its running mean (±0.4 s) instead. The pelvis scales its tilt (never its
//   heading) and the root its height. Clamped to the joint ranges.
// - Height: end effectors moved up/down by meters (default 0.25·r m): arms = wrists via arm IK
//   (elbow direction and hand orientation kept), weighted by how far the wrist is raised in that
//   frame (the peak gets the full offset, the hanging arm none); legs = ankles during swing via
//   leg IK ("lift the knee higher"); root = the pelvis during flight phases ("jump higher").
// - Mirror: whole-body mirror about the vertical plane through the first frame's pelvis along its
//   heading: left/right joints swapped, local rotations reflected (x,y,z,w) -> (x,-y,-z,w), root
//   lateral offset negated, heading change mirrored, contacts swapped. Its own inverse.
// - SideSwap: only the named parts (parts 0: the source's arms or legs, by ctx or by activity)
//   and their mirror images take each other's mirrored motion ("with the other hand": the left
//   arm waves, the right arm takes the left arm's quiet motion). A leg swap also mirrors root,
//   spine and head (weight shift) and the arms the source action drives.
// - Direction "reverse": with ctx.sourceAction the action is regenerated through
//   the edit context's motion model with the direction flipped (forward<->backward, left<->right, clockwise<->
//   counterclockwise; none = forward) from the same first pose and duration, replacing the parts
//   the action drives. Without it (or when that fails) the clip is played backwards in time with
//   the root path re-anchored at the first frame's position: a time-reversed walk is a backward
//   walk. "turn_other_way": the body mirror (as Mirror) of everything the source action drives.
// - TurnScale: heading change relative to the first frame multiplied by the factor (or set to
//   `degrees`, keeping the turn's sign); root path increments rotated along; feet re-locked.
// - Repetitions: cycles.h finds the repetitions (flight phases for jumps, gait cycles for
//   locomotion, oscillation peaks otherwise). "add" inserts copies of the cleanest cycle,
//   "remove"/"set" deletes cycles; the rest is re-anchored (heading, position) and the seam
//   faded with slerp over up to 8 frames.
// - Timing: start_earlier / start_later shift the action by 0.5·(r/0.4) s (idle lead removed or
//   first pose held; the clip keeps its length where idle frames allow); hold / pause freeze at
//   the window start (whole clip: its middle) for 1·(r/0.4) s with 0.2 s eases; stop_at_end eases
//   to a stop at the first double-support frame from 2/3 of the clip and holds it; truncate cuts
//   where `action` begins (stand_up: the final rise of the pelvis; sit/crouch/kneel/lie: the first
//   descent; jump: the first take-off; locomotion: travel; other: its parts' first motion), or at
//   the window start, or keeps the first half with no clue, easing out over 0.2 s.
// - Posture over the window (degrees, default 15·(r/0.4)°): lean_forward / lean_back / bend
//   (spine flexion; bend on a clip that already bends scales the flexion), straighten (spine
//   flexion removed), back_straight (removed from the spine, 70 % of it moved to a hip hinge:
//   pelvis tilted, thighs kept, feet unmoved), arms_shoulder_height (wrists to shoulder height, arm
//   near straight, by IK), look_down / look_up (neck+head), knees_bent (pelvis lowered
//   0.08·(r/0.4) m, feet kept by leg IK).
// - AddAction: `action` synthesised from the window's first pose for the window's duration,
//   composed with the SINC rules (compose::stitchAll): the source keeps what the action does not
//   take; in a shorter window the parts blend back to the source over the window's last 0.3 s.
// - Suppress: parts hold the window's first pose; legs imply the root. An action: its catalog
//   parts hold the pose where it begins (found as for truncate) to the end of the clip. An action with flight phases ("don't jump") or a vertical excursion loses it: each jump
//   is replaced by the surrounding stance and the travel it made is taken out of what follows.
// - Style: mapped onto the others, scaled by r/0.4: energetic/excited/happy (speed 1.2,
//   amplitude 1.25, sharper), tired/sad/exhausted/lazy (speed 0.8, amplitude 0.8, spine +8°, head
//   down 10°), old (0.75, 0.75, spine +12°), angry/aggressive (1.15, 1.2, sharper, lean 5°),
//   relaxed/calm (0.9, 0.9, smoother), proud/confident (straighten, look up 5°), smoother (rotations
//   low-passed, Gaussian sigma 1.5 frames), sharper (the opposite: high frequencies boosted).
// - Stride: travel along the path scaled (factor, or +meters) and every ankle position moved
//   along the travel direction by the same scaling, solved with leg IK (planted feet stay planted
//   at their new spots); the achievable factor is clamped to [0.5, 1.4].
//
// Edit strength s in [0, 2]: 0 returns the source exactly. Timing operators run first at the
// strength-scaled size (speed factor^s, counts round(n·s), durations ·s, warps blended); the
// spatial operators' result is then slerped with that timing reference per frame and joint by s
// (s > 1 extrapolates, clamped to joint ranges).
// Post-process (only frames and parts an operator touched): foot locking (rig::lockFeet limited
// to frames whose legs or root changed), ground clamp on those frames, sign continuity.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/model/motion_model.h"
#include "core/motion/motion.h"
#include "core/plan/edit_program.h"
#include "core/util/result.h"

namespace mar::edit {

struct EditContext {
    std::optional<ActionSpec> sourceAction;  // what the clip was generated from, when known
    PartSet sourceParts = 0;                 // parts that action drives (0 = unknown)
    uint32_t seed = 1;                       // for operators that synthesise (AddAction, Direction)
    const model::MotionModel* model = nullptr;  // who synthesises for them; none: models::defaultModel()
};

// What a clip generated from `plan` tells the operators: its action when the plan is exactly one
// action (so they may regenerate it), and the parts its actions drive (`knownParts` when the
// caller has them from the model, else the catalog's).
EditContext contextFromPlan(const ActionPlan& plan, PartSet knownParts = 0);

struct EditResult {
    Motion motion;
    std::vector<std::string> applied;        // one line per operator that changed the clip
    std::vector<std::string> skipped;        // operators that could not apply, with the reason
};

constexpr float kMaxEditStrength = 2.0f;

// Errors: empty or invalid source motion, strength not finite or outside [0, 2]. A program with
// no operator (not understood) returns the source unchanged with a `skipped` line saying so.
Result<EditResult> applyEdit(const Motion& source, const EditProgram& program, float strength = 1.0f,
                             const EditContext& ctx = {});

// Building blocks, exposed for tests and tools.
// Whole-body mirror (as the Mirror operator): its own inverse up to float rounding.
Motion mirrorMotion(const Motion& m);
// Pose-level reflection about the world YZ plane (no re-anchoring).
Pose mirrorPose(const Pose& p);

}  // namespace mar::edit
