// Left/right and direction operators: mirror, side swap, reverse direction, turn the other
// way, turn scale; and stride (path length with re-planted feet).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/edit/op_internal.h"
#include "core/rig/blend.h"
#include "core/rig/foot_contact.h"
#include "core/rig/ground_frame.h"
#include "core/rig/rig.h"

namespace mar::edit {

Pose mirrorPose(const Pose& p) {
    Pose o;
    o.root = vec3(-p.root.x, p.root.y, p.root.z);
    // Reflection across the YZ plane conjugates a rotation by diag(-1,1,1): axis (x,y,z) ->
    // (x,-y,-z) with the angle kept.
    for (int j = 0; j < kNumJoints; ++j) {
        const quat& q = p.rot[mirrorJoint(j)];
        o.rot[j] = quat(q.w, q.x, -q.y, -q.z);
    }
    return o;
}

Motion mirrorMotion(const Motion& m) {
    Motion o = m;
    if (m.frames.empty()) return o;
    const rig::GroundFrame g = rig::GroundFrame::of(m.frames[0]);
    for (size_t f = 0; f < m.frames.size(); ++f) o.frames[f] = g.toWorld(mirrorPose(g.toLocal(m.frames[f])));
    for (auto& c : o.contacts) std::swap(c[0], c[1]);
    return o;
}

namespace detail {
namespace {

// Copies the mirrored motion onto `parts` over the window (faded), marking what changed.
void applyMirrored(Work& w, const Motion& mir, PartSet parts, const Range& r) {
    auto wt = windowWeights(w.n(), r);
    for (int f = r.a; f <= r.b; ++f) {
        Pose before = w.m.frames[f];
        rig::blendInto(w.m.frames[f], mir.frames[f], rig::JointWeights::of(parts, wt[f]));
        touchDiff(w, f, before, parts);
    }
    if (parts & kLegs && w.m.hasContacts() && mir.hasContacts())
        for (int f = r.a; f <= r.b; ++f) w.m.contacts[f] = mir.contacts[f];
}

float unwrappedTurn(const Motion& m, std::vector<float>* out = nullptr) {
    float acc = 0, prev = headingOf(m.frames[0].rot[0]);
    if (out) out->assign(1, 0.0f);
    for (int f = 1; f < m.numFrames(); ++f) {
        float h = headingOf(m.frames[f].rot[0]);
        acc += std::remainder(h - prev, 2.0f * kPi);
        prev = h;
        if (out) out->push_back(acc);
    }
    return acc;
}

std::optional<Direction> flipped(const ActionSpec& s) {
    if (!s.params.direction) return Direction::Backward;
    switch (*s.params.direction) {
        case Direction::Forward: return Direction::Backward;
        case Direction::Backward: return Direction::Forward;
        case Direction::Left: return Direction::Right;
        case Direction::Right: return Direction::Left;
        case Direction::Clockwise: return Direction::CounterClockwise;
        case Direction::CounterClockwise: return Direction::Clockwise;
        case Direction::Up: return Direction::Down;
        case Direction::Down: return Direction::Up;
        default: return std::nullopt;
    }
}

// A synthesised motion brought to the source's rate and exact frame count.
Motion fitTo(Motion g, const Motion& like) {
    if (std::fabs(g.fps - like.fps) > 1e-3f) {
        auto r = resample(g, like.fps);
        if (r) g = std::move(r.value());
    }
    if (g.numFrames() != like.numFrames()) {
        g.frames.resize(like.numFrames(), g.frames.back());
        if (!g.contacts.empty()) g.contacts.resize(like.numFrames(), g.contacts.back());
    }
    return g;
}

}  // namespace

OpResult opMirror(Work& w, const EditOperator& op, const Env&) {
    Motion mir = mirrorMotion(w.m);
    applyMirrored(w, mir, kAllParts, windowFrames(w.m, op.window));
    return std::string("mirrored left/right");
}

// The side the clip's sided action uses: the context's, else the more active limb.
static Side activeSide(const Motion& m, const Env& env) {
    if (env.ctx.sourceAction && env.ctx.sourceAction->params.side && *env.ctx.sourceAction->params.side != Side::Both)
        return *env.ctx.sourceAction->params.side;
    auto J0 = jointPositions(m.skeleton, m.frames.front());
    float l = 0, r = 0;
    bool arms = (env.active & kArms) != 0;
    int lj = arms ? LeftWrist : LeftAnkle, rj = arms ? RightWrist : RightAnkle;
    for (const Pose& p : m.frames) {
        auto j = jointPositions(m.skeleton, p);
        l = std::max(l, glm::length((j[lj] - j[0]) - (J0[lj] - J0[0])));
        r = std::max(r, glm::length((j[rj] - j[0]) - (J0[rj] - J0[0])));
    }
    return l > 1.2f * r ? Side::Left : r > 1.2f * l ? Side::Right : Side::Both;
}

OpResult opSideSwap(Work& w, const EditOperator& op, const Env& env) {
    if (detailIs(op, SideSwapKind::ToLeft) || detailIs(op, SideSwapKind::ToRight)) {
        Side want = detailIs(op, SideSwapKind::ToLeft) ? Side::Left : Side::Right;
        Side cur = activeSide(w.m, env);
        if (cur == want) return OpResult::error(std::string("side swap: the clip already uses the ") + sideName(want) + " side");
        if (cur == Side::Both) return OpResult::error("side swap: the clip uses both sides alike");
    }
    PartSet p = op.parts;
    if (!p) {
        PartSet act = env.active;
        if (env.ctx.sourceAction && env.ctx.sourceAction->params.side) {
            // A sided action: its limbs are the arms unless it only drives legs (kick).
            p = (act & kArms) ? kArms : (act & kLegs) ? kLegs : kArms;
        } else p = (act & kArms) && !(act & kLegs) ? kArms : (act & kLegs) ? kLegs : kArms;
    }
    PartSet s = p | mirrorParts(p);
    s &= ~partBit(Part::Root);
    if (s & kLegs) {
        // The weight shift of a leg action lives in the pelvis and trunk: mirror them too, and
        // the arms the action drives (balance), never arms doing something else.
        s |= kLegs | partBit(Part::Root) | partBit(Part::Spine) | partBit(Part::Head);
        PartSet armsOfAction = env.ctx.sourceParts ? (env.ctx.sourceParts & kArms) : (env.active & kArms);
        s |= armsOfAction;
    }
    if (s == 0) return OpResult::error("side swap: no sided parts to swap");
    Motion mir = mirrorMotion(w.m);
    applyMirrored(w, mir, s, windowFrames(w.m, op.window));
    return "swapped sides of " + partSetToString(s);
}

OpResult opDirection(Work& w, const EditOperator& op, const Env& env) {
    const int n = w.n();
    Range r = windowFrames(w.m, op.window);
    // A target direction the clip does not already go becomes a reversal / a turn the other way.
    std::optional<DirectionKind> mode = detailAs<DirectionKind>(op);
    const std::string name = detailName(op);
    if (mode == DirectionKind::Forward || mode == DirectionKind::Backward) {
        vec3 d = w.m.frames.back().root - w.m.frames.front().root;
        vec3 fwd = yawRotation(headingOf(w.m.frames.front().rot[0])) * vec3(0, 0, 1);
        float along = glm::dot(vec3(d.x, 0.0f, d.z), fwd);
        if (mode == DirectionKind::Backward ? along < -0.2f : along > 0.2f)
            return OpResult::error("direction: the clip already goes " + name);
        mode = DirectionKind::Reverse;
    } else if (mode == DirectionKind::Left || mode == DirectionKind::Right) {
        float turn = unwrappedTurn(w.m);
        vec3 d = w.m.frames.back().root - w.m.frames.front().root;
        vec3 left = yawRotation(headingOf(w.m.frames.front().rot[0])) * vec3(1, 0, 0);
        float lat = glm::dot(vec3(d.x, 0.0f, d.z), left);
        float sgn = std::fabs(turn) > deg2rad(10.0f) ? turn : (std::fabs(lat) > 0.2f ? lat : 0.0f);
        if (sgn == 0.0f) return OpResult::error("direction: the clip neither turns nor travels sideways");
        if ((sgn > 0) == (mode == DirectionKind::Left)) return OpResult::error("direction: the clip already goes " + name);
        mode = DirectionKind::TurnOtherWay;
    }
    if (mode == DirectionKind::TurnOtherWay) {
        float turn = unwrappedTurn(w.m);
        vec3 d = w.m.frames.back().root - w.m.frames.front().root;
        if (std::fabs(turn) < deg2rad(10.0f) && glm::length(vec2(d.x, d.z)) < 0.2f)
            return OpResult::error("turn the other way: the clip neither turns nor travels sideways");
        PartSet s = env.ctx.sourceParts ? env.ctx.sourceParts | kLegsAndRoot : kAllParts;
        Motion mir = mirrorMotion(w.m);
        applyMirrored(w, mir, s, r);
        return fmt("turns the other way (%.0f -> %.0f deg)", rad2deg(turn), rad2deg(unwrappedTurn(w.m)));
    }
    if (mode != DirectionKind::Reverse) return OpResult::error("direction: unknown kind '" + name + "'");
    vec3 d0 = w.m.frames.back().root - w.m.frames.front().root;
    float travel = glm::length(vec2(d0.x, d0.z));
    if (env.ctx.sourceAction) {
        ActionSpec sp = *env.ctx.sourceAction;
        auto dir = flipped(sp);
        if (dir) {
            sp.params.direction = *dir;
            auto out = synthesizeStep(env, sp, w.m.duration(), w.m.frames.front());
            if (out && out->motion.numFrames() > 1) {
                Motion g = fitTo(std::move(out->motion), w.m);
                PartSet parts = env.ctx.sourceParts ? env.ctx.sourceParts : out->parts;
                for (int f = 0; f < n; ++f) {
                    Pose before = w.m.frames[f];
                    rig::copyParts(w.m.frames[f], g.frames[f], parts);
                    touchDiff(w, f, before, parts);
                }
                if (parts & kLegs) w.m.contacts = rig::detectContacts(w.m);
                return "regenerated '" + sp.action + "' going " + directionName(*dir);
            }
        }
    }
    if (travel < 0.2f && std::fabs(unwrappedTurn(w.m)) > deg2rad(10.0f)) {
        // A turn on the spot reversed turns the other way.
        PartSet s = env.ctx.sourceParts ? env.ctx.sourceParts | kLegsAndRoot : kAllParts;
        float before = unwrappedTurn(w.m);
        applyMirrored(w, mirrorMotion(w.m), s, r);
        return fmt("turns the other way (%.0f -> %.0f deg)", rad2deg(before), rad2deg(unwrappedTurn(w.m)));
    }
    if (travel < 0.2f) return OpResult::error("reverse direction: the clip does not travel (moves " + fmt("%.2f m)", travel));
    // Played backwards in time, re-anchored at the first frame: a backward walk.
    Motion src = w.m;
    quat yaw = yawRotation(headingOf(src.frames.front().rot[0]) - headingOf(src.frames.back().rot[0]));
    vec3 o0 = src.frames.front().root, o1 = src.frames.back().root;
    PartSet parts = env.ctx.sourceParts ? env.ctx.sourceParts | kLegsAndRoot : kAllParts;
    for (int f = 0; f < n; ++f) {
        Pose q = src.frames[n - 1 - f];
        vec3 dd = yaw * vec3(q.root.x - o1.x, 0.0f, q.root.z - o1.z);
        q.root = vec3(o0.x + dd.x, q.root.y, o0.z + dd.z);
        q.rot[0] = normalizeSafe(yaw * q.rot[0]);
        Pose before = w.m.frames[f];
        rig::copyParts(w.m.frames[f], q, parts);
        touchDiff(w, f, before, parts);
        if (w.m.hasContacts()) w.m.contacts[f] = src.contacts[n - 1 - f];
    }
    return std::string("played backwards in time (reversed direction)");
}

OpResult opTurnScale(Work& w, const EditOperator& op, const Env& env) {
    std::vector<float> h;
    float turn = unwrappedTurn(w.m, &h);
    if (std::fabs(turn) < deg2rad(5.0f)) return OpResult::error("turn: the clip does not turn");
    float k;
    if (op.magnitude.degrees && std::isfinite(*op.magnitude.degrees)) {
        float deg = std::fabs(*op.magnitude.degrees), cur = rad2deg(std::fabs(turn));
        float want = detailIs(op, TurnScaleKind::More) ? cur + deg : detailIs(op, TurnScaleKind::Less) ? std::max(0.0f, cur - deg) : deg;
        k = want / cur;
    }
    else k = directedFactor(op.magnitude, !detailIs(op, TurnScaleKind::Less));
    k = std::clamp(1.0f + (k - 1.0f) * env.strength, 0.0f, 8.0f);
    const int n = w.n();
    Range r = windowFrames(w.m, op.window);
    auto wt = windowWeights(n, r);
    Motion src = w.m;
    vec3 pos = src.frames.front().root;
    float extra = 0.0f;  // accumulated added yaw: grows inside the window, persists after it
    for (int f = 0; f < n; ++f) {
        if (f > 0) {
            if (f >= r.a && f <= r.b) extra += (k - 1.0f) * wt[f] * (h[f] - h[f - 1]);
            vec3 step = src.frames[f].root - src.frames[f - 1].root;
            pos += yawRotation(extra) * vec3(step.x, 0.0f, step.z);
        }
        if (f < r.a) continue;
        Pose before = w.m.frames[f];
        w.m.frames[f].root = vec3(pos.x, src.frames[f].root.y, pos.z);
        w.m.frames[f].rot[0] = normalizeSafe(yawRotation(extra) * src.frames[f].rot[0]);
        touchDiff(w, f, before, partBit(Part::Root));
    }
    return fmt("turn %.0f -> %.0f deg", rad2deg(turn), rad2deg(unwrappedTurn(w.m)));
}

OpResult opStride(Work& w, const EditOperator& op, const Env& env) {
    const int n = w.n();
    const Motion src = w.m;
    vec3 d = src.frames.back().root - src.frames.front().root;
    float travel = glm::length(vec2(d.x, d.z));
    if (travel < 0.3f) return OpResult::error("stride: the clip does not travel (moves less than 0.3 m)");
    bool up = detailIs(op, StrideKind::Further) || detailIs(op, StrideKind::LongerSteps);
    float k = op.magnitude.meters && std::isfinite(*op.magnitude.meters)
                  ? (travel + (up ? 1.0f : -1.0f) * std::fabs(*op.magnitude.meters)) / travel
                  : directedFactor(op.magnitude, up);
    k = std::clamp(1.0f + (k - 1.0f) * env.strength, 0.5f, 1.4f);
    vec3 dir = glm::normalize(vec3(d.x, 0.0f, d.z));
    vec3 o = src.frames.front().root;
    auto stretch = [&](const vec3& p) {
        float along = glm::dot(vec3(p.x - o.x, 0.0f, p.z - o.z), dir);
        return p + (k - 1.0f) * along * dir;
    };
    for (int f = 0; f < n; ++f) {
        auto j = jointPositions(src.skeleton, src.frames[f]);
        Pose& p = w.m.frames[f];
        Pose before = p;
        p.root = stretch(src.frames[f].root);
        placeAnkle(src.skeleton, p, Side::Left, stretch(j[LeftAnkle]));
        placeAnkle(src.skeleton, p, Side::Right, stretch(j[RightAnkle]));
        touchDiff(w, f, before, kLegsAndRoot);
    }
    vec3 d2 = w.m.frames.back().root - w.m.frames.front().root;
    return fmt("path %.2f -> %.2f m (steps x%.2f)", travel, glm::length(vec2(d2.x, d2.z)), k);
}

}  // namespace detail
}  // namespace mar::edit
