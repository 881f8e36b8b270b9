#include "render/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace mar::render {

vec3 OrbitCamera::eye() const {
    vec3 dir(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
    return target + dir * distance;
}

mat4 OrbitCamera::view() const { return glm::lookAt(eye(), target, vec3(0, 1, 0)); }

mat4 OrbitCamera::projection(float aspect) const {
    return glm::perspective(fovY, aspect > 0 ? aspect : 1.0f, nearPlane, farPlane);
}

void OrbitCamera::orbit(float dYaw, float dPitch) {
    yaw += dYaw;
    pitch = std::clamp(pitch + dPitch, deg2rad(-85.0f), deg2rad(85.0f));
}

void OrbitCamera::pan(float dx, float dy) {
    mat4 v = view();
    vec3 right(v[0][0], v[1][0], v[2][0]);
    vec3 up(v[0][1], v[1][1], v[2][1]);
    target += (-right * dx + up * dy) * distance;
}

void OrbitCamera::zoom(float factor) {
    if (std::isfinite(factor) && factor > 0) distance = std::clamp(distance * factor, 0.3f, 150.0f);
}

void OrbitCamera::frame(const vec3& lo, const vec3& hi, float aspect) {
    // Fit the box's height and its widest horizontal extent seen from any yaw, so orbiting
    // never clips the figure; the depth extent is added so the near side still fits.
    target = 0.5f * (lo + hi);
    vec3 ext = hi - lo;
    float halfV = 0.5f * fovY;
    float halfH = std::atan(std::tan(halfV) * std::max(aspect, 0.1f));
    float halfHeight = 0.5f * ext.y * std::cos(pitch) + 0.5f * std::max(ext.x, ext.z) * std::sin(std::fabs(pitch));
    float halfWidth = 0.5f * std::sqrt(ext.x * ext.x + ext.z * ext.z);
    float d = std::max(halfHeight / std::tan(halfV), halfWidth / std::tan(halfH)) + 0.4f * halfWidth;
    distance = std::clamp(d * 1.04f, 0.5f, 150.0f);
}

}  // namespace mar::render
