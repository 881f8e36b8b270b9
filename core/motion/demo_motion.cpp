#include "core/motion/demo_motion.h"

#include <algorithm>
#include <cmath>

#include "core/motion/kinematics.h"

namespace mar {

Motion demoMotion(float seconds) {
    seconds = std::clamp(std::isfinite(seconds) ? seconds : 4.0f, 0.1f, 600.0f);
    Motion m;
    const Skeleton& s = m.skeleton;
    int n = static_cast<int>(std::lround(seconds * m.fps)) + 1;
    const float stepHz = 1.0f;      // one left+right step cycle per second
    const float waveHz = 1.5f;
    auto X = vec3(1, 0, 0), Y = vec3(0, 1, 0), Z = vec3(0, 0, 1);
    for (int f = 0; f < n; ++f) {
        float t = f / m.fps;
        float ph = 2 * kPi * stepHz * t;
        Pose p = Pose::rest(s);
        // Stepping in place: each thigh lifts during its half cycle, the knee follows.
        float liftL = std::max(0.0f, std::sin(ph)), liftR = std::max(0.0f, -std::sin(ph));
        p.rot[LeftHip] = axisAngle(X, -deg2rad(35) * liftL);
        p.rot[LeftKnee] = axisAngle(X, deg2rad(65) * liftL);
        p.rot[LeftAnkle] = axisAngle(X, deg2rad(-10) * liftL);
        p.rot[RightHip] = axisAngle(X, -deg2rad(35) * liftR);
        p.rot[RightKnee] = axisAngle(X, deg2rad(65) * liftR);
        p.rot[RightAnkle] = axisAngle(X, deg2rad(-10) * liftR);
        // Weight shift over the stance foot, small bob, counter-rotating spine.
        float sway = 0.025f * std::sin(ph + kPi / 2);
        p.root = s.offsets[0] + vec3(sway, -0.012f * (liftL + liftR), 0.0f);
        p.rot[Pelvis] = axisAngle(Z, 0.03f * std::sin(ph + kPi / 2)) * axisAngle(Y, 0.06f * std::sin(ph));
        p.rot[Spine1] = axisAngle(Y, -0.04f * std::sin(ph));
        p.rot[Spine3] = axisAngle(Y, -0.04f * std::sin(ph)) * axisAngle(X, 0.03f);
        p.rot[Head] = axisAngle(Y, 0.05f * std::sin(ph)) * axisAngle(X, 0.04f);
        // Left arm hangs and swings opposite the left leg.
        p.rot[LeftShoulder] = axisAngle(Z, deg2rad(-72)) * axisAngle(Y, deg2rad(12) * std::sin(ph));
        p.rot[LeftElbow] = axisAngle(Y, deg2rad(-18));
        // Right arm raised beside the head, waving from the elbow at 1.5 Hz.
        float wave = std::sin(2 * kPi * waveHz * t);
        p.rot[RightCollar] = axisAngle(Z, deg2rad(-8));
        p.rot[RightShoulder] = axisAngle(Z, deg2rad(-40)) * axisAngle(Y, deg2rad(-15));
        p.rot[RightElbow] = axisAngle(Z, deg2rad(-75) + deg2rad(25) * wave);
        p.rot[RightWrist] = axisAngle(Z, deg2rad(10) * wave);
        m.frames.push_back(p);
    }
    // Keep the lowest sole point on the floor.
    for (Pose& p : m.frames) {
        auto j = jointPositions(s, p);
        float low = std::min({j[LeftAnkle].y - 0.085f, j[RightAnkle].y - 0.085f, j[LeftFoot].y - 0.025f, j[RightFoot].y - 0.025f});
        p.root.y -= low;
    }
    sanitize(m);
    return m;
}

}  // namespace mar
