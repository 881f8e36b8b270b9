#include <algorithm>
#include <cmath>

#include "core/edit/op_internal.h"
#include "core/rig/anatomy.h"
#include "core/plan/catalog.h"
#include "core/models/builtin.h"
#include "core/rig/rig.h"

namespace mar::edit::detail {

float relAmount(const Magnitude& m) {
    float f = std::isfinite(m.factor) && m.factor > 0.0f ? m.factor : 1.4f;
    float r = f >= 1.0f ? f - 1.0f : 1.0f / f - 1.0f;
    if (r < 1e-4f) r = 0.4f;  // "1" carries no size: the default amount
    return std::min(r, 4.0f);
}

float intensity(const Magnitude& m) { return std::clamp(relAmount(m) / 0.4f, 0.25f, 2.5f); }

float directedFactor(const Magnitude& m, bool up) {
    float r = relAmount(m);
    return up ? 1.0f + r : 1.0f / (1.0f + r);
}

// Where `action` begins in the clip (the cut of "don't stand up"), -1 when not found.
int actionOnset(const Motion& m, const std::string& id) {
    if (m.numFrames() < 2) return -1;
    const int n = m.numFrames();
    std::vector<float> y(n);
    for (int f = 0; f < n; ++f) y[f] = m.frames[f].root.y;
    auto is = [&](std::initializer_list<const char*> ids) {
        for (const char* s : ids)
            if (id == s) return true;
        return false;
    };
    // Postural changes begin with the trunk before the pelvis moves: back up from the pelvis
    // cue to the last moment the body was still (within 1.5 s).
    const float cosStill = std::cos(deg2rad(0.5f) / 2.0f);
    auto stillAt = [&](int f) {
        if (f <= 0) return true;
        if (glm::length(m.frames[f].root - m.frames[f - 1].root) > 0.002f) return false;
        for (int j = 0; j < kNumJoints; ++j)
            if (std::fabs(glm::dot(m.frames[f].rot[j], m.frames[f - 1].rot[j])) < cosStill) return false;
        return true;
    };
    auto backToStill = [&](int f) {
        for (int g = f; g >= std::max(0, f - static_cast<int>(1.5f * m.fps)); --g)
            if (stillAt(g) && stillAt(g - 1)) return g;
        return f;
    };
    if (is({"stand_up", "get_up"})) {
        float lo = *std::min_element(y.begin(), y.end());
        if (y.back() - lo < 0.15f) return -1;
        int f = n - 1;
        while (f > 0 && y[f] > lo + 0.02f) --f;
        return backToStill(f);
    }
    if (is({"sit_down", "sit", "lie_down", "crouch", "squat", "kneel", "fall", "lunge", "pick_up"})) {
        for (int f = 0; f < n; ++f)
            if (y[f] < y[0] - 0.03f) return backToStill(f);
        return -1;
    }
    if (is({"jump", "hop", "jumping_jacks"})) {
        auto fl = flightPhases(m);
        if (fl.empty()) return -1;
        int b = fl.front().begin, g = b;
        for (int f = std::max(0, b - 30); f <= b; ++f)
            if (y[f] < y[g]) g = f;
        while (g > 0 && y[g] < y[0] - 0.01f) --g;
        return g;
    }
    if (is({"walk", "run", "jog", "march", "sneak", "limp", "skip", "side_step", "step", "crawl", "climb_stairs"})) {
        for (int f = 0; f < n; ++f) {
            vec3 d = m.frames[f].root - m.frames[0].root;
            if (glm::length(vec2(d.x, d.z)) > 0.05f) return std::max(0, f - 5);
        }
        return -1;
    }
    if (is({"turn", "spin"})) {
        float h0 = headingOf(m.frames[0].rot[0]);
        for (int f = 0; f < n; ++f)
            if (std::fabs(std::remainder(headingOf(m.frames[f].rot[0]) - h0, 2.0f * kPi)) > deg2rad(5.0f))
                return std::max(0, f - 3);
        return -1;
    }
    const ActionInfo* info = actionCatalog().find(id);
    if (!info) return -1;
    PartSet parts = actionCatalog().partsFor(*info, std::nullopt) | (info->sideParts ? partBit(Part::LeftArm) | partBit(Part::RightArm) : 0u);
    const float c = std::cos(deg2rad(8.0f) / 2.0f);
    for (int f = 0; f < n; ++f)
        for (int j : jointsOf(parts))
            if (std::fabs(glm::dot(m.frames[f].rot[j], m.frames[0].rot[j])) < c) return std::max(0, f - 3);
    return -1;
}

int actionEnd(const Motion& m, int onset) {
    // The first moment after the onset (and at least 0.3 s in) when the body is still for 0.2 s.
    const int n = m.numFrames();
    const int hold = std::max(2, static_cast<int>(0.2f * m.fps));
    int still = 0;
    const float cosLim = std::cos(deg2rad(0.5f) / 2.0f);  // < 0.5 deg per frame on every joint
    for (int f = std::max(1, onset + static_cast<int>(0.3f * m.fps)); f < n; ++f) {
        bool quiet = glm::length(m.frames[f].root - m.frames[f - 1].root) < 0.002f;
        for (int j = 0; j < kNumJoints && quiet; ++j) quiet = std::fabs(glm::dot(m.frames[f].rot[j], m.frames[f - 1].rot[j])) > cosLim;
        still = quiet ? still + 1 : 0;
        if (still >= hold) return f - hold;
    }
    return n - 1;
}

Range windowFrames(const Motion& m, const TimeWindow& w) {
    const int n = m.numFrames();
    Range r{0, n - 1};
    if (n <= 1 || w.kind == TimeWindow::Kind::Whole) return r;
    auto byFraction = [&] {
        float from = std::isfinite(w.from) ? std::clamp(w.from, 0.0f, 1.0f) : 0.0f;
        float to = std::isfinite(w.to) ? std::clamp(w.to, 0.0f, 1.0f) : 1.0f;
        if (to < from) std::swap(from, to);
        Range q{static_cast<int>(std::floor(from * (n - 1))), static_cast<int>(std::ceil(to * (n - 1)))};
        q.b = std::max(q.a, std::min(q.b, n - 1));
        return q;
    };
    if (w.kind == TimeWindow::Kind::Occurrence && w.occurrence != 0) {
        Cycles c = detectCycles(m);
        int k = w.occurrence < 0 ? static_cast<int>(c.occurrences.size()) + w.occurrence : w.occurrence - 1;
        if (k >= 0 && k < static_cast<int>(c.occurrences.size())) {
            const FrameSpan& s = c.occurrences[k];
            return {std::clamp(s.begin, 0, n - 1), std::clamp(s.end - 1, 0, n - 1)};
        }
    }
    if (w.kind == TimeWindow::Kind::During) {
        const std::string& d = w.during;
        if (d.find("jump") != std::string::npos || d.find("flight") != std::string::npos ||
            d.find("hop") != std::string::npos) {
            auto fl = flightPhases(m);
            if (!fl.empty()) return {std::max(0, fl.front().begin - 6), std::min(n - 1, fl.back().end + 6)};
        }
        if (d.find("turn") != std::string::npos || d.find("spin") != std::string::npos) {
            int a = -1, b = -1;
            for (int f = 1; f < n; ++f) {
                float dh = headingOf(m.frames[f].rot[0]) - headingOf(m.frames[f - 1].rot[0]);
                dh = std::remainder(dh, 2.0f * kPi);
                if (std::fabs(dh) * m.fps > deg2rad(20.0f)) {
                    if (a < 0) a = f - 1;
                    b = f;
                }
            }
            if (a >= 0) return {a, b};
        }
        // "before X" / "after X" / "X": where the action X is found in the clip.
        std::string id = d;
        int mode = 0;
        if (id.rfind("before ", 0) == 0) id = id.substr(7), mode = -1;
        else if (id.rfind("after ", 0) == 0) id = id.substr(6), mode = 1;
        for (char& ch : id)
            if (ch == ' ') ch = '_';
        int on = actionOnset(m, id);
        if (on >= 0) {
            int end = actionEnd(m, on);
            if (mode < 0 && on > 0) return {0, on};
            if (mode > 0 && end < n - 1) return {end, n - 1};
            if (mode == 0) return {on, end};
        }
    }
    return byFraction();
}

std::vector<float> windowWeights(int n, const Range& r, int maxRamp) {
    std::vector<float> w(n, 0.0f);
    int ramp = std::min(maxRamp, r.len() / 4);
    for (int f = r.a; f <= r.b && f < n; ++f) {
        float v = 1.0f;
        if (r.a > 0 && ramp > 0 && f - r.a < ramp) v = std::min(v, rig::minJerk((f - r.a + 1.0f) / (ramp + 1.0f)));
        if (r.b < n - 1 && ramp > 0 && r.b - f < ramp) v = std::min(v, rig::minJerk((r.b - f + 1.0f) / (ramp + 1.0f)));
        w[f] = v;
    }
    return w;
}

std::vector<int> jointsOf(PartSet parts) {
    std::vector<int> js;
    for (int i = 0; i < kNumParts; ++i)
        if (parts & (1u << i)) {
            if (Part(i) == Part::Root) js.push_back(Pelvis);
            else for (int j : partJoints(Part(i))) js.push_back(j);
        }
    std::sort(js.begin(), js.end());
    js.erase(std::unique(js.begin(), js.end()), js.end());
    return js;
}

PartSet mirrorParts(PartSet p) {
    PartSet o = 0;
    for (int i = 0; i < kNumParts; ++i)
        if (p & (1u << i)) o |= partBit(mirrorPart(Part(i)));
    return o;
}

PartSet measuredActiveParts(const Motion& m) {
    PartSet out = 0;
    if (m.frames.empty()) return out;
    const Pose& p0 = m.frames.front();
    const float cosLim = std::cos(deg2rad(8.0f) / 2.0f);
    for (const Pose& p : m.frames) {
        vec3 d = p.root - p0.root;
        if (glm::length(d) > 0.05f || std::fabs(glm::dot(p.rot[0], p0.rot[0])) < cosLim) out |= partBit(Part::Root);
        for (int j = 1; j < kNumJoints; ++j)
            if (std::fabs(glm::dot(p.rot[j], p0.rot[j])) < cosLim) out |= partBit(partOfJoint(j));
    }
    return out;
}

quat slerpExt(const quat& a, const quat& b, float t) {
    quat d = glm::conjugate(a) * alignSign(b, a);
    return normalizeSafe(a * fromRotationVector(toRotationVector(d) * t));
}

quat meanRotation(const std::vector<quat>& qs) {
    if (qs.empty()) return quat(1, 0, 0, 0);
    quat s(0, 0, 0, 0);
    for (const quat& q : qs) {
        quat a = alignSign(q, qs.front());
        s = quat(s.w + a.w, s.x + a.x, s.y + a.y, s.z + a.z);
    }
    return normalizeSafe(s);
}

quat keepInRange(int joint, const quat& q, const quat& ref) {
    if (joint <= 0 || anat::limitViolation(joint, q, 0.0f).empty()) return q;
    if (!anat::limitViolation(joint, ref, 0.0f).empty()) {
        // The reference is outside too: clamp the angles (not for shoulders, whose Euler angles
        // do not match how the check judges them) or leave it.
        if (joint == LeftShoulder || joint == RightShoulder) return q;
        return anat::clampToLimits(joint, q);
    }
    float lo = 0.0f, hi = 1.0f;
    for (int i = 0; i < 10; ++i) {
        float mid = 0.5f * (lo + hi);
        if (anat::limitViolation(joint, slerpShortest(ref, q, mid), 0.0f).empty()) lo = mid;
        else hi = mid;
    }
    return slerpShortest(ref, q, lo);
}

void placeWrist(const Skeleton& s, Pose& p, Side side, const vec3& target) {
    int sh = rig::sideJoint(side, LeftShoulder), el = sh + 2, wr = sh + 4;
    auto j = jointPositions(s, p);
    auto g = globalRotations(p);
    vec3 axis = j[wr] - j[sh];
    vec3 dir(0, -1, 0);
    if (glm::length(axis) > 1e-5f) {
        vec3 u = glm::normalize(axis);
        vec3 off = (j[el] - j[sh]) - glm::dot(j[el] - j[sh], u) * u;
        if (glm::length(off) > 1e-4f) dir = glm::normalize(off);
    }
    rig::armIK(s, p, side, target, dir);
    auto g2 = globalRotations(p);
    p.rot[wr] = normalizeSafe(glm::conjugate(g2[el]) * g[wr]);
}

void placeAnkle(const Skeleton& s, Pose& p, Side side, const vec3& target) {
    int ankle = side == Side::Left ? LeftAnkle : RightAnkle, hip = ankle - 6;
    auto j = jointPositions(s, p);
    auto g = globalRotations(p);
    quat footG = g[ankle];
    vec3 legAxis = j[ankle] - j[hip];
    vec3 hinge = g[hip] * anat::axis(ankle - 3, anat::Dof::Flexion);
    vec3 kneeDir = glm::length(legAxis) > 1e-6f ? glm::cross(glm::normalize(legAxis), hinge) : footG * vec3(0, 0, 1);
    if (glm::length(kneeDir) < 1e-4f) kneeDir = footG * vec3(0, 0, 1);
    rig::legIK(s, p, side, target, glm::normalize(kneeDir));
    auto g2 = globalRotations(p);
    p.rot[ankle] = normalizeSafe(glm::conjugate(g2[ankle - 3]) * footG);
}

Pose sampleAt(const Motion& m, double x) {
    const int n = m.numFrames();
    if (!(x > 0.0)) return m.frames.front();
    if (x >= n - 1) return m.frames.back();
    int i = static_cast<int>(std::floor(x));
    double fr = x - i;
    if (fr < 1e-7) return m.frames[i];
    if (fr > 1.0 - 1e-7) return m.frames[i + 1];
    return lerpPose(m.frames[i], m.frames[i + 1], static_cast<float>(fr));
}

void retime(Work& w, const std::vector<double>& pos) {
    Motion out = w.m;
    out.frames.clear();
    out.contacts.clear();
    std::vector<PartSet> touched;
    const bool hasC = w.m.hasContacts();
    const int n = w.n();
    for (double x : pos) {
        double c = std::clamp(x, 0.0, static_cast<double>(n - 1));
        int near = static_cast<int>(std::lround(c));
        bool exact = std::fabs(c - near) < 1e-7;
        out.frames.push_back(exact ? w.m.frames[near] : sampleAt(w.m, c));
        touched.push_back(exact ? w.touched[near] : kAllParts);
        if (hasC) out.contacts.push_back(w.m.contacts[near]);
    }
    w.m = std::move(out);
    w.touched = std::move(touched);
}

Result<model::StepMotion> synthesizeStep(const Env& env, const ActionSpec& spec, float duration, const Pose& start) {
    model::StepRequest req;
    req.spec = spec;
    req.duration = duration;
    req.seed = env.ctx.seed;
    req.start = start;
    const model::MotionModel& m = env.ctx.model ? *env.ctx.model : models::defaultModel();
    return m.generate(req);
}

void touchDiff(Work& w, int f, const Pose& before, PartSet candidates) {
    const Pose& p = w.m.frames[f];
    for (int i = 0; i < kNumParts; ++i) {
        PartSet bit = 1u << i;
        if (!(candidates & bit) || (w.touched[f] & bit)) continue;
        bool diff = false;
        if (Part(i) == Part::Root) diff = p.root != before.root || p.rot[0] != before.rot[0];
        else
            for (int j : partJoints(Part(i))) diff = diff || p.rot[j] != before.rot[j];
        if (diff) w.touched[f] |= bit;
    }
}

}  // namespace mar::edit::detail
