// Locomotion and dynamic actions: idle, gait (walk/run/...), turns, steps, jumps, hops.
#include <algorithm>
#include <cmath>

#include "core/rig/anatomy.h"
#include "core/synth/gait.h"

namespace mar::synth {
namespace {

using anat::Dof;

float speedParam(const GenContext& c) {
    return c.spec.params.speed ? std::clamp(*c.spec.params.speed, 0.3f, 3.0f) : 1.0f;
}

MoveDir moveDir(const GenContext& c, MoveDir def = MoveDir::Forward) {
    if (!c.spec.params.direction) return def;
    switch (*c.spec.params.direction) {
        case Direction::Backward: return MoveDir::Backward;
        case Direction::Left: return MoveDir::Left;
        case Direction::Right: return MoveDir::Right;
        default: return MoveDir::Forward;
    }
}

// Style presets by action, scaled by the prompt's speed and the seed.
GaitStyle walkStyle(GenContext& c, float speedMul) {
    GaitStyle s;
    float k = std::clamp(speedMul, 0.4f, 2.2f);
    s.speed = 1.25f * k * c.var.jitter(1.0f, 0.06f);
    s.cadence = 110.0f * std::pow(k, 0.45f);
    s.armSwing = c.var.jitter(18.0f, 0.2f) * std::sqrt(k);
    s.clearance = 0.065f + 0.02f * (k - 1.0f);
    s.stepWidth = c.var.jitter(0.085f, 0.1f);
    if (k > 1.5f) {  // brisk walking: longer strides, more lean and swing
        s.trunkLean = 7.0f;
        s.pelvisDrop = 0.06f;
    }
    return s;
}

GaitStyle runStyle(GenContext& c, float speedMul, bool jog) {
    GaitStyle s;
    float k = std::clamp(speedMul, 0.5f, 1.8f);
    s.speed = (jog ? 2.1f : 2.9f) * k * c.var.jitter(1.0f, 0.05f);
    s.cadence = (jog ? 158.0f : 170.0f) * std::pow(k, 0.3f);
    s.swingFrac = jog ? 0.62f : 0.7f;
    s.clearance = jog ? 0.17f : 0.24f;  // real runs keep the ankle ~0.65 m below the pelvis
    s.pelvisDrop = jog ? 0.07f : 0.08f;
    s.bob = jog ? 0.03f : 0.035f;
    s.trunkLean = jog ? 9.0f : 15.0f;
    s.armSwing = c.var.jitter(jog ? 30.0f : 38.0f, 0.15f);
    s.elbowBase = jog ? 80.0f : 88.0f;
    s.elbowSwing = 12.0f;
    s.heelStrike = 6.0f;
    s.toeOff = 30.0f;
    s.stepWidth = 0.06f;
    return s;
}

int countParam(const GenContext& c) { return c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 300) : -1; }

void gait(GenContext& c, Motion& m, GaitPlan plan) {
    // Circles: "walk in a circle (counter)clockwise" -> constant curvature, one full turn.
    if (c.spec.params.direction == Direction::Clockwise || c.spec.params.direction == Direction::CounterClockwise ||
        c.spec.params.direction == Direction::Around) {
        float sign = c.spec.params.direction == Direction::Clockwise ? -1.0f : 1.0f;
        float turns = c.spec.params.angleDeg ? *c.spec.params.angleDeg / 360.0f : 1.0f;
        plan.pathTurn = sign * 2.0f * kPi * std::max(turns, 0.1f);
        plan.dir = MoveDir::Forward;
    }
    plan.firstLeft = c.var.uniform(0, 1) < 0.5f;
    generateGait(c, plan, m);
}

void walk(GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = walkStyle(c, speedParam(c));
    p.dir = moveDir(c);
    if (p.dir == MoveDir::Backward) {
        p.style.speed *= 0.85f;  // real backward walking (Bandai capture): ~1.1-1.2 m/s
        p.style.cadence *= 0.92f;
        p.style.heelStrike = -6.0f;
        p.style.toeOff = 8.0f;
        p.style.armSwing *= 0.5f;
    } else if (p.dir != MoveDir::Forward) {
        p.style.speed *= 0.45f;
        p.style.cadence *= 0.85f;
        p.style.heelStrike = 0.0f;
        p.style.toeOff = 6.0f;
    }
    if (c.spec.params.style == "tired" || c.spec.params.style == "sad" || c.spec.params.style == "old") {
        p.style.speed *= 0.75f;
        p.style.trunkLean += 8.0f;
        p.style.armSwing *= 0.5f;
    }
    p.steps = countParam(c);
    gait(c, m, p);
}

void runGen(GenContext& c, Motion& m, bool jog) {
    GaitPlan p;
    p.style = runStyle(c, speedParam(c), jog);
    p.dir = moveDir(c);
    if (p.dir != MoveDir::Forward) p.style.speed *= 0.5f;
    p.steps = countParam(c);
    gait(c, m, p);
}

void march(GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = walkStyle(c, speedParam(c) * 0.8f);
    p.style.kneeLift = 0.16f;
    p.style.armSwing = 35.0f;
    p.style.elbowBase = 10.0f;
    p.style.heelStrike = 4.0f;
    p.style.cadence = 116.0f;
    p.dir = moveDir(c);
    p.steps = countParam(c);
    gait(c, m, p);
}

void sneak(GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = walkStyle(c, speedParam(c) * 0.45f);
    p.style.pelvisDrop = 0.14f;
    p.style.trunkLean = 18.0f;
    p.style.heelStrike = -4.0f;
    p.style.toeOff = 20.0f;
    p.style.armSwing = 8.0f;
    p.style.elbowBase = 60.0f;
    p.style.clearance = 0.09f;
    p.dir = moveDir(c);
    p.steps = countParam(c);
    gait(c, m, p);
}

void limp(GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = walkStyle(c, speedParam(c) * 0.6f);
    p.style.bob = 0.035f;
    p.style.limp = 1.0f;
    p.style.trunkLean = 8.0f;
    p.dir = moveDir(c);
    p.steps = countParam(c);
    gait(c, m, p);
}

void skip(GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = runStyle(c, speedParam(c) * 0.7f, true);
    p.style.kneeLift = 0.15f;
    p.style.bob = 0.06f;
    p.style.armSwing = 45.0f;
    p.style.elbowBase = 40.0f;
    p.steps = countParam(c);
    gait(c, m, p);
}

void sideStep(GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = walkStyle(c, 0.5f * speedParam(c));
    p.style.heelStrike = 0.0f;
    p.style.toeOff = 5.0f;
    p.style.stepWidth = 0.2f;
    auto d = c.spec.params.direction;
    p.dir = d == Direction::Right ? MoveDir::Right : MoveDir::Left;
    if (!d) p.dir = (c.spec.params.side == Side::Right) ? MoveDir::Right : MoveDir::Left;
    p.steps = countParam(c);
    p.firstLeft = p.dir == MoveDir::Left;
    generateGait(c, p, m);
}

void stairs(GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = walkStyle(c, 0.6f * speedParam(c));
    p.style.rise = 0.16f;
    p.style.clearance = 0.12f;
    p.style.trunkLean = 10.0f;
    p.style.speed = 0.28f / (60.0f / p.style.cadence);  // one 28 cm tread per step
    p.steps = countParam(c);
    if (c.spec.params.direction == Direction::Down) c.notes.push_back("stairs are climbed upwards (descending is not modelled yet)");
    gait(c, m, p);
}

// Turning on the spot: small pivot steps rotate the feet, the pelvis leads.
void turn(GenContext& c, Motion& m, float defaultDeg) {
    float deg = c.spec.params.angleDeg ? *c.spec.params.angleDeg : defaultDeg;
    if (c.spec.params.direction == Direction::Around && !c.spec.params.angleDeg) deg = 180.0f;
    deg = std::clamp(deg, 5.0f, 1080.0f);
    bool right = c.spec.params.direction == Direction::Right || c.spec.params.direction == Direction::Clockwise ||
                 (!c.spec.params.direction && c.spec.params.side == Side::Right);
    GaitPlan p;
    p.style = walkStyle(c, speedParam(c));
    p.style.speed = 0.0f;
    p.style.cadence = 100.0f * speedParam(c);
    p.style.heelStrike = 2.0f;
    p.style.toeOff = 8.0f;
    p.style.clearance = 0.05f;
    p.style.armSwing = 6.0f;
    p.style.pelvisDrop = 0.03f;
    p.style.bob = 0.006f;
    p.turnTotal = deg2rad(deg) * (right ? -1.0f : 1.0f);
    p.steps = std::max(2, static_cast<int>(std::ceil(deg / 32.0f)));
    p.firstLeft = !right;
    generateGait(c, p, m);
}

void step(GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = walkStyle(c, 0.7f * speedParam(c));
    p.dir = moveDir(c);
    if (p.dir != MoveDir::Forward) {
        p.style.speed *= 0.7f;
        p.style.heelStrike = 0.0f;
    }
    p.steps = countParam(c) > 0 ? countParam(c) : 1;
    p.firstLeft = c.spec.params.side ? *c.spec.params.side != Side::Right : true;
    if (p.dir == MoveDir::Left) p.firstLeft = true;
    if (p.dir == MoveDir::Right) p.firstLeft = false;
    generateGait(c, p, m);
}

// Standing idle: breathing, slow weight shifts, arms settling to the sides.
void idle(GenContext& c, Motion& m) {
    const Skeleton& sk = c.skel;
    Pose base = c.start;
    bool standing = c.posture == Posture::Standing;
    Pose relaxed = base;
    if (standing) {
        Pose n = neutralStance(sk);
        for (int j : {LeftCollar, RightCollar, LeftShoulder, RightShoulder, LeftElbow, RightElbow, LeftWrist, RightWrist,
                      LeftHand, RightHand, Spine1, Spine2, Spine3, Neck, Head})
            relaxed.rot[j] = n.rot[j];
    }
    auto j0 = jointPositions(sk, base);
    auto g0 = globalRotations(base);
    float period = c.var.uniform(3.5f, 5.0f);
    for (int f = 0; f < c.frames; ++f) {
        float t = c.t(f);
        float settle = minJerk(t / 0.9f);
        Pose p = lerpPose(base, relaxed, settle);
        float b = std::sin(2 * kPi * (t / period + c.var.phase));
        float sway = std::sin(2 * kPi * (t / (period * 1.9f) + 0.3f * c.var.phase));
        p.rot[Spine3] = p.rot[Spine3] * anat::rot(Spine3, Dof::Flexion, -1.0f * b);
        p.rot[Head] = p.rot[Head] * anat::rot(Head, Dof::Rotation, 3.0f * sway * c.var.amp);
        if (standing) {
            p.root = base.root + vec3(0.012f * sway * c.var.amp, -0.004f * (1 + b), 0);
            for (Side sd : {Side::Left, Side::Right}) {
                int a = sideJoint(sd, LeftAnkle);
                legIK(sk, p, sd, j0[a], g0[Pelvis] * vec3(0, 0, 1));
                setFootOrientation(p, sd, headingOf(g0[a]), 0.0f);
            }
        }
        m.frames.push_back(p);
    }
}

// Jumps: crouch (anticipation), push-off with arm swing, ballistic flight, absorbing landing.
// The pelvis height is one C1 curve: the push ends at take-off speed v0 = sqrt(2 g h), the flight
// is ballistic, the landing starts at -v0, so nothing pops.
void jump(GenContext& c, Motion& m) {
    const Skeleton& sk = c.skel;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 50) : 1;
    bool forward = c.spec.params.direction == Direction::Forward;
    bool backward = c.spec.params.direction == Direction::Backward;
    float amp = (c.spec.params.amplitude ? *c.spec.params.amplitude : 1.0f) * c.var.amp;
    const float g = 9.81f;
    float height = std::clamp(0.3f * amp, 0.08f, 0.7f);
    float v0 = std::sqrt(2.0f * g * height);
    float flightT = 2.0f * v0 / g;
    float dist = forward ? 0.8f * amp : backward ? -0.35f * amp : 0.0f;
    const float prep = 0.4f, push = 0.16f, land = 0.4f, drop = 0.16f * c.var.jitter(1.0f, 0.1f), landDrop = 0.12f;
    float cycle = prep + push + flightT + land;
    const float lead = 0.15f;
    float avail = c.duration - lead - 0.3f;
    if (n * cycle > avail) n = std::max(1, static_cast<int>(avail / cycle));
    Pose base = neutralStance(sk);
    auto j0 = jointPositions(sk, c.start);
    vec3 feet[2] = {j0[LeftAnkle], j0[RightAnkle]};
    for (vec3& a : feet) a.y = sk.restPositions()[LeftAnkle].y;
    base.root.x = 0.5f * (feet[0].x + feet[1].x);
    base.root.z = 0.5f * (feet[0].z + feet[1].z);
    const float standY = base.root.y;
    auto hermite = [](float u, float p0, float v0_, float p1, float v1, float T) {
        float u2 = u * u, u3 = u2 * u;
        return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * v0_ * T + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * v1 * T;
    };
    for (int f = 0; f < c.frames; ++f) {
        float t = c.t(f) - lead;
        int k = std::clamp(static_cast<int>(std::floor(t / cycle)), 0, n - 1);
        float tl = t < 0 ? 0.0f : std::min(t - k * cycle, cycle);
        if (t >= n * cycle) tl = cycle;
        float y = 0, fwd = dist * k, air = 0;
        float tFly0 = prep + push, tFly1 = tFly0 + flightT;
        if (tl < prep) {
            y = -drop * minJerk(tl / prep);
        } else if (tl < tFly0) {
            y = hermite((tl - prep) / push, -drop, 0.0f, 0.0f, v0, push);
        } else if (tl < tFly1) {
            float u = tl - tFly0;
            y = v0 * u - 0.5f * g * u * u;
            fwd += dist * minJerk(u / flightT);
            air = 1;
        } else {
            float u = (tl - tFly1) / land;
            fwd += dist;
            y = u < 0.4f ? hermite(u / 0.4f, 0.0f, -v0, -landDrop, 0.0f, 0.4f * land)
                         : -landDrop * (1.0f - minJerk((u - 0.4f) / 0.6f));
        }
        // Horizontal travel needs the pelvis to lead a little before take-off.
        float crouch = std::clamp(-y / drop, 0.0f, 1.2f);
        Pose p = base;
        p.root = vec3(base.root.x, standY + y, base.root.z + fwd);
        p.rot[Pelvis] = anat::rot(Pelvis, Dof::Flexion, 22.0f * crouch);
        p.rot[Spine1] = anat::rot(Spine1, Dof::Flexion, 8.0f * crouch);
        p.rot[Spine2] = anat::rot(Spine2, Dof::Flexion, 4.0f * crouch);
        p.rot[Neck] = anat::rot(Neck, Dof::Flexion, -14.0f * crouch);
        p.rot[Head] = anat::rot(Head, Dof::Flexion, -6.0f * crouch);
        // Arms: back in the crouch, up through the push, down for the landing.
        float armT = tl;
        float swing = keyframes(armT, {{0.0f, 0.0f}, {0.8f * prep, -35.0f}, {tFly0 + 0.5f * flightT, 125.0f * std::min(amp, 1.1f)},
                                       {tFly1 + 0.1f, 25.0f}, {cycle, 0.0f}});
        for (int s = 0; s < 2; ++s) {
            Side sd = s == 0 ? Side::Left : Side::Right;
            vec3 a = feet[s] + vec3(0, 0, fwd);
            if (air) a.y += std::max(0.0f, y) * 0.9f;  // legs tuck a little in flight
            legIK(sk, p, sd, a, vec3(0.15f * sideSign(sd), 0, 1));
            float pitch = air ? -18.0f * std::min(1.0f, y / std::max(height, 0.01f)) : 0.0f;
            setFootOrientation(p, sd, 0.0f, pitch);
            int sh = sideJoint(sd, LeftShoulder);
            p.rot[sh] = glm::angleAxis(deg2rad(-swing), vec3(1, 0, 0)) * anat::rot(sh, Dof::Abduction, -74.0f);
            p.rot[sh + 2] = anat::rot(sh + 2, Dof::Flexion, 15.0f + 0.12f * std::fabs(swing));
        }
        m.frames.push_back(p);
    }
}

