// Locomotion and dynamic actions: idle, gait (walk/run/...), turns, steps, jumps, hops. The gait
// styles are data (assets/actions/gaits.json); idle, jump and hop are physics/timing code.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/rig/anatomy.h"
#include "core/synth/action_data.h"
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

// The action's style from gaits.json, at the prompt's speed, direction and style.
GaitStyle styleFor(const GaitAction& a, const GaitTable& t, GenContext& c, MoveDir dir) {
    GaitStyle s = t.preset(a.preset)->at(c.var, speedParam(c) * a.speedFactor);
    a.mod.apply(s);
    if (dir == MoveDir::Backward) a.backward.apply(s);
    else if (dir != MoveDir::Forward) a.sideways.apply(s);
    for (const GaitStyleMod& sm : a.styles)
        if (c.spec.params.style && std::find(sm.names.begin(), sm.names.end(), *c.spec.params.style) != sm.names.end())
            sm.mod.apply(s);
    if (a.treadM > 0.0f) s.speed = a.treadM / (60.0f / s.cadence);  // one tread per step
    if (a.cadencePerSpeed > 0.0f) s.cadence = a.cadencePerSpeed * speedParam(c);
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

// Walk, run, jog, march, sneak, limp: along the prompt's direction (or a circle).
void travel(const GaitAction& a, const GaitTable& t, GenContext& c, Motion& m) {
    GaitPlan p;
    p.dir = moveDir(c);
    p.style = styleFor(a, t, c, p.dir);
    p.steps = countParam(c);
    gait(c, m, p);
}

void skip(const GaitAction& a, const GaitTable& t, GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = styleFor(a, t, c, MoveDir::Forward);
    p.steps = countParam(c);
    gait(c, m, p);
}

void sideStep(const GaitAction& a, const GaitTable& t, GenContext& c, Motion& m) {
    GaitPlan p;
    auto d = c.spec.params.direction;
    p.dir = d == Direction::Right ? MoveDir::Right : MoveDir::Left;
    if (!d) p.dir = (c.spec.params.side == Side::Right) ? MoveDir::Right : MoveDir::Left;
    p.style = styleFor(a, t, c, p.dir);
    p.steps = countParam(c);
    p.firstLeft = p.dir == MoveDir::Left;
    generateGait(c, p, m);
}

void stairs(const GaitAction& a, const GaitTable& t, GenContext& c, Motion& m) {
    GaitPlan p;
    p.style = styleFor(a, t, c, MoveDir::Forward);
    p.steps = countParam(c);
    c.onTreads = true;
    if (c.spec.params.direction == Direction::Down) {
        // Down: the same treads below the start level, landing on the ball of the foot.
        p.style.rise = -p.style.rise;
        p.style.trunkLean = 2.0f;
        p.style.heelStrike = -12.0f;
        c.belowFloor = true;
    }
    gait(c, m, p);
}

// Turning on the spot: small pivot steps rotate the feet, the pelvis leads.
void turn(const GaitAction& a, const GaitTable& t, GenContext& c, Motion& m, float defaultDeg) {
    float deg = c.spec.params.angleDeg ? *c.spec.params.angleDeg : defaultDeg;
    // "turn around" is a half turn; "spin around" stays a full one.
    if (c.spec.params.direction == Direction::Around && !c.spec.params.angleDeg) deg = std::max(deg, 180.0f);
    // "spin around twice", "turn left three times": the count repeats the turn.
    if (countParam(c) > 1) deg *= static_cast<float>(std::min(countParam(c), 6));
    deg = std::clamp(deg, 5.0f, 1080.0f);
    bool right = c.spec.params.direction == Direction::Right || c.spec.params.direction == Direction::Clockwise ||
                 (!c.spec.params.direction && c.spec.params.side == Side::Right);
    GaitPlan p;
    p.style = styleFor(a, t, c, MoveDir::Forward);
    p.turnTotal = deg2rad(deg) * (right ? -1.0f : 1.0f);
    p.steps = std::max(2, static_cast<int>(std::ceil(deg / a.degPerStep)));
    p.firstLeft = !right;
    generateGait(c, p, m);
}

void step(const GaitAction& a, const GaitTable& t, GenContext& c, Motion& m) {
    GaitPlan p;
    p.dir = moveDir(c);
    p.style = styleFor(a, t, c, p.dir);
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
    const float lead = 0.15f;
    float avail = c.duration - lead - 0.3f;
    const bool travelFwd = forward && 0.8f * amp > 0.01f;
    // A counted series ("leap forward twice") that does not fit the time is quickened rather
    // than cut short: every phase, the flight included (a lower jump), down to 60 % of its time.
    float quick = 1.0f;
    if (c.spec.params.count) {
        float h0 = std::clamp(0.3f * amp, 0.08f, 0.7f);
        float natural = 0.4f + 0.22f + 2.0f * std::sqrt(2.0f * h0 / g) + (travelFwd ? 0.6f : 0.4f);
        if (n * natural > avail) quick = std::clamp(avail / (n * natural), 0.6f, 1.0f);
    }
    float height = std::clamp(0.3f * amp, 0.08f, 0.7f) * quick * quick;
    float v0 = std::sqrt(2.0f * g * height);
    float flightT = 2.0f * v0 / g;
    float dist = forward ? 0.8f * amp : backward ? -0.35f * amp : 0.0f;
    // Sideways jumps travel along the body's left (+X) or right; turning jumps ("a half-turn jump
    // to the left": counterclockwise = positive heading) rotate during each flight.
    float side = c.spec.params.direction == Direction::Left ? 0.5f * amp : c.spec.params.direction == Direction::Right ? -0.5f * amp : 0.0f;
    bool turning = c.spec.params.direction == Direction::Clockwise || c.spec.params.direction == Direction::CounterClockwise;
    float yawPerJump = turning ? deg2rad(c.spec.params.angleDeg.value_or(180.0f)) *
                                     (c.spec.params.direction == Direction::Clockwise ? -1.0f : 1.0f)
                               : 0.0f;
    // A jump forward crouches deeper, lands deeper (real: up to ~44 cm) and takes longer to absorb it.
    const float prep = 0.4f * quick, push = 0.22f * quick, land = (travelFwd ? 0.6f : 0.4f) * quick;
    const float drop = (travelFwd ? 0.22f : 0.16f) * c.var.jitter(1.0f, 0.1f);
    const float landDrop = travelFwd ? std::clamp(0.3f * amp, 0.18f, 0.4f) : 0.12f;
    const float lean = travelFwd ? 0.13f : 0.0f;  // pelvis ahead of the feet at take-off, behind them at landing
    const float vx = travelFwd ? (dist - 2.0f * lean) / std::max(flightT, 0.05f) : 0.0f;
    float cycle = prep + push + flightT + land;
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
        float y = 0, fwd = dist * k, lat = side * k, yaw = yawPerJump * k, air = 0;
        float tFly0 = prep + push, tFly1 = tFly0 + flightT;
        float pOff = 0.0f, tuck = 0.0f, leanDeg = 0.0f;  // pelvis ahead of the feet (m), feet drawn up (m), trunk lean
        if (tl < prep) {
            y = -drop * minJerk(tl / prep);
            pOff = -0.4f * lean * minJerk(tl / prep);  // the hips sit back in the crouch
        } else if (tl < tFly0) {
            y = hermite((tl - prep) / push, -drop, 0.0f, 0.0f, v0, push);
            pOff = hermite((tl - prep) / push, -0.4f * lean, 0.0f, lean, vx, push);
            leanDeg = 16.0f * minJerk((tl - prep) / push);
        } else if (tl < tFly1) {
            float u = tl - tFly0;
            y = v0 * u - 0.5f * g * u * u;
            fwd += dist * minJerk(u / flightT);
            lat += side * minJerk(u / flightT);
            yaw += yawPerJump * minJerk(u / flightT);
            air = 1;
            // Ballistic: the pelvis moves at a constant speed while the legs swing through under it.
            pOff = lean + vx * u - dist * minJerk(u / flightT);
            tuck = (travelFwd ? 0.2f : 0.08f) * amp * std::sin(kPi * u / flightT);
            leanDeg = 16.0f * (1.0f - minJerk(u / flightT));
        } else {
            float u = (tl - tFly1) / land;
            fwd += dist;
            lat += side;
            yaw += yawPerJump;
            y = u < 0.4f ? hermite(u / 0.4f, 0.0f, -v0, -landDrop, 0.0f, 0.4f * land)
                         : -landDrop * (1.0f - minJerk((u - 0.4f) / 0.6f));
            pOff = hermite(std::min(1.0f, u / 0.6f), -lean, vx, 0.0f, 0.0f, 0.6f * land);
        }
        // Horizontal travel needs the pelvis to lead a little before take-off.
        float crouch = std::clamp(-y / drop, 0.0f, 1.2f);
        Pose p = base;
        const quat spin = yawRotation(yaw);
        const vec3 centre(base.root.x + lat, 0.0f, base.root.z + fwd);
        p.root = vec3(centre.x, standY + y, centre.z) + spin * vec3(0.0f, 0.0f, pOff);
        p.rot[Pelvis] = spin * anat::rot(Pelvis, Dof::Flexion, (travelFwd ? 28.0f : 22.0f) * crouch + leanDeg);
        p.rot[Spine1] = anat::rot(Spine1, Dof::Flexion, 8.0f * crouch);
        p.rot[Spine2] = anat::rot(Spine2, Dof::Flexion, 4.0f * crouch);
        p.rot[Neck] = anat::rot(Neck, Dof::Flexion, -14.0f * crouch);
        p.rot[Head] = anat::rot(Head, Dof::Flexion, -6.0f * crouch);
        // Arms: back in the crouch, up through the push, down for the landing.
        float armT = tl;
        // Forward: the arms drive forward at take-off and stay forward to balance the landing.
        float swing = travelFwd ? keyframes(armT, {{0.0f, 0.0f}, {0.8f * prep, -55.0f}, {tFly0, 95.0f}, {tFly0 + 0.5f * flightT, 115.0f * std::min(amp, 1.1f)},
                                                   {tFly1 + 0.15f, 60.0f}, {cycle, 0.0f}})
                                : keyframes(armT, {{0.0f, 0.0f}, {0.8f * prep, -35.0f}, {tFly0 + 0.5f * flightT, 125.0f * std::min(amp, 1.1f)},
                                                   {tFly1 + 0.1f, 25.0f}, {cycle, 0.0f}});
        for (int s = 0; s < 2; ++s) {
            Side sd = s == 0 ? Side::Left : Side::Right;
            vec3 a = centre + spin * (feet[s] - vec3(base.root.x, 0.0f, base.root.z));
            a.y = feet[s].y;
            if (air) a.y += std::max(0.0f, y) * 0.9f + tuck;  // the legs tuck in flight
            legIK(sk, p, sd, a, spin * vec3(0.15f * sideSign(sd), 0, 1));
            float pitch = air ? -18.0f * std::min(1.0f, y / std::max(height, 0.01f)) : 0.0f;
            setFootOrientation(p, sd, yaw, pitch);
            int sh = sideJoint(sd, LeftShoulder);
            p.rot[sh] = glm::angleAxis(deg2rad(-swing), vec3(1, 0, 0)) * anat::rot(sh, Dof::Abduction, -74.0f);
            p.rot[sh + 2] = anat::rot(sh + 2, Dof::Flexion, 15.0f + 0.12f * std::fabs(swing));
        }
        m.frames.push_back(p);
    }
}

