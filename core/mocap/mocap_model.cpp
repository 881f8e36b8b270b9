#include "core/mocap/mocap_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>

#include "core/plan/catalog.h"
#include "core/rig/foot_contact.h"
#include "core/rig/rig.h"

#ifndef MARIONETTE_SOURCE_DIR
#define MARIONETTE_SOURCE_DIR ""
#endif

namespace mar::mocap {

namespace {

thread_local MocapModel::Stats gStats;

float smoothstep(float u) {
    u = std::clamp(u, 0.0f, 1.0f);
    return u * u * (3.0f - 2.0f * u);
}

vec3 yawed(float h, float x, float z) { return yawRotation(h) * vec3(x, 0.0f, z); }

float speedOf(const ActionSpec& s) { return s.params.speed && *s.params.speed > 0.05f ? std::clamp(*s.params.speed, 0.3f, 3.0f) : 1.0f; }

bool isCircle(const ActionSpec& s) {
    auto d = s.params.direction;
    return d == Direction::Clockwise || d == Direction::CounterClockwise || (d == Direction::Around && s.action != "turn");
}

bool isGait(const std::string& a) { return a == "walk" || a == "run" || a == "jog"; }

// The plan's motion as a root path (canonical frame: start at the origin facing +Z), one sample
// per frame plus a second of future, so every matching query sees 1 s ahead.
struct Trajectory {
    std::vector<vec3> pos;   // y = 0
    std::vector<float> face;
};

Trajectory buildTrajectory(const ActionSpec& spec, float T, int frames) {
    const auto& p = spec.params;
    const std::string& a = spec.action;
    float spd = speedOf(spec);
    // A run at the captured runs' speed (CMU 02_03 2.3 m/s, the dev clip 2.5 m/s), not the
    // procedural 2.9: the database has no faster running, and its legs must cover the ground.
    float v = a == "run" ? 2.5f : a == "jog" ? 2.1f : a == "walk" ? 1.25f : a == "side_step" ? 0.56f : 0.0f;
    float per = a == "run" || a == "jog" ? 0.36f : a == "side_step" ? 0.8f : 0.55f;  // s per step (repetitions.json)
    vec3 dir(0, 0, 1);
    float pathTurn = 0, turnTotal = 0;
    if (a == "side_step") {
        bool right = p.direction == Direction::Right || (!p.direction && p.side == Side::Right);
        dir = right ? vec3(-1, 0, 0) : vec3(1, 0, 0);
    } else if (isCircle(spec) && isGait(a)) {
        float turns = p.angleDeg ? std::clamp(*p.angleDeg / 360.0f, 0.1f, 10.0f) : 1.0f;
        pathTurn = (p.direction == Direction::Clockwise ? -1.0f : 1.0f) * 2.0f * kPi * turns;
    } else if (p.direction == Direction::Backward) {
        dir = vec3(0, 0, -1);
        v *= a == "walk" ? 0.85f : 0.5f;
    } else if (p.direction == Direction::Left || p.direction == Direction::Right) {
        dir = vec3(p.direction == Direction::Left ? 1.0f : -1.0f, 0, 0);
        v *= a == "walk" ? 0.45f : 0.5f;
    }
    if (a == "turn") {
        float deg = p.angleDeg ? *p.angleDeg : (p.direction == Direction::Around ? 180.0f : 90.0f);
        bool right = p.direction == Direction::Right || p.direction == Direction::Clockwise || (!p.direction && p.side == Side::Right);
        turnTotal = deg2rad(std::clamp(deg, 5.0f, 1080.0f)) * (right ? -1.0f : 1.0f);
    }
    v *= spd;
    // Distance: a step count fixes it (count x speed x step period), else speed over the duration.
    float ta = std::min(0.6f, T / 3.0f);
    float D = p.count && *p.count > 0 && v > 0 ? std::min(*p.count, 300) * v * per / spd : v * std::max(0.0f, T - ta);
    float vc = T - ta > 1e-3f ? D / (T - ta) : 0.0f;
    auto s = [&](float t) {
        if (t <= 0) return 0.0f;
        if (t >= T) return D;
        if (t < ta) return vc * t * t / (2 * ta);
        if (t > T - ta) return D - vc * (T - t) * (T - t) / (2 * ta);
        return vc * ta / 2 + vc * (t - ta);
    };
    Trajectory tr;
    int n = frames + 31;
    tr.pos.assign(n, vec3(0.0f));
    tr.face.assign(n, 0.0f);
    float prevS = 0;
    for (int f = 0; f < n; ++f) {
        float t = f / kDefaultFps;
        float sf = s(t);
        if (turnTotal != 0) tr.face[f] = turnTotal * smoothstep((t - 0.1f) / std::max(0.2f, T - 0.4f));
        else if (D > 0) tr.face[f] = pathTurn * sf / D;
        if (f > 0) {
            float hm = 0.5f * (tr.face[f] + tr.face[f - 1]);
            tr.pos[f] = tr.pos[f - 1] + (sf - prevS) * (yawRotation(hm) * dir);
        }
        prevS = sf;
    }
    return tr;
}

// A database frame relative to its own smoothed path: what playback carries over to ours.
constexpr int kPathHalfWindow = 16;  // frames
struct LocalPose {
    std::array<quat, kNumJoints> rot;  // rot[0]: pelvis without the path heading
    vec3 root;                         // x, z: sway off the smoothed path (path frame); y: height
};

// slerpShortest(identity, off[j], w) for every joint and many w: the sign alignment, the dot,
// the angle and its sine depend only on the offsets, so they are made once per jump. The same
// floats in the same order as slerpShortest's.
class OffsetSlerp {
public:
    void set(const std::array<quat, kNumJoints>& off) {
        const quat a(1, 0, 0, 0);
        for (int j = 0; j < kNumJoints; ++j) {
            b_[j] = alignSign(off[j], a);
            d_[j] = glm::dot(a, b_[j]);
            if (d_[j] > 0.9995f) continue;
            th_[j] = std::acos(glm::clamp(d_[j], -1.0f, 1.0f));
            s_[j] = std::sin(th_[j]);
        }
    }
    quat at(int j, float t) const {
        const quat a(1, 0, 0, 0);
        if (d_[j] > 0.9995f) return normalizeSafe(a * (1.0f - t) + b_[j] * t);
        return normalizeSafe(a * (std::sin((1.0f - t) * th_[j]) / s_[j]) + b_[j] * (std::sin(t * th_[j]) / s_[j]));
    }

private:
    std::array<quat, kNumJoints> b_{};
    std::array<float, kNumJoints> d_{}, th_{}, s_{};
};

// localPose() for one playback: each frame's heading (its sin and cos) is computed once, not
// once per window holding it, and the last poses are kept (a frame between i and i + 1 needs
// both, the next one i + 1 again). The sums are the same, in the same order.
class PathFrames {
public:
    LocalPose localPose(const Clip& c, int i) {
        for (const Memo& m : memo_)
            if (m.clip == &c && m.i == i) return m.pose;
        LocalPose l = compute(c, i);
        memo_[next_] = {&c, i, l};
        next_ = (next_ + 1) % memo_.size();
        return l;
    }
    // Between frames i and i+1 (t in [0, 1)): played at a rate other than the capture's.
    LocalPose localPoseAt(const Clip& c, int i, float t) {
        LocalPose a = localPose(c, i);
        if (t <= 1e-4f || i + 1 >= c.numFrames()) return a;
        LocalPose b = localPose(c, i + 1);
        for (int j = 0; j < kNumJoints; ++j) a.rot[j] = normalizeSafe(slerpShortest(a.rot[j], b.rot[j], t));
        a.root = a.root + (b.root - a.root) * t;
        return a;
    }

private:
    struct Memo {
        const Clip* clip = nullptr;
        int i = -1;
        LocalPose pose;
    };
    std::array<Memo, 3> memo_;
    size_t next_ = 0;
    struct Trig {
        const Clip* clip;
        std::vector<std::array<float, 2>> sc;  // sin, cos of the heading; NaN: not yet computed
    };
    std::vector<Trig> trig_;

