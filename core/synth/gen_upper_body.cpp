// Upper-body actions: gestures, reaches, head and torso movements (DESIGN §5).
// Every generator layers its action on the start pose through gesture::Kit/Body: the trunk and
// head add to the start's rotations, arm targets live in chest-local outward coordinates (see
// gesture_kit.h) so one set of numbers serves both sides, and the hand paths are keyed in seconds
// with overshoot-free cubic / minimum-jerk timing. Gestures rise from the relaxed arm, act, and
// return to it, then hold still for the next clip; pose actions (raise/lower arm, t/a-pose, cross
// arms, hands on hips, carry) hold their pose to the end.
#include <algorithm>
#include <cmath>

#include "core/motion/kinematics.h"
#include "core/rig/anatomy.h"
#include "core/rig/leg_fk.h"
#include "core/synth/gesture_kit.h"
#include "core/synth/synth.h"

namespace mar::synth {
namespace {
using namespace gesture;

constexpr float kTwoPi = 2.0f * kPi;
constexpr float kReach = 0.50f;  // comfortable near-straight reach (upper arm + forearm = 0.515 m)

// Rise over [a0, a1], act, return over [r0, r1] (r1 = end of motion before the settle).
struct Env {
    float a0, a1, r0, r1;
    float operator()(float t) const { return envelope(t, a0, a1, r0, r1); }
    float window() const { return std::max(0.0f, r0 - a1); }
};

Env gestureEnv(const Kit& k, float rise, float fall, float t0 = 0.05f) {
    float e = k.end();
    rise /= k.tempo;
    fall /= k.tempo;
    float avail = std::max(0.2f, e - t0);
    float sc = std::min(1.0f, 0.8f * avail / (rise + fall));
    rise *= sc;
    fall *= sc;
    return {t0, t0 + rise, e - fall, e};
}

// Rises and holds to the end (pose actions).
Env holdEnv(const Kit& k, float rise, float t0 = 0.05f) {
    rise = std::min(rise / k.tempo, 0.75f * std::max(0.2f, k.end() - t0));
    return {t0, t0 + rise, 1e9f, 1e9f};
}

// Squeezes a keyed timeline whose natural length `last` does not fit before the end.
void fitTimes(std::initializer_list<float*> ts, float last, float e) {
    if (last <= e || last <= 0.0f) return;
    float f = e / last;
    for (float* t : ts) *t *= f;
}

float upperArmLen(const Kit& k) { return glm::length(k.c.skel.offsets[LeftElbow]); }
float forearmLen(const Kit& k) { return glm::length(k.c.skel.offsets[LeftWrist]); }

// Outward sign of a world lateral direction for an arm: +1 when world +X (the character's
// left) is that arm's outward side.
float outwardOfWorldX(Side arm, float worldX) { return worldX * sideSign(arm); }

// Elevation (deg) of a reach/raise for a target height; `def` when none was asked for.
float elevationFor(std::optional<TargetHeight> h, float def) {
    if (!h) return def;
    switch (*h) {
        case TargetHeight::Floor: return -70.0f;
        case TargetHeight::Knee: return -60.0f;
        case TargetHeight::Waist: return -38.0f;
        case TargetHeight::Chest: return -15.0f;
        case TargetHeight::Shoulder: return 0.0f;
        case TargetHeight::Head: return 32.0f;
        case TargetHeight::Overhead: return 70.0f;
    }
    return def;
}

vec3 dirOf(float elevDeg, float azimuthOutDeg) {  // outward coords: azimuth 0 = forward, 90 = outward
    float e = deg2rad(elevDeg), a = deg2rad(azimuthOutDeg);
    return {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
}

// ------------------------------------------------------------------ torso and head

void genBend(Kit& k, Motion& m) {
    Direction d = k.direction().value_or(Direction::Forward);
    Env env = gestureEnv(k, 1.0f, 1.0f);
    float hold = k.c.var.uniform(-0.04f, 0.04f);
    float F = 0, L = 0;
    if (d == Direction::Backward) F = -28.0f * k.amp;
    else if (d == Direction::Left) L = 32.0f * k.amp;
    else if (d == Direction::Right) L = -32.0f * k.amp;
    else F = std::clamp(72.0f * k.amp, 20.0f, 95.0f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        // A slow extra sink during the hold: the trunk hangs rather than freezes.
        float sink = 1.0f + (hold + 0.04f) * window(t, env.a1, env.r0, 0.3f);
        b.spine(F * w * sink, L * w, 0.0f);
        b.head(F > 0 ? 12.0f * w : -0.4f * F * w, -0.3f * L * w, 0.0f);
    });
}

void genLean(Kit& k, Motion& m) {
    Direction d = k.direction().value_or(Direction::Forward);
    Env env = gestureEnv(k, 0.8f, 0.8f);
    float F = 0, L = 0;
    // "lean a little" is still a visible lean: at least 0.9 of the normal one (a real walk's
    // trunk already tilts ~5 deg, calibration in core/metrics/semantic_calibration).
    float a = std::max(k.amp, 0.9f) * k.c.var.uniform(0.9f, 1.1f);
    if (d == Direction::Backward) F = -20.0f * a;
    else if (d == Direction::Left) L = 22.0f * a;
    else if (d == Direction::Right) L = -22.0f * a;
    else F = 26.0f * a;
    float swayPh = k.c.var.phase;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float sway = 1.5f * std::sin(kTwoPi * (t / 2.7f + swayPh)) * window(t, env.a1, env.r0, 0.4f);
        b.spine(F * w + (F != 0 ? sway : 0.0f), L * w + (L != 0 ? sway : 0.0f), 0.0f);
        b.head(-0.45f * F * w, -0.45f * L * w, 0.0f);  // keep the gaze roughly level
    });
}

void genBow(Kit& k, Motion& m) {
    // A bow is a hip hinge (Bandai bow, side view): the pelvis tips forward and shifts back ~6 cm
    // over planted feet, the back stays fairly flat (trunk ~34 deg, the head ~50 cm from where it
    // stood relative to the pelvis) and the head stays nearly in line with it, not dropped.
    const float tilt = std::clamp(52.0f * k.amp, 20.0f, 80.0f);  // trunk pitch, hip + spine
    // Seeded style: how much of the bow comes from the hips, how much the back rounds, the gaze.
    const float hingeFrac = k.c.var.uniform(0.55f, 0.7f);
    const float H = hingeFrac * tilt, F = 1.15f * (1.0f - hingeFrac) * tilt;
    const float headF = k.c.var.uniform(-2.0f, 8.0f) * std::min(k.amp, 1.3f);
    // Nobody bows perfectly square: the hips and the shoulder line turn a degree or two as the
    // weight settles (real: pelvis 1.5 deg, shoulders 3 deg, 5-95% range).
    const float yawP = 1.45f * k.c.var.uniform(0.95f, 1.05f), yawS = 0.9f * k.c.var.uniform(0.95f, 1.05f);
    const float ph = k.c.var.phase;
    Env env = gestureEnv(k, 0.5f, 0.65f);
    // Hold at the bottom about half a second, the rest of the time stays upright.
    float holdS = std::min(0.5f / k.tempo, 0.3f * env.window());
    float down0 = std::max(env.a0, env.r0 - holdS - (env.a1 - env.a0));
    Env bow{down0, down0 + (env.a1 - env.a0), env.r0, env.r1};
    // The arms hang straight down from the shoulders (or, seeded, the hands clasp in front of the
    // thighs) instead of turning with the chest; the pelvis shifts back to balance the trunk and
    // the knees soften a little (real peak knee flexion 16 deg).
    const bool clasp = k.c.var.uniform(0.0f, 1.0f) < 0.45f;
    const float back = k.c.var.uniform(0.055f, 0.07f) * std::min(k.amp, 1.3f);
    const float sink = k.c.var.uniform(0.016f, 0.022f) * std::min(k.amp, 1.3f);
    const Skeleton& sk = k.c.skel;
    const auto j0 = jointPositions(sk, k.c.start);
    const auto g0 = globalRotations(k.c.start);
    float reach[2];
    for (int s = 0; s < 2; ++s) {
        int hip = s == 0 ? LeftHip : RightHip;
        float l1 = glm::length(sk.offsets[hip + 3]), l2 = glm::length(sk.offsets[hip + 6]);
        reach[s] = std::min(glm::length(j0[hip] - j0[hip + 6]), 0.999f * (l1 + l2));
    }
    const vec3 fwdDir = g0[Pelvis] * vec3(0, 0, 1);
    k.run(m, [&](Body& b, float t) {
        float w = bow(t);
        Pose& p = b.pose();
        p.root = k.c.start.root - fwdDir * (back * w) - vec3(0.0f, sink * w, 0.0f);
        float on = window(t, env.a0, env.r1, 0.4f);
        float turnP = yawP * on * std::sin(kTwoPi * (t / 1.7f + ph));
        float turnS = yawS * on * std::sin(kTwoPi * (t / 1.3f + 0.6f * ph + 0.25f));
        p.rot[Pelvis] = normalizeSafe(glm::angleAxis(deg2rad(turnP), vec3(0, 1, 0)) * k.c.start.rot[Pelvis] *
                                      anat::rot(Pelvis, anat::Dof::Flexion, H * w));
        // Lower the pelvis until both ankles are within the legs' start reach, then re-solve the
        // legs onto the planted ankles with the feet keeping their global orientation.
        JointPositions jp;
        std::array<quat, kNumJoints> gl;
        rig::legChainFK(sk, p, jp, gl);
        float drop = 0.0f;
        for (int s = 0; s < 2; ++s) {
            int hip = s == 0 ? LeftHip : RightHip, ak = hip + 6;
            vec3 d = jp[hip] - j0[ak];
            float h2 = reach[s] * reach[s] - d.x * d.x - d.z * d.z;
            if (h2 > 0.0f && d.y > std::sqrt(h2)) drop = std::max(drop, d.y - std::sqrt(h2));
        }
        p.root.y -= drop;
        for (Side sd : {Side::Left, Side::Right}) {
            int ak = sideJoint(sd, LeftAnkle);
            legIK(sk, p, sd, j0[ak], fwdDir);
            rig::legChainFK(sk, p, jp, gl);
            p.rot[ak] = normalizeSafe(glm::inverse(gl[ak - 3]) * g0[ak]);
        }
        b.spine(F * w, 0.0f, turnS);
        b.head(headF * w, 0.0f, -0.5f * turnS);
        for (Side s : {Side::Left, Side::Right}) {
            vec3 sh = b.chestPoint(s, k.shoulder);
            // Hanging arms fall a little back towards the thighs (real wrist travel 0.18 m).
            vec3 target = sh + vec3(-0.04f * sideSign(s), -0.5f, -0.08f);
            if (clasp) target = p.root + vec3(0.025f * sideSign(s), -0.12f, 0.2f);
            b.arm(s, sweep(k.rest(s), b.armVecToWorld(s, target), w), mixDir(k.restP(s), vec3(0.4f, -0.6f, -0.6f), w));
        }
    });
}

