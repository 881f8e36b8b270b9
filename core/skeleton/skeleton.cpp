#include "core/skeleton/skeleton.h"

#include <bit>
#include <cctype>

namespace mar {
namespace {

constexpr const char* kNames[kNumJoints] = {
    "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2",
    "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar",
    "right_collar", "head", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
    "left_wrist", "right_wrist", "left_hand", "right_hand"};
constexpr const int* kParents = kJointParents;
constexpr const char* kPartNames[kNumParts] = {"root", "spine", "head", "left_arm",
                                               "right_arm", "left_leg", "right_leg"};

std::string normalisePartName(std::string_view s) {
    std::string out;
    for (char c : s) out += (c == ' ' || c == '-') ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

}  // namespace

const char* jointName(int j) { return (j >= 0 && j < kNumJoints) ? kNames[j] : "?"; }
int jointParent(int j) { return (j >= 0 && j < kNumJoints) ? kParents[j] : -1; }

std::optional<int> jointFromName(std::string_view name) {
    for (int j = 0; j < kNumJoints; ++j)
        if (name == kNames[j]) return j;
    return std::nullopt;
}

int mirrorJoint(int j) {
    static const int table[kNumJoints] = {Pelvis, RightHip, LeftHip, Spine1, RightKnee, LeftKnee, Spine2, RightAnkle,
                                          LeftAnkle, Spine3, RightFoot, LeftFoot, Neck, RightCollar, LeftCollar, Head,
                                          RightShoulder, LeftShoulder, RightElbow, LeftElbow, RightWrist, LeftWrist,
                                          RightHand, LeftHand};
    return (j >= 0 && j < kNumJoints) ? table[j] : j;
}

const char* partName(Part p) {
    int i = static_cast<int>(p);
    return (i >= 0 && i < kNumParts) ? kPartNames[i] : "?";
}

std::optional<Part> partFromName(std::string_view name) {
    std::string n = normalisePartName(name);
    for (int i = 0; i < kNumParts; ++i)
        if (n == kPartNames[i]) return static_cast<Part>(i);
    return std::nullopt;
}

const std::vector<int>& partJoints(Part p) {
    static const std::vector<int> table[kNumParts] = {
        {Pelvis},
        {Spine1, Spine2, Spine3},
        {Neck, Head},
        {LeftCollar, LeftShoulder, LeftElbow, LeftWrist, LeftHand},
        {RightCollar, RightShoulder, RightElbow, RightWrist, RightHand},
        {LeftHip, LeftKnee, LeftAnkle, LeftFoot},
        {RightHip, RightKnee, RightAnkle, RightFoot}};
    return table[static_cast<int>(p)];
}

Part mirrorPart(Part p) {
    switch (p) {
        case Part::LeftArm: return Part::RightArm;
        case Part::RightArm: return Part::LeftArm;
        case Part::LeftLeg: return Part::RightLeg;
        case Part::RightLeg: return Part::LeftLeg;
        default: return p;
    }
}

int partCount(PartSet s) { return std::popcount(s & kAllParts); }

std::string partSetToString(PartSet s) {
    std::string out;
    for (int i = 0; i < kNumParts; ++i)
        if (s & (1u << i)) {
            if (!out.empty()) out += '+';
            out += kPartNames[i];
        }
    return out.empty() ? "none" : out;
}

std::array<vec3, kNumJoints> Skeleton::restPositions() const {
    std::array<vec3, kNumJoints> w{};
    for (int j = 0; j < kNumJoints; ++j) w[j] = (kParents[j] < 0 ? vec3(0) : w[kParents[j]]) + offsets[j];
    return w;
}

Skeleton Skeleton::fromRestPositions(const std::array<vec3, kNumJoints>& world) {
    Skeleton s;
    for (int j = 0; j < kNumJoints; ++j) s.offsets[j] = world[j] - (kParents[j] < 0 ? vec3(0) : world[kParents[j]]);
    return s;
}

const Skeleton& defaultSkeleton() {
    // World rest positions after SMPL's neutral joint layout, scaled to a 1.75 m adult and
    // lifted so the soles rest on y = 0 (the head joint sits ~0.2 m below the crown).
    static const Skeleton s = Skeleton::fromRestPositions({{
        {0.000f, 0.950f, 0.000f},    // pelvis
        {0.085f, 0.870f, -0.010f},   // left_hip
        {-0.085f, 0.870f, -0.010f},  // right_hip
        {0.000f, 1.060f, -0.020f},   // spine1
        {0.105f, 0.490f, 0.000f},    // left_knee
        {-0.105f, 0.490f, 0.000f},   // right_knee
        {0.000f, 1.190f, -0.010f},   // spine2
        {0.100f, 0.085f, -0.035f},   // left_ankle
        {-0.100f, 0.085f, -0.035f},  // right_ankle
        {0.000f, 1.245f, 0.005f},    // spine3
        {0.115f, 0.025f, 0.095f},    // left_foot
        {-0.115f, 0.025f, 0.095f},   // right_foot
        {0.000f, 1.460f, -0.020f},   // neck
        {0.075f, 1.375f, -0.005f},   // left_collar
        {-0.075f, 1.375f, -0.005f},  // right_collar
        {0.000f, 1.555f, 0.030f},    // head
        {0.175f, 1.405f, -0.020f},   // left_shoulder
        {-0.175f, 1.405f, -0.020f},  // right_shoulder
        {0.440f, 1.395f, -0.040f},   // left_elbow
        {-0.440f, 1.395f, -0.040f},  // right_elbow
        {0.690f, 1.400f, -0.035f},   // left_wrist
        {-0.690f, 1.400f, -0.035f},  // right_wrist
        {0.775f, 1.392f, -0.045f},   // left_hand
        {-0.775f, 1.392f, -0.045f},  // right_hand
    }});
    return s;
}

}  // namespace mar
