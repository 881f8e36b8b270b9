// The SMPL 24-joint skeleton (DESIGN §4.1) and Marionette's seven body parts (§4.2).
// Joint order is SMPL's; parents precede children, so one forward pass does FK.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/math/rotation.h"

namespace mar {

constexpr int kNumJoints = 24;

enum class Part : int { Root = 0, Spine, Head, LeftArm, RightArm, LeftLeg, RightLeg };

enum Joint : int {
    Pelvis = 0, LeftHip, RightHip, Spine1, LeftKnee, RightKnee, Spine2, LeftAnkle, RightAnkle,
    Spine3, LeftFoot, RightFoot, Neck, LeftCollar, RightCollar, Head, LeftShoulder, RightShoulder,
    LeftElbow, RightElbow, LeftWrist, RightWrist, LeftHand, RightHand
};

// Parent of each joint (-1 for the pelvis), for tight loops that index it directly.
inline constexpr int kJointParents[kNumJoints] = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8,
                                                  9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
// Whether a joint is some joint's parent (false for the feet, the head and the hands).
inline constexpr bool kJointHasChildren[kNumJoints] = {true, true, true, true, true, true, true, true, true, true, false, false,
                                                       true, true, true, false, true, true, true, true, true, true, false, false};

const char* jointName(int j);                       // "pelvis", "left_hip", ...
int jointParent(int j);                             // -1 for the pelvis (and for invalid indices)
std::optional<int> jointFromName(std::string_view name);
// The same joint on the other side of the body (left_hip <-> right_hip); centre joints map to themselves.
int mirrorJoint(int j);

// The character's left or right (+X is the left), or both sides.
enum class Side { Left, Right, Both };

constexpr int kNumParts = 7;
using PartSet = unsigned;  // bit i = Part(i)
constexpr PartSet partBit(Part p) { return 1u << static_cast<int>(p); }
constexpr PartSet kAllParts = (1u << kNumParts) - 1;
constexpr PartSet kLegsAndRoot = partBit(Part::Root) | partBit(Part::LeftLeg) | partBit(Part::RightLeg);

const char* partName(Part p);                       // "root", "spine", "head", "left_arm", ...
std::optional<Part> partFromName(std::string_view name);  // accepts "left arm" and "left_arm"
const std::vector<int>& partJoints(Part p);         // DESIGN §4.2 table
// The part each joint belongs to (the inverse of partJoints), for per-joint loops.
inline constexpr Part kJointParts[kNumJoints] = {
    Part::Root,     Part::LeftLeg,  Part::RightLeg, Part::Spine,   Part::LeftLeg,  Part::RightLeg,
    Part::Spine,    Part::LeftLeg,  Part::RightLeg, Part::Spine,   Part::LeftLeg,  Part::RightLeg,
    Part::Head,     Part::LeftArm,  Part::RightArm, Part::Head,    Part::LeftArm,  Part::RightArm,
    Part::LeftArm,  Part::RightArm, Part::LeftArm,  Part::RightArm, Part::LeftArm, Part::RightArm};
inline Part partOfJoint(int j) { return (j >= 0 && j < kNumJoints) ? kJointParts[j] : Part::Root; }
Part mirrorPart(Part p);
int partCount(PartSet s);
std::string partSetToString(PartSet s);             // "left_arm+right_arm"

// Rest-pose geometry: each joint's offset from its parent in the rest (T-pose) frame, metres,
// Y up, facing +Z, left = +X. Local joint frames are world-aligned in the rest pose (SMPL).
struct Skeleton {
    std::array<vec3, kNumJoints> offsets{};   // offsets[0] = pelvis rest position (root height)
    // World rest positions (sum of offsets along the chain).
    std::array<vec3, kNumJoints> restPositions() const;
    static Skeleton fromRestPositions(const std::array<vec3, kNumJoints>& world);
    bool operator==(const Skeleton&) const = default;
};

// The built-in skeleton: SMPL proportions for a ~1.75 m adult, feet on y = 0.
const Skeleton& defaultSkeleton();

}  // namespace mar