void genTwist(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.35f, 0.35f);
    int n = k.reps(env.window(), 0.55f * k.tempo, 1);
    float R = std::clamp(50.0f * k.amp * k.c.var.uniform(0.85f, 1.15f), 10.0f, 80.0f);
    float follow = k.c.var.uniform(0.1f, 0.45f), bendF = k.c.var.uniform(-3.0f, 6.0f);
    float sgn = k.direction() == Direction::Right ? -1.0f : 1.0f;
    k.run(m, [&](Body& b, float t) {
        float a = window(t, env.a0, env.r1, 0.35f);
        float ph = std::clamp((t - env.a0) / (env.r1 - env.a0), 0.0f, 1.0f) * n;
        float r = sgn * R * a * std::sin(kTwoPi * ph);
        b.spine(bendF * a, 0.0f, r);
        b.head(0.0f, 0.0f, follow * r);
    });
}

void genLook(Kit& k, Motion& m) {
    Direction d = k.direction().value_or(Direction::Around);
    float a = k.amp * k.c.var.uniform(0.92f, 1.08f);
    float yaw = std::clamp(62.0f * a, 15.0f, 120.0f), pitch = 0.0f;
    if (d == Direction::Right) yaw = -yaw;
    else if (d == Direction::Up) pitch = -32.0f * a, yaw = 0.0f;
    else if (d == Direction::Down) pitch = 38.0f * a, yaw = 0.0f;
    else if (d != Direction::Left && d != Direction::Around) yaw = 0.0f, pitch = 6.0f;  // forward: settle the gaze
    Env env = gestureEnv(k, 0.55f, 0.55f);
    FTrack yawT, pitchT;
    if (d == Direction::Around) {
        float e = k.end(), y = std::fabs(yaw);
        float first = k.c.var.uniform(0.0f, 1.0f) < 0.5f ? 1.0f : -1.0f;
        yawT.key(0.05f, 0).key(0.3f * e, first * y).key(0.42f * e, first * y).key(0.72f * e, -first * y)
            .key(0.8f * e, -first * y).key(e, 0);
        pitchT.key(0.05f, 0).key(0.3f * e, -4).key(0.72f * e, 3).key(e, 0);
    }
    k.run(m, [&](Body& b, float t) {
        if (d == Direction::Around) {
            b.head(pitchT.at(t), 0.0f, yawT.at(t));
        } else {
            float w = env(t);
            b.head(pitch * w, 0.06f * yaw * w, yaw * w);  // a slight tilt goes with the turn
        }
    });
}

void genNod(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.2f, 0.25f, k.c.var.uniform(0.05f, 0.2f));
    int n = k.reps(env.window() + 0.2f, 1.6f * k.tempo, 1);
    float span = env.r1 - env.a0;
    float A = std::clamp(16.0f * k.amp * k.c.var.uniform(0.8f, 1.25f), 4.0f, 35.0f);
    float turn = k.c.var.uniform(-8.0f, 8.0f);
    k.run(m, [&](Body& b, float t) {
        float on = window(t, env.a0, env.r1, 0.3f);
        float ph = std::clamp((t - env.a0) / span, 0.0f, 1.0f) * n;
        float decay = 1.0f - 0.25f * std::clamp((t - env.a0) / span, 0.0f, 1.0f);  // later nods smaller
        float f = A * decay * 0.5f * (1.0f - std::cos(kTwoPi * ph));
        b.head(f - 2.0f * std::sin(kTwoPi * ph) * on, 0.0f, turn * on);
    });
}

void genShakeHead(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.2f, 0.25f);
    int n = k.reps(env.window() + 0.2f, 1.5f * k.tempo, 1);
    float span = env.r1 - env.a0;
    float A = std::clamp(30.0f * k.amp, 8.0f, 60.0f);
    k.run(m, [&](Body& b, float t) {
        float u = std::clamp((t - env.a0) / span, 0.0f, 1.0f);
        float a = std::sin(kPi * u);  // grows then fades
        float r = A * std::sqrt(a) * std::sin(kTwoPi * n * u);
        b.head(3.0f * a, 0.0f, r);
    });
}

// ------------------------------------------------------------------ arm poses

void genRaiseArm(Kit& k, Motion& m) {
    Direction d = k.direction().value_or(Direction::Up);
    if (k.height() == TargetHeight::Overhead && (d == Direction::Forward || d == Direction::Left || d == Direction::Right))
        d = Direction::Up;
    Env env = holdEnv(k, 0.9f);
    float L = kReach * k.c.var.uniform(0.95f, 1.0f);
    float jit = k.c.var.uniform(-6.0f, 6.0f);
    struct Goal {
        ArmPath path;
        float elev = 0, prot = 0;
    };
    std::vector<std::pair<Side, Goal>> goals;
    for (Side s : k.arms()) {
        Goal g;
        g.path.key(env.a0, k.rest(s), k.restP(s));
        if (d == Direction::Up) {
            g.path.key(0.5f * (env.a0 + env.a1), L * dirOf(5.0f, 45.0f + jit), vec3(0.2f, -1.0f, -0.3f));
            g.path.key(env.a1, L * dirOf(78.0f + 0.5f * jit, 20.0f), vec3(1.0f, 0.1f, -0.3f));
            g.elev = 15.0f;
        } else if (d == Direction::Left || d == Direction::Right) {
            g.path.key(env.a1, L * dirOf(elevationFor(k.height(), 0.0f) + jit, 82.0f), vec3(0.0f, -0.4f, -1.0f));
            g.elev = 6.0f;
        } else if (d == Direction::Backward) {
            g.path.key(env.a1, L * dirOf(-45.0f + jit, 170.0f), vec3(0.3f, -0.2f, 1.0f));
        } else {
            float e = d == Direction::Down ? -45.0f : elevationFor(k.height(), 0.0f);
            g.path.key(env.a1, L * dirOf(e + jit, 6.0f), vec3(0.5f, -1.0f, 0.0f));
            g.prot = 6.0f;
        }
        goals.push_back({s, std::move(g)});
    }
    float ph = k.c.var.phase;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        for (auto& [s, g] : goals) {
            vec3 v, pole;
            g.path.at(t, v, pole);
            v.y += 0.006f * std::sin(kTwoPi * (t / 3.1f + ph)) * w;  // holding an arm up is never perfectly still
            b.collar(s, g.elev * w, g.prot * w);
            b.arm(s, v, pole);
        }
    });
}

void genLowerArm(Kit& k, Motion& m) {
    Env env = holdEnv(k, 1.0f);
    float ph = k.c.var.phase;
    // Where the arms come to rest differs a little from seed to seed (hang, elbow softness).
    float hang = k.c.var.uniform(-7.0f, 7.0f), soft = k.c.var.uniform(0.95f, 1.0f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float sway = 2.0f * std::sin(kTwoPi * (t / 3.4f + ph)) * smooth((t - env.a1) / 0.6f);
        for (Side s : k.arms()) {
            int i = s == Side::Right;
            vec3 r = glm::angleAxis(deg2rad(sway + hang), vec3(1, 0, 0)) * k.rest(s) * soft;
            b.collar(s, 0.0f);
            b.arm(s, sweep(k.startVec[i], r, w), mixDir(k.startPole[i], k.restP(s), w));
        }
    });
}

void genCanonical(Kit& k, Motion& m, float shoulderAbd) {
    float dur = std::min(k.c.var.uniform(0.6f, 1.0f) / k.tempo, 0.7f * k.end());
    k.run(m, [&](Body& b, float t) {
        float w = minJerk((t - 0.05f) / dur);
        Pose& p = b.pose();
        for (Side s : {Side::Left, Side::Right}) {
            for (int jl : {LeftCollar, LeftShoulder, LeftElbow, LeftWrist, LeftHand}) {
                int jj = sideJoint(s, jl);
                quat goal = jl == LeftShoulder ? anat::rot(jj, anat::Dof::Abduction, shoulderAbd) : quat(1, 0, 0, 0);
                p.rot[jj] = slerpShortest(k.c.start.rot[jj], goal, w);
            }
        }
    });
}

void genCrossArms(Kit& k, Motion& m) {
    Env env = holdEnv(k, 1.1f);
    float h = k.c.var.uniform(-0.02f, 0.02f);
    bool leftOver = k.c.var.uniform(0.0f, 1.0f) < 0.5f;  // which forearm lies on top
    ArmPath path[2];
    for (Side s : {Side::Left, Side::Right}) {
        bool over = (s == Side::Left) == leftOver;
        // The outer forearm lies in front and a little lower, the inner one against the chest
        // and higher, so the two cross with a forearm's thickness between them.
        vec3 goal = over ? vec3(-0.07f, -0.035f + h, 0.25f) : vec3(-0.08f, 0.05f + h, 0.165f);
        ArmPath& p = path[s == Side::Right];
        float mid = env.a0 + 0.55f * (env.a1 - env.a0);
        p.key(env.a0, k.rest(s), k.restP(s));
        p.key(mid, k.pt(vec3(0.12f, -0.16f + (over ? 0.05f : 0.0f), over ? 0.36f : 0.3f)), vec3(0.5f, -1.0f, -0.2f));
        p.key(env.a1, k.pt(goal), vec3(0.55f, -1.0f, 0.05f));
    }
    float ph = k.c.var.phase;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float breath = 0.004f * std::sin(kTwoPi * (t / 3.8f + ph));
        for (Side s : {Side::Left, Side::Right}) {
            vec3 v, pole;
            path[s == Side::Right].at(t, v, pole);
            v.y += breath * w;
            b.arm(s, v, pole);
            b.palm(s, {0.0f, 0.0f, -1.0f}, w);
            b.wrist(s, 30.0f * w, 0.0f);  // hands wrap round the other arm
        }
    });
}

