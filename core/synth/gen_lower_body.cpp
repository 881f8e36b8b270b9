// Whole-body and lower-body actions: sitting, squatting, kneeling, lunges, getting down to and up
// from the floor, falls, kicks, exercises, acrobatics and object handling. Each generator
// authors key poses in anatomical angles (pose_body.h) with the body points that rest on the
// floor in each; the key evaluator (pose_keys.h) pivots the body about its supports, pins
// planted feet and hands with IK and keeps every joint in range. Timing follows DESIGN §5
// (sitting down ~1.8 s with a 30-40 deg forward trunk lean during the transfer, minimum-jerk
// reaches, anticipation and settle).
#include <algorithm>
#include <cmath>

#include "core/rig/anatomy.h"
#include "core/synth/action_data.h"
#include "core/synth/pose_body.h"
#include "core/synth/synth.h"

namespace mar::synth {
namespace {
using namespace keys;

constexpr Side kL = Side::Left, kR = Side::Right;
Side other(Side s) { return s == Side::Left ? Side::Right : Side::Left; }

Side sideOr(const GenContext& c, Side def) {
    auto s = c.spec.params.side;
    return (s && *s != Side::Both) ? *s : def;
}

// Key sequence under construction. Times are absolute seconds from the clip start.
struct Seq {
    GenContext& c;
    KeyTrack kt;
    float t = 0.0f;
    float pace = 1.0f;  // time multiplier: > 1 slower
    float amp = 1.0f;   // amplitude multiplier
    explicit Seq(GenContext& ctx) : c(ctx) {
        Key k0;
        k0.pose = ctx.start;
        k0.anchors = contactsNear(ctx.skel, ctx.start, 0.03f);
        kt.keys.push_back(k0);
        const ActionParams& pr = ctx.spec.params;
        float sp = pr.speed && *pr.speed > 0.05f ? std::clamp(*pr.speed, 0.25f, 4.0f) : 1.0f;
        pace = 1.0f / (sp * ctx.var.tempo);
        amp = std::clamp(pr.amplitude.value_or(1.0f) * ctx.var.amp, 0.3f, 1.8f);
        float phase = ctx.var.phase;
        kt.overlay = [phase](Pose& p, float tt) { breathe(p, tt, phase); };
    }
    static void breathe(Pose& p, float tt, float phase) {
        float b = std::sin(2.0f * kPi * (tt / 4.0f + phase));
        p.rot[Spine3] = normalizeSafe(p.rot[Spine3] * anat::rot(Spine3, anat::Dof::Flexion, -0.9f * b));
        p.rot[Neck] = normalizeSafe(p.rot[Neck] * anat::rot(Neck, anat::Dof::Flexion, 0.6f * b));
    }
    float remaining() const { return c.duration - t; }
    const Pose& lastPose() const { return kt.keys.back().pose; }
    ContactSet lastAnchors() const { return kt.keys.back().anchors; }
    Key& addPose(float dt, const Pose& p, ContactSet a, Ease e = Ease::MinJerk) {
        Key k;
        k.t = t + std::max(dt, 1.0f / 30.0f);
        k.pose = p;
        k.anchors = a;
        k.ease = e;
        t = k.t;
        kt.keys.push_back(k);
        return kt.keys.back();
    }
    Key& add(float dt, const BodyAngles& b, ContactSet a, Ease e = Ease::MinJerk) { return addPose(dt, buildPose(b), a, e); }
    Key& hold(float dt) {
        Key k = kt.keys.back();
        k.t = t + std::max(dt, 1.0f / 30.0f);
        k.ease = Ease::MinJerk;
        k.flight = false;
        k.arc = 0.0f;
        k.shift = vec3(0.0f);
        t = k.t;
        kt.keys.push_back(k);
        return kt.keys.back();
    }
    // Pace that fits `natural` seconds of authored motion (at pace 1) into what is left, keeping
    // `tail` seconds for the settle; never faster than twice the natural speed.
    float fit(float natural, float tail = 0.3f) const {
        float room = c.duration - t - tail;
        if (natural * pace <= room) return pace;
        return std::max(room / natural, 0.5f * pace);
    }
    void finish(Motion& m) {
        // Squeeze the keys into the clip when the authored motion is longer than the duration.
        // Keep a short hold at the end so the clip ends in a stable pose.
        float end = std::max(0.5f * c.duration, c.duration - 0.25f);
        if (t > end && t > 0.0f) {
            float f = end / t;
            for (Key& k : kt.keys) k.t *= f;
            t = end;
        }
        m.frames = evaluate(c.skel, kt, c.frames, c.fps);
    }
};

// A key pose from assets/actions/key_poses.json; `side` resolves its leg_side / leg_other.
const BodyAngles& pose(const char* name, Side side = kL) { return keyPoseTable().get(name, side); }

// Small per-seed asymmetry and amplitude jitter on a key.
BodyAngles vary(Seq& q, BodyAngles b, float spread = 1.0f) {
    float a = q.c.var.asym * spread;
    b.spineBend += 1.5f * a;
    b.neckTwist += 4.0f * a;
    b.leg[0].abd += 1.0f * a;
    b.leg[1].abd -= 1.0f * a;
    return b;
}

// Keeps the current thighs while the pelvis pitches by `d` degrees (leaning the trunk forward
// from a seated pose without lifting the knees).
Pose leanKeepingThighs(const Pose& p, float d) {
    Pose q = p;
    quat dq = glm::angleAxis(deg2rad(d), vec3(1, 0, 0));
    q.rot[Pelvis] = normalizeSafe(dq * p.rot[Pelvis]);
    for (int hip : {LeftHip, RightHip}) q.rot[hip] = normalizeSafe(glm::inverse(q.rot[Pelvis]) * p.rot[Pelvis] * p.rot[hip]);
    return q;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] posture transitions shared by several actions

void sitDownKeys(Seq& q) {
    float P = q.pace, a = q.amp;
    BodyAngles lean = pose("sit_down.lean");
    lean.spineFlex *= a;
    q.add(0.5f * P, vary(q, lean), kFeet, Ease::In);
    BodyAngles tr = pose("sit_down.transfer");
    tr.spineFlex = std::clamp(tr.spineFlex * a, 8.0f, 20.0f);
    q.add(0.6f * P, vary(q, tr), kFeet, Ease::Linear);
    BodyAngles seat = chairSitAngles();
    seat.spineFlex += q.c.var.uniform(-3.0f, 5.0f);
    q.add(0.7f * P, vary(q, seat), kFeet, Ease::Out);
}

void standUpKeys(Seq& q) {
    float P = q.pace;
    // Momentum transfer: trunk forward over the feet while the thighs stay on the seat.
    Pose lean = leanKeepingThighs(q.lastPose(), 20.0f);
    pb::spine(lean, 16.0f * q.amp);
    pb::neck(lean, -10.0f);
    q.addPose(0.55f * P, lean, kFeet, Ease::In);
    q.add(0.5f * P, vary(q, pose("stand_up.off")), kFeet, Ease::Linear);
    q.add(0.75f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::Out);
}

// Aims both arms (out `out`, forward `fwd`, chest frame) down until the palms reach the height of
// the `ref` contact (a foot or the seat already on the floor), so a key that puts the hands on
// the floor really has them there rather than leaving the IK to drag the body down to them.
void palmsToFloor(BodyAngles& b, Contact ref, float out, float fwd, float elbow = 8.0f) {
    const Skeleton& sk = defaultSkeleton();
    for (int i = 0; i < 2; ++i) {
        b.arm[i].relaxed = false;
        b.arm[i].elbow = elbow;
    }
    auto gap = [&](float down) {
        for (int i = 0; i < 2; ++i) b.arm[i].dir = glm::normalize(vec3(i == 0 ? out : -out, -down, fwd));
        Pose p = buildPose(b);
        auto j = jointPositions(sk, p);
        auto g = globalRotations(p);
        float palm = 0.5f * (contactPoint(sk, j, g, Contact::LPalm).y + contactPoint(sk, j, g, Contact::RPalm).y);
        return palm - contactPoint(sk, j, g, ref).y;
    };
    float lo = 0.0f, hi = 8.0f;  // dir.y from level to nearly straight down
    if (gap(hi) > 0.0f) return;  // out of reach: straight down, the pins take the rest
    for (int it = 0; it < 24; ++it) {
        float mid = 0.5f * (lo + hi);
        (gap(mid) > 0.0f ? lo : hi) = mid;
    }
    gap(hi);
}

// From sitting on the floor (knees up, hands behind) to standing, the way people do it: the feet
// tuck in under the knees and the hands go to the floor beside the hips; the hands push and the
// body rolls forward until the pelvis is over the feet (hands still down in front of the hips);
// then the hands come off and the legs push up from the deep squat. The pelvis is over the
// support (seat, feet, hands) throughout.
void floorSitToStand(Seq& q) {
    float P = q.pace;
    float side = q.c.var.uniform(-1.0f, 1.0f);  // seeded: how far out the hands go, trunk turn
    // The feet draw in under the knees while the seat and the hands behind it hold the body.
    BodyAngles tuck = floorSitAngles();
    for (LegAngles& l : tuck.leg) {
        l.hip = 124.0f;
        l.knee = 145.0f;
        l.abd = 14.0f;
    }
    q.add(0.5f * P, tuck, kPalms | cbit(Contact::Seat), Ease::MinJerk);
    tuck.spineTwist = 6.0f * side;
    // The trunk comes forward and the hands go down in front, beside the feet...
    BodyAngles reach = tuck;
    reach.pitch = 26.0f;
    reach.spineFlex = 36.0f;
    reach.neckFlex = -14.0f;
    palmsToFloor(reach, Contact::Seat, 0.4f + 0.05f * side, 0.6f, 12.0f);
    q.add(0.4f * P, reach, kFeet | cbit(Contact::Seat), Ease::MinJerk);
    // ...and the body rolls forward over the feet onto the hands: the pelvis leaves the floor
    // only once it is over the support of the feet and hands.
    BodyAngles roll = squatAngles(1.0f);
    roll.pitch = 36.0f;
    roll.spineFlex = 30.0f;
    roll.neckFlex = -22.0f;
    for (LegAngles& l : roll.leg) {
        l.knee = 132.0f;
        l.hip = 122.0f;
        l.abd = 14.0f;
    }
    palmsToFloor(roll, Contact::LSole, 0.35f + 0.05f * side, 0.35f, 12.0f);
    q.add(0.5f * P, roll, kFeet | kPalms, Ease::Out);  // the pelvis comes forward early, then up
    BodyAngles crouch = squatAngles(1.0f);
    crouch.pitch = 34.0f;
    crouch.spineFlex = 30.0f;
    crouch.neckFlex = -20.0f;
    for (LegAngles& l : crouch.leg) {
        l.knee = 128.0f;
        l.hip = 118.0f;
    }
    for (int i = 0; i < 2; ++i) {
        crouch.arm[i].relaxed = false;
        crouch.arm[i].dir = vec3(i == 0 ? 0.3f : -0.3f, -0.8f, 0.5f);
        crouch.arm[i].elbow = 25.0f;
    }
    q.add(0.35f * P, crouch, kFeet, Ease::MinJerk);
    BodyAngles mid = squatAngles(0.5f);
    mid.pitch = 22.0f;
    mid.spineFlex = 14.0f;
    q.add(0.45f * P, mid, kFeet, Ease::Linear);
    q.add(0.55f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::Out);
}

// Standing to sitting on the floor: squat down, hands reach back, sit.
void standToFloorSit(Seq& q) {
    float P = q.pace;
    BodyAngles down = squatAngles(0.8f);
    for (int i = 0; i < 2; ++i) {
        down.arm[i].relaxed = false;
        down.arm[i].dir = vec3(i == 0 ? 0.3f : -0.3f, -0.7f, 0.55f);
        down.arm[i].elbow = 20.0f;
    }
    q.add(0.8f * P, vary(q, down), kFeet, Ease::In);
    BodyAngles low = squatAngles(1.0f);
    low.pitch = 10.0f;
    low.spineFlex = 20.0f;
    for (LegAngles& l : low.leg) {
        l.knee = 122.0f;
        l.hip = 112.0f;
    }
    for (int i = 0; i < 2; ++i) {
        low.arm[i].relaxed = false;
        low.arm[i].dir = vec3(i == 0 ? 0.45f : -0.45f, -0.85f, -0.2f);
        low.arm[i].elbow = 10.0f;
    }
    q.add(0.45f * P, low, kFeet, Ease::Linear);
    q.add(0.55f * P, vary(q, floorSitAngles()), kFeet | kPalms | cbit(Contact::Seat), Ease::Out);
}

void floorSitToSupine(Seq& q, bool kneesUp) {
    float P = q.pace;
    BodyAngles mid = floorSitAngles();
    mid.pitch = -55.0f;
    mid.spineFlex = 0.0f;
    mid.neckFlex = 20.0f;
    // Legs come off the floor while the trunk goes down (feet never drag along the floor).
    for (LegAngles& l : mid.leg) {
        l.hip = kneesUp ? 72.0f : 80.0f;
        l.knee = kneesUp ? 100.0f : 60.0f;
        l.flat = kneesUp;
        l.ankle = -10.0f;
    }
    for (int i = 0; i < 2; ++i) {
        mid.arm[i].dir = vec3(i == 0 ? 0.5f : -0.5f, -0.8f, -0.3f);
        mid.arm[i].elbow = 60.0f;
    }
    q.add(0.7f * P, mid, cbit(Contact::Sacrum) | (kneesUp ? kFeet : 0u), Ease::MinJerk);
    q.add(0.75f * P, vary(q, supineAngles(kneesUp)),
          cbit(Contact::Sacrum) | cbit(Contact::Back) | (kneesUp ? kFeet : 0u), Ease::Out);
}

void supineToFloorSit(Seq& q) {
    float P = q.pace;
    // Knees draw up with the feet off the floor, then the trunk curls up onto the hands.
    BodyAngles draw = supineAngles(true);
    for (LegAngles& l : draw.leg) {
        l.hip = 75.0f;
        l.knee = 95.0f;
        l.flat = false;
        l.ankle = -5.0f;
    }
    q.add(0.45f * P, draw, cbit(Contact::Sacrum) | cbit(Contact::Back), Ease::In);
    BodyAngles mid = floorSitAngles();
    mid.pitch = -50.0f;
    mid.spineFlex = 24.0f;
    mid.neckFlex = 25.0f;
    for (LegAngles& l : mid.leg) {
        l.hip = 92.0f;
        l.knee = 100.0f;
    }
    for (int i = 0; i < 2; ++i) {
        mid.arm[i].dir = vec3(i == 0 ? 0.6f : -0.6f, -0.75f, -0.2f);
        mid.arm[i].elbow = 70.0f;
    }
    q.add(0.55f * P, mid, cbit(Contact::Sacrum) | kFeet, Ease::Linear);
    q.add(0.55f * P, vary(q, floorSitAngles()), cbit(Contact::Seat) | kFeet | kPalms, Ease::Out);
}

void kneelToStand(Seq& q, Side kneeling) {
    float P = q.pace;
    ContactSet a = q.lastAnchors();
    Side front = other(kneeling);
    if ((a & kKnees) == kKnees || (a & kPalms)) {
        // Both knees (or hands and knees): trunk upright, then bring the front foot forward.
        q.add(0.6f * P, tallKneelAngles(), kKnees, Ease::MinJerk);
        q.add(0.4f * P, pose("kneel_to_stand.lift", kneeling), knee(kneeling), Ease::Linear);
        q.add(0.35f * P, halfKneelAngles(kneeling), knee(kneeling) | sole(front), Ease::Out);
    }
    q.add(0.6f * P, pose("kneel_to_stand.rise", kneeling), sole(front) | sole(kneeling), Ease::In);
    q.add(0.6f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::Out);
}

// Brings a start that is not standing up onto its feet; adds a note saying so.
void standFirst(Seq& q) {
    Posture p = q.c.posture;
    if (p == Posture::Standing) return;
    switch (p) {
        case Posture::Sitting: standUpKeys(q); break;
        case Posture::Crouching:
            // Sitting on the floor reads as a crouch (pelvis low, knees up): get up off the floor.
            if (q.c.start.root.y < 0.3f) floorSitToStand(q);
            else q.add(0.9f * q.pace, standAngles(), kFeet);
            break;
        case Posture::Kneeling: {
            auto j = jointPositions(q.c.skel, q.c.start);
            kneelToStand(q, j[LeftKnee].y < j[RightKnee].y ? kL : kR);
            break;
        }
        case Posture::Lying:
            supineToFloorSit(q);
            floorSitToStand(q);
            break;
        default: break;
    }
    q.c.notes.push_back(std::string("started ") + postureName(p) + ": stood up first");
}

// ---------------------------------------------------------------------------------------------
// [SECTION] sitting, standing

void genSitDown(GenContext& c, Motion& m) {
    Seq q(c);
    if (c.posture == Posture::Sitting) {
        c.notes.push_back("already sitting");
    } else {
        if (c.posture != Posture::Crouching) standFirst(q);
        q.pace = q.fit(1.8f);
        // "sit on the floor / ground": down to the floor, not onto a chair.
        if (c.spec.params.height == TargetHeight::Floor) standToFloorSit(q);
        else sitDownKeys(q);
    }
    q.finish(m);
}

void genStandUp(GenContext& c, Motion& m) {
    Seq q(c);
    if (c.posture == Posture::Standing) {
        c.notes.push_back("already standing");
    } else if (c.posture == Posture::Sitting) {
        q.pace = q.fit(1.8f);
        standUpKeys(q);
    } else {
        standFirst(q);
    }
    q.finish(m);
}

void genSit(GenContext& c, Motion& m) {
    Seq q(c);
    if (c.posture != Posture::Sitting) {
        if (c.posture != Posture::Crouching && c.posture != Posture::Standing) standFirst(q);
        q.pace = q.fit(1.8f, 0.6f);
        sitDownKeys(q);
        c.notes.push_back("was not sitting: sat down first");
    }
    // Seated idle: slow trunk sway on top of the breathing.
    float ph = c.var.phase, am = q.amp;
    float t0 = q.t;
    q.kt.overlay = [ph, am, t0](Pose& p, float tt) {
        Seq::breathe(p, tt, ph);
        float w = window(tt, t0, 1e9f, 0.6f);
        float s = std::sin(2.0f * kPi * (tt / 5.5f + ph));
        p.rot[Spine1] = normalizeSafe(p.rot[Spine1] * anat::rot(Spine1, anat::Dof::LateralBend, 1.5f * am * s * w));
        p.rot[Spine2] = normalizeSafe(p.rot[Spine2] * anat::rot(Spine2, anat::Dof::Flexion, 1.5f * am * std::cos(2.0f * kPi * tt / 7.0f) * w));
    };
    q.finish(m);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] squat, crouch, kneel, lunge

void genSquat(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    const float per = 2.1f;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 100)
                                : std::max(1, static_cast<int>(std::floor((q.remaining() - 0.4f) / (per * q.pace))));
    q.pace = q.fit(n * per);
    float depth = std::clamp(0.92f * q.amp, 0.55f, 1.0f);
    for (int i = 0; i < n; ++i) {
        BodyAngles d = squatAngles(depth * (1.0f + 0.04f * q.c.var.uniform(-1.0f, 1.0f)));
        q.add(0.9f * q.pace, vary(q, d), kFeet, Ease::MinJerk);
        q.hold(0.2f * q.pace);
        q.add(0.85f * q.pace, vary(q, standAngles(), 0.5f), kFeet, Ease::MinJerk);
        if (i + 1 < n) q.hold(0.15f * q.pace);
    }
    q.finish(m);
}

void genCrouch(GenContext& c, Motion& m) {
    Seq q(c);
    if (c.posture != Posture::Crouching && c.posture != Posture::Standing) standFirst(q);
    q.pace = q.fit(1.1f, 0.5f);
    BodyAngles d = squatAngles(std::clamp(0.95f * q.amp, 0.6f, 1.0f));
    d.pitch += 6.0f;
    d.spineFlex += 14.0f;
    d.neckFlex -= 10.0f;
    for (LegAngles& l : d.leg) l.hip += 4.0f;
    q.add(1.1f * q.pace, vary(q, d), kFeet, Ease::MinJerk);
    float ph = c.var.phase, t0 = q.t;
    q.kt.overlay = [ph, t0](Pose& p, float tt) {
        Seq::breathe(p, tt, ph);
        float w = window(tt, t0, 1e9f, 0.5f);
        p.rot[Pelvis] = normalizeSafe(glm::angleAxis(deg2rad(1.2f * w * std::sin(2.0f * kPi * (tt / 3.1f + ph))), vec3(0, 0, 1)) * p.rot[Pelvis]);
    };
    q.finish(m);
}

void genKneel(GenContext& c, Motion& m) {
    Seq q(c);
    auto sp = c.spec.params.side;
    bool both = !sp || *sp == Side::Both;
    Side k = both ? (c.var.asym < 0 ? kL : kR) : *sp;
    if (c.posture == Posture::Kneeling) {
        c.notes.push_back("already kneeling");
        q.finish(m);
        return;
    }
    standFirst(q);
    q.pace = q.fit(both ? 2.5f : 1.3f, 0.4f);
    float P = q.pace;
    Side f = other(k);
    q.add(0.55f * P, vary(q, pose("kneel.back", k)), sole(f) | sole(k), Ease::MinJerk);  // the rear foot stays down, on its ball
    BodyAngles half = halfKneelAngles(k);
    q.add(0.75f * P, vary(q, half), sole(f) | knee(k), Ease::MinJerk);
    if (both) {
        q.hold(0.2f * P);
        // The front foot folds up first, the thigh swings down with the shin folded, the foot lands
        // last: going straight from the half kneel swept the foot through the floor and the anti-penetration lift raised the
        // whole body 15 cm off its kneeling knee.
        q.add(std::max(0.3f * P, 0.25f), pose("kneel.tuck", k), knee(k), Ease::MinJerk);  // the front foot lets go of its pin here: not in one frame
        q.add(0.2f * P, pose("kneel.lift", k), knee(k), Ease::In);
        q.add(0.2f * P, pose("kneel.lower", k), knee(k), Ease::Linear);
        q.add(0.3f * P, vary(q, tallKneelAngles()), knee(k), Ease::Out);
        q.hold(0.1f * P).anchors = kKnees;  // the landed knee takes weight once it is down (pinning it in flight flipped the foot)
    }
    q.finish(m);
}

void genLunge(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    Side lead = sideOr(c, kR), tr = other(lead);
    const float per = 2.5f;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 50)
                                : std::max(1, static_cast<int>(std::floor((q.remaining() - 0.3f) / (per * q.pace))));
    q.pace = q.fit(n * per);
    float a = std::clamp(q.amp, 0.6f, 1.3f);
    for (int i = 0; i < n; ++i) {
        float P = q.pace;
        BodyAngles sw = pose("lunge.swing", lead);
        sw.L(lead).hip *= a;
        q.add(0.35f * P, vary(q, sw), sole(tr), Ease::MinJerk);
        BodyAngles land = pose("lunge.land", lead);
        land.L(lead).hip *= a;
        land.L(tr).hip *= a;
        q.add(0.3f * P, land, kFeet, Ease::Linear);
        q.add(0.6f * P, vary(q, pose("lunge.low", lead)), kFeet, Ease::Out);
        q.hold(0.25f * P);
        q.add(0.55f * P, pose("lunge.rise", lead), sole(tr), Ease::MinJerk);
        q.add(0.4f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::Out);
    }
    q.finish(m);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] floor: lie down, get up, fall, stumble

