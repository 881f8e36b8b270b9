// The elbow flexion that puts the wrist a given distance from the shoulder (gesture::solveArm).
// The answer is defined by a 32-step float bisection over [kMinDeg, kMaxDeg] of the real,
// slightly off-axis rest bones; solve() returns exactly that answer but evaluates the float
// reach only at the few steps near it: the reach has a closed form (double), it is monotone in
// the flexion, and a step farther from the closed-form answer than the float error allows can
// only go one way.
#pragma once
#include "core/skeleton/skeleton.h"

namespace mar::synth::gesture {

class ElbowReach {
public:
    static constexpr float kMinDeg = 4.0f, kMaxDeg = 145.0f;
    // Bound on |reach(th) - model(th)| (m) that the skipped steps rely on; the float reach is
    // within 2 ulps (1.2e-7 m) of the model (test_elbow_reach checks < a quarter of this).
    static constexpr double kReachErr = 1e-6;

    ElbowReach(const Skeleton& s, Side side, float pronationDeg);
    // Local elbow rotation for flexion th (degrees), with the pronation.
    quat rot(float th) const;
    // Shoulder-wrist distance (float, the bisection's own measure) and its closed form (double).
    float reach(float th) const;
    double model(double thDeg) const;
    // The bisection's flexion for a shoulder-wrist distance D (clamped to the reachable range).
    // plain = evaluate every step (the reference the fast path must equal bit for bit).
    float solve(float D, bool plain = false) const;

private:
    vec3 o1_, o2_;
    quat qAbd_, qPron_;
    int el_;
    double P_ = 0, R_ = 0, phi_ = 0;     // reach² = P + 2 R cos(θ - φ), θ in radians
    double longest_ = 0, shortest_ = 0;  // the model at kMinDeg / kMaxDeg
    bool monotone_ = false;           // reach strictly decreasing over the whole range
};

}  // namespace mar::synth::gesture