// Hopping on one foot: the other knee is held up, small repeated hops.
void hop(GenContext& c, Motion& m) {
    const Skeleton& sk = c.skel;
    Side stand = c.spec.params.side.value_or(Side::Right) == Side::Left ? Side::Left : Side::Right;
    if (c.spec.params.side == Side::Both) stand = Side::Right;
    Side free = stand == Side::Left ? Side::Right : Side::Left;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 60) : -1;
    float period = 0.55f / std::clamp(speedParam(c), 0.5f, 2.0f);
    float height = 0.1f * c.var.amp;
    float lead = 0.5f;
    if (n < 0) n = std::max(1, static_cast<int>((c.duration - lead - 0.5f) / period));
    n = std::min(n, std::max(1, static_cast<int>((c.duration - lead - 0.4f) / period)));
    bool forward = c.spec.params.direction == Direction::Forward;
    float adv = forward ? 0.3f : 0.0f;
    Pose base = neutralStance(sk);
    auto j0 = jointPositions(sk, c.start);
    int sa = sideJoint(stand, LeftAnkle);
    vec3 foot = j0[sa];
    foot.y = sk.restPositions()[LeftAnkle].y;
    for (int f = 0; f < c.frames; ++f) {
        float t = c.t(f);
        float lift = minJerk(t / lead);  // raise the free leg, shift weight over the stance foot
        float endF = 1.0f - minJerk((t - (lead + n * period)) / 0.35f);
        lift = std::min(lift, endF);
        float ht = t - lead;
        float y = 0, z = 0, squash = 0;
        int k = static_cast<int>(std::floor(ht / period));
        if (ht >= 0 && k < n) {
            float u = ht / period - k;
            float air = 0.6f;
            if (u < air) y = height * 4 * (u / air) * (1 - u / air);
            else squash = std::sin(kPi * (u - air) / (1 - air));
            z = adv * (k + minJerk(u / air));
        } else if (ht >= 0) {
            z = adv * n;
        }
        Pose p = base;
        vec3 shift = vec3(foot.x * 0.8f * lift, 0, 0);
        p.root = vec3(base.root.x + shift.x, base.root.y - 0.03f - 0.06f * squash + y, base.root.z + z);
        p.rot[Spine1] = anat::rot(Spine1, Dof::LateralBend, -4.0f * sideSign(stand) * lift);
        vec3 a = foot + vec3(0, y, z);
        legIK(sk, p, stand, a, vec3(0, 0, 1));
        setFootOrientation(p, stand, 0.0f, y > 0.01f ? -10.0f : 0.0f);
        int hip = sideJoint(free, LeftHip);
        p.rot[hip] = anat::joint3(hip, 45.0f * lift, 4.0f, 0.0f);
        p.rot[hip + 3] = anat::rot(hip + 3, Dof::Flexion, 80.0f * lift);
        p.rot[hip + 6] = anat::rot(hip + 6, Dof::Flexion, -20.0f * lift);
        for (Side sd : {Side::Left, Side::Right}) {
            int sh = sideJoint(sd, LeftShoulder);
            float out = 30.0f * lift;
            p.rot[sh] = anat::rot(sh, Dof::Abduction, -74.0f + out);
            p.rot[sh + 2] = anat::rot(sh + 2, Dof::Flexion, 25.0f);
        }
        m.frames.push_back(p);
    }
}

}  // namespace

void registerLocomotion(std::vector<std::pair<std::string, Generator>>& out) {
    out.push_back({"idle", idle});
    out.push_back({"walk", walk});
    out.push_back({"run", [](GenContext& c, Motion& m) { runGen(c, m, false); }});
    out.push_back({"jog", [](GenContext& c, Motion& m) { runGen(c, m, true); }});
    out.push_back({"march", march});
    out.push_back({"sneak", sneak});
    out.push_back({"limp", limp});
    out.push_back({"skip", skip});
    out.push_back({"side_step", sideStep});
    out.push_back({"climb_stairs", stairs});
    out.push_back({"turn", [](GenContext& c, Motion& m) { turn(c, m, 90.0f); }});
    out.push_back({"spin", [](GenContext& c, Motion& m) { turn(c, m, 360.0f); }});
    out.push_back({"step", step});
    out.push_back({"jump", jump});
    out.push_back({"hop", hop});
}

}  // namespace mar::synth
