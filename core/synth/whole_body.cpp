#include "core/synth/whole_body.h"

#include <algorithm>
#include <cmath>

#include "core/rig/anatomy.h"
#include "core/rig/leg_fk.h"

namespace mar::synth {
namespace {

using anat::Dof;

constexpr float kHipTurn = 3.0f;  // deg, a one-arm gesture's hip turn at full effort

// Smoothed copy of a signal (centred moving average twice ~ a short Gaussian), so the layer
// follows the gesture without its fast detail.
std::vector<float> smoothSignal(std::vector<float> v, int r) {
    const int n = static_cast<int>(v.size());
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<float> out(n);
        for (int f = 0; f < n; ++f) {
            float s = 0;
            int c = 0;
            for (int d = -r; d <= r; ++d) {
                int g = std::clamp(f + d, 0, n - 1);
                s += v[g];
                ++c;
            }
            out[f] = s / c;
        }
        v = std::move(out);
    }
    return v;
}

// Largest distance of a joint from where it starts, in the pelvis' frame (so whole-body travel
// does not count).
float excursion(const std::vector<JointPositions>& J, const std::vector<Pose>& fr, int joint) {
    float mx = 0;
    quat q0 = glm::inverse(fr[0].rot[Pelvis]);
    vec3 r0 = q0 * (J[0][joint] - J[0][Pelvis]);
    for (size_t f = 0; f < J.size(); ++f) {
        vec3 r = glm::inverse(fr[f].rot[Pelvis]) * (J[f][joint] - J[f][Pelvis]);
        mx = std::max(mx, glm::length(r - r0));
    }
    return mx;
}

}  // namespace

