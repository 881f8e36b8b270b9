#include "core/synth/elbow_reach.h"

#include <algorithm>
#include <cmath>

#include "core/rig/anatomy.h"
#include "core/rig/rig.h"

namespace mar::synth::gesture {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

ElbowReach::ElbowReach(const Skeleton& s, Side side, float pronationDeg)
    : o1_(s.offsets[rig::sideJoint(side, LeftElbow)]),
      o2_(s.offsets[rig::sideJoint(side, LeftWrist)]),
      qAbd_(anat::rot(rig::sideJoint(side, LeftElbow), anat::Dof::Abduction, 0.0f)),
      qPron_(anat::rot(rig::sideJoint(side, LeftElbow), anat::Dof::Rotation, pronationDeg)),
      el_(rig::sideJoint(side, LeftElbow)) {
    // Rodrigues about the flexion axis a: o1·R(θ)v = A cosθ + B sinθ + C, v = the pronated forearm.
    using dv = glm::dvec3;
    const dv a(anat::axis(el_, anat::Dof::Flexion)), o1(o1_);
    const glm::dquat qv(glm::dquat(qAbd_) * glm::dquat(qPron_));
    const dv v = qv * dv(o2_);
    const double a1 = glm::dot(a, o1), av = glm::dot(a, v);
    const double A = glm::dot(o1, v) - a1 * av, B = glm::dot(o1, glm::cross(a, v)), C = a1 * av;
    P_ = glm::dot(o1, o1) + glm::dot(v, v) + 2.0 * C;
    R_ = std::hypot(A, B);
    phi_ = std::atan2(B, A);
    // Decreasing where θ - φ lies in (0, π): the whole range must, with room to spare.
    longest_ = model(kMinDeg);
    shortest_ = model(kMaxDeg);
    monotone_ = std::isfinite(P_) && R_ > 1e-6 && kMinDeg * kDeg - phi_ > 0.02 && phi_ + 3.14159265358979323846 - kMaxDeg * kDeg > 0.02;
}

quat ElbowReach::rot(float th) const { return anat::rot(el_, anat::Dof::Flexion, th) * qAbd_ * qPron_; }

float ElbowReach::reach(float th) const { return glm::length(o1_ + rot(th) * o2_); }

double ElbowReach::model(double thDeg) const { return std::sqrt(std::max(0.0, P_ + 2.0 * R_ * std::cos(thDeg * kDeg - phi_))); }

float ElbowReach::solve(float Din, bool plain) const {
    // D clamped to the float reaches of the ends; those two evaluations are skipped when the
    // model puts D clear inside them.
    float D = Din;
    if (plain || !monotone_ || !(double(Din) < longest_ - kReachErr && double(Din) > shortest_ + kReachErr))
        D = std::clamp(Din, reach(kMaxDeg), reach(kMinDeg));
    // Closed-form answer θs and a margin: within a window W around θs the model's slope is at
    // least sW (|f'| = R sin(θ-φ)/f, sin concave on the range, f <= sqrt(P+2R)), so a step more
    // than kReachErr/sW from θs differs from D by more than the float error, in the known direction.
    double lo0 = kMinDeg * kDeg, hi0 = kMaxDeg * kDeg, ts = 0, margin = 0;
    bool fast = !plain && monotone_ && std::isfinite(D);
    if (fast) {
        double c = std::clamp((double(D) * double(D) - P_) / (2.0 * R_), -1.0, 1.0);
        ts = std::clamp(phi_ + std::acos(c), lo0, hi0);
        const double W = 0.05;
        double wl = std::max(lo0, ts - W), wh = std::min(hi0, ts + W);
        double sW = R_ * std::min(std::sin(wl - phi_), std::sin(wh - phi_)) / std::sqrt(P_ + 2.0 * R_);
        margin = sW > 0.0 ? kReachErr / sW + 1e-9 : W;
        fast = margin < W;
    }
    float lo = kMinDeg, hi = kMaxDeg;
    for (int i = 0; i < 32; ++i) {
        float mid = 0.5f * (lo + hi);
        float nlo = lo, nhi = hi;
        double off = fast ? double(mid) * kDeg - ts : 0.0;
        bool longer;  // reach(mid) > D
        if (fast && off < -margin) longer = true;
        else if (fast && off > margin) longer = false;
        else longer = reach(mid) > D;
        if (longer) nlo = mid;
        else nhi = mid;
        // A step that changes nothing is a fixed point: the remaining steps would repeat it.
        if (nlo == lo && nhi == hi) break;
        lo = nlo;
        hi = nhi;
    }
    return 0.5f * (lo + hi);
}

}  // namespace mar::synth::gesture
