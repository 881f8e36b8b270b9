// Dancing: footwork on the beat (step-touches, grapevines, box steps, kick-ball-changes, turns),
// the weight carried over the foot that lands, a bounce in the knees, the hips and shoulders
// twisting against each other, and arm figures that change every phrase. The seed picks the
// style: which figures, their order, tempo, bounce and arm carriage. The feet are posed with IK
// on their own plants (they never slide); m.contacts says which are down.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/rig/anatomy.h"
#include "core/synth/pose_keys.h"
#include "core/synth/synth.h"

namespace mar::synth {
namespace {

using anat::Dof;

// The forward-back part of every arm figure, stretched: real dancers' wrists sweep 0.91-0.94 m
// (ours 0.69-0.79 before).
constexpr float kArmReach = 1.4f;
// The hips' share of the twist, which keeps one phase against the beat on every seed (a seeded
// phase made the twist add to one seed's half turn and cancel another's: pelvis yaw 68-155 deg).
constexpr float kHipTwist = 0.8f;
// The shoulders' share, the other way: with 0.9 the chest swung 137-141 deg (real 88-106).
constexpr float kShoulderTwist = 0.35f;

// One foot move on one beat, in the body frame of the moment (x left, z forward), relative to
// the foot that stays down: where the moving foot lands, how the body turns, how high it lifts.
struct Move {
    int foot;          // 0 = the phrase's lead foot, 1 = the other
    float x, z;        // landing offset from the stance foot (x outward of the lead side), m
    float turn;        // heading change over the beat (deg, + = towards the lead side)
    float lift;        // peak ankle lift (m)
    float kick = 0.0f; // forward flick of the foot at mid-swing (m)
};

using Figure = std::vector<Move>;

// Figures of eight beats (x is along the lead foot's side: + = further out on that side). Real
// dances (CMU 05_*, 60_*) travel: long steps that carry the body, broken by sharp turns. A 6 s
// dance plays only ~6 beats, so which half-figure a seed starts with decides its turning: every
// half-figure holds the same one half turn (a spin in one of them gave one seed 177 deg of pelvis
// yaw and a turnless kick-ball-change another 66; real 93-118). Lifts are ankle heights (m): every
// step clears the floor by ~11 cm (real 0.11-0.13) so the step is seen; a small ball-change step
// dropped under the step detector's 4 cm.
const std::vector<Figure>& figures() {
    static const std::vector<Figure> f = {
        // walk forward, pivot half round; walk back, pivot the other way
        {{0, 0.12f, 0.44f, 0, 0.10f}, {1, -0.12f, 0.44f, 0, 0.10f}, {0, 0.12f, 0.44f, 0, 0.10f}, {1, -0.16f, 0.06f, 180, 0.11f},
         {0, 0.12f, 0.44f, 0, 0.10f}, {1, -0.12f, 0.44f, 0, 0.10f}, {0, 0.12f, 0.44f, 0, 0.10f}, {1, -0.16f, 0.06f, -180, 0.11f}},
        // grapevine (side, behind, side) closed by a half turn on the lead foot; and back
        {{0, 0.42f, 0.0f, 0, 0.10f}, {1, 0.16f, -0.18f, 0, 0.10f}, {0, 0.42f, 0.10f, 0, 0.10f}, {1, -0.16f, 0.0f, 180, 0.11f},
         {1, -0.42f, 0.0f, 0, 0.10f}, {0, -0.16f, -0.18f, 0, 0.10f}, {1, -0.42f, 0.10f, 0, 0.10f}, {0, 0.16f, 0.0f, -180, 0.11f}},
        // promenade: long steps curving round, a half turn to close the arc
        {{0, 0.10f, 0.44f, 30, 0.10f}, {1, -0.10f, 0.44f, 30, 0.10f}, {0, 0.10f, 0.44f, 30, 0.10f}, {1, -0.16f, 0.06f, 180, 0.11f},
         {0, 0.10f, 0.44f, -30, 0.10f}, {1, -0.10f, 0.44f, -30, 0.10f}, {0, 0.10f, 0.44f, -30, 0.10f}, {1, -0.16f, 0.06f, -180, 0.11f}},
        // kick-ball-change travelling forward and a half turn out of it; travel and turn back
        {{0, 0.15f, 0.34f, 0, 0.22f, 0.35f}, {0, 0.15f, -0.06f, 0, 0.09f}, {1, -0.14f, 0.44f, 0, 0.10f}, {0, 0.16f, 0.06f, 180, 0.11f},
         {1, -0.12f, 0.44f, 0, 0.10f}, {0, 0.12f, 0.44f, 0, 0.10f}, {1, -0.12f, 0.44f, 0, 0.10f}, {0, 0.16f, 0.06f, -180, 0.11f}},
    };
    return f;
}

// Arm carriage of a figure (chest frame directions per arm at the beat phase u in [0,1) of a
// one-beat cycle); `s` = +1 for the lead arm, -1 for the other. Every figure sweeps the wrist
// forward and back (real wrists 0.91-0.94 m; arms swinging side to side in front of the chest, or
// held overhead, gave one seed 0.58 m and joint speeds under the real 595 deg/s). The sweeps stay
// in the arm's own sagittal half (never towards the other shoulder), where the shoulder's shortest
// arc from the T-pose is well defined: an arm swinging across and forward-back at once flipped.
struct ArmShape {
    vec3 dir;
    float elbow;
};
// A direction at `phi` degrees in the arm's sagittal plane (0 = down, 90 = forward, 180 = up),
// `k` out to the side.
vec3 sagittal(float phi, float k) { return vec3(k, -std::cos(deg2rad(phi)), std::sin(deg2rad(phi))); }
ArmShape armShape(int motif, float u, float s, float lat) {
    float c = std::cos(2.0f * kPi * u), sn = std::sin(2.0f * kPi * u), cs = c * s;
    switch (motif) {
        case 0:  // long arms sweeping forward-up and back-down against each other
            return {sagittal(30.0f + 70.0f * cs, lat * 0.3f), 20.0f + 25.0f * (0.5f - 0.5f * cs)};
        case 1:  // disco: one arm points up and forward, the other down and back
            return {vec3(lat * 0.5f, -0.8f + 1.6f * (0.5f + 0.5f * cs), kArmReach * 0.9f * cs), 25.0f + 40.0f * (0.5f - 0.5f * cs)};
        case 2:  // pumping: the arm drives forward straight and pulls back bent
            return {sagittal(25.0f + 65.0f * cs, lat * 0.25f), 20.0f + 70.0f * (0.5f - 0.5f * cs)};
        case 3:  // high sweeps: forward up over the head and back down behind
            return {sagittal(60.0f + 85.0f * cs, lat * 0.35f), 30.0f + 20.0f * c};
        default:  // open arms reaching out and in front, rolling, elbows soft
            return {vec3(lat * (0.45f + 0.35f * sn), -0.35f + 0.3f * cs, kArmReach * (0.35f + 0.6f * cs)), 35.0f + 20.0f * sn};
    }
}

}  // namespace

void genDance(GenContext& c, Motion& m) {
    if (c.posture != Posture::Standing) c.notes.push_back("dancing starts from standing");
    const Skeleton& sk = c.skel;
    Variation& v = c.var;
    const float speed = c.spec.params.speed ? std::clamp(*c.spec.params.speed, 0.5f, 2.0f) : 1.0f;
    const float amp = std::clamp(c.spec.params.amplitude.value_or(1.0f) * v.amp, 0.5f, 1.5f);
    // The seed's style: tempo, bounce, which figures in which order, arm motifs, lead side.
    // Real dances (CMU 05_*, salsa 60_*) travel in long steps at 67-71 steps/min, the pelvis
    // 0.73-0.80 m/s, hips and shoulders swinging through ~90-118 deg with the turns, wrists
    // sweeping ~0.9 m: one foot move per beat at that slow tempo, each move carrying the body.
    const float beat = 60.0f / (v.uniform(66.0f, 74.0f) * speed);
    const float moveT = beat;                      // one foot move per beat
    const float reach = v.uniform(1.8f, 2.0f);     // step size of this dancer (real: 0.38-0.39 m a step)
    // The free foot reaches past its landing and back; more (0.16-0.26 m) put the swing ankle out of
    // the leg's reach, so the IK lifted it: foot clearance 0.15-0.16 m on long steps (real 0.11-0.13).
    const float flick = v.uniform(0.06f, 0.10f) * amp;
    const float bounce = v.uniform(0.06f, 0.09f) * amp;  // real pelvis bob 5-18 cm
    const float twistAmp = v.uniform(50.0f, 60.0f) * amp;
    const int nFig = static_cast<int>(figures().size());
    std::array<int, 4> order{0, 1, 2, 3};
    for (int i = 3; i > 0; --i) std::swap(order[i], order[static_cast<int>(v.uniform(0.0f, i + 0.999f))]);
    std::array<int, 4> motifs{0, 1, 2, 3};
    for (int i = 3; i > 0; --i) std::swap(motifs[i], motifs[static_cast<int>(v.uniform(0.0f, i + 0.999f))]);
    if (v.uniform(0.0f, 1.0f) < 0.4f) motifs[static_cast<int>(v.uniform(0.0f, 3.999f))] = 4;
    const int lead0 = v.asym < 0.0f ? 0 : 1;  // 0 = left foot leads the first figure

    const auto rest = sk.restPositions();
    const float ankleH = rest[LeftAnkle].y;
    auto j0 = jointPositions(sk, c.start);
    std::array<vec3, 2> foot{vec3(j0[LeftAnkle].x, ankleH, j0[LeftAnkle].z), vec3(j0[RightAnkle].x, ankleH, j0[RightAnkle].z)};
    float heading = 0.0f;
    const float lead = 0.3f, tail = 0.5f;
    const int beats = std::max(4, static_cast<int>(std::lround((c.duration - lead - tail) / moveT)));  // foot moves

    // Plan: per beat, which foot moves from where to where, and the heading over it.
    struct Step {
        int foot;
        vec3 from, to;
        float h0, h1, lift, kick;
    };
    std::vector<Step> steps;
    for (int b = 0; b < beats; ++b) {
        // Half a figure at a time (four moves), so a short dance still shows several.
        int fig = order[(b / 4) % 4] % nFig;
        int leadFoot = ((b / 8) % 2 == 0) ? lead0 : 1 - lead0;
        const Move& mv = figures()[fig][b % 4 + 4 * ((b / 4) % 2)];
        int fm = mv.foot == 0 ? leadFoot : 1 - leadFoot;
        float out = leadFoot == 0 ? 1.0f : -1.0f;  // +x is the left side
        float turn = deg2rad(mv.turn) * out;
        float h1 = heading + turn;
        // The last beat comes home: feet side by side under the hips.
        bool closing = b >= beats - 1;
        vec3 stance = foot[1 - fm];
        vec3 off = yawRotation(h1) * vec3(mv.x * out * amp * reach, 0.0f, mv.z * amp * reach);
        if (closing) {
            h1 = heading;
            off = yawRotation(h1) * vec3((fm == 0 ? 1.0f : -1.0f) * 0.17f, 0.0f, 0.0f);
        }
        vec3 to = stance + off;
        // Feet never cross through each other: keep the moving foot at least 12 cm from the stance foot.
        vec3 d = to - stance;
        if (glm::length(d) < 0.12f) to = stance + (glm::length(d) > 1e-4f ? d / glm::length(d) : vec3(0.12f, 0, 0)) * 0.12f;
        to.y = ankleH;
        steps.push_back({fm, foot[fm], to, heading, h1, mv.lift * (0.9f + 0.1f * amp), 1.3f * mv.kick * amp});
        foot[fm] = to;
        heading = h1;
    }

    m.frames.clear();
    m.contacts.clear();
    const float standY = sk.offsets[0].y;
    Pose base = neutralStance(sk);
    vec3 smooth(0.0f);
    for (int f = 0; f < c.frames; ++f) {
        const float t = c.t(f);
        const float tb = (t - lead) / moveT;  // in foot moves
        const float on = window(t, lead - 0.2f, lead + beats * moveT + 0.1f, 0.35f);  // dancing at all
        Pose p = base;
        std::array<vec3, 2> ank{vec3(j0[LeftAnkle].x, ankleH, j0[LeftAnkle].z), vec3(j0[RightAnkle].x, ankleH, j0[RightAnkle].z)};
        std::array<float, 2> fh{0.0f, 0.0f}, pitch{0.0f, 0.0f};
        FootContact contact{true, true};
        float hd = 0.0f;
        // Replay the plan up to now: completed steps are planted, the current one swings.
        int cur = std::clamp(static_cast<int>(std::floor(tb)), -1, beats - 1);
        for (int b = 0; b <= cur && b < beats; ++b) {
            const Step& st = steps[b];
            float u = b < cur ? 1.0f : clamp01((tb - b) / 0.75f);  // swing over 75% of the move
            float e = minJerk(u);
            ank[st.foot] = glm::mix(st.from, st.to, e);
            vec3 away = st.to - st.from;
            away.y = 0.0f;
            if (glm::length(away) > 1e-3f) ank[st.foot] += glm::normalize(away) * (flick * liftBump(u, 0.55f));
            ank[st.foot].y = ankleH + st.lift * liftBump(u, 0.45f);
            if (st.kick > 0.0f) ank[st.foot] += yawRotation(st.h0) * vec3(0, 0, st.kick * liftBump(u, 0.5f));
            fh[st.foot] = st.h0 + (st.h1 - st.h0) * e;
            // The stance foot has pivoted to the new heading once the swing is done (it snapped back
            // to the old one for the rest of the beat: knees pointing backwards after a spin).
            fh[1 - st.foot] = (b < cur || u >= 1.0f) ? st.h1 : fh[1 - st.foot];
            hd = st.h0 + (st.h1 - st.h0) * minJerk(clamp01((tb - b) / 0.75f));  // turns with the swing
            if (b == cur && u < 1.0f) {
                contact[st.foot] = false;
                pitch[st.foot] = -12.0f * liftBump(u, 0.3f) + (st.kick > 0.0f ? 25.0f * liftBump(u, 0.5f) : 0.0f);
                fh[1 - st.foot] = st.h0 + (st.h1 - st.h0) * e;  // pivot on the stance foot while turning
            }
        }
        // The weight: over the stance foot while the other swings, between the feet once it is down.
        vec3 mid = 0.5f * (ank[0] + ank[1]);
        vec3 centre = mid;
        if (cur >= 0 && cur < beats) {
            const Step& st = steps[cur];
            float u = clamp01(tb - cur);
            vec3 stance = ank[1 - st.foot];
            float over = 0.7f * std::sin(kPi * clamp01(u / 0.8f));
            centre = glm::mix(mid, stance, over);
        }
        centre.y = 0.0f;
        if (f == 0) smooth = vec3(mid.x, 0.0f, mid.z);
        smooth += (centre - smooth) * 0.25f;  // the body lags the footwork a little (speed var: real +-82-84 %)
        const float tBeat = (t - lead) / beat;
        float phase = tBeat - std::floor(tBeat);
        float down = bounce * on * (0.6f + 0.4f * std::cos(2.0f * kPi * phase));
        p.root = vec3(smooth.x, standY - 0.02f * on - down, smooth.z);
        // Hips twist with the footwork, the shoulders further the other way (real shoulder and hip
        // yaw are alike, 88-118 deg, carried mostly by the turns); a side lean over the stance leg.
        float tw = twistAmp * on * std::sin(kPi * tb) * (lead0 == 0 ? 1.0f : -1.0f);
        float lean = 6.0f * amp * on * std::sin(kPi * tb);
        p.rot[Pelvis] = yawRotation(hd + deg2rad(kHipTwist * tw)) * glm::angleAxis(deg2rad(4.0f * on), vec3(1, 0, 0)) *
                        glm::angleAxis(deg2rad(0.3f * lean), vec3(0, 0, 1));
        keys::pb::spine(p, 4.0f * on + 4.0f * on * std::cos(2.0f * kPi * phase), -lean, -(kHipTwist + kShoulderTwist) * tw);
        keys::pb::neck(p, -2.0f + 6.0f * on * std::fabs(std::sin(kPi * tb)), 0.55f * tw, 0.5f * lean);
        for (int s = 0; s < 2; ++s) {
            Side sd = s == 0 ? Side::Left : Side::Right;
            // Knees point between the foot and the hips' heading, so crossing steps stay in the hip's range.
            float kh = 0.5f * (fh[s] + hd + deg2rad(kHipTwist * tw));
            vec3 kneeDir = yawRotation(kh) * vec3(0.25f * (s == 0 ? 1.0f : -1.0f), 0.0f, 1.0f);
            legIK(sk, p, sd, ank[s], kneeDir);
            setFootOrientation(p, sd, fh[s], pitch[s]);
        }
        // Arms: one motif per four-beat phrase (the slow tempo leaves ~6 beats), blended across changes.
        int phrase = std::max(0, static_cast<int>(std::floor(tBeat / 4.0f)));
        float inPhrase = tBeat / 4.0f - phrase;
        float blend = minJerk(clamp01((inPhrase - 0.9f) / 0.1f));
        float u2 = tBeat;  // an arm cycle every beat (real arms move fast: joints 595-1304 deg/s)
        for (int s = 0; s < 2; ++s) {
            Side sd = s == 0 ? Side::Left : Side::Right;
            float lat = s == 0 ? 1.0f : -1.0f, sgn = (s == lead0) ? 1.0f : -1.0f;
            ArmShape a0 = armShape(motifs[phrase % 4], u2, sgn, lat), a1 = armShape(motifs[(phrase + 1) % 4], u2, sgn, lat);
            Pose pa = p, pb2 = p, pr = p;
            keys::pb::arm(pa, sd, a0.dir, a0.elbow, -lat * 35.0f, 10.0f);
            keys::pb::arm(pb2, sd, a1.dir, a1.elbow, -lat * 35.0f, 10.0f);
            relaxArm(pr, sd, 0.0f, 14.0f);
            for (int j : {sideJoint(sd, LeftCollar), sideJoint(sd, LeftShoulder), sideJoint(sd, LeftElbow), sideJoint(sd, LeftWrist)}) {
                quat q = slerpShortest(pa.rot[j], pb2.rot[j], blend);
                p.rot[j] = slerpShortest(pr.rot[j], q, on);
            }
        }
        keys::clampPoseToLimits(p);  // crossing and turning steps: every joint stays in its range
        m.frames.push_back(p);
        m.contacts.push_back(contact);
    }
}

void registerDance(std::vector<std::pair<std::string, Generator>>& out) { out.push_back({"dance", genDance}); }

}  // namespace mar::synth
