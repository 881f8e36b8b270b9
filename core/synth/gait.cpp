#include "core/synth/gait.h"

#include <algorithm>
#include <cmath>

#include "core/rig/anatomy.h"

namespace mar::synth {
namespace {

using anat::Dof;

struct PathSample {
    vec3 pos;        // pelvis ground position (y = 0)
    float heading;
    float speed01;   // 0..1 fraction of cruise speed (drives bob and arm swing)
    vec3 fwd{0.0f, 0.0f, 1.0f};  // direction of travel
};

// Pelvis path sampled finely in time; s(t) follows a smooth speed window.
class PathTable {
public:
    PathTable(const GaitPlan& plan, float tA, float tB, float duration, float distance, float startHeading) {
        dt_ = 1.0f / 240.0f;
        int n = static_cast<int>(std::ceil(duration / dt_)) + 2;
        float ramp = std::clamp(0.35f * (tB - tA), 0.05f, 0.6f);
        std::vector<float> v(n);
        double area = 0;
        for (int i = 0; i < n; ++i) {
            v[i] = window(i * dt_, tA, tB, ramp);
            area += v[i] * dt_;
        }
        float scale = area > 1e-6 ? static_cast<float>(distance / area) : 0.0f;
        vec3 local(0, 0, 1);
        switch (plan.dir) {
            case MoveDir::Forward: local = {0, 0, 1}; break;
            case MoveDir::Backward: local = {0, 0, -1}; break;
            case MoveDir::Left: local = {1, 0, 0}; break;
            case MoveDir::Right: local = {-1, 0, 0}; break;
        }
        local_ = local;
        samples_.resize(n);
        vec3 pos(0.0f);
        float s = 0.0f;
        double acc = 0;  // fraction of the speed window elapsed (drives on-the-spot turns)
        for (int i = 0; i < n; ++i) {
            float sv = v[i] * scale;
            acc += v[i] * dt_;
            float h = distance > 1e-6f ? startHeading + plan.turnRate * s
                                       : startHeading + plan.turnTotal * static_cast<float>(area > 1e-6 ? acc / area : 0.0);
            samples_[i] = {pos, h, v[i]};
            pos += yawRotation(h) * local * (sv * dt_);
            s += sv * dt_;
        }
    }
    PathSample at(float t) const {
        float x = std::clamp(t / dt_, 0.0f, static_cast<float>(samples_.size() - 1));
        int i = static_cast<int>(x);
        int j = std::min(i + 1, static_cast<int>(samples_.size()) - 1);
        float w = x - i;
        const PathSample& a = samples_[i];
        const PathSample& b = samples_[j];
        float h = a.heading + (b.heading - a.heading) * w;
        return {glm::mix(a.pos, b.pos, w), h, a.speed01 + (b.speed01 - a.speed01) * w, yawRotation(h) * local_};
    }

private:
    float dt_;
    vec3 local_{0, 0, 1};
    std::vector<PathSample> samples_;
};

struct Plant {
    vec3 ankle;      // flat ankle position (world, canonical)
    float heading;   // foot heading
    float tLand;     // time the foot lands here
    float tLift;     // time it lifts off again (inf = never)
};

struct FootGeom {
    float ankleH, ballH, len;
    vec3 ankleToBall;  // rest offset from ankle to the foot (ball) joint
};

vec3 lateralAxis(float h) { return yawRotation(h) * vec3(1, 0, 0); }

// Rotation by `pitch` (deg, + = toes up) about the foot's lateral axis.
quat pitchRot(float heading, float pitchDeg) {
    return yawRotation(heading) * glm::angleAxis(deg2rad(-pitchDeg), vec3(1, 0, 0)) * yawRotation(-heading);
}

// Ankle position for a foot planted at `pl` pitched by `pitch`: pivots about the heel when the
// toes are up, about the ball when the heel is up, so the contact point stays fixed.
vec3 pivotAnkle(const Plant& pl, const FootGeom& g, float pitch) {
    quat r = pitchRot(pl.heading, pitch);
    vec3 fwd = yawRotation(pl.heading) * vec3(0, 0, 1);
    if (pitch >= 0.0f) {
        vec3 heel = pl.ankle + vec3(0, -g.ankleH, 0) - fwd * (0.45f * g.len);
        return heel + r * (pl.ankle - heel);
    }
    vec3 ball = pl.ankle + yawRotation(pl.heading) * g.ankleToBall;
    return ball + r * (pl.ankle - ball);
}

// Keeps the swing knee bent at least `minKneeDeg`: an ankle target too far from the hip (the
// foot left behind at toe-off, reached for at strike) is raised towards the buttock instead of
// straightening the leg, which is what made the knee snap straight for a frame.
vec3 foldSwingLeg(const Skeleton& sk, const Pose& p, Side sd, const vec3& ankle, float minKneeDeg) {
    if (minKneeDeg <= 0.5f) return ankle;
    int hip = sideJoint(sd, LeftHip);
    vec3 hipW = p.root + p.rot[Pelvis] * sk.offsets[hip];
    float l1 = glm::length(sk.offsets[hip + 3]), l2 = glm::length(sk.offsets[hip + 6]);
    float k = deg2rad(std::min(minKneeDeg, 150.0f));
    float rMax = std::sqrt(l1 * l1 + l2 * l2 + 2.0f * l1 * l2 * std::cos(k));
    vec3 d = ankle - hipW;
    if (glm::length(d) <= rMax) return ankle;
    float horiz = std::sqrt(d.x * d.x + d.z * d.z);
    if (horiz < rMax * 0.98f) {
        // Lift the foot (heel up behind) until it is in reach.
        return vec3(ankle.x, hipW.y - std::sqrt(rMax * rMax - horiz * horiz), ankle.z);
    }
    return hipW + d * (rMax / glm::length(d));
}

// Pelvis height gained on stairs at time t: one rise per step, during the single support on the
// new tread going up (the leading leg pushes the body up), during the swing going down (the
// stance knee lowers the body onto the next tread). Monotonic, so it never jumps or dips.
float stairHeight(const GaitStyle& st, int N, float t0, float Ts, float Tsw, float t) {
    if (st.rise == 0.0f) return 0.0f;
    float y = 0.0f;
    for (int k = 0; k < N; ++k) {
        float tLift = t0 + k * Ts, tLand = tLift + Tsw;
        float a = st.rise > 0.0f ? tLand - 0.15f * Ts : tLift + 0.25f * Tsw;
        float b = st.rise > 0.0f ? tLand + 0.75f * Ts : tLand + 0.3f * Ts;
        y += st.rise * minJerk(clamp01((t - a) / (b - a)));
    }
    return y;
}

}  // namespace

void generateGait(GenContext& ctx, const GaitPlan& plan, Motion& m) {
    const Skeleton& sk = ctx.skel;
    const GaitStyle& st = plan.style;
    const auto rest = sk.restPositions();
    FootGeom fg;
    fg.ankleH = rest[LeftAnkle].y;
    fg.ballH = rest[LeftFoot].y;
    fg.ankleToBall = sk.offsets[LeftFoot];
    fg.len = glm::length(fg.ankleToBall);

    const float D = ctx.duration;
    float Ts = 60.0f / std::max(st.cadence, 30.0f) / std::clamp(ctx.var.tempo, 0.8f, 1.25f);
    const float t0 = 0.12f;
    const float endPad = 0.25f;
    float Tsw = st.swingFrac * 2.0f * Ts;
    int N = plan.steps;
    if (N < 0) N = std::max(1, static_cast<int>(std::floor((D - t0 - endPad - Tsw) / Ts)));
    N = std::clamp(N, 1, 400);
    // Fit the schedule into the duration: the closing step (k = N) must land before the end.
    if (t0 + N * Ts + Tsw > D - endPad) {
        Ts = std::max(0.22f, (D - t0 - endPad) / (N + 2.0f * st.swingFrac));
        Tsw = st.swingFrac * 2.0f * Ts;
    }
    const bool flight = st.swingFrac > 0.5f;
    const float stanceT = 2.0f * Ts - Tsw;
    const float delta = flight ? 0.5f * stanceT : 0.5f * Ts;
    float stepLen = st.speed * Ts * ctx.var.jitter(1.0f, 0.05f);
    const float distance = stepLen * N;
    const float tA = t0, tB = t0 + N * Ts + Tsw;

    // Start pose: feet where they are, heading 0, pelvis height from the body's standing height.
    Pose start = ctx.start;
    auto sj = jointPositions(sk, start);
    const float standY = sk.offsets[0].y;  // pelvis height standing (rest)
    GaitPlan pathPlan = plan;
    if (plan.pathTurn != 0.0f && distance > 1e-3f) pathPlan.turnRate = plan.pathTurn / distance;
    PathTable path(pathPlan, tA, tB, D + 0.5f, distance, 0.0f);

    std::array<std::vector<Plant>, 2> plants;
    for (int s = 0; s < 2; ++s) {
        int ankle = s == 0 ? LeftAnkle : RightAnkle;
        vec3 a = sj[ankle];
        a.y = fg.ankleH;
        auto g = globalRotations(start);
        plants[s].push_back({a, headingOf(g[ankle]), -1.0f, INFINITY});
    }
    const float width = std::max(st.stepWidth, plan.dir == MoveDir::Left || plan.dir == MoveDir::Right ? 0.17f : 0.0f);
    for (int k = 0; k <= N; ++k) {
        bool left = (k % 2 == 0) == plan.firstLeft;
        int s = left ? 0 : 1;
        float tLift = t0 + k * Ts;
        float tLand = tLift + Tsw;
        float tp = k == N ? tB : tLand + delta;
        PathSample ps = path.at(tp);
        float side = left ? 1.0f : -1.0f;
        vec3 a = ps.pos + lateralAxis(ps.heading) * (side * width);
        // Stairs: step k lands on tread k + 1; the closing step joins the last tread.
        a.y = fg.ankleH + st.rise * std::min(k + 1, N);
        float toeOut = side * deg2rad(4.0f);
        plants[s].back().tLift = tLift;
        plants[s].push_back({a, ps.heading + toeOut, tLand, INFINITY});
    }

    m.frames.clear();
    m.contacts.clear();
    const float h = standY - st.pelvisDrop * ctx.var.jitter(1.0f, 0.1f);
    std::vector<float> swayHist;
    float swaySmoothed = 0.0f;
    for (int f = 0; f < ctx.frames; ++f) {
        float t = ctx.t(f);
        PathSample ps = path.at(t);
        // 1 while stepping, easing to 0 once the closing step has landed: posture (drop, lean,
        // tilt, bent running arms) returns to a relaxed stance when the body stops.
        const float moving = window(t, 0.0f, tB + 0.45f, 0.4f);
        Pose p = start;
        FootContact contact{false, false};
        vec3 ankleT[2];
        float pitch[2], footHead[2], swingFold[2] = {0.0f, 0.0f}, swingPhi[2] = {-1.0f, -1.0f}, stanceU[2] = {0.0f, 0.0f};
        bool toePivot[2] = {false, false};
        for (int s = 0; s < 2; ++s) {
            const auto& pl = plants[s];
            // Find the plant in stance, or the swing between two plants.
            size_t i = 0;
            while (i + 1 < pl.size() && t >= pl[i + 1].tLand) ++i;
            const Plant& cur = pl[i];
            bool moving = (i + 1 < pl.size()) && t >= cur.tLift;
            if (!moving) {
                float stance = (std::isinf(cur.tLift) ? 1e9f : cur.tLift) - std::max(cur.tLand, 0.0f);
                float since = t - cur.tLand;
                float until = cur.tLift - t;
                float pch = 0.0f;
                stanceU[s] = cur.tLand >= 0.0f && !std::isinf(cur.tLift) ? clamp01(since / std::max(stance, 1e-3f)) : 0.5f;
                if (cur.tLand >= 0.0f && since < 0.15f * stance) pch = st.heelStrike * (1.0f - minJerk(since / (0.15f * stance)));
                float roll = std::min(0.3f * stance, Ts * 0.55f);
                if (!std::isinf(cur.tLift) && until < roll) pch = -st.toeOff * minJerk(1.0f - until / roll);
                ankleT[s] = pivotAnkle(cur, fg, pch);
                pitch[s] = pch;
                footHead[s] = cur.heading;
                toePivot[s] = pch < 0.0f;
                contact[s] = true;
            } else {
                const Plant& nxt = pl[i + 1];
                float phi = clamp01((t - cur.tLift) / std::max(nxt.tLand - cur.tLift, 1e-3f));
                vec3 from = pivotAnkle(cur, fg, -st.toeOff);
                vec3 to = pivotAnkle(nxt, fg, st.heelStrike);
                float e = minJerk(phi);
                // The foot leaves the ground already moving forward with the body (a minimum-jerk
                // start from rest left it trailing 0.5 m behind the hip, and the swing fold then
                // lifted it 0.25 m): a Hermite ease with the body's share of the swing as its
                // initial slope, arriving at rest for the strike.
                float travel = path.at(cur.tLift).speed01 * stepLen * (nxt.tLand - cur.tLift) / Ts;
                float span = glm::length(vec2(to.x - from.x, to.z - from.z));
                float s0 = span > 0.05f ? std::clamp(travel / span, 0.0f, 0.9f) : 0.0f;
                // The toe clears the floor before the foot moves, and the foot arrives over its
                // plant before it sets down: moving along the floor counts as sliding (it did, up
                // to 5 cm a frame at the strike and the toe-off of running).
                float ph = phi;
                float eh = s0 * ph * (1.0f - ph) * (1.0f - ph) + ph * ph * (3.0f - 2.0f * ph);
                vec3 a = glm::mix(from, to, eh);
                a.y = glm::mix(from.y, to.y, e);
                if (st.rise != 0.0f) {
                    // Stairs: going up the foot rises first and then moves over the tread (the toe
                    // clears the riser); going down it moves out over the edge first, then lowers.
                    bool up = to.y > from.y + 0.01f, down = to.y < from.y - 0.01f;
                    float ev = up ? minJerk(clamp01(phi / 0.6f)) : down ? minJerk(clamp01((phi - 0.3f) / 0.7f)) : e;
                    float eh = up ? minJerk(clamp01((phi - 0.15f) / 0.85f)) : down ? minJerk(clamp01(phi / 0.75f)) : e;
                    a = glm::mix(from, to, eh);
                    a.y = glm::mix(from.y, to.y, ev);
                }
                // Running folds the swing leg early (heel towards the buttock), walking peaks mid-swing.
                float lift = liftBump(phi, flight ? 0.32f : 0.42f);
                a.y += (st.clearance + st.kneeLift) * lift;
                if (flight) {  // heel kicks up behind in running
                    vec3 back = -(yawRotation(cur.heading) * vec3(0, 0, 1));
                    a += back * (0.12f * liftBump(phi, 0.3f));
                }
                ankleT[s] = a;
                swingFold[s] = liftBump(phi, st.swingFoldPeak > 0.0f ? st.swingFoldPeak : flight ? 0.36f : 0.3f);
                swingPhi[s] = phi;
                pitch[s] = glm::mix(-st.toeOff, st.heelStrike, minJerk(phi)) + 12.0f * liftBump(phi) * (flight ? -0.5f : 0.6f);
                footHead[s] = cur.heading + (nxt.heading - cur.heading) * e;
            }
        }
        // Pelvis: path position, weight shift towards the stance foot, vertical bob.
        vec3 lat = lateralAxis(ps.heading);
        float stanceLat = 0.0f;
        int nStance = 0;
        for (int s = 0; s < 2; ++s)
            if (contact[s]) {
                stanceLat += glm::dot(ankleT[s] - ps.pos, lat);
                ++nStance;
            }
        float swayTarget = nStance ? 0.22f * stanceLat / nStance : 0.0f;
        swaySmoothed += (swayTarget - swaySmoothed) * 0.35f;
        float psi = (t - t0) / Ts;
        float lowPhase = flight ? (2.0f * st.swingFrac + (1.0f - st.swingFrac)) : 2.0f * st.swingFrac;
        float activity = std::max(ps.speed01, plan.turnTotal != 0.0f || st.speed < 0.05f ? window(t, tA, tB, 0.2f) * 0.5f : 0.0f);
        float bob = -st.bob * std::cos(2.0f * kPi * (psi - lowPhase)) * activity;
        float riseY = stairHeight(st, N, t0, Ts, Tsw, t);
        // Standing height at the level reached so far (the start and the stop blend towards it).
        float stopY = standY - 0.01f + riseY;
        float y = t < tA ? glm::mix(start.root.y, h + bob + riseY, minJerk(t / std::max(tA, 1e-3f)))
                         : glm::mix(stopY, h + bob + riseY, moving);
        // The body speeds up and slows down within each step (fastest around double support).
        float surge = st.speedSurge * stepLen / (2.0f * kPi) * std::sin(2.0f * kPi * (psi - (flight ? 0.5f : 0.88f))) * ps.speed01;
        p.root = ps.pos + lat * swaySmoothed + ps.fwd * surge + vec3(0, y, 0);

        // Pelvis rotation: heading, transverse rotation with the legs, small list and tilt.
        vec3 fwd = yawRotation(ps.heading) * vec3(0, 0, 1);
        float dz = glm::dot(ankleT[0] - ankleT[1], fwd);
        // Transverse pelvis rotation with the legs: the hip of the leading leg forward.
        float yawOff = -deg2rad(st.pelvisYaw) * std::clamp(dz / std::max(stepLen, 0.2f), -1.0f, 1.0f) * activity *
                       (plan.dir == MoveDir::Forward ? 1.0f : 0.5f);
        // A run's list is smaller (2 degrees): it switches three times a stride (stance, flight,
        // stance), and at 3 degrees it swayed the free head 12.8 cm (real runs: 4.8-11.5).
        const float listDeg = flight ? 2.0f : 3.0f;
        float list = std::clamp(deg2rad(listDeg) * (contact[0] ? -1.0f : 0.0f) + deg2rad(listDeg) * (contact[1] ? 1.0f : 0.0f), -0.06f, 0.06f) * activity;
        // Anterior pelvic tilt (~5-10 degrees in gait) keeps the trailing hip's extension in range.
        quat tilt = glm::angleAxis(deg2rad(0.6f * st.trunkLean + (flight ? 12.0f : 6.0f)) * moving, vec3(1, 0, 0)) *
                    glm::angleAxis(list, vec3(0, 0, 1));
        p.rot[Pelvis] = yawRotation(ps.heading + yawOff) * tilt;
        // Reach: a foot landing out of reach of the hip strikes with a locked knee (7 degrees in
        // running) and the knee then snaps to 30+ degrees in one frame, while the heel slides as the
        // limiter spreads the snap. The pelvis comes down instead, so the knee keeps at least
        // `strikeKnee` of flexion on a landing foot (joggers land on a bent knee); the landing foot's
        // share fades in over late swing, so the lowering starts before the strike.
        if (st.strikeKnee > 0.0f) {
            const float kneeMin = deg2rad(st.strikeKnee);
            float need = 0.0f;
            for (int s = 0; s < 2; ++s) {
                // Only around the strike: late in stance the heel rises and the toe pivot reaches back.
                float w = contact[s] ? 1.0f - minJerk(clamp01((stanceU[s] - 0.25f) / 0.3f))
                                     : swingPhi[s] >= 0.0f ? minJerk(clamp01((swingPhi[s] - 0.55f) / 0.45f)) : 0.0f;
                if (w <= 0.0f) continue;
                int hip = s == 0 ? LeftHip : RightHip;
                vec3 hipW = p.root + p.rot[Pelvis] * sk.offsets[hip];
                float l1 = glm::length(sk.offsets[hip + 3]), l2 = glm::length(sk.offsets[hip + 6]);
                float reach = std::sqrt(l1 * l1 + l2 * l2 + 2.0f * l1 * l2 * std::cos(kneeMin));
                vec3 d = ankleT[s] - hipW;
                float horiz2 = std::min(d.x * d.x + d.z * d.z, 0.95f * reach * reach);
                float over = hipW.y - (ankleT[s].y + std::sqrt(reach * reach - horiz2));
                // Soft maximum with zero (8 mm knee), so the lowering eases in and out.
                const float k = 0.008f;
                float soft = over > 8.0f * k ? over : k * std::log1p(std::exp(over / k));
                need = std::max(need, w * soft);
            }
            p.root.y -= need * moving;
        }

        // Legs by IK, feet oriented by their plant / swing pitch, toes flat during heel-off.
        for (int s = 0; s < 2; ++s) {
            Side sd = s == 0 ? Side::Left : Side::Right;
            vec3 kneeDir = yawRotation(footHead[s]) * vec3(0.05f * (s == 0 ? 1.0f : -1.0f), 0.0f, 1.0f);
            if (!contact[s]) ankleT[s] = foldSwingLeg(sk, p, sd, ankleT[s], st.swingKnee * swingFold[s]);
            legIK(sk, p, sd, ankleT[s], kneeDir);
            setFootOrientation(p, sd, footHead[s], pitch[s]);
            // The ankle dorsiflexes ~20 degrees at most: past that the heel must come up
            // (pivoting on the ball), as it does in late stance.
            int ankleJ = s == 0 ? LeftAnkle : RightAnkle;
            for (int it = 0; it < 4 && contact[s]; ++it) {
                float dorsi = anat::decompose(ankleJ, p.rot[ankleJ]).flex;
                if (dorsi <= 18.0f) break;
                size_t i = 0;
                const auto& pl = plants[s];
                while (i + 1 < pl.size() && t >= pl[i + 1].tLand) ++i;
                pitch[s] -= dorsi - 18.0f;
                ankleT[s] = pivotAnkle(pl[i], fg, pitch[s]);
                toePivot[s] = pitch[s] < 0.0f;
                legIK(sk, p, sd, ankleT[s], kneeDir);
                setFootOrientation(p, sd, footHead[s], pitch[s]);
            }
            if (!contact[s]) {  // in the air the foot keeps within the ankle's range
                anat::Angles an = anat::decompose(ankleJ, p.rot[ankleJ]);
                an.flex = std::clamp(an.flex, -45.0f, 18.0f);
                an.abd = std::clamp(an.abd, -15.0f, 15.0f);
                an.rot = std::clamp(an.rot, -20.0f, 20.0f);
                p.rot[ankleJ] = anat::joint3(ankleJ, an.flex, an.abd, an.rot);
            }
            int foot = s == 0 ? LeftFoot : RightFoot;
            if (toePivot[s]) {
                auto g = globalRotations(p);
                p.rot[foot] = normalizeSafe(glm::inverse(g[foot - 3]) * yawRotation(footHead[s]));
            } else {
                p.rot[foot] = quat(1, 0, 0, 0);
            }
        }

        // Trunk: lean, counter-rotation against the pelvis, head stabilised on the heading.
        float lean = st.trunkLean * moving;
        // The spine undoes the pelvis rotation and turns the shoulder line the other way.
        float shoulderTurn = st.pelvisYaw > 0.0f ? -st.shoulderYaw * rad2deg(yawOff) / st.pelvisYaw : 0.0f;
        float counter = -rad2deg(yawOff) + shoulderTurn;
        p.rot[Spine1] = anat::joint3(Spine1, 0.3f * lean - (flight ? 12.0f : 6.0f) * moving, 0.0f, 0.3f * counter);
        p.rot[Spine2] = anat::joint3(Spine2, 0.2f * lean, 0.0f, 0.35f * counter);
        p.rot[Spine3] = anat::joint3(Spine3, 0.1f * lean, 0.0f, 0.35f * counter);
        float headPitch = -0.5f * lean + 4.0f;
        // The head stays on the heading while the shoulders turn under it.
        p.rot[Neck] = anat::joint3(Neck, 0.5f * headPitch, 0.0f, -0.6f * shoulderTurn);
        p.rot[Head] = anat::joint3(Head, 0.5f * headPitch, 0.0f, -0.4f * shoulderTurn);

        // Arms swing against the legs: the left arm goes forward with the right foot.
        float half = std::max(stepLen * 0.5f, 0.15f);
        for (int s = 0; s < 2; ++s) {
            Side sd = s == 0 ? Side::Left : Side::Right;
            float rel = glm::dot(ankleT[s] - p.root, fwd) / half;  // + when this foot is ahead
            float sw = std::clamp(-rel, -1.2f, 1.2f) * st.armSwing * ctx.var.amp * activity - st.armBack * activity;
            if (plan.dir == MoveDir::Left || plan.dir == MoveDir::Right) sw *= 0.3f;
            float el = glm::mix(12.0f, st.elbowBase, moving) + st.elbowSwing * std::max(0.0f, (sw + st.armBack * activity) / std::max(st.armSwing, 1.0f));
            relaxArm(p, sd, sw, el);
        }
        m.frames.push_back(p);
        m.contacts.push_back(contact);
    }
}

}  // namespace mar::synth