void genLieDown(GenContext& c, Motion& m) {
    Seq q(c);
    if (c.posture == Posture::Lying) {
        c.notes.push_back("already lying");
        q.finish(m);
        return;
    }
    if (c.posture == Posture::Sitting) standUpKeys(q), c.notes.push_back("started sitting: stood up first");
    else if (c.posture == Posture::Kneeling) standFirst(q);
    q.pace = q.fit(3.4f * c.var.jitter(1.0f, 0.15f), 0.3f);  // seeded timing
    standToFloorSit(q);
    floorSitToSupine(q, false);
    q.finish(m);
}

void genGetUp(GenContext& c, Motion& m) {
    Seq q(c);
    switch (c.posture) {
        case Posture::Standing: c.notes.push_back("already standing"); break;
        case Posture::Sitting: q.pace = q.fit(1.8f); standUpKeys(q); break;
        case Posture::Lying:
            q.pace = q.fit(4.3f);
            supineToFloorSit(q);
            floorSitToStand(q);
            break;
        default: q.pace = q.fit(c.start.root.y < 0.3f ? 3.0f : 2.0f); standFirst(q); break;
    }
    q.finish(m);
}

void genFall(GenContext& c, Motion& m) {
    Seq q(c);
    if (c.posture == Posture::Lying) {
        c.notes.push_back("already on the floor");
        q.finish(m);
        return;
    }
    standFirst(q);
    q.pace = q.fit(2.0f, 0.3f);
    float P = q.pace;
    Side s = c.var.asym < 0 ? kL : kR;
    // Loses balance backwards: trunk tips back, arms fly forward, one foot steps back.
    BodyAngles tip = standAngles();
    tip.pitch = -12.0f;
    tip.spineFlex = 10.0f;
    tip.neckFlex = 20.0f;
    tip.L(s).hip = -12.0f;
    tip.L(s).knee = 30.0f;
    tip.L(s).flat = false;
    tip.L(other(s)).knee = 15.0f;
    tip.L(other(s)).hip = 10.0f;
    for (int i = 0; i < 2; ++i) {
        tip.arm[i].relaxed = false;
        tip.arm[i].dir = vec3(i == 0 ? 0.6f : -0.6f, 0.2f + 0.1f * c.var.asym * (i ? 1 : -1), 0.8f);
        tip.arm[i].elbow = 30.0f;
    }
    q.add(0.3f * P, tip, sole(other(s)), Ease::Out);
    BodyAngles buckle = squatAngles(0.7f);
    buckle.pitch = -5.0f;
    buckle.spineFlex = 18.0f;
    buckle.neckFlex = 20.0f;
    for (int i = 0; i < 2; ++i) {
        buckle.arm[i].relaxed = false;
        buckle.arm[i].dir = vec3(i == 0 ? 0.7f : -0.7f, -0.3f, -0.5f);
        buckle.arm[i].elbow = 20.0f;
    }
    q.add(0.3f * P, buckle, kFeet, Ease::Linear);
    BodyAngles hit = floorSitAngles();
    hit.pitch = -34.0f;
    q.add(0.3f * P, hit, cbit(Contact::Seat) | kFeet | kPalms, Ease::In);
    BodyAngles roll = supineAngles(true);
    roll.pitch = -75.0f;
    for (LegAngles& l : roll.leg) {
        l.hip = 70.0f;
        l.knee = 60.0f;
        l.flat = false;
        l.ankle = -10.0f;
    }
    for (int i = 0; i < 2; ++i) {
        roll.arm[i].dir = vec3(i == 0 ? 1.0f : -1.0f, -0.3f, 0.1f);
        roll.arm[i].elbow = 30.0f;
    }
    q.add(0.35f * P, roll, cbit(Contact::Sacrum) | cbit(Contact::Back), Ease::Out);
    BodyAngles rest = supineAngles(false);
    for (int i = 0; i < 2; ++i) {
        rest.arm[i].dir = vec3(i == 0 ? 1.0f : -1.0f, -0.6f + 0.2f * c.var.uniform(-1.0f, 1.0f), 0.0f);
        rest.arm[i].elbow = 25.0f;
    }
    rest.leg[0].knee = 10.0f + 10.0f * c.var.uniform(0.0f, 1.0f);
    q.add(0.6f * P, rest, cbit(Contact::Sacrum) | cbit(Contact::Back), Ease::MinJerk);
    q.finish(m);
}