// Hopping on one foot: the other knee is held up; each hop is a ballistic flight (~12 cm of
// pelvis rise, the stance foot tucking up under it for ~25 cm of clearance) and a ground phase in
// which the stance knee absorbs the landing and pushes off again. The pelvis height is one C1
// curve (Hermite ground phases matched to the take-off speed), so nothing pops.
void hop(GenContext& c, Motion& m) {
    const Skeleton& sk = c.skel;
    Side stand = c.spec.params.side.value_or(Side::Right) == Side::Left ? Side::Left : Side::Right;
    if (c.spec.params.side == Side::Both) stand = Side::Right;
    Side free = stand == Side::Left ? Side::Right : Side::Left;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 60) : -1;
    const float g = 9.81f, tempo = std::clamp(speedParam(c), 0.5f, 2.0f);
    const float rise = std::clamp(0.12f * c.var.amp * c.spec.params.amplitude.value_or(1.0f), 0.05f, 0.2f);
    const float tuck = 0.11f * c.var.jitter(1.0f, 0.15f);  // the stance foot draws up in flight
    const float v0 = std::sqrt(2.0f * g * rise), Tf = 2.0f * v0 / g;
    const float Tg = 0.24f / tempo, prep = 0.3f, settle = 0.35f;
    const float lead = 0.35f, period = Tf + Tg;
    if (n < 0) n = std::max(1, static_cast<int>((c.duration - lead - prep - settle + Tg) / period));
    n = std::min(n, std::max(1, static_cast<int>((c.duration - lead - prep - settle + Tg) / period)));
    // Travel per hop along the asked direction ("hop sideways to the right", "hop backwards").
    const auto dir = c.spec.params.direction;
    const vec3 adv = dir == Direction::Forward ? vec3(0, 0, 0.3f) : dir == Direction::Backward ? vec3(0, 0, -0.2f)
                     : dir == Direction::Left  ? vec3(0.25f, 0, 0) : dir == Direction::Right ? vec3(-0.25f, 0, 0) : vec3(0.0f);
    Pose base = neutralStance(sk);
    auto j0 = jointPositions(sk, c.start);
    int sa = sideJoint(stand, LeftAnkle);
    vec3 foot = j0[sa];
    foot.y = sk.restPositions()[LeftAnkle].y;
    const float tEnd = lead + prep + n * Tf + (n - 1) * Tg;  // last landing
    for (int f = 0; f < c.frames; ++f) {
        float t = c.t(f);
        float lift = minJerk(t / lead);  // raise the free leg, shift weight over the stance foot
        float endF = 1.0f - minJerk((t - tEnd - settle) / 0.35f);
        lift = std::min(lift, endF);
        float y = 0.0f, air = 0.0f;
        vec3 z(0.0f);
        float ht = t - lead;
        if (ht < 0.0f) {
        } else if (ht < prep) {  // the first push-off: dip and drive up to the take-off speed
            float u = ht / prep;
            y = (u * u * u - u * u) * v0 * prep;
        } else if (t < tEnd) {
            float tt = ht - prep;
            int k = static_cast<int>(std::floor(tt / period));
            float tl = tt - k * period;
            z = adv * static_cast<float>(k);
            if (tl < Tf) {
                y = v0 * tl - 0.5f * g * tl * tl;
                air = 1.0f;
                z += adv * minJerk(tl / Tf);
            } else {  // ground: land at -v0, absorb, push off at +v0
                float u = (tl - Tf) / Tg;
                y = -v0 * Tg * u * (1.0f - u);
                z += adv;
            }
        } else {  // the last landing is absorbed and the body comes to rest
            float u = clamp01((t - tEnd) / settle);
            y = (u * u * u - 2 * u * u + u) * (-v0 * settle);
            z = adv * static_cast<float>(n);
        }
        Pose p = base;
        vec3 shift = vec3(foot.x * 0.8f * lift, 0, 0);
        p.root = vec3(base.root.x + shift.x + z.x, base.root.y - 0.03f * lift + y, base.root.z + z.z);
        float crouch = std::max(0.0f, -y) / 0.1f;
        p.rot[Pelvis] = glm::angleAxis(deg2rad(4.0f * lift + 10.0f * crouch), vec3(1, 0, 0));
        p.rot[Spine1] = anat::rot(Spine1, Dof::LateralBend, -4.0f * sideSign(stand) * lift) * anat::rot(Spine1, Dof::Flexion, 4.0f * crouch);
        const float up = air * std::max(0.0f, y) / rise;  // 0 at take-off and landing, 1 at the top
        vec3 a = foot + vec3(z.x, std::max(0.0f, y) + tuck * up, z.z);
        legIK(sk, p, stand, a, vec3(0, 0, 1));
        setFootOrientation(p, stand, 0.0f, -18.0f * up);
        int hip = sideJoint(free, LeftHip);
        p.rot[hip] = anat::joint3(hip, (45.0f + 10.0f * air) * lift, 4.0f, 0.0f);
        p.rot[hip + 3] = anat::rot(hip + 3, Dof::Flexion, 80.0f * lift);
        p.rot[hip + 6] = anat::rot(hip + 6, Dof::Flexion, -20.0f * lift);
        // The arms go out for balance and lift with each take-off.
        for (Side sd : {Side::Left, Side::Right}) {
            int sh = sideJoint(sd, LeftShoulder);
            float out = (30.0f + 12.0f * up) * lift;
            p.rot[sh] = anat::rot(sh, Dof::Abduction, -74.0f + out);
            p.rot[sh + 2] = anat::rot(sh + 2, Dof::Flexion, 25.0f + 15.0f * crouch);
        }
        m.frames.push_back(p);
    }
}

}  // namespace