void genHandsOnHips(Kit& k, Motion& m) {
    Env env = holdEnv(k, 0.9f);
    float h = k.c.var.uniform(-0.015f, 0.02f), back = k.c.var.uniform(-0.02f, 0.02f);
    float ph = k.c.var.phase;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        for (Side s : {Side::Left, Side::Right}) {
            vec3 goal = b.armVecToPelvis(s, vec3(0.19f, 0.09f + h, 0.0f + back));
            vec3 mid = k.pt(vec3(0.30f, -0.2f, 0.05f));  // elbows swing out before the hands settle
            float w1 = clamp01(w * 1.6f), w2 = clamp01(w * 1.6f - 0.6f);
            vec3 v = sweep(sweep(k.rest(s), mid, w1), goal, w2);
            v.y += 0.003f * std::sin(kTwoPi * (t / 3.6f + ph)) * w;
            b.arm(s, v, mixDir(k.restP(s), vec3(1.0f, 0.1f, -0.55f), w));
            b.palm(s, {-1.0f, 0.0f, 0.0f}, w);
        }
    });
}

void genCarry(Kit& k, Motion& m) {
    Env env = holdEnv(k, 0.8f);
    // Upper arms hang, forearms level: elbows near 90 degrees under an object held at the waist.
    float wid = k.c.var.uniform(0.15f, 0.2f), hgt = k.c.var.uniform(-0.13f, -0.06f), dep = k.c.var.uniform(0.26f, 0.31f);
    float ph = k.c.var.phase;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        vec3 goal = k.pt(vec3(wid, hgt + 0.005f * std::sin(kTwoPi * (t / 2.2f + ph)) * w, dep));
        for (Side s : {Side::Left, Side::Right}) {
            b.arm(s, sweep(k.rest(s), goal, w), mixDir(k.restP(s), vec3(0.2f, -1.0f, -0.6f), w));
            b.palm(s, {-1.0f, 0.25f, 0.0f}, w);
        }
    });
}

// ------------------------------------------------------------------ gestures

void genWave(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.55f, 0.55f);
    float win = env.window();
    // Whole cycles in the window at 1.6-2.0 Hz (real waves: 1-2 Hz); a count overrides.
    int n = k.reps(win, 1.8f * k.tempo, 1);
    if (!k.c.spec.params.count)
        n = std::max({1, static_cast<int>(std::ceil(win * 1.6f)), std::min(n, static_cast<int>(std::floor(win * 2.0f)))});
    float hz = std::clamp(n / std::max(win, 0.1f), 0.6f, 3.2f);
    float A = std::clamp(24.0f * k.amp, 8.0f, 45.0f);
    float lift = k.height() == TargetHeight::Overhead ? 35.0f : 0.0f;
    // Upper arm above horizontal: real waves (Bandai capture) hold the wrist ~0.45 m above the
    // shoulder; 12-28 degrees of elevation with the forearm up puts it ~0.3-0.4 m above.
    float elev = k.c.var.uniform(12.0f, 28.0f) + lift;
    float fwd = k.c.var.uniform(18.0f, 32.0f);          // upper arm forward of the frontal plane
    float lean = k.c.var.uniform(6.0f, 16.0f);          // forearm tilted forward of vertical
    float L1 = upperArmLen(k), L2 = forearmLen(k);
    vec3 ua = dirOf(elev, 90.0f - fwd);
    // Two hands: not mirrored. The second arm rises a little later, waves out of phase and a
    // little lower or higher (seeded); on the way up each arm leads with the elbow (the arm is
    // shorter mid-transit: the elbow bends) instead of swinging up straight through the T-pose.
    const std::vector<Side> arms = k.arms();
    const float lag = k.c.var.uniform(0.05f, 0.12f), phaseOff = k.c.var.uniform(0.15f, 0.35f);
    const float elevOff = k.c.var.uniform(-8.0f, 8.0f);
    k.run(m, [&](Body& b, float t) {
        for (size_t ai = 0; ai < arms.size(); ++ai) {
            Side sd = arms[ai];
            const bool second = ai == 1;
            float ta = second ? t - lag : t;
            float w = env(ta);
            float osc = window(ta, env.a1 - 0.15f, env.r0 + 0.15f, 0.3f);
            float s = std::sin(kTwoPi * hz * (t - env.a1) - (second ? kTwoPi * phaseOff : 0.0f));
            float phi = deg2rad(8.0f + A * osc * s);
            vec3 fa(std::sin(phi), std::cos(phi) * std::cos(deg2rad(lean)), std::cos(phi) * std::sin(deg2rad(lean)));
            vec3 uaS = second ? dirOf(elev + elevOff, 90.0f - fwd) : ua;
            vec3 target = L1 * uaS + L2 * fa;
            vec3 v = sweep(k.rest(sd), target, w) * (1.0f - 0.22f * std::sin(kPi * w));  // elbow bends in transit
            b.collar(sd, 6.0f * w);
            b.arm(sd, v, mixDir(k.restP(sd), uaS, w));
            b.palm(sd, {0.0f, 0.0f, 1.0f}, w);
            // The hand lags the forearm a little: ulnar/radial deviation out of phase.
            b.wrist(sd, -8.0f * w, 12.0f * osc * std::sin(kTwoPi * hz * (t - env.a1) - 0.8f));
        }
    });
}

void genClap(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.45f, 0.5f);
    int n = k.reps(env.window(), 2.2f * k.tempo, 1);
    float per = env.window() / std::max(n, 1);
    float h = k.c.var.uniform(-0.03f, 0.04f), z = k.c.var.uniform(0.27f, 0.33f);
    // "clap overhead" / "above the head": the hands meet above the head, a little in front.
    const auto level = k.c.spec.params.height;
    if (level == TargetHeight::Overhead) h += 0.6f, z = 0.12f;
    else if (level == TargetHeight::Head) h += 0.35f, z = 0.2f;
    vec3 closed(0.028f, 0.03f + h, z);
    vec3 open(std::clamp(0.2f * k.amp, 0.1f, 0.32f), 0.06f + h, z - 0.03f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float sep = 1.0f;
        if (t > env.a1 && t < env.r0) sep = 0.5f + 0.5f * std::cos(kTwoPi * (t - env.a1) / per);
        vec3 p = glm::mix(closed, open, sep);
        for (Side s : {Side::Left, Side::Right}) {
            b.arm(s, sweep(k.rest(s), k.pt(p), w), mixDir(k.restP(s), vec3(0.7f, -0.7f, -0.25f), w));
            b.palm(s, {-1.0f, 0.0f, 0.1f}, w);
            b.wrist(s, 0.0f, -10.0f * w);
        }
    });
}

void genPoint(Kit& k, Motion& m) {
    Direction d = k.direction().value_or(Direction::Forward);
    Env env = gestureEnv(k, 0.6f, 0.6f);
    float jitE = k.c.var.uniform(-6.0f, 6.0f), jitA = k.c.var.uniform(-6.0f, 6.0f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        for (Side s : k.arms()) {
            vec3 dir;
            if (d == Direction::Up) dir = dirOf(70.0f + jitE, 20.0f + jitA);
            else if (d == Direction::Down) dir = dirOf(-48.0f + jitE, 15.0f + jitA);
            else if (d == Direction::Left || d == Direction::Right) {
                float out = outwardOfWorldX(s, d == Direction::Left ? 1.0f : -1.0f);
                dir = out > 0 ? dirOf(4.0f + jitE, 78.0f + jitA) : dirOf(4.0f + jitE, -50.0f + jitA);
            } else dir = dirOf(elevationFor(k.height(), 4.0f) + jitE, 8.0f + jitA);
            // A small settle after arriving, like a real point "lands".
            float land = 0.015f * std::sin(kTwoPi * 2.0f * (t - env.a1)) * window(t, env.a1, env.a1 + 0.5f, 0.2f);
            vec3 v = kReach * dir + vec3(0, land, 0);
            b.arm(s, sweep(k.rest(s), v, w), mixDir(k.restP(s), vec3(0.4f, -1.0f, -0.3f), w));
            b.palm(s, {0.0f, -1.0f, 0.0f}, 0.6f * w);
        }
    });
}