// A stepping key: `swing` leg off the floor (lifted), the other planted.
BodyAngles stepLift(Side swing, float hip, float knee) {
    BodyAngles b = standAngles();
    b.L(swing).hip = hip;
    b.L(swing).knee = knee;
    b.L(swing).flat = false;
    b.L(swing).ankle = 5.0f;
    return b;
}

void genStumble(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    bool backward = c.spec.params.direction && *c.spec.params.direction == Direction::Backward;
    int steps = std::clamp(2 + static_cast<int>(c.var.uniform(0.0f, 1.99f)), 1, 3);
    q.pace = q.fit(0.5f + 0.42f * steps + 0.6f, 0.2f);
    float P = q.pace, dirS = backward ? -1.0f : 1.0f;
    Side s = c.var.asym < 0 ? kL : kR;
    auto flail = [&](BodyAngles& b, float k) {
        for (int i = 0; i < 2; ++i) {
            float sg = i == 0 ? 1.0f : -1.0f;
            b.arm[i].relaxed = false;
            b.arm[i].dir = vec3(sg * (0.7f + 0.2f * k), 0.1f + 0.5f * k * (i == 0 ? 1.0f : 0.6f), dirS * 0.5f);
            b.arm[i].elbow = 35.0f + 20.0f * k;
        }
    };
    float lean = 22.0f * q.amp * dirS;
    for (int k = 0; k < steps; ++k) {
        Side sw = (k % 2 == 0) ? s : other(s);
        float f = 1.0f - 0.3f * k;  // each step smaller as balance returns
        BodyAngles lift = stepLift(sw, backward ? -20.0f * f : 40.0f * f, 55.0f);
        lift.pitch = lean * (1.0f - 0.3f * k);
        lift.spineFlex = 0.4f * lift.pitch;
        lift.neckFlex = -0.5f * lift.pitch;
        lift.L(other(sw)).hip = lift.pitch * 0.7f + 4.0f;
        lift.L(other(sw)).knee = 18.0f;
        flail(lift, 1.0f - 0.3f * k);
        q.add((k == 0 ? 0.22f : 0.2f) * P, lift, sole(other(sw)), k == 0 ? Ease::Out : Ease::Linear);
        BodyAngles land = standAngles();
        land.pitch = lean * (0.8f - 0.35f * k);
        land.spineFlex = 0.4f * land.pitch;
        land.neckFlex = -0.4f * land.pitch;
        float st = (backward ? 18.0f : 26.0f) * f * q.amp;
        land.L(sw).hip = land.pitch + dirS * st;
        land.L(sw).knee = 14.0f;
        land.L(other(sw)).hip = land.pitch - dirS * st * 0.6f;
        land.L(other(sw)).knee = 10.0f;
        land.L(other(sw)).footPitch = backward ? 0.0f : -15.0f;
        flail(land, 0.8f - 0.3f * k);
        q.add(0.2f * P, land, kFeet, Ease::Linear);
    }
    // Bring the back foot up beside the other and settle.
    Side last = ((steps - 1) % 2 == 0) ? s : other(s);
    BodyAngles close = stepLift(other(last), 20.0f * dirS, 35.0f);
    close.pitch = 4.0f * dirS;
    q.add(0.3f * P, close, sole(last), Ease::Linear);
    q.add(0.5f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::Out);
    q.finish(m);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] balance, kick, stomp, jumping jacks, dance

