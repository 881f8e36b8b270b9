// Rotation helpers on GLM. Quaternions are unit glm::quat (constructor order w,x,y,z;
// always read .x .y .z .w by name when serialising, never rely on memory order).
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace mar {

using glm::mat3;
using glm::mat4;
using glm::quat;
using glm::vec2;
using glm::vec3;
using glm::vec4;

constexpr float kPi = 3.14159265358979323846f;
inline float deg2rad(float d) { return d * kPi / 180.0f; }
inline float rad2deg(float r) { return r * 180.0f / kPi; }

// Rotation of `angle` radians about `axis` (need not be unit; zero axis gives identity).
quat axisAngle(const vec3& axis, float angle);
// Rotation vector (axis * angle, radians) as used by SMPL/AMASS, both ways.
quat fromRotationVector(const vec3& rv);
vec3 toRotationVector(const quat& q);

// The small primitives below sit in every per-frame and per-joint loop, so they are inline.
// No -ffast-math and no FMA on the target: inlined, they compute the same bits as out of line.

// True when every component is finite.
inline bool isFinite(const quat& q) {
    return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}
inline bool isFinite(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
// Normalises q; a zero, NaN or infinite quaternion becomes identity.
inline quat normalizeSafe(const quat& q) {
    if (!isFinite(q)) return quat(1, 0, 0, 0);
    float n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (!(n > 1e-12f) || !std::isfinite(n)) return quat(1, 0, 0, 0);
    return quat(q.w / n, q.x / n, q.y / n, q.z / n);
}

// Returns q or -q, whichever is closer to `ref` (same rotation, continuous sign).
inline quat alignSign(const quat& q, const quat& ref) { return glm::dot(q, ref) < 0.0f ? -q : q; }
// Shortest-path slerp that first aligns b's sign to a; t in [0,1].
inline quat slerpShortest(const quat& a, const quat& b, float t) {
    quat bb = alignSign(b, a);
    float d = glm::dot(a, bb);
    if (d > 0.9995f) return normalizeSafe(a * (1.0f - t) + bb * t);  // nlerp where slerp is unstable
    float th = std::acos(glm::clamp(d, -1.0f, 1.0f));
    float s = std::sin(th);
    return normalizeSafe(a * (std::sin((1.0f - t) * th) / s) + bb * (std::sin(t * th) / s));
}
// Flips signs along a sequence so that consecutive quaternions have a non-negative dot.
void makeSignContinuous(std::vector<quat>& seq);

// 6D rotation representation: the first two ROWS of the rotation matrix (research convention).
using Rot6D = std::array<float, 6>;
Rot6D toRot6D(const quat& q);
// Gram–Schmidt back to a rotation; degenerate input (zero/parallel rows) gives identity.
quat fromRot6D(const Rot6D& r);

// Heading: yaw angle (radians, about +Y) of the rotated +Z axis projected on the ground.
// Positive yaw turns +Z towards +X, i.e. to the character's left (right-handed, Y up).
float headingOf(const quat& q);
quat yawRotation(float yaw);
// Removes the heading: yawRotation(-headingOf(q)) * q, so the result faces +Z; keeps tilt.
quat removeYaw(const quat& q);

}  // namespace mar