// Shared by punch and box: guard, fast min-jerk extension (~0.15 s), short hold, retraction.
// `stance` (the punch on its own): the legs step into a staggered stance too — the lead foot
// (opposite the first punching hand) forward, knees bent, the hips bladed towards the rear
// side — and each punch turns the hips and drives the pelvis onto the front foot (real punches:
// pelvis yaw 35-54 deg, knees 54-84 deg). The legs are the catalog's optional parts: a
// composer gives them to a walk on another lane, and synthesize() holds them when not driven.
void punchSeries(Kit& k, Motion& m, const std::vector<Side>& order, float period, bool boxing, bool stance) {
    Env env = gestureEnv(k, 0.45f, 0.45f);
    float win = env.window();
    int n = k.reps(win, 1.0f / period, 1);
    float per = win / std::max(n, 1);
    float ext = std::min(0.15f / k.tempo, 0.3f * per), holdS = std::min(0.06f, 0.1f * per),
          ret = std::min(0.26f / k.tempo, 0.45f * per);
    float hgt = k.c.var.uniform(-0.03f, 0.03f);
    float reach = std::clamp(0.49f * k.c.var.uniform(0.95f, 1.0f), 0.35f, 0.5f);
    vec3 guard(0.11f, 0.17f + hgt, 0.24f);
    vec3 hit = reach * glm::normalize(k.pt(vec3(0.02f, 0.15f + hgt, 0.6f)));
    // The stance, seeded: step length, depth, how bladed, how hard the hips drive.
    const Side rearHand = order.front();
    const Side leadFoot = rearHand == Side::Right ? Side::Left : Side::Right;
    const float ls = sideSign(leadFoot);
    const float stepLen = k.c.var.uniform(0.30f, 0.40f) * std::clamp(k.amp, 0.8f, 1.2f);
    // Real punches bob the pelvis ~6 cm (Bandai jab): the drive sinks it 1-2.5 cm more.
    const float sink = k.c.var.uniform(0.065f, 0.08f), driveSink = k.c.var.uniform(0.01f, 0.025f);
    const float blade = k.c.var.uniform(20.0f, 25.0f), hipTurn = k.c.var.uniform(34.0f, 40.0f) * k.amp;
    const float drive = k.c.var.uniform(0.06f, 0.09f);
    const Skeleton& sk = k.c.skel;
    const auto j0 = jointPositions(sk, k.c.start);
    const float ankleH = sk.restPositions()[LeftAnkle].y;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float rot = 0.0f, flex = 0.0f;
        std::array<float, 2> x{0.0f, 0.0f};  // extension per arm
        float eRear = 0.0f, eLead = 0.0f;
        if (t > env.a1 && t < env.r0) {
            int i = std::min(n - 1, static_cast<int>((t - env.a1) / per));
            float tl = t - env.a1 - i * per;
            float e = tl < ext ? minJerk(tl / ext) : (tl < ext + holdS ? 1.0f : 1.0f - minJerk((tl - ext - holdS) / ret));
            Side s = order[static_cast<size_t>(i) % order.size()];
            x[s == Side::Right] = e;
            // The punching shoulder drives forward: real punches turn the trunk ~30 deg.
            rot = -sideSign(s) * (boxing ? 16.0f : 26.0f) * k.amp * e;
            flex = 4.0f * e;
            (s == rearHand ? eRear : eLead) = e;
        }
        float hipYaw = 0.0f;
        if (stance) {
            Pose& p = b.pose();
            // Bladed towards the rear side in the stance; the rear hand's punch turns the hips
            // square and past it, the lead hand's jab blades them a little more.
            hipYaw = ls * (-blade * w + hipTurn * eRear - 6.0f * eLead);
            float dr = eRear + 0.5f * eLead;
            p.rot[Pelvis] = yawRotation(deg2rad(hipYaw)) * k.c.start.rot[Pelvis];
            p.root = k.c.start.root + vec3(0.0f, -(sink * w + driveSink * dr), 0.45f * stepLen * w + drive * dr);
            for (Side sd : {Side::Left, Side::Right}) {
                const int an = sideJoint(sd, LeftAnkle);
                const bool isLead = sd == leadFoot;
                vec3 a(j0[an].x, ankleH, j0[an].z);
                float heading = 0.0f;
                if (isLead) {
                    a += vec3(-ls * 0.02f * w, 0.05f * liftBump(w, 0.45f), stepLen * w);  // steps forward, a little in
                    heading = deg2rad(-ls * 8.0f * w);
                } else {
                    heading = deg2rad(-ls * 20.0f * w);  // the rear foot turns out
                }
                float kh = 0.5f * (heading + deg2rad(hipYaw));
                legIK(sk, p, sd, a, yawRotation(kh) * vec3(0.2f * sideSign(sd), 0.0f, 1.0f));
                setFootOrientation(p, sd, heading, 0.0f);
                for (int j : {sideJoint(sd, LeftHip), sideJoint(sd, LeftKnee), an}) p.rot[j] = clampToLimits(j, p.rot[j]);
            }
        }
        b.spine(flex + (boxing ? 5.0f * w : 0.0f), 0.0f, rot);
        for (Side s : order) {
            float e = x[s == Side::Right];
            // The fist goes to the target ahead while the chest turns: the hit is turned back by
            // the trunk and hip rotation (chest frame, about its vertical).
            vec3 hitS = outward(s, yawRotation(deg2rad(-rot - hipYaw)) * outward(s, hit));
            vec3 g = glm::mix(k.pt(guard), hitS, e);
            vec3 pole = glm::mix(vec3(0.5f, -1.0f, -0.2f), vec3(0.6f, -0.6f, -0.5f), e);
            b.arm(s, sweep(k.rest(s), g, w), mixDir(k.restP(s), pole, w));
            b.palm(s, glm::mix(vec3(-1.0f, 0.0f, 0.0f), vec3(0.0f, -1.0f, 0.0f), e), w);
        }
        if (stance && order.size() == 1) {
            // The other hand keeps its guard up by the jaw, close in (an optional part too): real
            // punches move the free parts 41-53 cm, the guard coming up from the hip included.
            Side o = order.front() == Side::Right ? Side::Left : Side::Right;
            b.arm(o, sweep(k.rest(o), k.pt(guard + vec3(-0.01f, -0.06f, -0.05f)), w), mixDir(k.restP(o), vec3(0.5f, -1.0f, -0.2f), w));
            b.palm(o, vec3(-1.0f, 0.0f, 0.0f), w);
        }
    });
}

void genPunch(Kit& k, Motion& m) {
    std::vector<Side> order = k.arms();
    if (order.size() > 1 && k.c.var.uniform(0.0f, 1.0f) < 0.5f) std::swap(order[0], order[1]);
    punchSeries(k, m, order, 0.7f / k.tempo, false, true);
}

void genBox(Kit& k, Motion& m) {
    std::vector<Side> order{Side::Left, Side::Right};  // jab with the lead (left) hand, then the cross
    punchSeries(k, m, order, 0.55f / k.tempo, true, false);
}

// Overhand throw over the whole body (the catalog gives it the legs and root): the weight
// goes back as the lead (glove-side) knee lifts and the arm swings down and back up; the lead
// foot strides towards the target and lands while the hand is cocked behind the head (elbow up
// at shoulder height, out and back), the hips open first, the chest follows, the hand is released
// high in front, and the arm follows through across the body to the opposite hip with the trunk
// bent forward over the lead leg and the trail heel up. Seated, the upper body throws alone.
void genThrow(Kit& k, Motion& m) {
    const Skeleton& sk = k.c.skel;
    Side s = k.side == Side::Both ? Side::Right : k.side;
    Side o = s == Side::Right ? Side::Left : Side::Right;  // glove side: the striding leg
    float sg = sideSign(s);
    float sc = std::clamp(k.T / 2.5f, 0.7f, 2.0f);
    float e = k.end();
    float tWind = 0.8f * sc / k.tempo, tCock = tWind + 0.22f / k.tempo;
    float tRel = tCock + 0.16f / k.tempo, tFol = tRel + 0.3f / k.tempo;
    float tBack = tFol + 0.9f * sc / k.tempo;
    fitTimes({&tWind, &tCock, &tRel, &tFol, &tBack}, tBack, e);
    float a = k.amp, hi = k.c.var.uniform(-0.03f, 0.04f);
    float stride = k.c.var.uniform(0.36f, 0.5f), slot = k.c.var.uniform(-0.04f, 0.04f);  // seeded arm slot
    const vec3 sh = k.shoulder;
    ArmPath arm, glove;
    arm.key(0.05f, k.rest(s), k.restP(s))
        .key(glm::mix(0.05f, tWind, 0.55f), k.pt(sh + vec3(0.2f, -0.45f, -0.2f)), vec3(0.6f, -0.6f, -0.4f))
        .key(tWind, k.pt(sh + vec3(0.3f, 0.05f + hi, -0.3f)), vec3(0.8f, -0.5f, -0.3f))
        .key(tCock, k.pt(sh + vec3(0.26f + slot, 0.26f + hi, -0.14f)), vec3(1.0f, -0.15f, -0.35f))
        .key(tRel, 0.5f * glm::normalize(k.pt(sh + vec3(0.02f, 0.2f + hi, 0.4f))), vec3(0.6f, -0.4f, -0.4f))
        .key(tFol, k.pt(vec3(-0.24f, -0.32f, 0.5f)), vec3(0.5f, -0.4f, -0.7f))
        .key(tBack, k.rest(s), k.restP(s));
    glove.key(0.05f, k.rest(o), k.restP(o))
        .key(tWind, k.pt(sh + vec3(0.0f, 0.05f, 0.42f)), vec3(0.7f, -0.7f, 0.0f))   // pointing at the target
        .key(tCock, k.pt(sh + vec3(0.05f, 0.0f, 0.4f)), vec3(0.8f, -0.6f, 0.0f))
        .key(tRel, k.pt(vec3(0.24f, -0.12f, 0.2f)), vec3(0.5f, -1.0f, -0.4f))      // pulled in to the chest
        .key(tFol, k.pt(vec3(0.3f, -0.2f, 0.12f)), vec3(0.4f, -1.0f, -0.5f))
        .key(tBack, k.rest(o), k.restP(o));
    FTrack hip, rot, flex, lat, heel;
    hip.key(0.05f, 0).key(tWind, sg * 30 * a).key(tCock, sg * 12 * a).key(tRel, -sg * 28 * a).key(tFol, -sg * 40 * a).key(tBack, -sg * 8);
    rot.key(0.05f, 0).key(tWind, sg * 22 * a).key(tCock, sg * 30 * a).key(tRel, -sg * 6 * a).key(tFol, -sg * 18 * a).key(tBack, 0);
    flex.key(0.05f, 0).key(tWind, -6 * a).key(tCock, -8 * a).key(tRel, 12 * a).key(tFol, 24 * a).key(tBack, 0);
    lat.key(0.05f, 0).key(tWind, sg * 8 * a).key(tRel, -sg * 8 * a).key(tFol, -sg * 4 * a).key(tBack, 0);
    heel.key(0.05f, 0).key(tRel, 0).key(tFol, 1).key(glm::mix(tFol, tBack, 0.7f), 0);
    // Lead foot: lifts as the weight goes back, strides towards the target, lands before the release.
    const bool standing = k.c.posture == Posture::Standing;
    JointPositions j0 = jointPositions(sk, k.c.start);
    const int ia = o == Side::Right, ib = s == Side::Right;
    const vec3 ankle0[2] = {j0[LeftAnkle], j0[RightAnkle]};
    const vec3 ball0 = solePoints(sk, k.c.start, s).toe;
    auto g0 = globalRotations(k.c.start);
    const float heading0[2] = {headingOf(g0[LeftAnkle]), headingOf(g0[RightAnkle])};
    VTrack lead, root;
    vec3 land = ankle0[ia] + vec3(0.0f, 0.0f, stride);
    lead.key(0.05f, ankle0[ia]).key(glm::mix(0.05f, tWind, 0.4f), ankle0[ia])
        .key(tWind, ankle0[ia] + vec3(0.0f, 0.14f, 0.06f)).key(tCock, land);
    root.key(0.05f, vec3(0.0f)).key(glm::mix(0.05f, tWind, 0.4f), vec3(0.0f)).key(tWind, vec3(0.0f, -0.03f, -0.05f))
        .key(tCock, vec3(0.0f, -0.07f, 0.35f * stride)).key(tRel, vec3(0.0f, -0.08f, 0.55f * stride))
        .key(tFol, vec3(0.0f, -0.1f, 0.75f * stride)).key(tBack, vec3(0.0f, -0.02f, 0.5f * stride));
    const vec3 root0 = k.c.start.root;
    const quat pelvis0 = k.c.start.rot[Pelvis];
    FTrack pitch;
    pitch.key(0.05f, 0).key(tRel, 8 * a).key(tFol, 22 * a).key(tBack, 0);
    k.run(m, [&](Body& b, float t) {
        Pose& p = b.pose();
        float hy = hip.at(t);
        if (standing) {
            p.rot[Pelvis] = normalizeSafe(yawRotation(deg2rad(hy)) * glm::angleAxis(deg2rad(pitch.at(t)), vec3(1, 0, 0)) * pelvis0);
            p.root = root0 + root.at(t);
            // Lead leg: on its path, the knee towards the target; trail foot rolls onto its ball.
            vec3 kneeA = yawRotation(deg2rad(0.5f * hy)) * vec3(0.0f, 0.0f, 1.0f);
            legIK(sk, p, o, lead.at(t), kneeA);
            setFootOrientation(p, o, heading0[ia], 0.0f);
            float up = heel.at(t), open = deg2rad(-sg * 50.0f) * up;
            quat turn = yawRotation(open) * glm::angleAxis(deg2rad(40.0f * up), vec3(1, 0, 0));
            vec3 an = ball0 + turn * (ankle0[ib] - ball0);
            vec3 kneeB = yawRotation(deg2rad(0.6f * hy)) * vec3(0.0f, 0.0f, 1.0f);
            legIK(sk, p, s, an, kneeB);
            setFootOrientation(p, s, heading0[ib] + open, -40.0f * up);
        }
        b.spine(flex.at(t) + (standing ? 0.0f : pitch.at(t)), lat.at(t), rot.at(t) + (standing ? 0.0f : 0.5f * hy));
        b.head(-0.3f * flex.at(t), 0.0f, -0.6f * (rot.at(t) + hy));  // eyes stay on the target
        vec3 v, pole;
        arm.at(t, v, pole);
        float cock = window(t, tWind - 0.2f, tRel, 0.15f);
        b.collar(s, 10.0f * cock, 0.0f);
        b.arm(s, v, pole);
        b.wrist(s, -30.0f * cock, 0.0f);  // wrist laid back before release
        glove.at(t, v, pole);
        b.arm(o, v, pole);
        b.palm(o, vec3(0.0f, -0.3f, 1.0f), window(t, 0.05f, tRel, 0.3f));
    });
}