void genBalance(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    Side st = sideOr(c, kR), fr = other(st);
    q.pace = q.fit(1.6f, 0.6f);
    float P = q.pace, a = q.amp;
    BodyAngles shift = standAngles();
    shift.L(st).abd = -4.0f;
    shift.L(fr).abd = 9.0f;
    shift.roll = 2.0f * sideSign(st);
    q.add(0.45f * P, shift, kFeet, Ease::MinJerk);
    BodyAngles up = standAngles();
    up.L(st).abd = -3.0f;
    up.L(st).knee = 8.0f;
    up.L(fr).hip = std::clamp(80.0f * a, 45.0f, 100.0f);
    up.L(fr).knee = 90.0f;
    up.L(fr).flat = false;
    up.L(fr).ankle = -15.0f;
    up.L(fr).abd = 6.0f;
    for (int i = 0; i < 2; ++i) {
        up.arm[i].relaxed = false;
        up.arm[i].dir = vec3(i == 0 ? 1.0f : -1.0f, -0.25f + 0.05f * c.var.asym, 0.1f);
        up.arm[i].elbow = 15.0f;
    }
    q.add(0.6f * P, vary(q, up), sole(st), Ease::MinJerk);
    float holdT = std::max(0.3f, c.duration - q.t - 1.1f * P);
    float t0 = q.t;
    q.hold(holdT);
    BodyAngles down = standAngles();
    q.add(0.6f * P, down, kFeet, Ease::MinJerk);
    float ph = c.var.phase, t1 = q.t;
    float sgn = sideSign(st);
    q.kt.overlay = [ph, t0, t1, sgn](Pose& p, float tt) {
        Seq::breathe(p, tt, ph);
        float w = window(tt, t0 - 0.3f, t1 - 0.4f, 0.5f);
        float sx = std::sin(2.0f * kPi * (tt * 0.7f + ph)), sz = std::sin(2.0f * kPi * (tt * 0.45f + 0.3f + ph));
        // Sway about the standing ankle; the arms correct against it.
        p.rot[Pelvis] = normalizeSafe(glm::angleAxis(deg2rad(w * (1.6f * sx)), vec3(0, 0, 1)) *
                                      glm::angleAxis(deg2rad(w * 1.2f * sz), vec3(1, 0, 0)) * p.rot[Pelvis]);
        p.rot[LeftShoulder] = normalizeSafe(anat::rot(LeftShoulder, anat::Dof::Abduction, w * 6.0f * sx * sgn) * p.rot[LeftShoulder]);
        p.rot[RightShoulder] = normalizeSafe(anat::rot(RightShoulder, anat::Dof::Abduction, -w * 6.0f * sx * sgn) * p.rot[RightShoulder]);
    };
    q.finish(m);
}

// Arms of a kick key: the kicking side's arm and the other one, chest-frame directions.
void kickArms(BodyAngles& b, Side k, vec3 kDir, float kElbow, vec3 oDir, float oElbow) {
    float ks = sideSign(k);
    ArmAngles& ka = b.A(k);
    ArmAngles& oa = b.A(other(k));
    ka.relaxed = oa.relaxed = false;
    ka.dir = vec3(ks * kDir.x, kDir.y, kDir.z);
    ka.elbow = kElbow;
    oa.dir = vec3(-ks * oDir.x, oDir.y, oDir.z);
    oa.elbow = oElbow;
}

