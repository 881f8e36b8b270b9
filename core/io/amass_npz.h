// AMASS-style SMPL(+H) motion .npz import and export (DESIGN §3, §4.7).
//
// Conventions. AMASS is Z up; Marionette is Y up. The conversion is the proper rotation
// R = Rx(-90°), (x,y,z) -> (x,z,-y), never an axis swap. SMPL's template (and so every local
// joint frame) is Y up, facing +Z, left = +X, exactly like ours, so only the global
// orientation and the translation change:
//   rot0_ours  = R * rot0_amass
//   root_ours  = R * (trans + J0)          (pelvis world position; SMPL rotates about J0)
// and on export trans = R^-1 * root - J0. J0 is the SMPL template's rest pelvis joint
// (template frame, metres); without a body model the neutral SMPL value kAmassDefaultJ0 is
// used for both directions, so a round trip is exact. An error in J0 only shifts the whole path.
// An upright AMASS body has rot0 ≈ Rx(+90°) and then faces -Y in Z up, which maps to our +Z;
// a body facing +Y in the file faces -Z here. The heading is kept as it is in the file.
//
// Layout written: `poses` F×156 float64 axis-angle (SMPL+H: our joints 0..21, then 30 hand
// joints as zeros; our left_hand/right_hand (22, 23) have no SMPL+H counterpart and are
// dropped), `trans` F×3 float64, `mocap_framerate` (the motion's fps), `betas` 16 zeros,
// `gender` "neutral" (numpy unicode scalar).
//
// Read: `poses` F×66 (22 joints), F×72 (SMPL, 24 joints: hands used), F×156 (SMPL+H) or F×165
// (SMPL-X), float of any width; `trans` F×3; frame rate from `mocap_framerate`,
// `mocap_frame_rate` or `fps`; `gender` as str or bytes (optional, not used); `betas` ignored
// (the motion uses defaultSkeleton()). Resampled by time to 30 fps (duration kept). Values must
// be finite; durations above one hour are refused. Errors name the file and the member.
#pragma once
#include <filesystem>

#include "core/motion/motion.h"

namespace mar {

// Rest pelvis joint of the neutral SMPL template at betas = 0 (SMPL template frame, Y up).
inline const vec3 kAmassDefaultJ0{-0.0019f, -0.2233f, 0.0282f};

Status writeAmassNpz(const Motion& m, const std::filesystem::path& path, const vec3& j0 = kAmassDefaultJ0);
Result<Motion> readAmassNpz(const std::filesystem::path& path, const vec3& j0 = kAmassDefaultJ0);

}  // namespace mar