void genCatch(Kit& k, Motion& m) {
    float e = k.end();
    float tReady = std::min(0.55f / k.tempo, 0.3f * e), tCatch = std::max(tReady + 0.2f, 0.45f * e);
    float tAbs = tCatch + 0.3f, tHold = std::max(tAbs + 0.1f, e - 0.6f / k.tempo);
    float last = std::max(e, tHold + 0.5f);
    fitTimes({&tReady, &tCatch, &tAbs, &tHold}, last, e);
    float hi = k.c.var.uniform(-0.04f, 0.05f), off = k.c.var.uniform(-0.04f, 0.04f);
    ArmPath path[2];
    for (Side s : {Side::Left, Side::Right}) {
        float o = off * sideSign(s);  // the ball comes a little off-centre
        path[s == Side::Right]
            .key(0.05f, k.rest(s), k.restP(s))
            .key(tReady, k.pt(vec3(0.16f - o, 0.0f + hi, 0.34f)), vec3(0.4f, -1.0f, -0.2f))
            .key(tCatch, k.pt(vec3(0.12f - o, 0.07f + hi, 0.44f)), vec3(0.4f, -1.0f, -0.1f))
            .key(tAbs, k.pt(vec3(0.12f - 0.5f * o, -0.06f + hi, 0.27f)), vec3(0.5f, -1.0f, -0.3f))
            .key(tHold, k.pt(vec3(0.12f, -0.08f, 0.25f)), vec3(0.5f, -1.0f, -0.3f))
            .key(e, k.rest(s), k.restP(s));
    }
    k.run(m, [&](Body& b, float t) {
        float w = window(t, 0.05f, e, 0.4f);
        for (Side s : {Side::Left, Side::Right}) {
            vec3 v, pole;
            path[s == Side::Right].at(t, v, pole);
            b.arm(s, v, pole);
            b.palm(s, vec3(-0.55f, 0.35f, 0.75f), w);
            b.wrist(s, 0.0f, -12.0f * w);
        }
    });
}

void genReach(Kit& k, Motion& m) {
    Direction d = k.direction().value_or(k.height() == TargetHeight::Overhead ? Direction::Up : Direction::Forward);
    Env env = gestureEnv(k, 0.75f, 0.75f);
    float jit = k.c.var.uniform(-5.0f, 5.0f);
    float ext = k.c.var.uniform(0.92f, 1.0f);
    std::vector<Side> arms = k.arms();
    float sg = arms.size() == 1 ? sideSign(arms[0]) : 0.0f;
    float flex = 0, lat = 0, rot = 0;
    auto armDir = [&](Side s) {
        if (d == Direction::Up) return dirOf(80.0f + jit, 20.0f);
        if (d == Direction::Down) return dirOf(-58.0f + jit, 18.0f);
        if (d == Direction::Left || d == Direction::Right) {
            float out = outwardOfWorldX(s, d == Direction::Left ? 1.0f : -1.0f);
            return out > 0 ? dirOf(jit, 84.0f) : dirOf(jit - 5.0f, -48.0f);
        }
        return dirOf(elevationFor(k.height(), 2.0f) + jit, 8.0f);
    };
    if (d == Direction::Up) flex = -6, lat = -sg * 8;
    else if (d == Direction::Down) flex = 34;
    else if (d == Direction::Left || d == Direction::Right) {
        float wx = d == Direction::Left ? 1.0f : -1.0f;
        if (sg * wx > 0) lat = wx * 16;   // reaching out to its own side: bend that way
        else rot = wx * 24, flex = 6;     // across the body: turn the chest towards it
    } else {
        float e = elevationFor(k.height(), 2.0f);
        flex = 12 + std::max(0.0f, -e) * 0.45f;
        rot = -sg * 10;
    }
    flex *= k.amp;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        b.spine(flex * w, lat * w, rot * w);
        for (Side s : arms) {
            vec3 v = kReach * ext * armDir(s);
            b.collar(s, (d == Direction::Up ? 12.0f : 0.0f) * w, (d == Direction::Forward ? 10.0f : 4.0f) * w);
            b.arm(s, sweep(k.rest(s), v, w), mixDir(k.restP(s), vec3(0.5f, -1.0f, -0.2f), w));
            b.palm(s, {-0.3f, -1.0f, 0.0f}, 0.7f * w);
            b.wrist(s, 0.0f, -8.0f * w);
        }
    });
}

// Push (palms forward, out) or pull (grip out, draw in towards the body), count repetitions.
void genPushPull(Kit& k, Motion& m, bool push) {
    Env env = gestureEnv(k, 0.5f, 0.5f);
    int n = k.reps(env.window(), 0.55f * k.tempo, 1);
    float per = env.window() / std::max(n, 1);
    float hgt = k.c.var.uniform(-0.04f, 0.04f), wid = k.c.var.uniform(0.15f, 0.19f);
    vec3 nearP(wid + 0.02f, 0.02f + hgt - (push ? 0.0f : 0.08f), push ? 0.22f : 0.13f);
    vec3 farP(wid, 0.03f + hgt, 0.5f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float x = push ? 0.0f : 1.0f;  // 1 = out
        if (t > env.a1 && t < env.r0) {
            float u = (t - env.a1) / per;
            u -= std::floor(u);
            float y = u < 0.45f ? minJerk(u / 0.45f) : (u < 0.65f ? 1.0f : 1.0f - minJerk((u - 0.65f) / 0.35f));
            x = push ? y : 1.0f - y;
        } else if (!push) {
            x = 1.0f;
        }
        float out = x * kReach * 1.0f;
        vec3 g = glm::mix(k.pt(nearP), glm::normalize(k.pt(farP)) * out, x);
        float lean = push ? 9.0f * x : -8.0f * (1.0f - x) * window(t, env.a1, env.r0, 0.2f);
        b.spine(lean * w * k.amp, 0.0f, 0.0f);
        for (Side s : {Side::Left, Side::Right}) {
            vec3 pole = push ? vec3(0.5f, -1.0f, -0.3f) : glm::mix(vec3(0.3f, -0.6f, -1.0f), vec3(0.4f, -1.0f, -0.1f), x);
            b.arm(s, sweep(k.rest(s), g, w), mixDir(k.restP(s), pole, w));
            b.palm(s, push ? vec3(0.0f, -1.0f, 0.0f) : vec3(-0.3f, -1.0f, 0.0f), w);
            b.wrist(s, push ? -55.0f * w : 15.0f * w, 0.0f);  // push: heel of the hand leads
        }
    });
}

// Both shoulders up 3-6 cm with the head level (a small chin tuck, no tilt). The seed picks the
// style: palms turned up and out ("who knows", at a seeded width), or arms left hanging, and how
// high and how long; the free parts (legs, trunk) keep breathing through the whole-body layer.
void genShrug(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.4f, 0.6f);
    float hold = std::min(k.c.var.uniform(0.2f, 0.45f), 0.4f * env.window());
    Env up{env.a0, env.a1, env.a1 + hold, env.a1 + hold + (env.r1 - env.r0)};
    float E = std::clamp(k.c.var.uniform(30.0f, 38.0f) * k.amp, 12.0f, 40.0f);
    float tilt = k.c.var.uniform(-3.0f, 3.0f);
    bool palmsUp = k.c.var.uniform(0.0f, 1.0f) < 0.65f;
    float width = k.c.var.uniform(0.26f, 0.38f);
    float lag = k.c.var.uniform(0.0f, 0.06f);  // one shoulder a little behind the other
    k.run(m, [&](Body& b, float t) {
        float w = up(t);
        b.head(-3.0f * w, tilt * w, 0.0f);
        for (Side s : {Side::Left, Side::Right}) {
            float ws = s == Side::Left ? w : up(t - lag);
            b.collar(s, E * ws, 4.0f * ws);
            if (palmsUp) {
                vec3 g = k.pt(vec3(width, -0.26f + 0.05f * ws, 0.2f));
                b.arm(s, sweep(k.rest(s), g, ws), mixDir(k.restP(s), vec3(0.3f, -0.6f, -1.0f), ws));
                b.palm(s, {0.2f, 1.0f, 0.2f}, ws);  // palms up: "who knows"
            } else {
                b.arm(s, k.rest(s), k.restP(s));    // the arms hang and ride up with the shoulders
            }
        }
    });
}

// Hand brought to a point of the head (head-local outward coords, metres from the head joint),
// the fingers aimed at `aim` (head-local too). `wiggle` adds a small oscillation there.
struct HeadTarget {
    vec3 wrist, pole, palm;
    vec3 wiggle{0.0f};
    float hz = 0.0f;
};

void toHead(Kit& k, Motion& m, const HeadTarget& ht, const Env& env, float headFlex, float headLat,
            const FTrack* headPitch = nullptr) {
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        if (headFlex != 0 || headLat != 0 || headPitch)
            b.head(headFlex * w + (headPitch ? headPitch->at(t) : 0.0f), headLat * w, 0.0f);
        for (Side s : k.arms()) {
            float osc = std::sin(kTwoPi * ht.hz * t) * window(t, env.a1, env.r0, 0.2f);
            vec3 g = b.armVecToHead(s, ht.wrist + ht.wiggle * osc);
            b.arm(s, sweep(k.rest(s), g, w), mixDir(k.restP(s), ht.pole, w));
            b.palm(s, ht.palm, w);
        }
    });
}