// A front kick as real ones are kicked (Bandai kick, CMU 10_0x soccer kicks): the body steps into
// it with the support foot, the kicking thigh swings back with the knee bent (~95 deg), whips
// through to a straight-knee extension with the trunk leaning back ~30 deg and the shoulders
// turning against the hips, the arms out for balance (the kicking side's arm back, the other
// forward across); then the kicking foot lands in front and the support foot closes up.
void frontKickKeys(Seq& q, Side k, int n, float a, bool stepIn) {
    Side sp = other(k);
    float P = q.pace, ks = sideSign(k);
    Variation& v = q.c.var;
    // Seeded style: the length of the step in, the back-lift, the lean and the arm carriage.
    const float stride = v.uniform(16.0f, 24.0f) * std::min(a, 1.15f);  // hip angle of the steps (deg)
    const float backLift = v.uniform(88.0f, 100.0f);                       // knee at the back-swing
    // Squeezed in after getting up (no room for the step): a smaller, quicker kick.
    const float big = stepIn ? 1.0f : 0.75f;
    const float lean = v.uniform(-22.0f, -17.0f) * std::min(a, 1.1f) * big;
    const float armOut = v.uniform(0.0f, 1.0f);
    // The step in: the support foot goes forward, the kicking leg trails with its heel up.
    BodyAngles lift = stepLift(sp, 36.0f, 55.0f);
    lift.pitch = 3.0f;
    lift.L(k).knee = 10.0f;
    kickArms(lift, k, vec3(0.15f, -0.85f, 0.45f), 30.0f, vec3(0.2f, -0.9f, -0.35f), 20.0f);
    if (stepIn) q.add(0.2f * P, vary(q, lift), sole(k), Ease::In);
    BodyAngles plant = standAngles();
    plant.pitch = 2.0f;
    plant.L(sp).hip = stride;
    plant.L(sp).knee = 14.0f;
    plant.L(k).hip = -stride;
    plant.L(k).knee = 16.0f;
    plant.L(k).footPitch = -20.0f;  // on the ball, ready to swing
    plant.yaw = -6.0f * ks;
    kickArms(plant, k, vec3(0.2f, -0.7f, 0.55f), 35.0f, vec3(0.45f, -0.6f, -0.4f), 20.0f);
    if (stepIn) q.add(0.18f * P, plant, kFeet, Ease::Out);
    for (int i = 0; i < n; ++i) {
        // Back-swing: the thigh behind, the knee bent, the other arm out and back.
        BodyAngles back = standAngles();
        back.pitch = 4.0f;
        back.yaw = 10.0f * ks;
        back.spineTwist = -20.0f * ks;  // wound up: the shoulders turn with the kicking hip going back
        back.L(sp).abd = -3.0f;
        // The body glides on over the planted foot through the kick (support thigh 10 deg ahead of
        // the pelvis at the back-swing, -2 at the extension, -10 at the follow-through); hip
        // flexion is relative to the pelvis, so it follows the trunk's pitch.
        back.L(sp).hip = back.pitch + 10.0f;
        back.L(sp).knee = 22.0f;
        back.L(k).flat = false;
        back.L(k).hip = i == 0 && stepIn ? -22.0f : 10.0f;  // from the stance (or a re-chamber): a shorter back-lift
        back.L(k).knee = backLift;
        back.L(k).ankle = -30.0f;
        kickArms(back, k, vec3(0.05f, -0.45f, 0.85f), 40.0f, vec3(0.8f + 0.2f * armOut, 0.05f + 0.2f * armOut, -0.5f), 25.0f);
        q.add((i == 0 ? 0.26f : 0.28f) * P, vary(q, back), sole(sp), Ease::MinJerk);
        // The thigh drives through, the knee still bent: the swing accelerates into the extension.
        BodyAngles ch = back;
        ch.pitch = -4.0f;
        ch.yaw = 0.0f;
        ch.spineTwist = 8.0f * ks;
        ch.L(sp).hip = ch.pitch + 4.0f;
        ch.L(sp).knee = 16.0f;
        ch.L(k).hip = 50.0f;
        ch.L(k).knee = 88.0f;  // the knee opens late, in one snap
        ch.L(k).ankle = -30.0f;
        kickArms(ch, k, vec3(0.4f, -0.5f, 0.2f), 35.0f, vec3(0.6f, 0.05f, 0.3f), 30.0f);
        q.add(0.22f * P, ch, sole(sp), Ease::In);
        // Extension: the foot ~1 m up at full speed, the trunk back, the shoulders against the hips.
        BodyAngles ex = standAngles();
        ex.pitch = lean;
        ex.spineFlex = -12.0f;
        ex.neckFlex = 14.0f;  // the eyes stay on the target
        ex.yaw = -22.0f * ks * a;
        ex.spineTwist = 46.0f * ks * a;
        ex.L(sp).abd = -3.0f;
        ex.L(sp).hip = ex.pitch - 2.0f;  // at 6 deg the pelvis slid 20 cm back behind the foot
        ex.L(sp).knee = 8.0f;
        ex.L(k).flat = false;
        ex.L(k).hip = std::min(112.0f * a, 118.0f) * big;
        ex.L(k).knee = 4.0f;
        ex.L(k).ankle = -35.0f;
        kickArms(ex, k, vec3(0.6f, -0.4f - 0.15f * armOut, -0.7f), 30.0f, vec3(0.3f, -0.05f + 0.15f * armOut, 0.9f), 40.0f);
        q.add(0.16f * P, ex, sole(sp), Ease::Out);
        q.hold(0.05f * P);
        if (i + 1 < n) continue;
        // Follow through and land in front; the support foot, now behind on its ball, closes up.
        BodyAngles fall = ex;
        fall.pitch = -6.0f;
        fall.spineFlex = -4.0f;
        fall.neckFlex = 6.0f;
        fall.yaw = -8.0f * ks;
        fall.spineTwist = 12.0f * ks;
        fall.L(sp).hip = fall.pitch - 10.0f;
        fall.L(sp).knee = 14.0f;
        fall.L(k).hip = 45.0f;
        fall.L(k).knee = 40.0f;
        fall.L(k).ankle = -10.0f;
        kickArms(fall, k, vec3(0.45f, -0.6f, -0.45f), 30.0f, vec3(0.25f, -0.5f, 0.6f), 35.0f);
        q.add(0.2f * P, fall, sole(sp), Ease::MinJerk);
        BodyAngles land = standAngles();
        land.pitch = 2.0f;
        land.L(k).hip = 0.8f * stride;
        land.L(k).knee = 16.0f;
        land.L(sp).hip = -0.8f * stride;
        land.L(sp).knee = 12.0f;
        land.L(sp).footPitch = -18.0f;
        kickArms(land, k, vec3(0.3f, -0.8f, -0.3f), 25.0f, vec3(0.2f, -0.8f, 0.35f), 25.0f);
        q.add(0.18f * P, land, kFeet, Ease::Out);
        BodyAngles close = stepLift(sp, 18.0f, 38.0f);
        close.L(k).knee = 8.0f;
        q.add(0.18f * P, close, sole(k), Ease::MinJerk);
    }
}

void genKick(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    auto dir = c.spec.params.direction;
    bool sideKick = dir && (*dir == Direction::Left || *dir == Direction::Right);
    Side def = sideKick ? (*dir == Direction::Left ? kL : kR) : kR;
    Side k = sideOr(c, def), sp = other(k);
    const float per = sideKick ? 1.2f : 0.72f;
    const float extra = sideKick ? 0.3f : 0.9f;  // the side kick's weight shift; the front kick's step in, landing and close
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 50)
                                : std::max(1, static_cast<int>(std::floor((q.remaining() - 0.5f - extra) / (per * q.pace))));
    n = std::min(n, 1 + static_cast<int>(c.duration / 1.0f));
    // The front kick's step in needs 0.38 s (at pace 1); without the room (a kick after getting
    // up from the floor), it kicks from the stance rather than squeezing everything in.
    const bool stepIn = !sideKick && q.remaining() - 0.2f >= 0.85f * (n * per + extra) * q.pace;
    q.pace = q.fit(n * per + extra - (sideKick || stepIn ? 0.0f : 0.38f), 0.2f);
    float a = std::clamp(q.amp, 0.6f, 1.25f);
    float P = q.pace;
    if (!sideKick) {
        frontKickKeys(q, k, n, a, stepIn);
        q.add(0.2f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::MinJerk);
        q.kt.smoothing = 0.035f;  // keep the snap of the extension
        q.finish(m);
        return;
    }
    BodyAngles prep = standAngles();
    prep.L(sp).abd = -3.0f;
    prep.L(k).abd = 7.0f;
    prep.roll = 2.0f * sideSign(sp);
    q.add(0.3f * P, prep, kFeet, Ease::MinJerk);
    for (int i = 0; i < n; ++i) {
        BodyAngles ch = standAngles();
        ch.L(sp).abd = -3.0f;
        ch.L(sp).knee = 12.0f;
        ch.L(sp).hip = 6.0f;
        ch.L(k).flat = false;
        BodyAngles ex = ch;
        float away = sideSign(sp);  // lean towards the support side
        ch.roll = 10.0f * away;
        ch.L(k).hip = 60.0f;
        ch.L(k).knee = 110.0f;
        ch.L(k).abd = 30.0f;
        ch.L(k).rot = 20.0f;
        ch.L(k).ankle = -10.0f;
        ex.roll = 24.0f * away * a;
        ex.L(k).hip = 18.0f;
        ex.L(k).knee = 6.0f;
        ex.L(k).abd = 46.0f;
        ex.L(k).rot = 15.0f;
        ex.L(k).ankle = 5.0f;
        ex.L(sp).abd = 4.0f;
        ex.L(sp).knee = 10.0f;
        q.add(0.3f * P, vary(q, ch), sole(sp), Ease::MinJerk);
        q.add(0.14f * P, ex, sole(sp), Ease::Out);
        q.hold(0.12f * P);
        q.add(0.2f * P, ch, sole(sp), Ease::MinJerk);
        if (i + 1 < n) continue;
        BodyAngles down = standAngles();
        down.L(k).abd = 5.0f;
        q.add(0.35f * P, down, kFeet, Ease::MinJerk);
    }
    q.add(0.3f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::MinJerk);
    q.kt.smoothing = 0.035f;  // keep the snap of the extension
    q.finish(m);
}

