#include "core/math/rotation.h"

#include <cmath>

namespace mar {

quat axisAngle(const vec3& axis, float angle) {
    float len = glm::length(axis);
    if (!(len > 1e-12f) || !std::isfinite(angle)) return quat(1, 0, 0, 0);
    return glm::angleAxis(angle, axis / len);
}

quat fromRotationVector(const vec3& rv) {
    float angle = glm::length(rv);
    if (!(angle > 1e-12f)) return quat(1, 0, 0, 0);
    return glm::angleAxis(angle, rv / angle);
}

vec3 toRotationVector(const quat& qIn) {
    quat q = normalizeSafe(qIn);
    if (q.w < 0) q = -q;
    float s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
    if (s < 1e-9f) return vec3(2.0f * q.x, 2.0f * q.y, 2.0f * q.z);
    float angle = 2.0f * std::atan2(s, q.w);
    return vec3(q.x, q.y, q.z) * (angle / s);
}

void makeSignContinuous(std::vector<quat>& seq) {
    for (size_t i = 1; i < seq.size(); ++i) seq[i] = alignSign(seq[i], seq[i - 1]);
}

Rot6D toRot6D(const quat& q) {
    mat3 m = glm::mat3_cast(normalizeSafe(q));  // column-major: m[col][row]
    return {m[0][0], m[1][0], m[2][0], m[0][1], m[1][1], m[2][1]};
}

quat fromRot6D(const Rot6D& r) {
    vec3 a(r[0], r[1], r[2]), b(r[3], r[4], r[5]);
    if (!isFinite(a) || !isFinite(b)) return quat(1, 0, 0, 0);
    float la = glm::length(a);
    if (la < 1e-9f) return quat(1, 0, 0, 0);
    vec3 r0 = a / la;
    vec3 b2 = b - glm::dot(r0, b) * r0;
    float lb = glm::length(b2);
    if (lb < 1e-9f) return quat(1, 0, 0, 0);
    vec3 r1 = b2 / lb;
    vec3 r2 = glm::cross(r0, r1);
    mat3 m;
    for (int c = 0; c < 3; ++c) {
        m[c][0] = r0[c];
        m[c][1] = r1[c];
        m[c][2] = r2[c];
    }
    return normalizeSafe(glm::quat_cast(m));
}

float headingOf(const quat& q) {
    vec3 f = normalizeSafe(q) * vec3(0, 0, 1);
    if (f.x * f.x + f.z * f.z < 1e-10f) {  // looking straight up/down: use the up vector's tilt
        vec3 u = normalizeSafe(q) * vec3(0, 1, 0);
        return std::atan2(-u.x * f.y, -u.z * f.y);
    }
    return std::atan2(f.x, f.z);
}

quat yawRotation(float yaw) { return glm::angleAxis(yaw, vec3(0, 1, 0)); }

quat removeYaw(const quat& q) {
    // Defined through headingOf so that headingOf(removeYaw(q)) == 0 exactly: the forward axis
    // is rotated back onto the YZ plane (a world-space yaw applied on the left).
    quat qq = normalizeSafe(q);
    return normalizeSafe(yawRotation(-headingOf(qq)) * qq);
}

}  // namespace mar