void genSalute(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.45f, 0.4f);
    HeadTarget ht{vec3(0.17f, 0.06f + k.c.var.uniform(-0.01f, 0.015f), 0.05f), vec3(1.0f, 0.15f, 0.35f),
                  vec3(0.35f, -1.0f, 0.2f)};
    toHead(k, m, ht, env, 0.0f, 0.0f);
}

void genScratchHead(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.55f, 0.55f);
    float back = k.c.var.uniform(-0.03f, 0.02f);
    HeadTarget ht{vec3(0.15f, 0.14f, back), vec3(1.0f, 0.2f, 0.2f), vec3(-1.0f, -0.4f, 0.0f),
                  vec3(0.0f, 0.012f, 0.022f), 3.5f * k.tempo};
    toHead(k, m, ht, env, 0.0f, 0.0f);
}

void genTouchFace(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.6f, 0.6f);
    float hgt = k.c.var.uniform(-0.02f, 0.02f);
    HeadTarget ht{vec3(0.07f, -0.1f + hgt, 0.15f), vec3(0.3f, -1.0f, -0.1f), vec3(-0.7f, 0.0f, -0.7f),
                  vec3(0.0f, 0.008f, 0.0f), 1.2f};
    toHead(k, m, ht, env, 0.0f, 0.0f);
}

void genPhoneCall(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.7f, 0.7f);
    float sg = k.side == Side::Left ? 1.0f : -1.0f;
    HeadTarget ht{vec3(0.09f, -0.05f, 0.07f), vec3(0.4f, -1.0f, 0.3f), vec3(-1.0f, 0.0f, 0.0f),
                  vec3(0.0f, 0.004f, 0.0f), 0.7f};
    // Talking: small irregular nods while listening.
    FTrack pitch;
    float ph = k.c.var.phase;
    for (float t = env.a1; t < env.r0; t += 0.6f) pitch.key(t, 4.0f * std::sin(kTwoPi * (t * 0.9f + ph)));
    toHead(k, m, ht, env, 3.0f, 10.0f * sg, pitch.empty() ? nullptr : &pitch);
}

void genDrink(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.8f, 0.8f);
    FTrack pitch;  // the head tips back while sipping
    float mid = 0.5f * (env.a1 + env.r0);
    pitch.key(env.a1, 0).key(mid, -16.0f * k.amp).key(env.r0, 0);
    // Cup at the lips: the wrist sits below and in front of the mouth, elbow out and down.
    HeadTarget ht{vec3(0.07f, -0.12f, 0.17f), vec3(0.8f, -1.0f, -0.1f), vec3(-1.0f, 0.0f, 0.0f)};
    toHead(k, m, ht, env, 0.0f, 0.0f, &pitch);
}

void genEat(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.45f, 0.5f);
    int n = k.reps(env.window(), 0.8f * k.tempo, 1);
    float per = env.window() / std::max(n, 1);
    vec3 plate(0.16f, -0.22f + k.c.var.uniform(-0.03f, 0.03f), 0.33f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float up = 0.0f;  // 0 = at the plate, 1 = at the mouth
        if (t > env.a1 && t < env.r0) {
            float u = (t - env.a1) / per;
            u -= std::floor(u);
            up = u < 0.4f ? minJerk(u / 0.4f) : (u < 0.6f ? 1.0f : 1.0f - minJerk((u - 0.6f) / 0.4f));
        }
        b.head(8.0f * up, 0.0f, 0.0f);
        for (Side s : k.arms()) {
            vec3 mouth = b.armVecToHead(s, vec3(0.05f, -0.08f, 0.16f));
            vec3 g = sweep(k.pt(plate), mouth, up);
            b.arm(s, sweep(k.rest(s), g, w), mixDir(k.restP(s), vec3(0.3f, -1.0f, -0.2f), w));
            b.palm(s, glm::mix(vec3(0, -1, 0), vec3(-1, 0, 0), up), w);
        }
    });
}

void genWipe(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.5f, 0.5f);
    float hz = 0.9f * k.tempo;
    float r = std::clamp(0.09f * k.amp, 0.03f, 0.14f);
    vec3 c(0.14f, -0.22f + k.c.var.uniform(-0.02f, 0.02f), 0.27f);
    float dir = k.direction() == Direction::CounterClockwise ? -1.0f : 1.0f;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float a = window(t, env.a1 - 0.1f, env.r0 + 0.1f, 0.3f);
        float ph = kTwoPi * hz * (t - env.a1) * dir;
        vec3 p = c + a * r * vec3(std::sin(ph), 0.0f, std::cos(ph) - 1.0f);
        for (Side s : k.arms()) {
            b.arm(s, sweep(k.rest(s), k.pt(p), w), mixDir(k.restP(s), vec3(0.6f, -0.5f, -0.6f), w));
            b.palm(s, {0.0f, -1.0f, 0.0f}, w);
            b.wrist(s, -15.0f * w, 0.0f);
        }
    });
}

void genSwingArms(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.3f, 0.4f);
    float hz = 0.8f * k.tempo;
    float A = std::clamp(38.0f * k.amp, 10.0f, 55.0f);
    k.run(m, [&](Body& b, float t) {
        float a = env(t);
        float s = std::sin(kTwoPi * hz * (t - env.a0));
        for (Side sd : {Side::Left, Side::Right}) {
            float ang = A * a * s * (sd == Side::Left ? 1.0f : -1.0f);
            // forward swings go a little higher than backward ones (shoulder extension is limited)
            if (ang < 0) ang *= 0.75f;
            quat q = glm::angleAxis(deg2rad(-ang), vec3(1, 0, 0));
            vec3 v = q * k.rest(sd);
            v *= 1.0f - 0.06f * std::max(0.0f, std::sin(deg2rad(ang)));  // elbow softens in front
            b.arm(sd, v, q * k.restP(sd));
        }
    });
}

void genCircleArms(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.6f, 0.6f);
    float hz = 1.0f * k.tempo;
    float r = std::clamp(0.3f * k.amp, 0.1f, 0.55f);
    float dir = (k.direction() == Direction::Backward || k.direction() == Direction::CounterClockwise) ? -1.0f : 1.0f;
    vec3 base = dirOf(-6.0f, 86.0f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float a = window(t, env.a1 - 0.2f, env.r0 + 0.2f, 0.4f);
        float ph = kTwoPi * hz * (t - env.a1) * dir;
        vec3 dvec = glm::normalize(base + a * r * vec3(0.0f, std::cos(ph) - 1.0f, std::sin(ph)));
        for (Side s : {Side::Left, Side::Right}) {
            b.arm(s, sweep(k.rest(s), kReach * dvec, w), mixDir(k.restP(s), vec3(0.0f, -0.4f, -1.0f), w));
            b.palm(s, {0.0f, -1.0f, 0.0f}, w);
        }
    });
}

void genShakeHands(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.6f, 0.55f);
    int n = k.reps(std::max(0.0f, env.window() - 0.3f), 2.2f * k.tempo, 2);
    float pumpS = std::min(env.window(), n / (2.2f * k.tempo));
    float p0 = env.a1 + 0.5f * (env.window() - pumpS);
    vec3 c(0.05f, -0.16f + k.c.var.uniform(-0.02f, 0.03f), 0.33f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float pump = 0.0f;
        if (t > p0 && t < p0 + pumpS) pump = 0.035f * k.amp * std::sin(kTwoPi * n * (t - p0) / pumpS);
        for (Side s : k.arms()) {
            b.arm(s, sweep(k.rest(s), k.pt(c + vec3(0, pump, 0)), w), mixDir(k.restP(s), vec3(0.4f, -1.0f, -0.4f), w));
            b.palm(s, {-1.0f, -0.15f, 0.0f}, w);
        }
    });
}

void genPlayViolin(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.8f, 0.7f);
    float hz = 0.7f * k.tempo;
    float len = std::clamp(1.0f * k.amp, 0.5f, 1.3f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float play = window(t, env.a1 - 0.1f, env.r0 + 0.1f, 0.3f);
        b.head(10.0f * w, 12.0f * w, 22.0f * w);  // chin on the rest, turned to the instrument
        float vib = 0.004f * std::sin(kTwoPi * 5.5f * t) * play;
        vec3 fret = k.pt(vec3(0.3f + vib, 0.17f, 0.38f));
        b.arm(Side::Left, sweep(k.rest(Side::Left), fret, w), mixDir(k.restP(Side::Left), vec3(0.0f, -1.0f, 0.1f), w));
        b.palm(Side::Left, {-0.8f, 0.3f, -0.3f}, w);
        // The bow runs across the strings near the left shoulder out to the right (outward for the right arm).
        float s = 0.5f - 0.5f * std::cos(kTwoPi * hz * (t - env.a1)) * play;  // mid-bow while not playing
        vec3 nearB(-0.04f, 0.2f, 0.27f), farB(-0.04f + 0.42f * len, 0.1f, 0.3f);
        vec3 bow = glm::mix(nearB, farB, s);
        b.arm(Side::Right, sweep(k.rest(Side::Right), k.pt(bow), w), mixDir(k.restP(Side::Right), vec3(0.8f, -0.4f, -0.3f), w));
        b.palm(Side::Right, {0.0f, -1.0f, 0.0f}, w);
    });
}

void genPlayGuitar(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.8f, 0.7f);
    float hz = 2.4f * k.tempo;
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float play = window(t, env.a1 - 0.1f, env.r0 + 0.1f, 0.3f);
        float chord = 0.03f * std::floor(std::fmod(std::max(0.0f, t - env.a1) / 1.5f, 3.0f)) * play;
        vec3 fret = k.pt(vec3(0.38f - chord, -0.06f + 0.3f * chord, 0.27f));
        b.arm(Side::Left, sweep(k.rest(Side::Left), fret, w), mixDir(k.restP(Side::Left), vec3(0.2f, -1.0f, -0.3f), w));
        b.palm(Side::Left, {-0.3f, 0.2f, -1.0f}, w);
        float strum = 0.055f * std::sin(kTwoPi * hz * (t - env.a1)) * play;
        vec3 hole(0.0f, -0.19f + strum, 0.25f);
        b.arm(Side::Right, sweep(k.rest(Side::Right), k.pt(hole), w), mixDir(k.restP(Side::Right), vec3(0.6f, -0.3f, -0.5f), w));
        b.palm(Side::Right, {-0.5f, 0.0f, -1.0f}, w);
        b.wrist(Side::Right, 12.0f * std::sin(kTwoPi * hz * (t - env.a1) + 0.6f) * play, 0.0f);
    });
}