void genStomp(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    Side k = sideOr(c, kR), sp = other(k);
    const float per = 0.9f;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 50)
                                : std::max(1, static_cast<int>(std::floor((q.remaining() - 0.4f) / (per * q.pace))));
    n = std::min(n, 2);
    if (c.spec.params.count) n = std::clamp(*c.spec.params.count, 1, 50);
    q.pace = q.fit(n * per + 0.3f);
    float P = q.pace, a = std::clamp(q.amp, 0.6f, 1.3f);
    for (int i = 0; i < n; ++i) {
        BodyAngles up = pose("stomp.lift", k);
        up.L(k).hip *= a;
        up.L(k).knee *= a;
        q.add(0.4f * P, vary(q, up), sole(sp), Ease::MinJerk);
        q.add(0.13f * P, pose("stomp.hit"), kFeet, Ease::In);
        q.add(0.37f * P, standAngles(), kFeet, Ease::MinJerk);
    }
    q.finish(m);
}

void genJumpingJacks(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    const float per = 1.0f;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 100)
                                : std::max(1, static_cast<int>(std::floor((q.remaining() - 0.6f) / (per * q.pace))));
    q.pace = q.fit(n * per + 0.3f);
    float P = q.pace, a = std::clamp(q.amp, 0.6f, 1.3f);
    auto jack = [&](bool apart, bool bent) {
        BodyAngles b = standAngles();
        for (int i = 0; i < 2; ++i) {
            float sg = i == 0 ? 1.0f : -1.0f;
            LegAngles& l = b.leg[i];
            l.abd = apart ? 14.0f * a : 2.0f;
            l.rot = apart ? -10.0f : -4.0f;
            l.knee = bent ? 22.0f : 6.0f;
            l.hip = bent ? 16.0f : 3.0f;
            l.footPitch = bent ? 0.0f : -25.0f;
            ArmAngles& ar = b.arm[i];
            ar.relaxed = false;
            ar.dir = apart ? vec3(sg * 0.3f, 1.0f, 0.08f) : vec3(sg * 0.2f, -1.0f, 0.02f);
            ar.elbow = apart ? 12.0f : 10.0f;
        }
        b.pitch = bent ? 6.0f : 0.0f;
        return b;
    };
    q.add(0.25f * P, jack(false, true), kFeet, Ease::MinJerk);
    for (int i = 0; i < 2 * n; ++i) {
        bool apart = (i % 2) == 0;
        q.add(0.1f * P, jack(!apart, false), kFeet, Ease::Linear);  // push off onto the toes
        Key& land = q.add(0.22f * P, jack(apart, true), kFeet, Ease::Smooth);
        land.flight = true;
        land.arc = 0.07f * a;
        q.add(0.18f * P, jack(apart, i + 1 == 2 * n ? false : true), kFeet, Ease::Smooth);
    }
    q.add(0.35f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::MinJerk);
    q.finish(m);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] floor exercises: crawl, push-ups, sit-ups

void toHandsAndKnees(Seq& q) {
    float P = q.pace;
    BodyAngles reach = squatAngles(0.8f);
    reach.pitch = 40.0f;
    reach.spineFlex = 30.0f;
    reach.neckFlex = -20.0f;
    for (LegAngles& l : reach.leg) l.hip += 10.0f;
    for (int i = 0; i < 2; ++i) {
        reach.arm[i].relaxed = false;
        reach.arm[i].dir = vec3(i == 0 ? 0.2f : -0.2f, 0.1f, 1.0f);
        reach.arm[i].elbow = 10.0f;
    }
    q.add(0.7f * P, reach, kFeet, Ease::In);
    BodyAngles hands = reach;
    hands.pitch = 60.0f;
    hands.spineFlex = 10.0f;
    for (LegAngles& l : hands.leg) {
        l.hip = 100.0f;
        l.knee = 110.0f;
        l.footPitch = -20.0f;
    }
    q.add(0.45f * P, hands, kFeet | kPalms, Ease::Linear);
    q.add(0.5f * P, quadrupedAngles(), kKnees | kPalms, Ease::Out);
}

void genCrawl(GenContext& c, Motion& m) {
    Seq q(c);
    ContactSet a0 = q.lastAnchors();
    if ((a0 & kPalms) != kPalms || (a0 & kKnees) != kKnees) {
        if (c.posture == Posture::Sitting || c.posture == Posture::Lying) standFirst(q);
        toHandsAndKnees(q);
    }
    float half = 0.55f * q.pace;
    int halves = std::max(2, static_cast<int>(std::floor((c.duration - q.t - 0.4f) / half)));
    float a = std::clamp(q.amp, 0.6f, 1.3f);
    Side lead = c.var.asym < 0 ? kL : kR;
    for (int h = 0; h < halves; ++h) {
        Side arm = (h % 2 == 0) ? lead : other(lead);  // this hand and the opposite knee move
        Side leg = other(arm);
        BodyAngles b = quadrupedAngles();
        ContactSet hold = palm(other(arm)) | knee(other(leg));
        BodyAngles mid = b;
        mid.A(arm).dir = vec3(sideSign(arm) * 0.12f, 0.35f, 1.0f);
        mid.A(arm).elbow = 25.0f;
        mid.L(leg).hip = 92.0f;
        mid.L(leg).knee = 80.0f;
        mid.spineBend = 4.0f * sideSign(arm);
        q.add(0.5f * half, mid, hold, h == 0 ? Ease::In : Ease::Linear);
        BodyAngles land = b;
        float st = 14.0f * a;
        land.A(arm).dir = vec3(sideSign(arm) * 0.12f, 0.05f + 0.012f * st, 1.0f);
        land.A(other(arm)).dir = vec3(sideSign(other(arm)) * 0.12f, 0.05f - 0.012f * st, 1.0f);
        land.L(leg).hip = 84.0f + st * 0.8f;
        land.L(other(leg)).hip = 84.0f - st * 0.8f;
        q.add(0.5f * half, land, kPalms | kKnees, Ease::Linear);
    }
    q.add(0.4f * q.pace, quadrupedAngles(), kPalms | kKnees, Ease::Out);
    q.finish(m);
}

void genPushUp(GenContext& c, Motion& m) {
    Seq q(c);
    if (c.posture == Posture::Sitting || c.posture == Posture::Lying) standFirst(q);
    float P = q.pace;
    ContactSet a0 = q.lastAnchors();
    if ((a0 & kPalms) != kPalms) {
        toHandsAndKnees(q);
    }
    // Legs back one at a time into the plank.
    Side s = c.var.asym < 0 ? kL : kR;
    BodyAngles one = quadrupedAngles();
    one.L(s) = plankAngles(0.0f).L(s);
    one.pitch = 76.0f;
    q.add(0.45f * P, one, kPalms | knee(other(s)) | sole(s), Ease::MinJerk);
    q.add(0.45f * P, plankAngles(0.0f), kPalms | kFeet, Ease::MinJerk);
    const float per = 1.3f;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 100)
                                : std::max(1, static_cast<int>(std::floor((q.remaining() - 0.3f) / (per * q.pace))));
    q.pace = q.fit(n * per);
    float depth = std::clamp(105.0f * q.amp, 85.0f, 115.0f);
    for (int i = 0; i < n; ++i) {
        q.add(0.65f * q.pace, plankAngles(depth), kPalms | kFeet, Ease::MinJerk);
        q.add(0.5f * q.pace, plankAngles(0.0f), kPalms | kFeet, Ease::MinJerk);
        q.hold(0.15f * q.pace);
    }
    q.finish(m);
}