    const std::array<float, 2>& headingTrig(const Clip& c, int f) {
        Trig* t = nullptr;
        for (Trig& x : trig_)
            if (x.clip == &c) t = &x;
        if (!t) {
            trig_.push_back({&c, std::vector<std::array<float, 2>>(c.numFrames(), {std::nanf(""), 0.0f})});
            t = &trig_.back();
        }
        std::array<float, 2>& e = t->sc[f];
        if (std::isnan(e[0])) {
            float h = headingOf(c.frames[f].rot[0]);
            e = {std::sin(h), std::cos(h)};
        }
        return e;
    }

    LocalPose compute(const Clip& c, int i) {
        const int n = c.numFrames();
        float sx = 0, sz = 0;
        vec3 mean(0.0f);
        int cnt = 0;
        // About one walking stride either side: a shorter window follows the pelvis' yaw and sway
        // oscillation (a half-stride average keeps ~60% of it) and playback would lose that part.
        // Symmetric near the clip's ends (a window clamped there lags the path, and that lag became
        // a forward offset that a jump away decayed into a speed dip to 0.4 m/s on a run).
        const int hw = std::max(0, std::min({kPathHalfWindow, i, n - 1 - i}));
        for (int k = -hw; k <= hw; ++k) {
            const int f = std::clamp(i + k, 0, n - 1);
            const std::array<float, 2>& h = headingTrig(c, f);
            sx += h[0];
            sz += h[1];
            mean += c.frames[f].root;
            ++cnt;
        }
        float hs = std::atan2(sx, sz);
        mean /= static_cast<float>(cnt);
        const Pose& p = c.frames[i];
        LocalPose l;
        l.rot = p.rot;
        l.rot[0] = normalizeSafe(yawRotation(-hs) * p.rot[0]);
        vec3 d = yawRotation(-hs) * vec3(p.root.x - mean.x, 0.0f, p.root.z - mean.z);
        l.root = vec3(d.x, p.root.y, d.z);
        return l;
    }
};

// Mean horizontal root speed (m/s) of the stride of a clip that holds frame i: from the last
// touch-down of a foot at or before i to its next one (both steps), taken from the clip's contact
// flags; *next is that next touch-down. Without one there (a stand, a clip's end), +-15 frames.
float strideSpeed(const Clip& c, int i, int* next) {
    const int n = c.numFrames();
    auto down = [&](int f, int s) { return f > 0 && f < n && c.contacts[f][s] && !c.contacts[f - 1][s]; };
    int a = -1, b = -1;
    if (static_cast<int>(c.contacts.size()) == n) {
        for (int s = 0; s < 2; ++s) {
            int lo = i, hi = i + 1;
            while (lo > 0 && i - lo < 45 && !down(lo, s)) --lo;
            while (hi < n && hi - i < 45 && !down(hi, s)) ++hi;
            if (down(lo, s) && down(hi, s) && hi - lo >= 10 && (b < 0 || hi < b)) { a = lo; b = hi; }
        }
    }
    if (b < 0) {
        a = std::max(0, i - 15);
        b = std::min(n - 1, i + 15);
        *next = i + 15;
    } else {
        *next = b;
    }
    if (b <= a) return 0.0f;
    vec3 d = c.frames[b].root - c.frames[a].root;
    return std::hypot(d.x, d.z) * kDefaultFps / static_cast<float>(b - a);
}

Pose toCanonical(const Pose& w, float h, const vec3& o) {
    Pose c = w;
    quat inv = yawRotation(-h);
    c.root = inv * (w.root - vec3(o.x, 0.0f, o.z));
    c.rot[0] = normalizeSafe(inv * w.rot[0]);
    return c;
}

Pose fromCanonical(const Pose& c, float h, const vec3& o) {
    Pose w = c;
    w.root = yawRotation(h) * c.root + vec3(o.x, 0.0f, o.z);
    w.rot[0] = normalizeSafe(yawRotation(h) * c.rot[0]);
    return w;
}

// Caps how far each leg joint (hips, knees, ankles) turns in one frame, carrying the rest over to
// the next frames, so the leg never snaps. What snapped without it (bench --naturalness, mocap run
// and jog): toe-off in the brisk walks a fast gait has to borrow (07_12: 31 deg/frame at 30 fps)
// played up to 1.15x fast, the foot lock's IK releasing on top of that, and the first jumps away
// from a standing start (46-59 deg/frame on a jog). Applied after foot locking, the last pose change.
void limitLegRates(Motion& m, float maxStep) {
    static constexpr int kLeg[] = {LeftHip, RightHip, LeftKnee, RightKnee, LeftAnkle, RightAnkle};
    for (int f = 1; f < m.numFrames(); ++f) {
        for (int j : kLeg) {
            const quat& prev = m.frames[f - 1].rot[j];
            quat& cur = m.frames[f].rot[j];
            float d = std::min(1.0f, std::fabs(glm::dot(prev, cur)));
            float angle = 2.0f * std::acos(d);
            if (angle > maxStep) cur = normalizeSafe(slerpShortest(prev, cur, maxStep / angle));
        }
    }
}

// Finishes a canonical motion: blends in from the start pose, places it in the world, locks the feet.
// `contacts` (one per frame, from the database's captured clips) are pinned by foot locking.
// `legStep` > 0: the most a leg joint may turn in one frame (radians, see limitLegRates).
Motion finish(std::vector<Pose> frames, std::vector<FootContact> contacts, const Pose& startCan, float blendIn, float h0, const vec3& org,
              float legStep = 0.0f) {
    int nb = std::min(static_cast<int>(frames.size()) - 1, static_cast<int>(std::lround(std::max(0.0f, blendIn) * kDefaultFps)));
    for (int f = 0; f < nb; ++f) frames[f] = lerpPose(startCan, frames[f], smoothstep((f + 1.0f) / (nb + 1.0f)));
    Motion m;
    m.fps = kDefaultFps;
    for (const Pose& p : frames) m.frames.push_back(fromCanonical(p, h0, org));
    sanitize(m);
    m.contacts = contacts.size() == m.frames.size() ? std::move(contacts) : rig::detectContacts(m);
    rig::lockFeet(m, 4);
    if (legStep > 0) limitLegRates(m, legStep);
    rig::clampToGround(m);
    return m;
}

}  // namespace

MocapModel::MocapModel(std::shared_ptr<const Database> db, MatchOptions opt) : index_(db), full_(std::move(db)), opt_(opt) {}

MocapModel::MocapModel(std::shared_ptr<const Database> index, std::filesystem::path file, MatchOptions opt)
    : index_(std::move(index)), file_(std::move(file)), opt_(opt) {}

const Database* MocapModel::full() const {
    std::call_once(once_, [&] {
        if (full_) return;
        full_ = loadLibrary(file_, &loadError_);
        if (full_ && full_->hash != index_->hash) {
            loadError_ = "motion library '" + file_.string() + "' changed while in use";
            full_.reset();
        }
    });
    return full_.get();
}

MocapModel::Stats MocapModel::lastStats() { return gStats; }

std::string MocapModel::description() const {
    return "motion capture database (" + std::to_string(index_->numOriginals()) +
           " clips): motion matching for locomotion, labelled segments for discrete actions";
}

namespace {
// Segments that can play `spec`: its action, not poor; of those, the ones on its side, and of
// those the ones in its direction when the data has them. The side is kept when no segment has
// the direction: "raise up the left hand" (direction up, which no raise is labelled with) fell
// back to every raise, so it played the right-hand ones and the free right wrist rose 70 cm.
std::vector<int> candidates(const Database& db, const ActionSpec& spec) {
    std::vector<int> all, sided, aimed;
    for (int i = 0; i < static_cast<int>(db.segments.size()); ++i) {
        const Segment& s = db.segments[i];
        if (s.action != spec.action || s.quality == Quality::Poor || s.end - s.start < 0.3f) continue;
        all.push_back(i);
        bool sideOk = !spec.params.side || *spec.params.side == Side::Both || s.side == spec.params.side;
        bool dirOk = !spec.params.direction || s.direction == spec.params.direction;
        if (sideOk) sided.push_back(i);
        if (sideOk && dirOk) aimed.push_back(i);
    }
    return !aimed.empty() ? aimed : !sided.empty() ? sided : all;
}
}  // namespace

bool MocapModel::covers(const ActionSpec& spec) const {
    const std::string& a = spec.action;
    if (spec.params.style) return false;  // styles (tired, happy...) are the procedural library's
    auto dirSeconds = [&](const std::string& act, Direction d) {
        float t = 0;
        for (const Segment& s : index_->segments)
            if (s.action == act && s.direction == d && s.quality != Quality::Poor && !index_->clips[s.clip].mirrored) t += s.end - s.start;
        return t;
    };
    if (isGait(a)) {
        if (index_->secondsOf(a) < 3.0f) return false;
        auto d = spec.params.direction;
        if (d == Direction::Backward) return dirSeconds(a, Direction::Backward) >= 2.0f;
        if (d == Direction::Left || d == Direction::Right) return index_->secondsOf("side_step") + dirSeconds(a, *d) >= 2.0f;
        // A circle or curve needs walking-while-turning data, as a turn does: with a few seconds of
        // it, matching a long curved path keeps jumping between the same few frames (a body frozen
        // on one frame and drifting, seen on a 9 s circle).
        if (d == Direction::Clockwise || d == Direction::CounterClockwise) return index_->secondsOf("turn") >= 30.0f;
        return true;
    }
    // Standing still stays the procedural stance (also the fallback plan of unknown prompts).
    if (a == "idle") return false;
    // Turning on the spot pivots on a planted foot in the capture, which the seam foot lock
    // (rig::lockFeet, heel/toe pins) cannot follow: a turn needs plenty of data to be preferred.
    if (a == "turn") return index_->secondsOf(a) >= 30.0f;
    if (isLocomotion(a)) return index_->secondsOf(a) >= 2.0f;
    // Punches and kicks stay procedural: the captured punches are boxing combinations that move
    // both fists alike (a "right punch" fails which-hand-moves, 0.71/0.71 m) and the captured
    // kicks stay low (ankle 0.37 m below the pelvis, a front kick reaches ~0.1), seen with
    // `marionette bench --semantics` (issue 13).
    if (a == "punch" || a == "kick") return false;
    // Discrete actions: hand-labelled segments only (whole-trial labels from descriptions are too coarse).
    // A direction the prompt asks for ("jump to the left", a turning jump) must be in the data:
    // a captured jump in place is not a jump to the left. So must both sides ("raise both
    // arms": a one-arm raise is not it).
    const bool both = spec.params.side == Side::Both;
    for (const Segment& s : index_->segments)
        if (s.action == a && (s.quality == Quality::Good || s.quality == Quality::Ok) && s.end - s.start >= 0.3f &&
            (!spec.params.direction || s.direction == spec.params.direction) && (!both || s.side == Side::Both))
            return true;
    return false;
}

float MocapModel::naturalDuration(const ActionSpec& spec) const {
    const ActionParams& p = spec.params;
    if (p.durationS && std::isfinite(*p.durationS)) return std::clamp(*p.durationS, 0.3f, 120.0f);
    float speed = speedOf(spec);
    const std::string& a = spec.action;
    if (isCircle(spec) && isGait(a) && !(p.count && *p.count > 0)) {
        float turns = p.angleDeg ? std::clamp(*p.angleDeg / 360.0f, 0.1f, 10.0f) : 1.0f;
        bool fast = a == "run" || a == "jog";
        return std::clamp(2.0f * kPi * (fast ? 2.5f : 1.3f) * turns / ((fast ? 2.6f : 1.2f) * speed) + 1.2f, 0.5f, 120.0f);
    }
    int n = p.count && *p.count > 0 ? std::min(*p.count, 200) : 0;
    if (isLocomotion(a) && n > 0) {
        float per = a == "run" || a == "jog" ? 0.36f : a == "side_step" ? 0.8f : 0.55f;
        return std::clamp((n * per + 1.0f) / speed, 0.5f, 120.0f);
    }
    const ActionInfo* info = actionCatalog().find(a);
    float d = info ? info->duration : 2.0f;
    if (!isLocomotion(a)) {
        auto c = candidates(*index_, spec);
        if (!c.empty()) {
            const Segment& s = index_->segments[c.front()];
            d = std::clamp(s.end - s.start, 0.5f, 8.0f);
        }
        if (n > 0) d *= std::min(n, 20);
    }
    return std::clamp(d / speed, 0.3f, 120.0f);
}

Result<model::StepMotion> MocapModel::generate(const model::StepRequest& req) const {
    float T = req.duration ? *req.duration : naturalDuration(req.spec);
    if (!std::isfinite(T) || T < 0.1f || T > 600.0f) return Result<model::StepMotion>::error("duration must be between 0.1 and 600 seconds");
    if (req.start) {
        for (const quat& q : req.start->rot)
            if (!isFinite(q)) return Result<model::StepMotion>::error("start pose has a non-finite rotation");
        if (!isFinite(req.start->root)) return Result<model::StepMotion>::error("start pose has a non-finite root");
    }
    const Database* db = full();
    if (!db) return Result<model::StepMotion>::error(loadError_);
    // A start on its own floor (the foot of a stair descent, rig::startFloor) plays on a floor
    // raised to y = 0, where the captured heights, the foot lock and the ground clamp belong, and
    // is lowered back. Else the captured pelvis height put a walk after "walk down the stairs"
    // back at 0.94 m above the upper floor.
    const float floorY = req.start ? rig::startFloor(defaultSkeleton(), *req.start) : 0.0f;
    if (floorY == 0.0f) return isLocomotion(req.spec.action) ? locomotion(*db, req, T) : segment(*db, req, T);
    model::StepRequest raised = req;
    raised.start->root.y -= floorY;
    for (Pose& p : raised.past) p.root.y -= floorY;
    auto r = isLocomotion(req.spec.action) ? locomotion(*db, raised, T) : segment(*db, raised, T);
    if (r)
        for (Pose& p : r->motion.frames) p.root.y += floorY;
    return r;
}

Result<model::StepMotion> MocapModel::locomotion(const Database& db, const model::StepRequest& req, float T) const {
    const int N = static_cast<int>(std::lround(T * kDefaultFps)) + 1;
    Pose startW = req.start ? *req.start : rig::neutralStance(defaultSkeleton());
    float h0 = headingOf(startW.rot[0]);
    vec3 org = startW.root;
    Pose startCan = toCanonical(startW, h0, org);
    Trajectory tr = buildTrajectory(req.spec, T, N);
    gStats = {};
    auto t0 = std::chrono::steady_clock::now();

    float q[kBoxStride] = {};  // the query; its padding stays 0
    auto setTrajectory = [&](int f) {
        int k = 15;
        float h = tr.face[f];
        for (int t : {10, 20, 30}) {
            vec3 d = yawRotation(-h) * (tr.pos[f + t] - tr.pos[f]);
            q[k] = d.x; q[k + 1] = d.z;
            k += 2;
        }
        for (int t : {10, 20, 30}) {
            float dh = tr.face[f + t] - h;
            q[k] = std::sin(dh); q[k + 1] = std::cos(dh);
            k += 2;
        }
        for (int j = 15; j < kFeatureDim; ++j) q[j] = (q[j] - db.featureMean[j]) * db.featureScale[j];
    };
    float poseW = 1.0f;  // extra weight of the pose features (feet, hip) for the first search
    const Gait gait = db.frameGait.size() == static_cast<size_t>(db.totalFrames()) ? gaitOf(req.spec.action) : Gait::None;
    auto cost = [&](int g, float bound) {
        const float* x = db.feature(g);
        // A frame of another gait costs more (kGaitMismatchCost); blockBound() leaves it out,
        // which keeps it a lower bound.
        float c = gait != Gait::None && db.frameGait[g] != gait ? kGaitMismatchCost : 0.0f;
        // Stops once the partial sum reaches the bound: such a frame cannot win, and the sum of
        // one that can is the full one, added in the same order.
        int k = 0;
        for (; k < 15 && c < bound; ++k) c += poseW * (x[k] - q[k]) * (x[k] - q[k]);
        for (; k < kFeatureDim && c < bound; ++k) c += (x[k] - q[k]) * (x[k] - q[k]);
        return c;
    };
    // Whether a box (a block's, a group's) cannot beat `bound`: c, a lower bound of cost() over it (the
    // weighted distance from q to the box, per feature), has c * 0.998 >= bound. c is summed in lanes
    // of 4, another order than cost()'s, so within a few 1e-6 of the sequential sum; the margin
    // (0.998, where the sequential sum needed 0.999 for cost()'s rounding) covers both.
    using V4 = float __attribute__((vector_size(16)));
    static_assert(kBoxStride % 4 == 0 && kBoxStride >= kFeatureDim, "box rows are lanes of 4");
    alignas(16) float boxW[kBoxStride];  // per feature: poseW for the pose features, else 1
    auto boxPruned = [&](const float* lo, const float* hi, float bound) {
        // max(0, lo - q) + max(0, q - hi): the gap to the box (one term is 0; a NaN gives 0).
        const V4 zero = {0, 0, 0, 0};
        V4 acc = zero;
        for (int k = 0; k < kBoxStride; k += 4) {
            V4 l, h, qq, w;
            std::memcpy(&l, lo + k, sizeof l);
            std::memcpy(&h, hi + k, sizeof h);
            std::memcpy(&qq, q + k, sizeof qq);
            std::memcpy(&w, boxW + k, sizeof w);
            const V4 a = l - qq, b = qq - h;
            const V4 d = (a > zero ? a : zero) + (b > zero ? b : zero);
            acc += w * d * d;
        }
        return ((acc[0] + acc[1]) + (acc[2] + acc[3])) * 0.998f >= bound;
    };
    const size_t numBlocks = static_cast<size_t>((db.totalFrames() + kMatchBlock - 1) / kMatchBlock);
    const bool blocks = db.blockAny.size() == numBlocks && db.groupAny.size() == (numBlocks + kMatchGroup - 1) / kMatchGroup;
    // Best matchable frame: the lowest cost, the earliest frame among equal costs; with `pick` > 0
    // the pick-th best distinct clip (seeded variety at the start). `seed` (pick 0), a frame
    // likely to be close (the one playing), is costed first so the bound prunes from the start;
    // the frames before it then win ties, the order a plain scan gives. Pruning only skips frames
    // that cannot win, so the result is the full scan's.
    // Global frames a search may not return: those just played (see kNoReturn below).
    int avoidLo = -1, avoidHi = -1;
    auto search = [&](int pick, int seed) {
        ++gStats.searches;
        for (int k = 0; k < kBoxStride; ++k) boxW[k] = k < 15 ? poseW : 1.0f;
        const int total = db.totalFrames();
        float bound = 1e30f, tieBound = 1e30f;  // tieBound: the bound for frames before bestG (c <= bound wins)
        int bestG = -1;
        auto take = [&](float c, int g) {
            bound = c;
            tieBound = std::nextafter(c, 1e31f);
            bestG = g;
        };
        if (pick == 0 && seed >= 0 && seed < total && db.matchable[seed] && !(seed >= avoidLo && seed <= avoidHi)) {
            float c = cost(seed, 1e30f);
            if (c < 1e30f) take(c, seed);
        }
        // Per clip (in clip order, as the sort's ties need): its best frame; only clips with a
        // matchable frame take part.
        std::vector<std::pair<float, int>> perClip(pick > 0 ? db.clips.size() : 0, {1e30f, -1});
        std::vector<uint8_t> seen(perClip.size(), 0);
        // A block's frames are costed together (lanes of 4), each lane with cost()'s operations in
        // its order, so each full sum is cost()'s; they are then taken in frame order, as the scan
        // takes them.
        const bool lanes = blocks && db.blockFeatures.size() == numBlocks * kFeatureDim * kMatchBlock;
        auto costBlock = [&](int g0) {
            static_assert(kMatchBlock == 16, "a block is 4 lanes of 4");
            constexpr float kInf = std::numeric_limits<float>::infinity();
            alignas(16) float c[kMatchBlock];
            // Frames at or above `out` cannot win (the largest bound any of the block's frames has).
            float out = pick == 0 ? tieBound : 0.0f;
            for (int i = 0; i < kMatchBlock; ++i) {
                const int g = g0 + i;
                const bool open = g < total && db.matchable[g] && !(g >= avoidLo && g <= avoidHi) && (pick > 0 || g != bestG);
                c[i] = !open ? kInf : gait != Gait::None && db.frameGait[g] != gait ? kGaitMismatchCost : 0.0f;
                if (open && pick > 0) {
                    seen[db.frameClip[g]] = 1;
                    out = std::max(out, perClip[db.frameClip[g]].first);
                }
            }
            V4 acc[4];
            std::memcpy(acc, c, sizeof c);
            // Whether every lane has reached `out`: none can win, as cost()'s stop.
            auto allOut = [&] {
                const V4 t = {out, out, out, out};
                auto m = (acc[0] < t) | (acc[1] < t) | (acc[2] < t) | (acc[3] < t);
                return (m[0] | m[1] | m[2] | m[3]) == 0;
            };
            const float* x = &db.blockFeatures[static_cast<size_t>(g0 / kMatchBlock) * kFeatureDim * kMatchBlock];
            const V4 pw = {poseW, poseW, poseW, poseW};
            for (int k = 0; k < 15; ++k, x += kMatchBlock) {
                const V4 qk = {q[k], q[k], q[k], q[k]};
                for (int v = 0; v < 4; ++v) {
                    V4 xv;
                    std::memcpy(&xv, x + 4 * v, sizeof xv);
                    const V4 d = xv - qk;
                    acc[v] += pw * d * d;
                }
            }
            if (allOut()) return;
            for (int k = 15; k < kFeatureDim; ++k, x += kMatchBlock) {
                const V4 qk = {q[k], q[k], q[k], q[k]};
                for (int v = 0; v < 4; ++v) {
                    V4 xv;
                    std::memcpy(&xv, x + 4 * v, sizeof xv);
                    const V4 d = xv - qk;
                    acc[v] += d * d;
                }
                if (k == 20 && allOut()) return;
            }
            std::memcpy(c, acc, sizeof c);
            for (int i = 0; i < kMatchBlock; ++i) {
                const int g = g0 + i;
                if (c[i] == kInf) continue;  // not open (an open frame's sum of finite features is finite)
                if (pick > 0) {
                    auto& best = perClip[db.frameClip[g]];
                    if (c[i] < best.first) best = {c[i], g};
                } else if (c[i] < (g < bestG ? tieBound : bound)) {
                    take(c[i], g);
                }
            }
        };
        for (int g = 0; g < total; ++g) {
            if (blocks && g % kMatchBlock == 0) {
                // Skip a group of blocks, or a block, that cannot beat the best so far (per clip
                // when picking): the same frames visited in the same order otherwise.
                auto pruned = [&](int len, const uint8_t* any, const float* lo, const float* hi) {
                    if (!*any) return true;
                    if (pick == 0) return bound < 1e30f && boxPruned(lo, hi, g < bestG ? tieBound : bound);
                    const int last = std::min(g + len, total) - 1, k = db.frameClip[g];
                    return db.frameClip[last] == k && perClip[k].first < 1e30f && boxPruned(lo, hi, perClip[k].first);
                };
                const size_t b = static_cast<size_t>(g / kMatchBlock), s = b / kMatchGroup;
                constexpr int kGroupFrames = kMatchBlock * kMatchGroup;
                if (g % kGroupFrames == 0 &&
                    pruned(kGroupFrames, &db.groupAny[s], &db.groupLo[s * kBoxStride], &db.groupHi[s * kBoxStride])) {
                    g += kGroupFrames - 1;
                    continue;
                }
                if (pruned(kMatchBlock, &db.blockAny[b], &db.blockLo[b * kBoxStride], &db.blockHi[b * kBoxStride])) {
                    g += kMatchBlock - 1;
                    continue;
                }
                if (lanes) {
                    costBlock(g);
                    g += kMatchBlock - 1;
                    continue;
                }
            }
            if (!db.matchable[g] || (g >= avoidLo && g <= avoidHi)) continue;
            if (pick > 0) {
                const int k = db.frameClip[g];
                seen[k] = 1;
                float c = cost(g, perClip[k].first);
                if (c < perClip[k].first) perClip[k] = {c, g};
            } else if (g != bestG) {
                const float limit = g < bestG ? tieBound : bound;
                float c = cost(g, limit);
                if (c < limit) take(c, g);
            }
        }
        if (pick > 0) {
            std::vector<std::pair<float, int>> best;  // per clip: (cost, frame)
            for (size_t k = 0; k < perClip.size(); ++k)
                if (seen[k]) best.push_back(perClip[k]);
            std::sort(best.begin(), best.end());
            if (best.empty()) return std::pair<float, int>{1e30f, -1};
            size_t i = std::min(static_cast<size_t>(pick), best.size() - 1);
            while (i > 0 && best[i].first > 1.5f * best[0].first + 0.5f) --i;
            return best[i];
        }
        return bestG < 0 ? std::pair<float, int>{1e30f, -1} : std::pair<float, int>{bound, bestG};
    };

    // Initial query: the start pose's feet and velocity, the plan's trajectory.
    {
        Clip tmp;
        for (const Pose& p : req.past) tmp.frames.push_back(toCanonical(p, h0, org));
        tmp.frames.push_back(startCan);
        rawFeatures(tmp, tmp.numFrames() - 1, q);
        for (int j = 0; j < 15; ++j) q[j] = (q[j] - db.featureMean[j]) * db.featureScale[j];
        setTrajectory(0);
    }
    // The first frame must continue the start pose (usually standing): its pose weighs more.
    poseW = 4.0f;
    auto first = search(static_cast<int>(req.seed % 3), -1);
    poseW = 1.0f;
    if (first.second < 0) return Result<model::StepMotion>::error("the motion library has no locomotion frames");
    int clip = db.frameClip[first.second], idx = db.frameIndex[first.second];
    std::array<quat, kNumJoints> offR;
    offR.fill(quat(1, 0, 0, 0));
    OffsetSlerp offS;
    offS.set(offR);
    vec3 offP(0.0f);
    float sinceJump = 1e9f;
    const float tau = std::max(0.05f, opt_.blendTime);
    auto apply = [&](const LocalPose& src, float w) {
        LocalPose o = src;
        if (w <= 0) return o;
        for (int j = 0; j < kNumJoints; ++j) o.rot[j] = normalizeSafe(offS.at(j, w) * src.rot[j]);
        o.root = src.root + offP * w;
        return o;
    };
    auto decay = [&](float t) { return 1.0f - smoothstep(t / tau); };
    PathFrames path;
    std::vector<Pose> out;
    std::vector<FootContact> contacts;
    out.reserve(N);
    // Root speed normalisation: the clip plays faster or slower (within kMinRate..kMaxRate) so
    // its legs cover the ground the trajectory does; what is left over is foot locking's, whose
    // corrections (released in a few frames after each contact) would otherwise pop the knees.
    // The rate comes from the stride's mean speed: a rate from the speed of the last few frames
    // played the slow part of each stride fast and the fast part slow, flattening the speed's
    // variation within the stride (a run at +-7.6% where its capture has +-10%, issue 11). A run
    // holds it to the stride's next touch-down (or the next jump), which keeps its feet planted
    // (slide 0.46 against 0.54 cm/frame); a walk follows the trajectory's start every frame (held
    // over a stride there, a walk from standing got a flight phase).
    constexpr float kMinRate = 0.8f, kMaxRate = 1.15f;
    float phase = 0.0f;  // fraction of the way from idx to idx + 1
    float rate = 1.0f;
    int rateClip = -1, rateUntil = 0;  // the clip and frame the rate holds to
    for (int f = 0; f < N; ++f) {
        if (f > 0) {
            if (gait != Gait::Fast || clip != rateClip || idx >= rateUntil) {
                int next = idx;
                float have = strideSpeed(db.clips[clip], idx, &next);
                // The trajectory's mean speed over the frames this stride will take to play.
                const int span = std::clamp(static_cast<int>(std::lround((next - idx) / std::max(rate, kMinRate))), 4, 30);
                float want = glm::length(tr.pos[f + span] - tr.pos[f]) * kDefaultFps / static_cast<float>(span);
                rate = want > 0.4f && have > 0.4f ? std::clamp(want / have, kMinRate, kMaxRate) : 1.0f;
                rateClip = clip;
                rateUntil = std::max(idx + 1, next);
            }
            phase += rate;
            int adv = static_cast<int>(phase);
            phase -= static_cast<float>(adv);
            idx += adv;
            sinceJump += 1.0f / kDefaultFps;
        }
        const Clip& c = db.clips[clip];
        bool atEnd = idx >= c.numFrames() - 1;
        if (atEnd) {
            idx = c.numFrames() - 1;
            phase = 0.0f;
        }
        // A run plays a whole stride before it may jump again: the library's one captured run
        // (02_03, 1.4 s) has a valid second of future only in its first half, so matching jumped
        // back every step from the fast part of a stride to its start, skipping the slow part
        // (the played speed varied +-6% where the capture's varies +-10%). Frames of another
        // gait (a brisk walk at the start) are left at the next search.
        constexpr float kFastStrideS = 0.75f;  // two running steps at 160 steps/min
        const int gNow = db.clipStart[clip] + idx;
        const bool dwell = gait == Gait::Fast && sinceJump < kFastStrideS && db.frameGait[gNow] == gait && db.matchable[gNow];
        if (f > 0 && ((f % std::max(1, opt_.searchEvery) == 0 && !dwell) || atEnd)) {
            int g = db.clipStart[clip] + idx;
            std::copy(db.feature(g), db.feature(g) + 15, q);
            setTrajectory(f);
            float curCost = db.matchable[g] && !atEnd ? cost(g, 1e30f) : 1e30f;
            // No jump back into the frames just played: at the end of a short matchable island
            // (a few frames of walking while turning) the best match was its own start again,
            // every search, which froze the body on those frames while the offsets re-applied
            // at each jump folded its legs up (a 9 s circle, issue 11).
            constexpr int kNoReturn = 30;
            avoidLo = g - std::min(idx, kNoReturn);
            avoidHi = g - 4;
            auto b = search(0, g);
            avoidLo = avoidHi = -1;
            bool near = b.second >= 0 && db.frameClip[b.second] == clip && std::abs(db.frameIndex[b.second] - idx) <= 3;
            if (b.second >= 0 && !near && b.first < curCost * 0.9f) {
                // Inertialize: the offset from the new source to what would have played now.
                LocalPose cont = apply(path.localPoseAt(c, idx, phase), decay(sinceJump));
                clip = db.frameClip[b.second];
                idx = db.frameIndex[b.second];
                phase = 0.0f;
                LocalPose nw = path.localPose(db.clips[clip], idx);
                for (int j = 0; j < kNumJoints; ++j) offR[j] = normalizeSafe(alignSign(cont.rot[j], nw.rot[j]) * glm::inverse(nw.rot[j]));
                offS.set(offR);
                offP = cont.root - nw.root;
                sinceJump = 0;
                ++gStats.jumps;
            }
        }
        LocalPose l = apply(path.localPoseAt(db.clips[clip], idx, phase), decay(sinceJump));
        Pose p;
        p.rot = l.rot;
        p.rot[0] = normalizeSafe(yawRotation(tr.face[f]) * l.rot[0]);
        p.root = tr.pos[f] + yawed(tr.face[f], l.root.x, l.root.z) + vec3(0, l.root.y, 0);
        out.push_back(p);
        gStats.played.push_back(db.clipStart[clip] + idx);
        contacts.push_back(db.clips[clip].contacts[std::min(db.clips[clip].numFrames() - 1, idx + (phase >= 0.5f ? 1 : 0))]);
    }
    gStats.searchMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    model::StepMotion sm;
    sm.motion = finish(std::move(out), std::move(contacts), startCan, req.blendIn, h0, org, glm::radians(opt_.maxLegStepDeg));
    sm.parts = req.spec.parts ? req.spec.parts : kAllParts;
    sm.model = id();
    return sm;
}

Result<model::StepMotion> MocapModel::segment(const Database& db, const model::StepRequest& req, float T) const {
    auto cands = candidates(db, req.spec);
    if (cands.empty()) return Result<model::StepMotion>::error("the motion library has no '" + req.spec.action + "' segments");
    Pose startW = req.start ? *req.start : rig::neutralStance(defaultSkeleton());
    float h0 = headingOf(startW.rot[0]);
    vec3 org = startW.root;
    Pose startCan = toCanonical(startW, h0, org);
    int reps = req.spec.params.count && *req.spec.params.count > 0 ? std::min(*req.spec.params.count, 20) : 1;
    const int N = static_cast<int>(std::lround(T * kDefaultFps)) + 1;
    std::vector<Pose> out;
    std::vector<FootContact> contacts;
    float endHeading = 0;
    vec3 endPos(0.0f);
    uint32_t rng = req.seed * 2654435761u + 12345u;
    for (int r = 0; r < reps; ++r) {
        rng = rng * 1664525u + 1013904223u;
        const Segment& s = db.segments[cands[(rng >> 8) % cands.size()]];
        Clip scratch;
        const Clip& c = db.clipFrames(s.clip, scratch);
        int n = (r + 1) * N / reps - r * N / reps;
        float per = n / kDefaultFps, len = s.end - s.start;
        // Time-warp to the requested length; a much longer segment is cropped (seeded window) instead.
        float a = s.start, b = s.end;
        if (len > 1.5f * per) {
            rng = rng * 1664525u + 1013904223u;
            a = s.start + (len - 1.5f * per) * ((rng >> 8) % 1000) / 1000.0f;
            b = a + 1.5f * per;
        }
        Motion src;
        src.frames = c.frames;
        Pose first = src.sample(a);
        float hs = headingOf(first.rot[0]);
        for (int f = 0; f < n; ++f) {
            float t = a + (b - a) * (n > 1 ? f / static_cast<float>(n - 1) : 0.0f);
            // TEACH alignment: the segment's start heading and position onto where the last one ended.
            Pose p = toCanonical(src.sample(t), hs, first.root);
            p = fromCanonical(p, endHeading, endPos);
            out.push_back(p);
            contacts.push_back(c.contacts[std::clamp(static_cast<int>(std::lround(t * kDefaultFps)), 0, c.numFrames() - 1)]);
        }
        endHeading = headingOf(out.back().rot[0]);
        endPos = out.back().root;
    }
    model::StepMotion sm;
    sm.motion = finish(std::move(out), std::move(contacts), startCan, req.blendIn, h0, org);
    sm.parts = req.spec.parts ? req.spec.parts : kAllParts;  // the action's parts, for SINC with others
    sm.model = id();
    return sm;
}

std::shared_ptr<const Database> loadLibrary(const std::filesystem::path& path, std::string* note, bool indexOnly,
                                            std::filesystem::path* found) {
    static std::mutex mu;
    static std::map<std::string, std::shared_ptr<const Database>> cache;
    namespace fs = std::filesystem;
    std::vector<fs::path> tries;
    if (!path.empty()) tries.push_back(path);
    else {
        if (const char* e = std::getenv("MARIONETTE_LIBRARY")) {
            if (std::string(e) == "none") {
                if (note) *note = "motion library disabled (MARIONETTE_LIBRARY=none)";
                return nullptr;
            }
            if (*e) tries.push_back(e);
        }
        std::error_code ec;
        fs::path exe = fs::read_symlink("/proc/self/exe", ec);
        if (!ec) {
            tries.push_back(exe.parent_path() / "mocap" / "cmu.mdb");
            tries.push_back(exe.parent_path().parent_path() / "share" / "marionette" / "mocap" / "cmu.mdb");
        }
        if (*MARIONETTE_SOURCE_DIR) tries.push_back(fs::path(MARIONETTE_SOURCE_DIR) / "assets" / "mocap" / "cmu.mdb");
    }
    std::lock_guard<std::mutex> lock(mu);
    for (const fs::path& p : tries) {
        std::error_code ec;
        if (path.empty() && !fs::is_regular_file(p, ec)) continue;
        std::string key = (indexOnly ? "index:" : "full:") + p.string();
        if (found) *found = p;
        auto it = cache.find(key);
        if (it != cache.end()) return it->second;
        auto db = readDatabase(p, indexOnly);
        if (!db) {
            if (note) *note = db.message();
            if (!path.empty()) return nullptr;
            continue;
        }
        auto sp = std::make_shared<const Database>(std::move(*db));
        cache[key] = sp;
        return sp;
    }
    if (note && note->empty()) *note = "no motion library found (assets/mocap/cmu.mdb): the mocap model is unavailable";
    return nullptr;
}

}  // namespace mar::mocap