Generator makeGaitGenerator(const std::string& id, const GaitTable& t) {
    const GaitAction* a = t.action(id);
    if (!a || !t.preset(a->preset)) return {};
    using Fn = void (*)(const GaitAction&, const GaitTable&, GenContext&, Motion&);
    Fn fn = id == "skip" ? skip : id == "side_step" ? sideStep : id == "climb_stairs" ? stairs : id == "step" ? step : travel;
    if (id == "turn" || id == "spin") {
        float deg = id == "turn" ? 90.0f : 360.0f;
        return [a, &t, deg](GenContext& c, Motion& m) { turn(*a, t, c, m, deg); };
    }
    return [a, &t, fn](GenContext& c, Motion& m) { fn(*a, t, c, m); };
}

void registerLocomotion(std::vector<std::pair<std::string, Generator>>& out) {
    out.push_back({"idle", idle});
    for (const char* id : {"walk", "run", "jog", "march", "sneak", "limp", "skip", "side_step", "climb_stairs", "turn", "spin",
                           "step"}) {
        Generator g = makeGaitGenerator(id, gaitTable());
        if (!g) {
            std::fprintf(stderr, "marionette: built-in actions/gaits.json has no gait for '%s'\n", id);
            std::abort();  // programmer error: the asset is compiled in
        }
        out.push_back({id, std::move(g)});
    }
    out.push_back({"jump", jump});
    out.push_back({"hop", hop});
}

}  // namespace mar::synth