void genSitUp(GenContext& c, Motion& m) {
    Seq q(c);
    ContactSet a0 = q.lastAnchors();
    if (c.posture == Posture::Lying && (a0 & cbit(Contact::Back))) {
        q.add(0.6f * q.pace, supineAngles(true), cbit(Contact::Sacrum) | cbit(Contact::Back), Ease::MinJerk);
        q.kt.keys.back().anchors |= kFeet;
    } else {
        if (c.posture != Posture::Standing) standFirst(q);
        q.pace = q.fit(2.6f, 1.2f);
        standToFloorSit(q);
        floorSitToSupine(q, true);
    }
    const float per = 1.8f;
    int n = c.spec.params.count ? std::clamp(*c.spec.params.count, 1, 100)
                                : std::max(1, static_cast<int>(std::floor((q.remaining() - 0.2f) / (per * q.pace))));
    q.pace = q.fit(n * per, 0.1f);
    bool crossed = c.var.uniform(0.0f, 1.0f) < 0.4f;
    auto armsOf = [&](BodyAngles& b) {
        for (int i = 0; i < 2; ++i) {
            float sg = i == 0 ? 1.0f : -1.0f;
            b.arm[i].relaxed = false;
            if (crossed) {
                b.arm[i].dir = vec3(sg * 0.35f, -0.55f, 0.6f);
                b.arm[i].elbow = 125.0f;
            } else {  // hands behind the head, elbows out
                b.arm[i].dir = vec3(sg * 0.95f, 0.45f, 0.05f);
                b.arm[i].elbow = 140.0f;
                b.arm[i].twist = sg * -60.0f;
            }
        }
    };
    ContactSet lying = cbit(Contact::Sacrum) | cbit(Contact::Back) | kFeet;
    BodyAngles down = supineAngles(true);
    armsOf(down);
    q.add(0.4f * q.pace, down, lying, Ease::MinJerk);
    for (int i = 0; i < n; ++i) {
        BodyAngles up = supineAngles(true);
        up.pitch = -40.0f;
        up.spineFlex = std::clamp(45.0f * q.amp, 30.0f, 60.0f);
        up.neckFlex = 25.0f;
        for (LegAngles& l : up.leg) {
            l.hip = 92.0f;
            l.knee = 100.0f;
        }
        armsOf(up);
        q.add(0.8f * q.pace, up, cbit(Contact::Seat) | kFeet, Ease::MinJerk);
        q.add(0.8f * q.pace, down, lying, Ease::MinJerk);
        q.hold(0.2f * q.pace);
    }
    q.finish(m);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] acrobatics: handstand, cartwheel

// Acrobatics need their full tempo: after getting up there may be no time left for them.
bool roomFor(Seq& q, float need, const char* what) {
    if (q.remaining() >= need) return true;
    q.c.notes.push_back(std::string("no time left for the ") + what + " after standing up");
    return false;
}

void genHandstand(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    if (!roomFor(q, 2.4f, "handstand")) return q.finish(m);
    q.pace = q.fit(3.0f, 0.2f);
    float P = q.pace;
    Side lead = c.var.asym < 0 ? kL : kR;
    auto armsUp = [](BodyAngles& b, float spread) {
        for (int i = 0; i < 2; ++i) {
            b.arm[i].relaxed = false;
            b.arm[i].dir = vec3(i == 0 ? spread : -spread, 1.0f, 0.1f);
            b.arm[i].elbow = 4.0f;
        }
    };
    BodyAngles prep = standAngles();
    armsUp(prep, 0.2f);
    prep.L(lead).hip = 30.0f;
    prep.L(lead).knee = 30.0f;
    prep.L(lead).flat = false;
    q.add(0.45f * P, prep, sole(other(lead)), Ease::MinJerk);
    BodyAngles reach = standAngles();
    armsUp(reach, 0.25f);
    reach.pitch = 70.0f;
    reach.spineFlex = 20.0f;
    reach.neckFlex = -25.0f;
    reach.L(lead).hip = 110.0f;
    reach.L(lead).knee = 60.0f;
    reach.L(other(lead)).hip = 70.0f;
    reach.L(other(lead)).knee = 5.0f;
    q.add(0.5f * P, reach, kFeet | kPalms, Ease::MinJerk);
    BodyAngles kick = standAngles();
    armsUp(kick, 0.25f);
    kick.pitch = 135.0f;
    kick.neckFlex = -30.0f;
    kick.L(lead).hip = 70.0f;
    kick.L(lead).knee = 20.0f;
    kick.L(other(lead)).hip = -20.0f;
    kick.L(other(lead)).knee = 5.0f;
    for (LegAngles& l : kick.leg) l.flat = false, l.ankle = -30.0f;
    q.add(0.4f * P, kick, kPalms, Ease::Linear);
    BodyAngles inv = standAngles();
    armsUp(inv, 0.25f);
    inv.pitch = 178.0f;
    inv.spineFlex = -6.0f;
    inv.neckFlex = -30.0f;
    for (LegAngles& l : inv.leg) l.hip = 0.0f, l.knee = 3.0f, l.flat = false, l.ankle = -35.0f, l.abd = 2.0f, l.rot = 0.0f;
    q.add(0.35f * P, inv, kPalms, Ease::Out);
    float t0 = q.t;
    q.hold(std::max(0.3f, c.duration - q.t - 1.35f * P));
    float t1 = q.t;
    q.add(0.35f * P, kick, kPalms, Ease::MinJerk);
    BodyAngles land = reach;
    land.pitch = 75.0f;
    q.add(0.4f * P, land, kPalms | kFeet, Ease::Linear);
    q.add(0.6f * P, vary(q, standAngles(), 0.5f), kFeet, Ease::MinJerk);
    float ph = c.var.phase;
    q.kt.overlay = [=](Pose& p, float tt) {
        float w = window(tt, t0, t1, 0.3f);
        float s = std::sin(2.0f * kPi * (tt * 0.8f + ph));
        p.rot[Pelvis] = normalizeSafe(glm::angleAxis(deg2rad(2.0f * w * s), vec3(1, 0, 0)) * p.rot[Pelvis]);
        p.rot[Spine2] = normalizeSafe(p.rot[Spine2] * anat::rot(Spine2, anat::Dof::Flexion, -2.0f * w * s));
    };
    q.finish(m);
}

void genCartwheel(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    if (!roomFor(q, 2.0f, "cartwheel")) return q.finish(m);
    auto d = c.spec.params.direction;
    Side lead = (d && *d == Direction::Right) ? kR : (d && *d == Direction::Left) ? kL : sideOr(c, kL);
    Side tr = other(lead);
    float sg = sideSign(lead);  // +1 travels to +X (the left)
    q.pace = q.fit(2.4f, 0.1f);
    float P = q.pace;
    // Seeded style: how wide the legs split over the top, how wide the arms, the landing knee.
    const float split = c.var.uniform(38.0f, 54.0f), wide = c.var.uniform(-0.1f, 0.1f), landKnee = c.var.uniform(12.0f, 28.0f);
    auto armsV = [wide](BodyAngles& b, float spread) {
        spread += wide;
        for (int i = 0; i < 2; ++i) {
            b.arm[i].relaxed = false;
            b.arm[i].dir = vec3(i == 0 ? spread : -spread, 1.0f, 0.05f);
            b.arm[i].elbow = 4.0f;
        }
    };
    BodyAngles prep = standAngles();
    armsV(prep, 0.45f);
    prep.L(lead).abd = 22.0f;
    prep.L(lead).knee = 25.0f;
    prep.L(lead).flat = false;
    q.add(0.4f * P, prep, sole(tr), Ease::MinJerk);
    BodyAngles step = standAngles();
    armsV(step, 0.45f);
    step.L(lead).abd = 25.0f;
    step.L(lead).knee = 20.0f;
    step.L(lead).rot = -20.0f;
    step.roll = 8.0f * sg;
    q.add(0.25f * P, step, kFeet, Ease::Linear);
    BodyAngles hand1 = standAngles();
    armsV(hand1, 0.5f);
    hand1.roll = 50.0f * sg;
    hand1.spineBend = 24.0f * sg;
    hand1.L(lead).abd = 10.0f;
    hand1.L(lead).knee = 45.0f;
    hand1.L(lead).hip = 20.0f;
    hand1.A(lead).dir = vec3(sg * 0.9f, 0.45f, 0.05f);
    hand1.L(tr).abd = 45.0f;
    hand1.L(tr).flat = false;
    q.add(0.35f * P, hand1, sole(lead) | palm(lead), Ease::Linear);
    BodyAngles inv = standAngles();
    armsV(inv, 0.3f);
    inv.roll = 180.0f * sg;
    for (LegAngles& l : inv.leg) l.abd = split, l.knee = 4.0f, l.flat = false, l.ankle = -30.0f, l.hip = 4.0f, l.rot = 0.0f;
    q.add(0.35f * P, inv, kPalms, Ease::Linear);
    BodyAngles foot1 = standAngles();
    armsV(foot1, 0.5f);
    foot1.roll = 235.0f * sg;
    foot1.spineBend = -40.0f * sg;  // the landing leg reaches the floor by bending the trunk
    foot1.L(tr).abd = split + 3.0f;
    foot1.L(tr).knee = landKnee;
    foot1.L(lead).abd = 40.0f;
    foot1.L(lead).flat = false;
    q.add(0.35f * P, foot1, palm(tr) | sole(tr), Ease::Linear);
    BodyAngles up = standAngles();
    armsV(up, 0.45f);
    up.roll = 345.0f * sg;
    up.L(lead).abd = 22.0f;
    up.L(tr).abd = 14.0f;
    up.L(tr).knee = 18.0f;
    q.add(0.35f * P, up, kFeet, Ease::Linear);
    BodyAngles end = standAngles();
    end.roll = 360.0f * sg;
    q.add(0.5f * P, vary(q, end, 0.5f), kFeet, Ease::Out);
    q.finish(m);
}