// Right-handed golf swing over the whole body (the catalog gives it the legs and root): an
// athletic address (knees flexed, hinged at the hips, hips pushed back), a backswing that turns
// the shoulders ~90 degrees over a ~45 degree hip turn with the hands above the trail shoulder,
// the weight moving to the trail foot and then, hips first, to the lead foot; a high finish on
// the lead leg with the trail heel up. The feet stay where they stand (leg IK every frame).
void genGolfSwing(Kit& k, Motion& m) {
    const Skeleton& sk = k.c.skel;
    float e = k.end();
    float sc = std::clamp(k.T / 4.0f, 0.7f, 2.0f) / k.tempo;
    float tAddr = 0.7f * sc, tSet = tAddr + 0.25f * sc, tTop = tSet + 0.75f * sc;
    float tImp = tTop + 0.3f / k.tempo, tFin = tImp + 0.35f / k.tempo, tHold = tFin + 0.45f * sc;
    float tEnd = tHold + 0.8f * sc;
    fitTimes({&tAddr, &tSet, &tTop, &tImp, &tFin, &tHold, &tEnd}, tEnd, e);
    float a = std::clamp(k.amp, 0.85f, 1.15f);
    // Seeded style: a shorter or longer backswing, a more or less upright posture, finish height.
    float hi = k.c.var.uniform(-0.04f, 0.04f), turn = k.c.var.uniform(0.9f, 1.08f) * a;
    float hinge = k.c.var.uniform(27.0f, 35.0f), fin = k.c.var.uniform(-0.05f, 0.05f);
    // Grip centre in chest-local WORLD-side coordinates (x + = character's left).
    VTrack grip;
    vec3 addr(0.03f, -0.44f, 0.27f);
    grip.key(tAddr, addr).key(tSet, addr + vec3(-0.08f, 0.04f, 0.0f))
        .key(tTop, vec3(-0.24f, 0.42f + hi, 0.22f)).key(glm::mix(tTop, tImp, 0.55f), vec3(-0.2f, -0.08f, 0.3f))  // the hands drop in front of the trail hip
        .key(tImp, addr + vec3(0.0f, 0.0f, 0.03f))
        .key(glm::mix(tImp, tFin, 0.4f), vec3(0.16f, -0.12f, 0.42f))  // both arms extended at the target
        .key(tFin, vec3(0.14f, 0.44f + fin, 0.24f)).key(tHold, vec3(0.15f, 0.42f + fin, 0.2f));
    FTrack hip, chest, flex, headYaw, shift, heel;
    // Hip (pelvis) and chest (over the pelvis) yaw: shoulders = their sum; + = to the left (target).
    hip.key(0.05f, 0).key(tAddr, 0).key(tSet, -8 * turn).key(tTop, -45 * turn).key(tImp, 30).key(tFin, 72).key(tHold, 74).key(tEnd, 0);
    chest.key(0.05f, 0).key(tAddr, 0).key(tSet, -10 * turn).key(tTop, -44 * turn).key(tImp, -24).key(tFin, 50).key(tHold, 48).key(tEnd, 0);
    flex.key(0.05f, 0).key(tAddr, 4).key(tTop, 2).key(tImp, 5).key(tFin, -6).key(tHold, -8).key(tEnd, 0);
    headYaw.key(0.05f, 0).key(tAddr, 0).key(tTop, 40 * turn).key(tImp, 4).key(tFin, -20).key(tHold, -24).key(tEnd, 0);
    // Weight: pelvis towards the trail foot (-X) at the top, then past the lead foot (+X).
    shift.key(0.05f, 0).key(tAddr, 0).key(tTop, -0.04f).key(tImp, 0.06f).key(tFin, 0.1f).key(tHold, 0.1f).key(tEnd, 0);
    heel.key(0.05f, 0).key(tImp, 0).key(tFin, 1).key(tHold, 1).key(glm::mix(tHold, tEnd, 0.75f), 0);
    JointPositions j0 = jointPositions(sk, k.c.start);
    const vec3 ankle0[2] = {j0[LeftAnkle], j0[RightAnkle]};
    const vec3 pivot0[2] = {solePoints(sk, k.c.start, Side::Left).heel, solePoints(sk, k.c.start, Side::Right).toe};
    auto g0 = globalRotations(k.c.start);
    const float heading0[2] = {headingOf(g0[LeftAnkle]), headingOf(g0[RightAnkle])};
    const vec3 root0 = k.c.start.root;
    const quat pelvis0 = k.c.start.rot[Pelvis];
    // Seated (or any other start): the upper body swings alone, the legs keep the start pose.
    const bool standing = k.c.posture == Posture::Standing;
    k.run(m, [&](Body& b, float t) {
        Pose& p = b.pose();
        float w = window(t, 0.05f, tEnd, tAddr - 0.05f);  // the address posture
        float hg = hinge * w * (1.0f - 0.75f * heel.at(t));  // stands up into the finish
        if (!standing) hg = 0.0f;
        if (standing) p.rot[Pelvis] = normalizeSafe(yawRotation(deg2rad(hip.at(t))) * glm::angleAxis(deg2rad(hg), vec3(1, 0, 0)) * pelvis0);
        if (standing) p.root = root0 + vec3(shift.at(t), -0.04f * w, -0.06f * w * (1.0f - 0.6f * heel.at(t)));
        for (Side s : standing ? std::vector<Side>{Side::Left, Side::Right} : std::vector<Side>{}) {
            int i = s == Side::Right;
            float up = i == 1 ? heel.at(t) : 0.0f;  // the trail foot rolls onto its ball
            float open = deg2rad(i == 0 ? 30.0f : 40.0f) * heel.at(t);
            // The foot turns open about a point that stays on the floor (the lead heel, the trail
            // ball), so foot locking finds nothing to correct; the trail heel rises about the ball.
            quat turn = yawRotation(open) * glm::angleAxis(deg2rad(38.0f * up), vec3(1, 0, 0));
            vec3 an = pivot0[i] + turn * (ankle0[i] - pivot0[i]);
            // The knees follow the hips part of the way (the lead knee kicks in on the backswing)
            // and the lead foot pivots open into the finish: the hips stay inside their rotation.
            float kneeYaw = deg2rad(0.45f * hip.at(t)) - sideSign(s) * 0.1f * w;
            vec3 kneeDir = yawRotation(kneeYaw) * vec3(0.0f, 0.0f, 1.0f) + vec3(0.35f * up, 0.0f, 0.0f);
            legIK(sk, p, s, an, glm::normalize(kneeDir));
            // The trail foot turns on its ball too.
            setFootOrientation(p, s, heading0[i] + open, -38.0f * up);
        }
        b.spine(flex.at(t) + (standing ? 0.0f : 0.6f * hinge * w), -6.0f * w, chest.at(t) + (standing ? 0.0f : 0.5f * hip.at(t)));
        float headDown = 6.0f * window(t, 0.05f, tImp + 0.1f, tAddr - 0.05f);
        b.head(headDown, 0.0f, headYaw.at(t) - 0.3f * hip.at(t));  // eyes stay on the ball
        vec3 g = grip.at(t);
        for (Side s : {Side::Left, Side::Right}) {
            // Left hand above the right on the club: 4 cm apart along it.
            vec3 hand = g + (s == Side::Left ? vec3(0.0f, 0.02f, 0.0f) : vec3(-0.01f, -0.025f, 0.0f));
            vec3 local = outward(s, hand);
            vec3 pole = s == Side::Left ? vec3(0.5f, -1.0f, 0.0f) : vec3(0.3f, -1.0f, -0.1f);
            b.collar(s, 0.0f, 10.0f * w);
            b.arm(s, sweep(k.rest(s), k.pt(local), w), mixDir(k.restP(s), pole, w));
            b.palm(s, s == Side::Left ? vec3(-0.3f, 0.0f, -1.0f) : vec3(-0.3f, 0.0f, 1.0f), 0.6f * w);
        }
    });
}

void genTennisSwing(Kit& k, Motion& m) {
    Side s = k.side == Side::Both ? Side::Right : k.side;
    float sg = sideSign(s);
    float e = k.end();
    float sc = std::clamp(k.T / 2.5f, 0.7f, 2.0f) / k.tempo;
    float tReady = 0.45f * sc, tBack = tReady + 0.5f * sc, tHit = tBack + 0.22f / k.tempo, tFol = tHit + 0.25f / k.tempo;
    float tEnd = tFol + 0.7f * sc;
    fitTimes({&tReady, &tBack, &tHit, &tFol, &tEnd}, tEnd, e);
    float a = k.amp, hi = k.c.var.uniform(-0.04f, 0.04f);
    ArmPath arm;
    arm.key(0.05f, k.rest(s), k.restP(s))
        .key(tReady, k.pt(vec3(0.14f, -0.2f + hi, 0.3f)), vec3(0.4f, -1.0f, -0.3f))
        .key(tBack, k.pt(vec3(0.42f, -0.06f + hi, -0.14f)), vec3(0.3f, -1.0f, -0.3f))
        .key(tHit, 0.5f * glm::normalize(k.pt(vec3(0.42f, -0.12f + hi, 0.42f))), vec3(0.2f, -1.0f, -0.3f))
        .key(tFol, k.pt(vec3(-0.12f, 0.22f, 0.3f)), vec3(0.7f, -0.3f, 0.3f))
        .key(tEnd, k.rest(s), k.restP(s));
    FTrack rot;
    rot.key(0.05f, 0).key(tReady, sg * 6 * a).key(tBack, sg * 40 * a).key(tHit, -sg * 4 * a).key(tFol, -sg * 38 * a).key(tEnd, 0);
    k.run(m, [&](Body& b, float t) {
        b.spine(5.0f * window(t, 0.05f, tEnd, 0.4f), 0.0f, rot.at(t));
        vec3 v, pole;
        arm.at(t, v, pole);
        b.arm(s, v, pole);
        b.palm(s, {0.0f, 0.0f, 1.0f}, window(t, tReady, tFol, 0.2f));
    });
}