void addWholeBody(const Skeleton& sk, const Pose& start, const WholeBodyInput& in, Motion& m) {
    const int n = m.numFrames();
    if (n < 2) return;
    const float fps = m.fps;
    const auto J = motionJointPositions(m);
    const float still = 0.02f;  // m: a driven limb that moves less than this is left idle by its generator

    // The working effector: the wrist or ankle the action moves most.
    const int effectors[4] = {LeftWrist, RightWrist, LeftAnkle, RightAnkle};
    float ex[4];
    int work = -1;
    for (int i = 0; i < 4; ++i) {
        Part pt = partOfJoint(effectors[i]);
        ex[i] = (in.driven & partBit(pt)) ? excursion(J, m.frames, effectors[i]) : 0.0f;
        if (ex[i] > 0.06f && (work < 0 || ex[i] > ex[work])) work = i;
    }
    auto driven = [&](Part p) { return (in.driven & partBit(p)) != 0; };
    bool armFree[2] = {!driven(Part::LeftArm) || ex[0] < still, !driven(Part::RightArm) || ex[1] < still};
    const bool legsFree = !(in.driven & kLegsAndRoot);
    const bool spineFree = !driven(Part::Spine);
    const bool headFree = !driven(Part::Head);
    const bool legAction = work >= 2;
    // A working arm: its gesture's seeded lean is smaller and compensated at the neck (the real
    // one-arm gestures keep the head within 2-3.5 cm of the pelvis).
    const bool armWork = work >= 0 && !legAction;
    const Side workSide = work < 0 ? Side::Right : (work % 2 == 0 ? Side::Left : Side::Right);
    const float ws = sideSign(workSide);  // +1: working side is the left (+X)
    // Looking at the hand means nothing when it works at the head (salute, phone call).
    bool handAtHead = false;
    if (work >= 0 && work < 2)
        for (const auto& j : J) handAtHead = handAtHead || glm::length(j[effectors[work]] - j[Head]) < 0.3f;

    // Effort: how far the working effector is from its start (0..1), smoothed; its speed adds
    // the quick reactions (a kick's arms fly out with the leg).
    // `outward`: how far out from its shoulder, horizontally, the working hand is where it works
    // (0..1, over the frames of full effort): the chest turns towards a hand working in front or
    // to the side, not under one raised overhead (real: the other wrist moves 5 cm in a wave,
    // 3.7 cm when a hand goes up).
    // `handHeight`: the working hand's mean height above its shoulder there (m).
    std::vector<float> effort(n, 0.0f), speed(n, 0.0f), out(n, 1.0f), up(n, 0.0f);
    float outward = 1.0f, handHeight = 0.0f;
    if (work >= 0) {
        int e = effectors[work];
        vec3 r0 = glm::inverse(m.frames[0].rot[Pelvis]) * (J[0][e] - J[0][Pelvis]);
        for (int f = 0; f < n; ++f) {
            vec3 r = glm::inverse(m.frames[f].rot[Pelvis]) * (J[f][e] - J[f][Pelvis]);
            effort[f] = std::clamp(glm::length(r - r0) / std::max(0.35f, 0.8f * ex[work]), 0.0f, 1.0f);
            if (f > 0) speed[f] = glm::length(J[f][e] - J[f - 1][e]) * fps;
            if (work < 2) {
                vec3 h = glm::inverse(m.frames[f].rot[Pelvis]) * (J[f][e] - J[f][sideJoint(workSide, LeftShoulder)]);
                out[f] = std::clamp(std::hypot(h.x, h.z) / 0.3f, 0.0f, 1.0f);
                up[f] = h.y;
            }
        }

        speed[0] = speed[std::min(1, n - 1)];
        effort = smoothSignal(effort, static_cast<int>(0.12f * fps));
        speed = smoothSignal(speed, static_cast<int>(0.08f * fps));
        for (float& s : speed) s = std::clamp(s / 4.0f, 0.0f, 1.0f);
        double os = 0.0;
        int oc = 0;
        double us = 0.0;
        for (int f = 0; f < n; ++f)
            if (effort[f] > 0.8f) os += out[f], us += up[f], ++oc;
        if (oc) outward = static_cast<float>(os / oc), handHeight = static_cast<float>(us / oc);
    }

    // A gesture's idle parts vary little between performers (the real one-arm gestures: other
    // wrist 4-6 cm, head 2-3.5 cm, pelvis 1.5-2 cm): a tenth of the seeded amplitude spread; a kick's
    // balance reaction and an action without a working limb (a nod) keep all of it.
    const float a = work < 0 || legAction ? std::clamp(in.amp, 0.6f, 1.4f) : 1.0f + 0.1f * (std::clamp(in.amp, 0.6f, 1.4f) - 1.0f);
    const float breathP = 3.6f + 1.2f * std::fabs(std::sin(7.1f * in.phase + 1.0f));
    const float swayP = 5.5f + 2.0f * std::fabs(std::sin(3.3f * in.phase + 0.4f));
    const bool standing = in.posture == Posture::Standing;
    // Planted feet of the start, for re-solving standing legs after the pelvis moved.
    const auto j0 = jointPositions(sk, start);
    const auto g0 = globalRotations(start);
    float reach[2];
    for (int s = 0; s < 2; ++s) {
        int hip = s == 0 ? LeftHip : RightHip;
        float l1 = glm::length(sk.offsets[hip + 3]), l2 = glm::length(sk.offsets[hip + 6]);
        reach[s] = std::min(glm::length(j0[hip] - j0[hip + 6]), 0.999f * (l1 + l2));
    }

    for (int f = 0; f < n; ++f) {
        Pose& p = m.frames[f];
        const float t = f / fps;
        const float in0 = minJerk(std::min(1.0f, t / 0.6f));  // ease in from the start pose
        const float b = std::sin(2.0f * kPi * (t / breathP + in.phase));
        const float sway = std::sin(2.0f * kPi * (t / swayP + 0.37f * in.phase)) * in0;
        const float sway2 = std::sin(2.0f * kPi * (t / (0.61f * swayP) + 0.71f * in.phase)) * in0;
        const float e = effort[f], sp = speed[f];
        const vec3* target = work >= 0 && !handAtHead ? &J[f][effectors[work]] : nullptr;

        if (spineFree) {
            // Seeded posture: some performers stand a little more upright or slumped.
            float flex = -0.8f * b + 1.2f * sway2 * a + (armWork ? 1.5f : 2.5f) * in.lean * in0;
            float lat = ws * 1.0f * sway * a + ws * (work >= 0 && !legAction ? 0.35f * e * (0.8f + 0.4f * in.lean) : 0.0f);
            float rot = ws * (work >= 0 ? (legAction ? -6.0f * e : 3.2f * e * outward) : 0.0f) * a;
            if (legAction) flex -= 4.0f * e;  // the trunk counters a kick
            p.rot[Spine1] = normalizeSafe(p.rot[Spine1] * anat::joint3(Spine1, 0.4f * flex, 0.0f, 0.3f * rot) *
                                          anat::rot(Spine1, Dof::LateralBend, 0.4f * lat));
            p.rot[Spine2] = normalizeSafe(p.rot[Spine2] * anat::joint3(Spine2, 0.3f * flex, 0.0f, 0.35f * rot) *
                                          anat::rot(Spine2, Dof::LateralBend, 0.3f * lat));
            p.rot[Spine3] = normalizeSafe(p.rot[Spine3] * anat::joint3(Spine3, 0.3f * flex, 0.0f, 0.35f * rot) *
                                          anat::rot(Spine3, Dof::LateralBend, 0.3f * lat));
        }
        if (headFree) {
            float yaw = ws * 1.5f * sway2 * a, pitch = 0.6f * b - (armWork ? 3.4f : 2.0f) * in.lean * in0;
            if (target && !legAction) {
                // Look part of the way towards the working hand.
                auto jp = jointPositions(sk, p);
                auto gr = globalRotations(p);
                vec3 d = glm::inverse(gr[Neck]) * (*target - jp[Head]);
                float wantYaw = rad2deg(std::atan2(d.x, std::max(d.z, 0.05f)));
                float wantPitch = rad2deg(std::atan2(d.y, std::sqrt(d.x * d.x + d.z * d.z)));
                yaw += std::clamp(0.1f * wantYaw, -25.0f, 25.0f) * e;
                // A hand raised overhead (not out in front) draws the eyes up a little more.
                pitch -= std::clamp((0.3f + 0.08f * (1.0f - outward)) * wantPitch, -15.0f, 30.0f) * e;
            }
            p.rot[Neck] = normalizeSafe(p.rot[Neck] * anat::joint3(Neck, 0.5f * pitch, 0.0f, 0.5f * yaw));
            p.rot[Head] = normalizeSafe(p.rot[Head] * anat::joint3(Head, 0.5f * pitch, 0.0f, 0.5f * yaw));
        }
        for (int s = 0; s < 2; ++s) {
            if (!armFree[s]) continue;
            Side sd = s == 0 ? Side::Left : Side::Right;
            int sh = sideJoint(sd, LeftShoulder), el = sh + 2;
            // Reacting arm: away from the body and bent with the effort (for balance when the
            // legs work), plus a slow pendulum with the sway.
            // A gesture's other arm only follows the trunk a little (real: 4-6 cm at the wrist).
            float abd = (legAction ? 22.0f * std::max(e, sp) + 6.0f * sp : 0.8f * e) * a + (legAction ? 1.0f : 0.6f) * sway;
            float fwd = (legAction ? 8.0f * e : 0.7f * e) * a + (legAction ? 1.5f : 0.8f) * sway2;
            float bend = (legAction ? 20.0f * e : 1.0f * e + 12.0f * sp) * a;
            p.rot[sh] = normalizeSafe(glm::angleAxis(deg2rad(-fwd), vec3(1, 0, 0)) * p.rot[sh] * anat::rot(sh, Dof::Abduction, abd));
            p.rot[el] = normalizeSafe(p.rot[el] * anat::rot(el, Dof::Flexion, bend));
            p.rot[sh] = anat::clampToLimits(sh, p.rot[sh]);
            p.rot[el] = anat::clampToLimits(el, p.rot[el]);
        }
        if (legsFree && standing && in0 > 0.0f) {
            // Weight shift towards the working side and a slow sway; the feet stay where they are.
            vec3 lat = g0[Pelvis] * vec3(1, 0, 0);
            vec3 fwdDir = g0[Pelvis] * vec3(0, 0, 1);
            // Real standing gestures move the pelvis 1.5-2 cm (wave, raise a hand).
            float shift = ((work >= 0 ? ws * 0.0152f * e * (0.9f + 0.15f * in.lean) : 0.0f) + ws * 0.00475f * sway * a) * in0;
            float fore = 0.004f * sway2 * a;
            p.root = p.root + lat * shift + fwdDir * fore + vec3(0, (-0.003f * (1.0f + b) - 0.004f * e) * in0, 0);
            // The hip over the loaded foot rises, the other side drops (its knee unlocks).
            p.rot[Pelvis] = normalizeSafe(glm::angleAxis(deg2rad(0.6f * shift / 0.03f), g0[Pelvis] * vec3(0, 0, 1)) * p.rot[Pelvis]);
            // The hips turn a little with the weight of a hand working in front or to the side
            // (real wave: 1.9 deg); a free spine turns back by as much, so the chest and the
            // gesture stay put. Raising a hand overhead is not covered yet.
            if (spineFree && armWork && handHeight < 0.3f) {
                float yaw = ws * kHipTurn * (e + 0.35f * sway2) * in0;
                const quat chest = p.rot[Pelvis] * p.rot[Spine1];
                p.rot[Pelvis] = normalizeSafe(glm::angleAxis(deg2rad(yaw), vec3(0, 1, 0)) * p.rot[Pelvis]);
                p.rot[Spine1] = normalizeSafe(glm::inverse(p.rot[Pelvis]) * chest);
            }
            // Lower the pelvis until each ankle is within the leg's start reach, so IK lands the
            // feet exactly where they were (a drifting foot would be re-pinned differently by
            // every later pass, and a mirror edit would no longer be its own inverse).
            // Leg-chain FK (rig/leg_fk.h): the same values as full FK for the joints read here.
            JointPositions jp;
            std::array<quat, kNumJoints> gl;
            rig::legChainFK(sk, p, jp, gl);
            float drop = 0.0f;
            for (Side sd : {Side::Left, Side::Right}) {
                int hip = sideJoint(sd, LeftHip), ak = hip + 6;
                vec3 d = jp[hip] - j0[ak];
                float h2 = reach[sd == Side::Left ? 0 : 1] * reach[sd == Side::Left ? 0 : 1] - d.x * d.x - d.z * d.z;
                if (h2 > 0.0f && d.y > std::sqrt(h2)) drop = std::max(drop, d.y - std::sqrt(h2));
            }
            p.root.y -= drop;
            for (Side sd : {Side::Left, Side::Right}) {
                int ak = sideJoint(sd, LeftAnkle);
                // The hinge solve misses by up to a millimetre near a straight knee: aim past
                // the miss until the ankle lands on its spot.
                vec3 aim = j0[ak];
                for (int it = 0; it < 4; ++it) {
                    legIK(sk, p, sd, aim, g0[Pelvis] * vec3(0, 0, 1));
                    rig::legChainFK(sk, p, jp, gl);
                    vec3 miss = j0[ak] - jp[ak];
                    if (glm::length(miss) < 2e-5f) break;
                    aim += miss;
                }
                // Keep the foot's global orientation: the sole stays flat where it was.
                rig::legChainFK(sk, p, jp, gl);
                p.rot[ak] = normalizeSafe(glm::inverse(gl[ak - 3]) * g0[ak]);
                int ft = ak + 3;
                p.rot[ft] = start.rot[ft];
            }
        }
    }
}

}  // namespace mar::synth