// ---------------------------------------------------------------------------------------------
// [SECTION] objects: pick up, place, lift

// Wrist targets for an object in front of the feet at height y (both hands, `half` apart).
std::array<std::optional<vec3>, 2> handsAt(const vec3& centre, float half) {
    return {centre + vec3(half, 0, 0), centre - vec3(half, 0, 0)};
}

struct ObjectSpot {
    vec3 centre;  // where the hands grasp it (wrist height)
    bool table;
};
ObjectSpot objectSpot(const Seq& q, float forward) {
    auto j = jointPositions(q.c.skel, q.c.start);
    vec3 mid = 0.5f * (j[LeftAnkle] + j[RightAnkle]);
    auto h = q.c.spec.params.height;
    bool table = h && (*h == TargetHeight::Waist || *h == TargetHeight::Chest || *h == TargetHeight::Knee);
    float y = table ? (*h == TargetHeight::Knee ? 0.5f : *h == TargetHeight::Chest ? 1.05f : 0.78f) : 0.07f;
    return {vec3(mid.x, y, mid.z + forward + (table ? 0.12f : 0.0f)), table};
}

BodyAngles bendFor(const ObjectSpot& o, bool straightBack) {
    if (o.table) {
        BodyAngles b = standAngles();
        float low = std::clamp((1.0f - o.centre.y) / 0.5f, 0.0f, 1.0f);
        b.pitch = 8.0f + 14.0f * low;
        b.spineFlex = 10.0f + 12.0f * low;
        b.neckFlex = 10.0f;
        for (LegAngles& l : b.leg) l.hip = b.pitch + 4.0f, l.knee = 10.0f + 25.0f * low;
        return b;
    }
    BodyAngles b = squatAngles(straightBack ? 0.95f : 0.8f);
    if (straightBack) {
        b.pitch = 32.0f;
        b.spineFlex = 8.0f;
        b.neckFlex = -16.0f;
        for (LegAngles& l : b.leg) l.hip = 124.0f, l.knee = 118.0f, l.abd = 16.0f, l.rot = -14.0f;
    } else {
        // Hips 125 and heels down (ankle dorsiflexion <= 25) leave the trunk to do the reach.
        b.pitch = 40.0f;
        b.spineFlex = 78.0f;
        b.neckFlex = -10.0f;
        for (LegAngles& l : b.leg) l.hip = 124.0f, l.knee = 108.0f, l.abd = 12.0f, l.rot = -10.0f;
    }
    return b;
}

void genPickUp(GenContext& c, Motion& m, bool place) {
    Seq q(c);
    standFirst(q);
    q.pace = q.fit(2.4f, 0.2f);
    float P = q.pace;
    ObjectSpot o = objectSpot(q, 0.3f + 0.03f * c.var.uniform(-1.0f, 1.0f));
    float half = 0.1f + 0.02f * c.var.uniform(-1.0f, 1.0f);
    vec3 held(o.centre.x, 1.0f, o.centre.z - (o.table ? 0.2f : 0.05f));
    BodyAngles bend = vary(q, bendFor(o, false));
    BodyAngles stand = vary(q, standAngles(), 0.5f);
    std::array<vec3, 2> elbows{vec3(1.0f, 0.0f, -0.3f), vec3(-1.0f, 0.0f, -0.3f)};
    if (place) {
        // Carrying: hands in front first (the start may have them anywhere).
        Key& k = q.add(0.4f * P, stand, kFeet, Ease::MinJerk);
        k.reach = handsAt(held, 0.14f);
        k.elbowDir = elbows;
    }
    Key& down = q.add(0.9f * P, bend, kFeet, Ease::MinJerk);
    down.reach = handsAt(o.centre, place ? 0.14f : half);
    down.elbowDir = elbows;
    Key& grasp = q.hold(0.35f * P);  // grasp / release
    grasp.reach = handsAt(o.centre, place ? half + 0.02f : 0.14f);
    Key& up = q.add(0.9f * P, stand, kFeet, Ease::MinJerk);
    if (!place) {
        up.reach = handsAt(held, 0.14f);
        up.elbowDir = elbows;
    }
    q.finish(m);
}

void genLift(GenContext& c, Motion& m) {
    Seq q(c);
    standFirst(q);
    q.pace = q.fit(2.8f, 0.2f);
    float P = q.pace;
    ObjectSpot o = objectSpot(q, 0.25f);
    if (!o.table) o.centre.y = 0.3f;  // handles of a ~0.35 m box
    float half = 0.2f;
    BodyAngles squat = vary(q, bendFor(o, true));
    std::array<vec3, 2> elbows{vec3(1.0f, -0.2f, -0.1f), vec3(-1.0f, -0.2f, -0.1f)};
    Key& down = q.add(1.0f * P, squat, kFeet, Ease::MinJerk);
    down.reach = handsAt(o.centre, half);
    down.elbowDir = elbows;
    q.hold(0.3f * P).reach = handsAt(o.centre, half - 0.02f);
    // The heavy pull: slow off the floor, legs drive, back stays straight.
    BodyAngles mid = squatAngles(0.55f);
    mid.pitch = 26.0f;
    mid.spineFlex = 2.0f;
    for (LegAngles& l : mid.leg) l.abd = 12.0f, l.rot = -10.0f;
    Key& k1 = q.add(0.7f * P, mid, kFeet, Ease::In);
    k1.reach = handsAt(vec3(o.centre.x, 0.5f, o.centre.z + 0.05f), half - 0.02f);
    k1.elbowDir = elbows;
    BodyAngles top = standAngles();
    top.pitch = -4.0f;
    top.spineFlex = -3.0f;
    Key& k2 = q.add(0.7f * P, top, kFeet, Ease::Out);
    k2.reach = handsAt(vec3(o.centre.x, 0.82f, o.centre.z + 0.02f), half - 0.02f);
    k2.elbowDir = elbows;
    q.finish(m);
}

}  // namespace

void registerLowerBody(std::vector<std::pair<std::string, Generator>>& out) {
    out.push_back({"sit_down", genSitDown});
    out.push_back({"stand_up", genStandUp});
    out.push_back({"sit", genSit});
    out.push_back({"squat", genSquat});
    out.push_back({"crouch", genCrouch});
    out.push_back({"kneel", genKneel});
    out.push_back({"lunge", genLunge});
    out.push_back({"lie_down", genLieDown});
    out.push_back({"get_up", genGetUp});
    out.push_back({"fall", genFall});
    out.push_back({"stumble", genStumble});
    out.push_back({"balance", genBalance});
    out.push_back({"kick", genKick});
    out.push_back({"stomp", genStomp});
    out.push_back({"jumping_jacks", genJumpingJacks});
    out.push_back({"crawl", genCrawl});
    out.push_back({"push_up", genPushUp});
    out.push_back({"sit_up", genSitUp});
    out.push_back({"handstand", genHandstand});
    out.push_back({"cartwheel", genCartwheel});
    out.push_back({"pick_up", [](GenContext& c, Motion& m) { genPickUp(c, m, false); }});
    out.push_back({"place", [](GenContext& c, Motion& m) { genPickUp(c, m, true); }});
    out.push_back({"lift", genLift});
}

}  // namespace mar::synth
