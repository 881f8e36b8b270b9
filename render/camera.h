// Orbit camera around a target point. yaw 0 puts the eye on +Z looking back at -Z, so a
// character in its rest pose (facing +Z) faces the camera.
#pragma once
#include "core/math/rotation.h"

namespace mar::render {

struct OrbitCamera {
    vec3 target{0.0f, 0.9f, 0.0f};
    float yaw = 0.35f;        // radians about +Y
    float pitch = 0.12f;      // radians, positive looks down on the target
    float distance = 4.2f;    // metres
    float fovY = 0.6109f;     // radians (35 degrees)
    float nearPlane = 0.05f, farPlane = 200.0f;

    vec3 eye() const;
    mat4 view() const;
    mat4 projection(float aspect) const;
    mat4 viewProjection(float aspect) const { return projection(aspect) * view(); }

    void orbit(float dYaw, float dPitch);              // pitch clamped to (-85, 85) degrees
    void pan(float dxScreen, float dyScreen);          // in units of the distance
    void zoom(float factor);                           // distance *= factor, clamped
    // Points at the centre of the box and backs off so it fits the view, keeping the angles.
    void frame(const vec3& lo, const vec3& hi, float aspect);
};

}  // namespace mar::render
