#include "core/synth/gesture_kit.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/rig/anatomy.h"
#include "core/plan/catalog.h"
#include "core/synth/elbow_reach.h"

namespace mar::synth::gesture {
namespace {

quat between(const vec3& a, const vec3& b) {
    vec3 u = glm::normalize(a), v = glm::normalize(b);
    float d = glm::clamp(glm::dot(u, v), -1.0f, 1.0f);
    vec3 ax = glm::cross(u, v);
    float l = glm::length(ax);
    if (l < 1e-7f) {
        if (d > 0.0f) return quat(1, 0, 0, 0);
        vec3 o = std::fabs(u.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 1, 0);
        return glm::angleAxis(kPi, glm::normalize(glm::cross(u, o)));
    }
    return glm::angleAxis(std::atan2(l, d), ax / l);
}

vec3 safeNormal(const vec3& v, const vec3& fallback) {
    float l = glm::length(v);
    return l > 1e-6f && std::isfinite(l) ? v / l : fallback;
}

// Fritsch–Carlson limited slope for one component at an interior key.
float slope(float d0, float d1) {
    if (d0 * d1 <= 0.0f) return 0.0f;
    float m = 0.5f * (d0 + d1);
    float lim = 3.0f * std::min(std::fabs(d0), std::fabs(d1));
    return std::clamp(m, -lim, lim);
}

// Per joint, cos²(θ0/2) for the largest rotation angle θ0 that cannot reach clampToLimits'
// inset limits: no Euler (Tait–Bryan) angle of a rotation exceeds its rotation angle, so when
// every inset limit lies more than θ0 (+1 degree for float error) from zero, such a rotation is
// returned unchanged. 2 (never met) where a limit is too close to zero to gain anything.
const std::array<float, kNumJoints>& quickInside() {
    static const std::array<float, kNumJoints> t = [] {
        std::array<float, kNumJoints> out{};
        out.fill(2.0f);
        const float inset = 1.0f;
        for (int j = 1; j < kNumJoints; ++j) {
            const anat::JointLimits& l = anat::limits(j);
            float m = 1e9f;
            for (anat::Range r : {l.flex, l.abd, l.rot}) m = std::min({m, r.hi - inset, -(r.lo + inset)});
            float th0 = m - 1.0f;
            if (th0 >= 2.0f) out[j] = std::pow(std::cos(0.5f * deg2rad(th0)), 2.0f);
        }
        return out;
    }();
    return t;
}

}  // namespace

quat clampToLimitsQuick(int j, const quat& q) {
    if (j > 0 && j < kNumJoints && q.w * q.w > quickInside()[j] * glm::dot(q, q)) return q;  // NaN: the full check
    return clampToLimits(j, q);
}

VTrack& VTrack::key(float t, const vec3& v) {
    if (!t_.empty() && t < t_.back()) t = t_.back();  // keep time order
    t_.push_back(t);
    v_.push_back(v);
    return *this;
}

vec3 VTrack::at(float t) const {
    if (t_.empty()) return vec3(0.0f);
    if (t <= t_.front()) return v_.front();
    if (t >= t_.back()) return v_.back();
    size_t i = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    float t0 = t_[i], t1 = t_[i + 1], h = t1 - t0;
    if (h < 1e-6f) return v_[i + 1];
    auto tangent = [&](size_t k) {
        vec3 m(0.0f);
        if (k == 0 || k + 1 >= t_.size()) return m;
        float ha = t_[k] - t_[k - 1], hb = t_[k + 1] - t_[k];
        if (ha < 1e-6f || hb < 1e-6f) return m;
        vec3 d0 = (v_[k] - v_[k - 1]) / ha, d1 = (v_[k + 1] - v_[k]) / hb;
        for (int c = 0; c < 3; ++c) m[c] = slope(d0[c], d1[c]);
        return m;
    };
    vec3 m0 = tangent(i), m1 = tangent(i + 1);
    float s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
    float h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    float mj = minJerk(s);
    vec3 out;
    for (int c = 0; c < 3; ++c) {
        if (m0[c] == 0.0f && m1[c] == 0.0f)
            out[c] = v_[i][c] + (v_[i + 1][c] - v_[i][c]) * mj;
        else
            out[c] = h00 * v_[i][c] + h10 * h * m0[c] + h01 * v_[i + 1][c] + h11 * h * m1[c];
    }
    return out;
}

ArmPath& ArmPath::key(float t, const vec3& armVec, const vec3& pole) {
    dir_.key(t, safeNormal(armVec, vec3(0, -1, 0)));
    len_.key(t, glm::length(armVec));
    pole_.key(t, safeNormal(pole, vec3(0, 0, -1)));
    return *this;
}

void ArmPath::at(float t, vec3& armVec, vec3& pole) const {
    armVec = safeNormal(dir_.at(t), vec3(0, -1, 0)) * len_.at(t);
    pole = safeNormal(pole_.at(t), vec3(0, 0, -1));
}

vec3 mixDir(const vec3& a, const vec3& b, float w) {
    vec3 ua = safeNormal(a, vec3(0, -1, 0)), ub = safeNormal(b, vec3(0, -1, 0));
    w = clamp01(w);
    vec3 d = glm::slerp(quat(1, 0, 0, 0), between(ua, ub), w) * ua;
    // Near-opposite directions (hanging -> overhead) have no well-defined great circle: bulge
    // the path out and forward, smoothly in the inputs, so the arm never swings through the body.
    float bulge = 1.2f * std::max(0.0f, -glm::dot(ua, ub));
    d += bulge * 4.0f * w * (1.0f - w) * glm::normalize(vec3(0.75f, 0.0f, 0.66f));
    return safeNormal(d, ub);
}

vec3 sweep(const vec3& a, const vec3& b, float w) {
    w = clamp01(w);
    float l = glm::length(a) + (glm::length(b) - glm::length(a)) * w;
    return mixDir(a, b, w) * l;
}

namespace {

// solveArm without the final error (Body::arm never reads it: one full FK less per arm).
// Gcol: the collar's world matrix (rig::jointWorldMatrix of the pose).
bool placeArm(const Skeleton& s, Pose& p, Side side, const vec3& target, const vec3& pole, float pronationDeg,
              const mat4& Gcol) {
    int sh = sideJoint(side, LeftShoulder), el = sideJoint(side, LeftElbow);
    // The shoulder frame only (the shoulder's parent is the collar).
    mat4 Lsh = glm::mat4_cast(p.rot[sh]);
    Lsh[3] = vec4(s.offsets[sh], 1.0f);
    const mat4 Gsh = Gcol * Lsh;
    vec3 S(Gsh[3]);
    quat gc = normalizeSafe(glm::quat_cast(mat3(Gcol)));
    // Wrist in the shoulder's local frame for an elbow flexion th (the real, slightly off-axis
    // rest bones): the shoulder-wrist distance shrinks monotonically as the elbow flexes.
    const ElbowReach reach(s, side, pronationDeg);
    const vec3 o1 = s.offsets[el], o2 = s.offsets[sideJoint(side, LeftWrist)];
    vec3 d = target - S;
    vec3 u = safeNormal(d, vec3(0, -1, 0));
    float th = reach.solve(glm::length(d));
    const quat qEl = reach.rot(th);
    vec3 wl = o1 + qEl * o2;
    // Align the local (wrist, elbow) pair with the world (target direction, pole side).
    vec3 x1 = glm::normalize(wl);
    vec3 y1 = o1 - glm::dot(o1, x1) * x1;
    y1 = safeNormal(y1, vec3(0, 0, -1));
    vec3 y2 = pole - glm::dot(pole, u) * u;
    if (glm::length(y2) < 1e-4f) y2 = glm::cross(u, vec3(sideSign(side), 0, 0));
    if (glm::length(y2) < 1e-4f) y2 = glm::cross(u, vec3(0, 0, 1));
    y2 = glm::normalize(y2);
    mat3 A(x1, y1, glm::cross(x1, y1)), B(u, y2, glm::cross(u, y2));
    quat gsh = normalizeSafe(glm::quat_cast(B * glm::transpose(A)));
    p.rot[sh] = normalizeSafe(glm::inverse(gc) * gsh);
    p.rot[el] = qEl;
    return true;
}

bool validArmRequest(Side side, const vec3& target, const vec3& pole, float pronationDeg) {
    return side != Side::Both && isFinite(target) && isFinite(pole) && std::isfinite(pronationDeg);
}

// The collar's world matrix from its parent's (spine3, the chest): the same products, in the
// same order, as rig::jointWorldMatrix.
mat4 collarFrame(const Skeleton& s, const Pose& p, Side side, const mat4& chest) {
    int col = sideJoint(side, LeftCollar);
    mat4 L = glm::mat4_cast(p.rot[col]);
    L[3] = vec4(s.offsets[col], 1.0f);
    return chest * L;
}

}  // namespace

float solveArm(const Skeleton& s, Pose& p, Side side, const vec3& target, const vec3& pole, float pronationDeg) {
    if (!validArmRequest(side, target, pole, pronationDeg)) return INFINITY;
    placeArm(s, p, side, target, pole, pronationDeg, rig::jointWorldMatrix(s, p, sideJoint(side, LeftCollar)));
    return glm::length(jointPositions(s, p)[sideJoint(side, LeftWrist)] - target);
}

void aimPalm(const Skeleton& s, Pose& p, Side side, const vec3& normal, float weight) {
    if (side == Side::Both || weight <= 0.0f || glm::length(normal) < 1e-6f) return;
    (void)s;
    int el = sideJoint(side, LeftElbow), wr = sideJoint(side, LeftWrist);
    const quat gEl = rig::jointWorldRotation(p, el), gWr = gEl * p.rot[wr];  // the wrist's parent is the elbow
    vec3 ax = glm::normalize(gEl * anat::axis(el, anat::Dof::Rotation));
    vec3 cur = gWr * vec3(0, -1, 0);
    vec3 a = cur - glm::dot(cur, ax) * ax, b = normal - glm::dot(normal, ax) * ax;
    if (glm::length(a) < 1e-4f || glm::length(b) < 1e-4f) return;
    a = glm::normalize(a);
    b = glm::normalize(b);
    float ang = std::atan2(glm::dot(glm::cross(a, b), ax), glm::dot(a, b));
    p.rot[el] = normalizeSafe(p.rot[el] * glm::angleAxis(ang * clamp01(weight), anat::axis(el, anat::Dof::Rotation)));
}

// ---- Body ----

void Body::spine(float flex, float lat, float rot) {
    static constexpr int js[3] = {Spine1, Spine2, Spine3};
    static constexpr float wf[3] = {0.42f, 0.33f, 0.25f};  // forward/lateral bending: most at spine1
    static constexpr float wr[3] = {0.30f, 0.34f, 0.36f};  // axial rotation: mostly thoracic
    for (int i = 0; i < 3; ++i)
        p_.rot[js[i]] = normalizeSafe(k_.c.start.rot[js[i]] * anat::joint3(js[i], flex * wf[i], lat * wf[i], rot * wr[i]));
}

void Body::head(float flex, float lat, float rot) {
    p_.rot[Neck] = normalizeSafe(k_.c.start.rot[Neck] * anat::joint3(Neck, 0.55f * flex, 0.5f * lat, 0.55f * rot));
    p_.rot[Head] = normalizeSafe(k_.c.start.rot[Head] * anat::joint3(Head, 0.45f * flex, 0.5f * lat, 0.45f * rot));
}

void Body::collar(Side s, float elev, float protract) {
    int col = sideJoint(s, LeftCollar);
    p_.rot[col] = anat::joint3(col, protract, elev, 0.0f);
}

vec3 Body::chestPoint(Side s, const vec3& local) const {
    return vec3(k_.chest(p_).m * vec4(outward(s, local), 1.0f));
}

vec3 Body::chestDir(Side s, const vec3& local) const {
    return k_.chest(p_).g * outward(s, local);
}

void Body::arm(Side s, const vec3& armVec, const vec3& pole, float pron) {
    if (s == Side::Both) return;
    int i = s == Side::Right;
    float w = minJerk(t_ / std::max(k_.startBlend[i], 1e-3f));
    vec3 v = w < 1.0f ? sweep(k_.startVec[i], armVec, w) : armVec;
    vec3 pl = w < 1.0f ? mixDir(k_.startPole[i], pole, w) : pole;
    vec3 target = chestPoint(s, k_.shoulder + v), poleW = chestDir(s, pl);
    if (!validArmRequest(s, target, poleW, pron)) return;
    placeArm(k_.c.skel, p_, s, target, poleW, pron, collarFrame(k_.c.skel, p_, s, k_.chest(p_).m));
}

vec3 Body::armVecToWorld(Side s, const vec3& world) const {
    mat4 inv = glm::inverse(k_.chest(p_).m);
    vec3 local = outward(s, vec3(inv * vec4(world, 1.0f)));
    return local - k_.shoulder;
}

vec3 Body::armVecToHead(Side s, const vec3& headLocal) const {
    mat4 h = forwardKinematics(k_.c.skel, p_)[Head];
    return armVecToWorld(s, vec3(h * vec4(outward(s, headLocal), 1.0f)));
}

vec3 Body::armVecToPelvis(Side s, const vec3& pelvisLocal) const {
    mat4 h = forwardKinematics(k_.c.skel, p_)[Pelvis];
    return armVecToWorld(s, vec3(h * vec4(outward(s, pelvisLocal), 1.0f)));
}

void Body::palm(Side s, const vec3& n, float weight) { aimPalm(k_.c.skel, p_, s, chestDir(s, n), weight); }

void Body::wrist(Side s, float flex, float dev) {
    int wr = sideJoint(s, LeftWrist);
    p_.rot[wr] = anat::joint3(wr, flex, dev, 0.0f);
}

// ---- Kit ----

const Kit::Chest& Kit::chest(const Pose& p) const {
    static constexpr int js[4] = {Pelvis, Spine1, Spine2, Spine3};  // spine3's chain
    bool hit = chest_.valid && std::memcmp(&chest_.root, &p.root, sizeof(vec3)) == 0;
    for (int i = 0; hit && i < 4; ++i) hit = std::memcmp(&chest_.rot[i], &p.rot[js[i]], sizeof(quat)) == 0;
    if (!hit) {
        chest_.root = p.root;
        for (int i = 0; i < 4; ++i) chest_.rot[i] = p.rot[js[i]];
        chest_.m = chestFrame(c.skel, p);
        chest_.g = rig::jointWorldRotation(p, Spine3);
        chest_.valid = true;
    }
    return chest_;
}

Kit::Kit(GenContext& ctx) : c(ctx) {
    const ActionInfo* info = actionCatalog().find(c.spec.action);
    side = c.spec.params.side.value_or(info ? info->defaultSide : Side::Right);
    const ActionParams& pr = c.spec.params;
    float pa = pr.amplitude && std::isfinite(*pr.amplitude) ? std::clamp(*pr.amplitude, 0.2f, 2.5f) : 1.0f;
    float ps = pr.speed && std::isfinite(*pr.speed) ? std::clamp(*pr.speed, 0.25f, 4.0f) : 1.0f;
    amp = c.var.amp * pa;
    tempo = c.var.tempo * ps;
    T = c.duration;
    settle = std::min(0.25f, 0.1f * T);
    // Relaxed arms of the neutral stance, in chest-local outward coordinates.
    const Skeleton& sk = c.skel;
    Pose n = neutralStance(sk);
    mat4 inv = glm::inverse(chestFrame(sk, n));
    auto j = jointPositions(sk, n);
    for (Side sd : {Side::Left, Side::Right}) {
        int sh = sideJoint(sd, LeftShoulder), el = sh + 2, wr = sh + 4;
        auto loc = [&](int k) { return outward(sd, vec3(inv * vec4(j[k], 1.0f))); };
        vec3 S = loc(sh), E = loc(el), W = loc(wr);
        if (sd == Side::Left) shoulder = S;
        restVec[sd == Side::Right] = W - S;
        vec3 mid = 0.5f * (S + W);
        restPole[sd == Side::Right] = safeNormal(E - mid, vec3(0.2f, 0.0f, -1.0f));
    }
    for (int j = 1; j < kNumJoints; ++j) startClamped_[j] = clampToLimits(j, normalizeSafe(c.start.rot[j]));
    // Where the start pose holds each arm, in its own chest frame.
    mat4 invS = glm::inverse(chestFrame(sk, c.start));
    auto js = jointPositions(sk, c.start);
    for (Side sd : {Side::Left, Side::Right}) {
        int i = sd == Side::Right, sh = sideJoint(sd, LeftShoulder);
        auto loc = [&](int k) { return outward(sd, vec3(invS * vec4(js[k], 1.0f))); };
        vec3 W = loc(sh + 4), E = loc(sh + 2);
        startVec[i] = W - shoulder;
        startPole[i] = safeNormal(E - 0.5f * (shoulder + W), restPole[i]);
        float ang = std::acos(std::clamp(glm::dot(safeNormal(startVec[i], vec3(0, -1, 0)),
                                                  safeNormal(restVec[i], vec3(0, -1, 0))), -1.0f, 1.0f));
        startBlend[i] = 0.3f + 0.5f * ang / kPi;  // 0.3 s from the sides, 0.8 s from overhead
    }
}

std::vector<Side> Kit::arms() const { return arms(side); }
std::vector<Side> Kit::arms(Side s) const {
    if (s == Side::Both) return {Side::Left, Side::Right};
    return {s};
}

int Kit::reps(float window, float hz, int minReps) const {
    const auto& cnt = c.spec.params.count;
    if (cnt && *cnt > 0) return std::min(*cnt, 200);
    return std::max(minReps, static_cast<int>(std::lround(std::max(0.0f, window) * hz)));
}

void Kit::finish(Pose& p, float t) const {
    // Legs and the root belong to other generators; everything else this family may write.
    for (int j = 1; j < kNumJoints; ++j) {
        Part pt = partOfJoint(j);
        if (pt == Part::LeftLeg || pt == Part::RightLeg) continue;
        // A joint the action left at the start pose clamps to what the start pose clamps to.
        p.rot[j] = std::memcmp(&p.rot[j], &c.start.rot[j], sizeof(quat)) == 0 ? startClamped_[j]
                                                                               : clampToLimitsQuick(j, normalizeSafe(p.rot[j]));
    }
    const float tIn = 0.3f;
    if (t < tIn) {
        float w = minJerk(t / tIn);
        for (int j = 1; j < kNumJoints; ++j) {
            Part pt = partOfJoint(j);
            if (pt == Part::LeftLeg || pt == Part::RightLeg) continue;
            p.rot[j] = slerpShortest(c.start.rot[j], p.rot[j], w);
        }
    }
}

}  // namespace mar::synth::gesture
