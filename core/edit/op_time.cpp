// Timing operators: speed (time warp), timing (shift, hold, stop, truncate), repetitions.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/edit/op_internal.h"
#include "core/plan/catalog.h"
#include "core/rig/foot_contact.h"

namespace mar::edit::detail {
namespace {

std::vector<double> identity(int a, int b) {  // [a, b)
    std::vector<double> v;
    for (int i = a; i < b; ++i) v.push_back(i);
    return v;
}

// Appends 2r output frames moving from x0 to x0 + r source frames with the rate going 1 -> 0
// (decelerate) or 0 -> 1 (accelerate).
void ease(std::vector<double>& pos, double x0, int r, bool decelerate) {
    for (int i = 0; i < 2 * r; ++i) {
        double u = static_cast<double>(i) / (2 * r);
        pos.push_back(decelerate ? x0 + r * (2 * u - u * u) : x0 + r * u * u);
    }
}

// First frame whose pose leaves frame 0 (any joint > 3 deg, root > 1 cm) and last frame that
// differs from the final pose, the same way.
bool differs(const Pose& a, const Pose& b) {
    if (glm::length(a.root - b.root) > 0.01f) return true;
    const float c = std::cos(deg2rad(3.0f) / 2.0f);
    for (int j = 0; j < kNumJoints; ++j)
        if (std::fabs(glm::dot(a.rot[j], b.rot[j])) < c) return true;
    return false;
}
int onsetFrame(const Motion& m) {
    for (int f = 0; f < m.numFrames(); ++f)
        if (differs(m.frames[f], m.frames.front())) return f;
    return m.numFrames();
}
int settleFrame(const Motion& m) {
    for (int f = m.numFrames() - 1; f >= 0; --f)
        if (differs(m.frames[f], m.frames.back())) return f;
    return -1;
}

// ---- repetitions: re-anchoring and seams ----

// Rigid ground transform taking pose `from` onto pose `to` (heading + horizontal position).
struct Anchor {
    quat yaw{1, 0, 0, 0};
    vec3 from{0.0f}, to{0.0f};
    Pose apply(const Pose& p) const {
        Pose o = p;
        vec3 d = yaw * vec3(p.root.x - from.x, 0.0f, p.root.z - from.z);
        o.root = vec3(to.x + d.x, p.root.y, to.z + d.z);
        o.rot[0] = normalizeSafe(yaw * p.rot[0]);
        return o;
    }
};
Anchor anchor(const Pose& from, const Pose& to) {
    Anchor a;
    a.yaw = yawRotation(headingOf(to.rot[0]) - headingOf(from.rot[0]));
    a.from = from.root;
    a.to = to.root;
    return a;
}

// Fades the difference between `want` (the pose the seam should continue from) and `have`
// (the first pose after the seam) out over frames [s, s + k) of `fr`.
void fadeSeam(std::vector<Pose>& fr, int s, int k, const Pose& want, const Pose& have) {
    std::array<quat, kNumJoints> d;
    for (int j = 0; j < kNumJoints; ++j) d[j] = normalizeSafe(want.rot[j] * glm::conjugate(alignSign(have.rot[j], want.rot[j])));
    float dy = want.root.y - have.root.y;
    for (int i = 0; i < k && s + i < static_cast<int>(fr.size()); ++i) {
        float w = 1.0f - static_cast<float>(i + 1) / (k + 1);
        Pose& p = fr[s + i];
        for (int j = 0; j < kNumJoints; ++j) p.rot[j] = normalizeSafe(slerpShortest(quat(1, 0, 0, 0), d[j], w) * p.rot[j]);
        p.root.y += dy * w;
    }
}

float seamCost(const Motion& m, int a, int b) {
    auto ja = jointPositions(m.skeleton, m.frames[a]), jb = jointPositions(m.skeleton, m.frames[b]);
    quat ia = yawRotation(-headingOf(m.frames[a].rot[0])), ib = yawRotation(-headingOf(m.frames[b].rot[0]));
    float c = 0;
    for (int j = 1; j < kNumJoints; ++j) c += glm::length(ia * (ja[j] - ja[0]) - ib * (jb[j] - jb[0]));
    return c + 4.0f * std::fabs(ja[0].y - jb[0].y);
}

void insertCycles(Work& w, int a, int b, int copies) {
    const Motion& src = w.m;
    const int n = w.n(), k = std::min(8, (b - a) / 3);
    const bool hasC = src.hasContacts();
    std::vector<Pose> out(src.frames.begin(), src.frames.begin() + b + 1);
    std::vector<PartSet> touched(w.touched.begin(), w.touched.begin() + b + 1);
    std::vector<FootContact> con;
    if (hasC) con.assign(src.contacts.begin(), src.contacts.begin() + b + 1);
    for (int c = 0; c < copies; ++c) {
        Anchor t = anchor(src.frames[a], out.back());
        int s = static_cast<int>(out.size());
        for (int f = a + 1; f <= b; ++f) {
            out.push_back(t.apply(src.frames[f]));
            touched.push_back(kAllParts);
            if (hasC) con.push_back(src.contacts[f]);
        }
        fadeSeam(out, s, k, out[s - 1], t.apply(src.frames[a]));
    }
    Anchor t = anchor(src.frames[b], out.back());
    for (int f = b + 1; f < n; ++f) {
        out.push_back(t.apply(src.frames[f]));
        touched.push_back(w.touched[f] | (out.back().root != src.frames[f].root ? partBit(Part::Root) : 0u));
        if (hasC) con.push_back(src.contacts[f]);
    }
    w.m.frames = std::move(out);
    w.m.contacts = std::move(con);
    w.touched = std::move(touched);
}

void removeCycles(Work& w, int a, int b) {
    const Motion& src = w.m;
    const int n = w.n(), k = std::min(8, std::max(1, (n - b) / 3));
    const bool hasC = src.hasContacts();
    std::vector<Pose> out(src.frames.begin(), src.frames.begin() + a + 1);
    std::vector<PartSet> touched(w.touched.begin(), w.touched.begin() + a + 1);
    std::vector<FootContact> con;
    if (hasC) con.assign(src.contacts.begin(), src.contacts.begin() + a + 1);
    Anchor t = anchor(src.frames[b], src.frames[a]);
    int s = static_cast<int>(out.size());
    for (int f = b + 1; f < n; ++f) {
        out.push_back(t.apply(src.frames[f]));
        touched.push_back(kAllParts);
        if (hasC) con.push_back(src.contacts[f]);
    }
    fadeSeam(out, s, k, src.frames[a], t.apply(src.frames[b]));
    w.m.frames = std::move(out);
    w.m.contacts = std::move(con);
    w.touched = std::move(touched);
}

}  // namespace

OpResult opSpeed(Work& w, const EditOperator& op, const Env& env) {
    bool up = !detailIs(op, SpeedDir::Slower);
    float k = directedFactor(op.magnitude, up);
    k = std::clamp(std::pow(k, env.strength), 0.1f, 10.0f);
    Range r = windowFrames(w.m, op.window);
    int len = r.b - r.a;
    if (len < 1) return OpResult::error("speed: the window is shorter than two frames");
    int len2 = std::max(1, static_cast<int>(std::lround(len / k)));
    if (w.n() - len + len2 > 200000) return OpResult::error("speed: the result would be too long");
    float before = w.m.duration();
    std::vector<double> pos = identity(0, r.a);
    for (int i = 0; i <= len2; ++i) pos.push_back(r.a + static_cast<double>(i) * len / len2);
    for (int f = r.b + 1; f < w.n(); ++f) pos.push_back(f);
    retime(w, pos);
    return fmt("speed x%.2f over %.2f-%.2f s: duration %.2f -> %.2f s", k, r.a / w.m.fps, r.b / w.m.fps, before,
               w.m.duration());
}

OpResult opTiming(Work& w, const EditOperator& op, const Env& env) {
    const int n = w.n();
    const float fps = w.m.fps, s = env.strength;
    const std::string d = detailName(op);  // for the messages
    const auto k = detailAs<TimingKind>(op);
    Range r = windowFrames(w.m, op.window);
    const bool whole = op.window.kind == TimeWindow::Kind::Whole;
    if (k == TimingKind::StartEarlier || k == TimingKind::StartLater) {
        int shift = static_cast<int>(std::lround(0.5f * intensity(op.magnitude) * s * fps));
        if (shift < 1) return OpResult::error(d + ": the shift rounds to zero frames");
        if (k == TimingKind::StartEarlier) {
            int cut = std::min(shift, onsetFrame(w.m));
            if (cut < 1) return OpResult::error("start earlier: the action already starts on the first frame");
            std::vector<double> pos = identity(cut, n);
            pos.insert(pos.end(), cut, n - 1);
            retime(w, pos);
            return fmt("started %.2f s earlier (idle lead removed, last pose held)", cut / fps);
        }
        std::vector<double> pos(shift, 0.0);
        auto rest = identity(0, n);
        pos.insert(pos.end(), rest.begin(), rest.end());
        int trim = std::min(shift, n - 1 - std::max(0, settleFrame(w.m)));
        pos.resize(pos.size() - trim);
        retime(w, pos);
        return fmt("started %.2f s later (first pose held; %.2f s of the settled end trimmed)", shift / fps, trim / fps);
    }
    if (k == TimingKind::Hold || k == TimingKind::Pause) {
        int p = whole ? n / 2 : r.a;
        int hold = static_cast<int>(std::lround(1.0f * intensity(op.magnitude) * s * fps));
        if (hold < 1) return OpResult::error(d + ": the pause rounds to zero frames");
        int e = std::min({static_cast<int>(0.2f * fps), hold / 3, p, n - 1 - p});
        std::vector<double> pos = identity(0, p - e);
        if (e > 0) ease(pos, p - e, e, true);
        pos.insert(pos.end(), hold - 2 * e, p);
        if (e > 0) ease(pos, p, e, false);
        auto rest = identity(p + e, n);
        pos.insert(pos.end(), rest.begin(), rest.end());
        retime(w, pos);
        return fmt("paused %.2f s at %.2f s", hold / fps, p / fps);
    }
    if (k == TimingKind::StopAtEnd) {
        int s0 = whole ? static_cast<int>(std::lround(2.0 / 3.0 * (n - 1))) : r.a;
        // Stop on a double-support frame near there, so the body is not frozen mid-stride.
        std::vector<FootContact> c = w.m.hasContacts() ? w.m.contacts : rig::detectContacts(w.m);
        int p = s0, best = 1 << 30;
        for (int f = std::max(0, s0 - 15); f <= std::min(n - 1, s0 + 15); ++f)
            if (c[f][0] && c[f][1] && std::abs(f - s0) < best) best = std::abs(f - s0), p = f;
        int e = std::min(6, p);
        if (p + e >= n - 1) return OpResult::error("stop at the end: the clip already ends there");
        std::vector<double> pos = identity(0, p - e);
        ease(pos, p - e, e, true);
        pos.resize(n, p);
        float k = std::min(s, 1.0f);
        for (int i = 0; i < n; ++i) pos[i] = i + k * (pos[i] - i);
        retime(w, pos);
        return fmt("stops at %.2f s and holds the pose to the end", p / fps);
    }
    if (k == TimingKind::Truncate) {
        int c = -1;
        std::string why;
        if (op.action && !op.action->action.empty()) {
            c = actionOnset(w.m, op.action->action);
            if (c < 0) return OpResult::error("truncate: found no '" + op.action->action + "' in the clip to cut");
            why = "where '" + op.action->action + "' begins";
        } else if (!whole) {
            c = r.a > 0 ? r.a : r.b;
            why = "at the window";
        } else {
            c = (n - 1) / 2;
            why = "keeping the first half (no action named)";
        }
        if (c < static_cast<int>(0.3f * fps)) return OpResult::error("truncate: less than 0.3 s would remain");
        int cs = static_cast<int>(std::lround((n - 1) - std::min(s, 1.0f) * (n - 1 - c)));
        int e = std::min(6, cs / 4);
        std::vector<double> pos = identity(0, cs - e);
        if (e > 0) ease(pos, cs - e, e, true);
        pos.push_back(cs);
        retime(w, pos);
        return fmt("cut at %.2f s ", cs / fps) + why;
    }
    return OpResult::error("timing: unknown kind '" + d + "'");
}

OpResult opRepetitions(Work& w, const EditOperator& op, const Env& env) {
    Cycles c = detectCycles(w.m, op.parts);
    if (c.count < 1 || c.bounds.size() < 2) return OpResult::error("repetitions: found no repeated movement in the clip");
    // Repetitions that never come back all the way up ("squat twice" with a shallow rise between)
    // read as one returning movement: the prompt's count says how many it holds, evenly timed.
    const int said = env.ctx.sourceAction && env.ctx.sourceAction->params.count ? *env.ctx.sourceAction->params.count : 0;
    if (c.signal == "action" && c.count == 1 && c.bounds.size() == 2 && said > 1 && said <= 50 && c.bounds[1] - c.bounds[0] >= 4 * said) {
        const int a = c.bounds[0], b = c.bounds[1];
        c.bounds.clear();
        c.occurrences.clear();
        for (int i = 0; i <= said; ++i) c.bounds.push_back(a + (b - a) * i / said);
        for (int i = 0; i < said; ++i) c.occurrences.push_back({c.bounds[i], c.bounds[i + 1]});
        c.count = said;
    }
    int target;
    int amount = op.magnitude.count ? std::clamp(*op.magnitude.count, 0, 200) : 1;
    if (detailIs(op, RepetitionKind::Add)) target = c.count + amount;
    else if (detailIs(op, RepetitionKind::Remove)) target = c.count - amount;
    else if (detailIs(op, RepetitionKind::Set)) {
        if (!op.magnitude.count) return OpResult::error("repetitions: 'set' needs a count");
        target = std::clamp(*op.magnitude.count, -1, 1000);
    } else return OpResult::error("repetitions: unknown kind '" + detailName(op) + "'");
    if (target < 1) return OpResult::error("repetitions: cannot remove every repetition (the clip shows " + std::to_string(c.count) + ")");
    if (target > 200) return OpResult::error("repetitions: at most 200");
    int delta = static_cast<int>(std::lround((target - c.count) * env.strength));
    if (delta == 0) return OpResult::error("repetitions: the clip already shows " + std::to_string(c.count));
    const int nb = static_cast<int>(c.bounds.size());
    if (delta > 0) {
        int bi = 0;
        float best = INFINITY;
        for (int i = 0; i + 1 < nb; ++i) {
            if (c.bounds[i + 1] - c.bounds[i] < 4) continue;
            float cost = seamCost(w.m, c.bounds[i], c.bounds[i + 1]);
            if (cost < best) best = cost, bi = i;
        }
        insertCycles(w, c.bounds[bi], c.bounds[bi + 1], delta);
    } else {
        int k = -delta;
        if (k > nb - 1) return OpResult::error("repetitions: only " + std::to_string(nb - 1) + " whole cycles can be removed");
        int bi = -1;
        float best = INFINITY;
        for (int i = nb - 1 - k; i >= 0; --i) {  // prefer later cycles: the beginning stays
            float cost = seamCost(w.m, c.bounds[i], c.bounds[i + k]);
            if (cost < best - 1e-3f) best = cost, bi = i;
        }
        if (bi < 0) bi = nb - 1 - k;
        removeCycles(w, c.bounds[bi], c.bounds[bi + k]);
    }
    return "repetitions (" + c.signal + "): " + std::to_string(c.count) + " -> " + std::to_string(c.count + delta);
}

}  // namespace mar::edit::detail