void genSwim(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.5f, 0.6f);
    int n = k.reps(env.window(), 1.0f / (1.6f / k.tempo), 1);
    float per = env.window() / std::max(n, 1);
    float wid = std::clamp(0.4f * k.amp, 0.25f, 0.5f);
    // Breaststroke, one cycle: hands at the chest, shoot forward, sweep out, pull in.
    vec3 chest(0.07f, 0.02f, 0.24f), glide(0.05f, 0.08f, 0.5f), outP(wid, 0.03f, 0.36f), in(0.16f, -0.1f, 0.2f);
    ArmPath path;
    path.key(env.a0, k.rest(Side::Left), k.restP(Side::Left)).key(env.a1, k.pt(chest), vec3(0.4f, -1.0f, -0.3f));
    for (int i = 0; i < n; ++i) {
        float t0 = env.a1 + i * per;
        path.key(t0 + 0.3f * per, glm::normalize(k.pt(glide)) * kReach, vec3(0.6f, -1.0f, 0.0f))
            .key(t0 + 0.55f * per, k.pt(outP), vec3(0.5f, 0.2f, -0.8f))
            .key(t0 + 0.8f * per, k.pt(in), vec3(0.8f, -0.3f, -0.6f))
            .key(t0 + per, k.pt(chest), vec3(0.4f, -1.0f, -0.3f));
    }
    path.key(env.r1, k.rest(Side::Left), k.restP(Side::Left));
    k.run(m, [&](Body& b, float t) {
        float breath = 0.0f;
        if (t > env.a1 && t < env.r0) {
            float u = (t - env.a1) / per;
            u -= std::floor(u);
            breath = std::sin(kPi * clamp01((u - 0.45f) / 0.5f));
        }
        float w = env(t);
        b.spine(4.0f * w - 8.0f * breath, 0.0f, 0.0f);
        b.head(6.0f * w - 16.0f * breath, 0.0f, 0.0f);
        vec3 v, pole;
        path.at(t, v, pole);
        for (Side s : {Side::Left, Side::Right}) {
            b.arm(s, v, pole);
            b.palm(s, {0.4f, -1.0f, 0.2f}, w);
        }
    });
}

void genStir(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.5f, 0.5f);
    float hz = 1.1f * k.tempo;
    float r = std::clamp(0.06f * k.amp, 0.02f, 0.1f);
    vec3 c(0.1f, -0.19f + k.c.var.uniform(-0.02f, 0.02f), 0.25f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float a = window(t, env.a1 - 0.1f, env.r0 + 0.1f, 0.3f);
        float ph = kTwoPi * hz * (t - env.a1);
        vec3 p = c + a * r * vec3(std::sin(ph), 0.0f, std::cos(ph) - 1.0f);
        for (Side s : k.arms()) {
            b.arm(s, sweep(k.rest(s), k.pt(p), w), mixDir(k.restP(s), vec3(0.7f, -0.6f, -0.3f), w));
            b.palm(s, {-1.0f, 0.0f, 0.0f}, w);
            b.wrist(s, 0.0f, 25.0f * w);  // spoon down
        }
    });
}

void genKnock(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 0.5f, 0.5f);
    float win = env.window();
    int n = k.reps(win * 0.7f, 4.0f * k.tempo, 2);
    float per = std::min(0.26f / k.tempo, 0.8f * win / n);
    float k0 = env.a1 + 0.5f * (win - n * per);
    vec3 door(0.12f, 0.2f + k.c.var.uniform(-0.03f, 0.03f), 0.38f);
    k.run(m, [&](Body& b, float t) {
        float w = env(t);
        float hit = 0.0f;
        if (t > k0 && t < k0 + n * per) {
            float u = (t - k0) / per;
            u -= std::floor(u);
            hit = 0.5f - 0.5f * std::cos(kTwoPi * u);
        }
        for (Side s : k.arms()) {
            vec3 p = door + vec3(0.0f, 0.0f, 0.05f * hit);
            b.arm(s, sweep(k.rest(s), k.pt(p), w), mixDir(k.restP(s), vec3(0.5f, -1.0f, -0.2f), w));
            b.palm(s, {-1.0f, 0.0f, 0.0f}, w);
            b.wrist(s, 12.0f * hit, 0.0f);
        }
    });
}

void genHug(Kit& k, Motion& m) {
    float e = k.end();
    float tOpen = std::min(0.6f / k.tempo, 0.25f * e), tWrap = tOpen + 0.5f / k.tempo;
    float tRel = std::max(tWrap + 0.3f, e - 0.8f / k.tempo), tOut = tRel + 0.3f;
    fitTimes({&tOpen, &tWrap, &tRel, &tOut}, std::max(e, tOut + 0.3f), e);
    float sq = k.c.var.uniform(0.01f, 0.025f), hgt = k.c.var.uniform(-0.04f, 0.03f);
    ArmPath path[2];
    for (Side s : {Side::Left, Side::Right}) {
        float lift = s == Side::Left ? 0.04f : -0.03f;  // one arm over the shoulder, one lower
        path[s == Side::Right]
            .key(0.05f, k.rest(s), k.restP(s))
            .key(tOpen, k.pt(vec3(0.42f, 0.02f + hgt, 0.3f)), vec3(0.5f, -1.0f, -0.2f))
            .key(tWrap, k.pt(vec3(0.08f, 0.04f + hgt + lift, 0.36f)), vec3(1.0f, -0.2f, 0.2f))
            .key(tRel, k.pt(vec3(0.08f, 0.04f + hgt + lift, 0.36f - sq)), vec3(1.0f, -0.2f, 0.2f))
            .key(tOut, k.pt(vec3(0.38f, 0.0f, 0.32f)), vec3(0.5f, -1.0f, -0.2f))
            .key(e, k.rest(s), k.restP(s));
    }
    FTrack flex;
    flex.key(0.05f, 0).key(tWrap, 9).key(tRel, 10).key(e, 0);
    k.run(m, [&](Body& b, float t) {
        b.spine(flex.at(t) * k.amp, 0.0f, 0.0f);
        float w = window(t, 0.05f, e, 0.4f);
        for (Side s : {Side::Left, Side::Right}) {
            vec3 v, pole;
            path[s == Side::Right].at(t, v, pole);
            b.arm(s, v, pole);
            b.palm(s, {-0.3f, 0.0f, -1.0f}, w * window(t, tOpen, tOut, 0.3f));
        }
    });
}

void genStretch(Kit& k, Motion& m) {
    Env env = gestureEnv(k, 1.0f, 0.9f);
    float sway = std::clamp(15.0f * k.amp, 3.0f, 24.0f);
    float first = k.c.var.uniform(0.0f, 1.0f) < 0.5f ? 1.0f : -1.0f;
    float hi = k.c.var.uniform(-0.02f, 0.02f);
    ArmPath path;
    float mid = env.a0 + 0.5f * (env.a1 - env.a0);
    path.key(env.a0, k.rest(Side::Left), k.restP(Side::Left))
        .key(mid, kReach * dirOf(10.0f, 30.0f), vec3(0.5f, -1.0f, -0.2f))
        .key(env.a1, k.pt(vec3(0.08f, 0.66f + hi, 0.05f)), vec3(1.0f, 0.0f, -0.3f))
        .key(env.r0, k.pt(vec3(0.08f, 0.66f + hi, 0.05f)), vec3(1.0f, 0.0f, -0.3f))
        .key(0.5f * (env.r0 + env.r1), kReach * dirOf(20.0f, 75.0f), vec3(0.0f, -0.5f, -1.0f))
        .key(env.r1, k.rest(Side::Left), k.restP(Side::Left));
    k.run(m, [&](Body& b, float t) {
        float up = window(t, env.a0, env.r1, 0.6f);
        float hold = window(t, env.a1, env.r0, 0.35f);
        float u = env.window() > 0 ? clamp01((t - env.a1) / env.window()) : 0.0f;
        float lat = first * sway * std::sin(kTwoPi * u) * hold;
        b.spine(-9.0f * up, lat, 0.0f);
        vec3 v, pole;
        path.at(t, v, pole);
        for (Side s : {Side::Left, Side::Right}) {
            b.collar(s, 16.0f * hold, 0.0f);
            b.arm(s, v, pole);
            b.palm(s, {-1.0f, 0.0f, 0.0f}, hold);
            b.wrist(s, -30.0f * hold, 0.0f);
        }
    });
}

void add(std::vector<std::pair<std::string, Generator>>& out, const char* id, void (*fn)(Kit&, Motion&)) {
    out.push_back({id, [fn](GenContext& c, Motion& m) {
                       Kit k(c);
                       fn(k, m);
                   }});
}

}  // namespace

void registerUpperBody(std::vector<std::pair<std::string, Generator>>& out) {
    add(out, "bend", genBend);
    add(out, "lean", genLean);
    add(out, "bow", genBow);
    add(out, "stretch", genStretch);
    add(out, "twist", genTwist);
    add(out, "raise_arm", genRaiseArm);
    add(out, "lower_arm", genLowerArm);
    add(out, "wave", genWave);
    add(out, "clap", genClap);
    add(out, "point", genPoint);
    add(out, "punch", genPunch);
    add(out, "throw", genThrow);
    add(out, "catch", genCatch);
    add(out, "reach", genReach);
    add(out, "push", [](Kit& k, Motion& m) { genPushPull(k, m, true); });
    add(out, "pull", [](Kit& k, Motion& m) { genPushPull(k, m, false); });
    add(out, "carry", genCarry);
    add(out, "look", genLook);
    add(out, "nod", genNod);
    add(out, "shake_head", genShakeHead);
    add(out, "shrug", genShrug);
    add(out, "salute", genSalute);
    add(out, "cross_arms", genCrossArms);
    add(out, "hands_on_hips", genHandsOnHips);
    add(out, "scratch_head", genScratchHead);
    add(out, "touch_face", genTouchFace);
    add(out, "phone_call", genPhoneCall);
    add(out, "drink", genDrink);
    add(out, "eat", genEat);
    add(out, "wipe", genWipe);
    add(out, "swing_arms", genSwingArms);
    add(out, "circle_arms", genCircleArms);
    add(out, "shake_hands", genShakeHands);
    add(out, "t_pose", [](Kit& k, Motion& m) { genCanonical(k, m, 0.0f); });
    add(out, "a_pose", [](Kit& k, Motion& m) { genCanonical(k, m, -45.0f); });
    add(out, "play_violin", genPlayViolin);
    add(out, "play_guitar", genPlayGuitar);
    add(out, "golf_swing", genGolfSwing);
    add(out, "tennis_swing", genTennisSwing);
    add(out, "swim", genSwim);
    add(out, "box", genBox);
    add(out, "stir", genStir);
    add(out, "knock", genKnock);
    add(out, "hug", genHug);
}

}  // namespace mar::synth
