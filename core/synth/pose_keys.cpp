#include "core/synth/pose_keys.h"

#include <algorithm>
#include <cmath>

#include "core/rig/anatomy.h"
#include "core/rig/leg_fk.h"

namespace mar::synth::keys {
namespace {

constexpr int kContacts = static_cast<int>(Contact::Count);

struct Fk {
    JointPositions j;
    std::array<quat, kNumJoints> g;
};
Fk fkAt(const Skeleton& s, const Pose& p, const vec3& root) {
    Pose q = p;
    q.root = root;
    Fk f;
    poseFK(s, q, f.j, f.g);
    return f;
}

quat between(const vec3& u, const vec3& v) {
    vec3 a = glm::normalize(u), b = glm::normalize(v);
    float d = glm::clamp(glm::dot(a, b), -1.0f, 1.0f);
    if (d > 0.999999f) return quat(1, 0, 0, 0);
    vec3 ax = glm::cross(a, b);
    if (glm::length(ax) < 1e-6f) ax = std::fabs(a.y) < 0.9f ? glm::cross(a, vec3(0, 1, 0)) : glm::cross(a, vec3(1, 0, 0));
    return glm::angleAxis(std::acos(d), glm::normalize(ax));
}

// Mean root that puts the contacts in `set` onto their targets (nullopt when the set is empty).
std::optional<vec3> solveRoot(const Skeleton& s, const Pose& p, ContactSet set, const std::array<vec3, kContacts>& target) {
    if (!set) return std::nullopt;
    Fk f = fkAt(s, p, vec3(0.0f));
    vec3 sum(0.0f);
    int n = 0;
    for (int c = 0; c < kContacts; ++c)
        if (set & (1u << c)) {
            sum += target[c] - contactPoint(s, f.j, f.g, static_cast<Contact>(c));
            ++n;
        }
    return sum / static_cast<float>(n);
}

Pose slerpRot(const Pose& a, const Pose& b, float w) {
    Pose p = a;
    for (int j = 0; j < kNumJoints; ++j) p.rot[j] = slerpShortest(a.rot[j], b.rot[j], w);
    return p;
}

void blendJoints(Pose& p, const Pose& ik, std::initializer_list<int> joints, float w) {
    for (int j : joints) p.rot[j] = slerpShortest(p.rot[j], ik.rot[j], clamp01(w));
}

// Pins a foot's ball at `toe` keeping the foot's world orientation; the knee keeps its bend plane.
void pinFoot(const Skeleton& s, Pose& p, Side side, const vec3& toe, float w) {
    if (w <= 0.0f) return;
    int hip = sideJoint(side, LeftHip), kn = hip + 3, an = hip + 6;
    Pose q = p;
    // Only the leg chains are read: their FK alone (the same values as the full pass).
    JointPositions j;
    std::array<quat, kNumJoints> g, g2;
    for (int it = 0; it < 2; ++it) {
        rig::legChainFK(s, q, j, g);
        vec3 cur = solePoints(s, j, g, side).toe;
        vec3 fwd = g[an] * vec3(0, 0, 1);
        fwd.y = 0.0f;
        fwd = glm::length(fwd) > 1e-4f ? glm::normalize(fwd) : vec3(0, 0, 1);
        vec3 pole = (j[kn] - j[hip]);
        vec3 axis = j[an] - j[hip];
        if (glm::length(axis) > 1e-5f) {
            axis = glm::normalize(axis);
            pole -= glm::dot(pole, axis) * axis;
        }
        pole = (glm::length(pole) > 1e-5f ? glm::normalize(pole) : vec3(0.0f)) + 0.3f * fwd;
        quat footG = g[an];
        legIK(s, q, side, j[an] + (toe - cur), pole);
        rig::legChainFK(s, q, j, g2);
        q.rot[an] = normalizeSafe(glm::inverse(g2[kn]) * footG);
    }
    blendJoints(p, q, {hip, kn, an}, w);
}

void pinHand(const Skeleton& s, Pose& p, Side side, const vec3& palmAt, float w, bool isPalm) {
    if (w <= 0.0f) return;
    int sh = sideJoint(side, LeftShoulder), el = sh + 2, wr = sh + 4;
    Pose q = p;
    for (int it = 0; it < 2; ++it) {
        JointPositions j;
        std::array<quat, kNumJoints> g;
        poseFK(s, q, j, g);
        vec3 cur = isPalm ? contactPoint(s, j, g, side == Side::Left ? Contact::LPalm : Contact::RPalm) : j[wr];
        vec3 pole = j[el] - j[sh];
        vec3 axis = j[wr] - j[sh];
        if (glm::length(axis) > 1e-5f) {
            axis = glm::normalize(axis);
            pole -= glm::dot(pole, axis) * axis;
        }
        vec3 bias = g[Spine3] * vec3(0.3f * sideSign(side), -0.5f, -0.6f);
        pole = (glm::length(pole) > 1e-5f ? glm::normalize(pole) : vec3(0.0f)) + 0.3f * glm::normalize(bias);
        armIK(s, q, side, j[wr] + (palmAt - cur), pole);
        if (isPalm) {
            // Palm flat on the floor; fingers along the forearm's ground direction, biased
            // away from the chest's back (forward when crawling, behind when leaning back).
            JointPositions j2;
            std::array<quat, kNumJoints> g2;
            poseFK(s, q, j2, g2);
            vec3 fa = j2[wr] - j2[el];
            vec3 fingers = vec3(fa.x, 0.0f, fa.z) + 0.5f * (g2[Spine3] * vec3(0, 1, 0)) - 0.5f * (g2[Spine3] * vec3(0, 0, 1));
            fingers.y = 0.0f;
            if (glm::length(fingers) > 1e-4f) {
                fingers = glm::normalize(fingers);
                float phi = side == Side::Left ? std::atan2(-fingers.z, fingers.x) : std::atan2(fingers.z, -fingers.x);
                quat flat = glm::angleAxis(phi, vec3(0, 1, 0));
                q.rot[wr] = normalizeSafe(glm::inverse(g2[el]) * flat);
                anat::Angles a = anat::decompose(wr, q.rot[wr]);
                const anat::JointLimits& l = anat::limits(wr);
                q.rot[wr] = anat::joint3(wr, std::clamp(a.flex, l.flex.lo, l.flex.hi), std::clamp(a.abd, l.abd.lo, l.abd.hi),
                                         std::clamp(a.rot, l.rot.lo, l.rot.hi));
            }
        }
    }
    blendJoints(p, q, {sh, el, wr}, w);
}

// Aims a thigh at a knee target (knees cannot be pinned by the ankle IK).
void pinKnee(const Skeleton& s, Pose& p, Side side, const vec3& kneeAt, float w) {
    if (w <= 0.0f) return;
    int hip = sideJoint(side, LeftHip), kn = hip + 3;
    JointPositions j;
    std::array<quat, kNumJoints> g, g2;
    rig::legChainFK(s, p, j, g);  // the knee contact reads the leg chain only
    Contact c = side == Side::Left ? Contact::LKnee : Contact::RKnee;
    vec3 cur = contactPoint(s, j, g, c);
    vec3 want = kneeAt - (cur - j[kn]);
    vec3 a = j[kn] - j[hip], b = want - j[hip];
    if (glm::length(a) < 1e-5f || glm::length(b) < 1e-5f) return;
    quat sw = between(a, b);
    Pose q = p;
    q.rot[hip] = normalizeSafe(glm::inverse(g[Pelvis]) * sw * g[hip]);
    // Keep the shank's world direction (it lies on the floor) by counter-rotating the knee.
    rig::legChainFK(s, q, j, g2);
    q.rot[kn] = normalizeSafe(glm::inverse(g2[hip]) * g[kn]);
    blendJoints(p, q, {hip, kn}, w);
}

}  // namespace

vec3 contactPoint(const Skeleton& s, const JointPositions& j, const std::array<quat, kNumJoints>& g, Contact c) {
    switch (c) {
        case Contact::LSole: return solePoints(s, j, g, Side::Left).toe;
        case Contact::RSole: return solePoints(s, j, g, Side::Right).toe;
        case Contact::LKnee: return j[LeftKnee] + g[LeftKnee] * vec3(0.0f, -0.045f, 0.05f);
        case Contact::RKnee: return j[RightKnee] + g[RightKnee] * vec3(0.0f, -0.045f, 0.05f);
        case Contact::LPalm: return j[LeftWrist] + g[LeftWrist] * vec3(0.05f, -0.03f, 0.0f);
        case Contact::RPalm: return j[RightWrist] + g[RightWrist] * vec3(-0.05f, -0.03f, 0.0f);
        case Contact::Seat: return j[Pelvis] + g[Pelvis] * vec3(0.0f, -0.16f, -0.03f);
        case Contact::Sacrum: return j[Pelvis] + g[Pelvis] * vec3(0.0f, -0.02f, -0.11f);
        case Contact::Back: return j[Spine3] + g[Spine3] * vec3(0.0f, 0.0f, -0.11f);
        case Contact::Count: break;
    }
    return j[Pelvis];
}

ContactSet contactsNear(const Skeleton& s, const Pose& p, float tol) {
    JointPositions j;
    std::array<quat, kNumJoints> g;
    poseFK(s, p, j, g);
    ContactSet out = 0;
    for (int c = 0; c < kContacts; ++c)
        if (contactPoint(s, j, g, static_cast<Contact>(c)).y < tol) out |= 1u << c;
    return out;
}

namespace {
// Approximate limb radii about each joint (skin below the joint centre).
constexpr float kJointRadius[kNumJoints] = {0.09f, 0.07f, 0.07f, 0.09f, 0.05f, 0.05f, 0.09f, 0.04f,
                                            0.04f, 0.09f, 0.025f, 0.025f, 0.05f, 0.05f, 0.05f, 0.09f,
                                            0.045f, 0.045f, 0.035f, 0.035f, 0.025f, 0.025f, 0.012f, 0.012f};
}  // namespace

float lowestBodyPoint(const Skeleton& s, const Pose& p) {
    JointPositions j;
    std::array<quat, kNumJoints> g;
    poseFK(s, p, j, g);
    float low = 1e9f;
    for (int k = 0; k < kNumJoints; ++k) low = std::min(low, j[k].y - kJointRadius[k]);
    for (int c = 0; c < kContacts; ++c) low = std::min(low, contactPoint(s, j, g, static_cast<Contact>(c)).y);
    for (Side sd : {Side::Left, Side::Right}) {
        SolePoints sp = solePoints(s, j, g, sd);
        low = std::min({low, sp.heel.y, sp.toe.y});
    }
    return low;
}

void liftFreeLimbs(const Skeleton& s, Pose& p, ContactSet held, float floorY) {
    for (int limb = 0; limb < 4; ++limb) {
        const bool leg = limb < 2;
        const Side side = limb % 2 == 0 ? Side::Left : Side::Right;
        const ContactSet mine = leg ? (sole(side) | knee(side)) : palm(side);
        if (held & mine) continue;  // a support: its pin decides where it is
        const int root = sideJoint(side, leg ? LeftHip : LeftShoulder);
        const int step = leg ? 3 : 2;
        for (int it = 0; it < 3; ++it) {
            JointPositions j;
            std::array<quat, kNumJoints> g;
            poseFK(s, p, j, g);
            // Lowest skin point of this limb.
            vec3 P(0.0f, 1e9f, 0.0f);
            auto consider = [&](const vec3& q) {
                if (q.y < P.y) P = q;
            };
            for (int k = 1; k <= 3; ++k) consider(j[root + k * step] - vec3(0.0f, kJointRadius[root + k * step], 0.0f));
            if (leg) {
                SolePoints sp = solePoints(s, j, g, side);
                consider(sp.heel);
                consider(sp.toe);
                consider(contactPoint(s, j, g, side == Side::Left ? Contact::LKnee : Contact::RKnee));
            } else {
                consider(contactPoint(s, j, g, side == Side::Left ? Contact::LPalm : Contact::RPalm));
            }
            float d = floorY - P.y;
            if (d <= 1e-4f) break;
            // Swing the limb about its root joint until that point rises by d.
            vec3 v = P - j[root];
            float r = glm::length(v);
            if (r < 1e-3f) break;
            vec3 axis = glm::cross(v, vec3(0, 1, 0));
            if (glm::length(axis) < 1e-5f) axis = g[Pelvis] * vec3(-1, 0, 0);  // straight down: swing it forward
            axis = glm::normalize(axis);
            float phi = std::acos(std::clamp(v.y / r, -1.0f, 1.0f));
            float phi2 = std::acos(std::clamp((v.y + d + 0.002f) / r, -1.0f, 1.0f));
            float th = std::min(phi - phi2, deg2rad(25.0f));  // bounded: a swing, never a new pose
            if (th <= 0.0f) break;
            quat R = glm::angleAxis(th, axis);
            int parent = kJointParents[root];
            quat pg = parent >= 0 ? g[parent] : quat(1, 0, 0, 0);
            p.rot[root] = normalizeSafe(glm::inverse(pg) * R * g[root]);
        }
    }
}

float ease(Ease e, float u) {
    u = clamp01(u);
    switch (e) {
        case Ease::MinJerk: return minJerk(u);
        case Ease::Smooth: return smooth(u);
        case Ease::Linear: return u;
        case Ease::In: return u * u * (1.5f - 0.5f * u);  // starts at rest, arrives moving
        case Ease::Out: return 1.0f - (1.0f - u) * (1.0f - u) * (1.5f - 0.5f * (1.0f - u));
    }
    return u;
}

std::vector<Pose> evaluate(const Skeleton& s, const KeyTrack& track, int frames, float fps, int* clamped) {
    if (clamped) *clamped = 0;
    std::vector<Pose> out;
    if (frames <= 0 || track.keys.empty() || !(fps > 0.0f)) return out;
    const auto& k = track.keys;
    const int n = static_cast<int>(k.size());
    std::array<vec3, kContacts> target{};
    std::vector<vec3> rootK(n);
    std::vector<Pose> keyPose(n);  // key poses with the overlay applied at their times

    auto withOverlay = [&](Pose p, float t) {
        if (track.overlay) track.overlay(p, t);
        return p;
    };
    keyPose[0] = withOverlay(k[0].pose, k[0].t);
    rootK[0] = k[0].pose.root;
    {
        Fk f = fkAt(s, keyPose[0], rootK[0]);
        for (int c = 0; c < kContacts; ++c)
            if (k[0].anchors & (1u << c)) {
                target[c] = contactPoint(s, f.j, f.g, static_cast<Contact>(c));
                target[c].y = 0.0f;
            }
    }
    // Per-segment data: the targets in force and the root at each key.
    std::vector<std::array<vec3, kContacts>> targetsAt(n, target);
    for (int i = 1; i < n; ++i) {
        keyPose[i] = withOverlay(k[i].pose, k[i].t);
        ContactSet shared = k[i - 1].anchors & k[i].anchors;
        Fk f = fkAt(s, keyPose[i], vec3(0.0f));
        vec3 r = rootK[i - 1] + k[i].shift;
        if (shared) {
            vec3 sum(0.0f);
            int m = 0;
            for (int c = 0; c < kContacts; ++c)
                if (shared & (1u << c)) {
                    sum += target[c] - contactPoint(s, f.j, f.g, static_cast<Contact>(c));
                    ++m;
                }
            r.x = sum.x / m;
            r.z = sum.z / m;
        }
        if (k[i].anchors) {
            float sy = 0.0f;
            int m = 0;
            for (int c = 0; c < kContacts; ++c)
                if (k[i].anchors & (1u << c)) {
                    sy += -contactPoint(s, f.j, f.g, static_cast<Contact>(c)).y;
                    ++m;
                }
            r.y = sy / m;
        }
        rootK[i] = r;
        Fk fr = fkAt(s, keyPose[i], r);
        for (int c = 0; c < kContacts; ++c)
            if ((k[i].anchors & (1u << c)) && !(shared & (1u << c))) {
                target[c] = contactPoint(s, fr.j, fr.g, static_cast<Contact>(c));
                target[c].y = 0.0f;
            }
        targetsAt[i] = target;
    }

    // Interpolated rotations, then a short Gaussian smoothing so that via keys do not stop the
    // body (minimum-jerk per segment would come to rest at every key).
    std::vector<Pose> raw(frames);
    {
        int sg = 1;
        for (int f = 0; f < frames; ++f) {
            float t = f / fps;
            if (n == 1 || t <= k[0].t) raw[f] = k[0].pose;
            else if (t >= k[n - 1].t) raw[f] = k[n - 1].pose;
            else {
                while (sg < n - 1 && t > k[sg].t) ++sg;
                float u = (t - k[sg - 1].t) / std::max(k[sg].t - k[sg - 1].t, 1e-4f);
                raw[f] = slerpRot(k[sg - 1].pose, k[sg].pose, ease(k[sg].ease, u));
            }
        }
    }
    std::vector<Pose> smoothed = raw;
    const float sigma = std::max(0.0f, track.smoothing) * fps;
    if (sigma > 0.3f) {
        std::vector<float> wts;
        for (int f = 1; f < frames; ++f) {
            float sf = sigma * std::min(1.0f, f / (3.0f * sigma));  // frame 0 stays the start pose
            if (sf < 0.3f) continue;
            int r = static_cast<int>(std::ceil(2.5f * sf));
            // The kernel's weights, the same for every joint.
            wts.resize(2 * r + 1);
            for (int d = -r; d <= r; ++d) wts[d + r] = std::exp(-0.5f * d * d / (sf * sf));
            for (int j = 0; j < kNumJoints; ++j) {
                quat acc(0, 0, 0, 0);
                for (int d = -r; d <= r; ++d) {
                    int g = std::clamp(f + d, 0, frames - 1);
                    float wt = wts[d + r];
                    quat q = alignSign(raw[g].rot[j], raw[f].rot[j]);
                    acc = quat(acc.w + wt * q.w, acc.x + wt * q.x, acc.y + wt * q.y, acc.z + wt * q.z);
                }
                smoothed[f].rot[j] = normalizeSafe(acc);
            }
        }
    }

    out.reserve(frames);
    int seg = 1;
    int keyRootsSeg = -1;
    std::array<std::optional<vec3>, 2> keyRoots;
    for (int f = 0; f < frames; ++f) {
        float t = f / fps;
        Pose p;
        ContactSet pinOld = 0, pinNew = 0, pinBoth = 0;
        float w = 1.0f;
        const std::array<vec3, kContacts>* tg = &targetsAt[n - 1];
        if (n == 1 || t <= k[0].t) {
            p = keyPose[0];
            p.root = rootK[0];
            pinBoth = k[0].anchors;
            tg = &targetsAt[0];
            w = 1.0f;
        } else if (t >= k[n - 1].t) {
            p = withOverlay(smoothed[f], t);
            ContactSet a = k[n - 1].anchors;
            auto sr = solveRoot(s, p, a, targetsAt[n - 1]);
            auto s1 = solveRoot(s, keyPose[n - 1], a, targetsAt[n - 1]);
            p.root = sr && s1 ? rootK[n - 1] + (*sr - *s1) : rootK[n - 1];
            pinBoth = a;
        } else {
            while (seg < n - 1 && t > k[seg].t) ++seg;
            const Key& a = k[seg - 1];
            const Key& b = k[seg];
            float span = std::max(b.t - a.t, 1e-4f);
            float u = (t - a.t) / span;
            w = ease(b.ease, u);
            p = withOverlay(smoothed[f], t);
            ContactSet shared = a.anchors & b.anchors;
            ContactSet held = shared ? shared : a.anchors;
            tg = &targetsAt[seg];
            const auto& tgOld = targetsAt[seg - 1];
            // Shared targets are equal in both arrays; releasing ones live in the old array.
            std::optional<vec3> sr, s0, s1;
            if (!b.flight && held) {
                sr = solveRoot(s, p, held, tgOld);
                // The key poses' roots depend on the segment only.
                if (keyRootsSeg != seg) {
                    keyRoots = {solveRoot(s, keyPose[seg - 1], held, tgOld), solveRoot(s, keyPose[seg], held, tgOld)};
                    keyRootsSeg = seg;
                }
                s0 = keyRoots[0];
                s1 = keyRoots[1];
            }
            if (sr) {
                p.root = *sr + (1.0f - w) * (rootK[seg - 1] - *s0) + w * (rootK[seg] - *s1);
            } else {
                float lin = b.flight ? u : w;
                p.root = glm::mix(rootK[seg - 1], rootK[seg], lin);
            }
            p.root.y += b.arc * 4.0f * u * (1.0f - u);
            pinBoth = shared;
            pinOld = a.anchors & ~shared;
            pinNew = b.anchors & ~shared;
            if (b.flight) pinOld = pinNew = pinBoth = 0;
            // Hand reach targets.
            for (int sd = 0; sd < 2; ++sd) {
                Side side = sd == 0 ? Side::Left : Side::Right;
                std::optional<vec3> tw;
                float rw = 0.0f;
                vec3 edir = glm::mix(a.elbowDir[sd], b.elbowDir[sd], w);
                if (a.reach[sd] && b.reach[sd]) tw = glm::mix(*a.reach[sd], *b.reach[sd], w), rw = 1.0f;
                else if (b.reach[sd]) tw = b.reach[sd], rw = w;
                else if (a.reach[sd]) tw = a.reach[sd], rw = 1.0f - w;
                if (tw && rw > 0.0f) {
                    Pose q = p;
                    int sh = sideJoint(side, LeftShoulder);
                    armIK(s, q, side, *tw, edir);
                    blendJoints(p, q, {sh, sh + 2}, rw);
                }
            }
        }
        if (t >= k[n - 1].t) {
            for (int sd = 0; sd < 2; ++sd)
                if (k[n - 1].reach[sd]) {
                    Side side = sd == 0 ? Side::Left : Side::Right;
                    armIK(s, p, side, *k[n - 1].reach[sd], k[n - 1].elbowDir[sd]);
                }
        }
        auto weightOf = [&](Contact c) {
            unsigned bit = cbit(c);
            if (pinBoth & bit) return 1.0f;
            // Releasing supports let go early and new ones take hold late in the segment, so
            // the IK never drags a limb through a long reach (which can flip the knee plane).
            if (pinOld & bit) return 1.0f - smooth(w / 0.35f);
            if (pinNew & bit) return smooth((w - 0.65f) / 0.35f);
            return 0.0f;
        };
        const auto& tgOld = (t > k[0].t && t < k[n - 1].t) ? targetsAt[seg - 1] : *tg;
        auto tgtOf = [&](Contact c) { return (pinOld & cbit(c)) ? tgOld[static_cast<int>(c)] : (*tg)[static_cast<int>(c)]; };
        for (Side sd : {Side::Left, Side::Right}) {
            Contact kc = sd == Side::Left ? Contact::LKnee : Contact::RKnee;
            pinKnee(s, p, sd, tgtOf(kc), weightOf(kc));
        }
        for (Side sd : {Side::Left, Side::Right}) {
            Contact fc = sd == Side::Left ? Contact::LSole : Contact::RSole;
            pinFoot(s, p, sd, tgtOf(fc), weightOf(fc));
            Contact hc = sd == Side::Left ? Contact::LPalm : Contact::RPalm;
            pinHand(s, p, sd, tgtOf(hc), weightOf(hc), true);
        }
        if (track.post) track.post(p, t);
        if (clampPoseToLimits(p) > 2.0f && clamped) ++*clamped;
        float low = lowestBodyPoint(s, p);
        if (low < -0.004f) {
            // A free limb through the floor while a support is held: raise that limb; lifting
            // the whole root would pull the supports off the floor. The root still rises for
            // what remains (the trunk, or no support held).
            ContactSet held = 0;
            for (int c = 0; c < kContacts; ++c)
                if (weightOf(static_cast<Contact>(c)) > 0.5f) held |= 1u << c;
            if (held) {
                // Limbs taking hold or letting go in this segment are not free: their pins decide.
                liftFreeLimbs(s, p, held | pinBoth | pinOld | pinNew, -0.004f);
                clampPoseToLimits(p);
                low = lowestBodyPoint(s, p);
            }
            if (low < -0.004f) p.root.y += -low - 0.004f;
        }
        out.push_back(p);
    }
    return out;
}

float clampPoseToLimits(Pose& p) {
    float worst = 0.0f;
    for (int j = 1; j < kNumJoints; ++j) {
        anat::Angles a = anat::decompose(j, p.rot[j]);
        const anat::JointLimits& l = anat::limits(j);
        anat::Angles c{std::clamp(a.flex, l.flex.lo, l.flex.hi), std::clamp(a.abd, l.abd.lo, l.abd.hi),
                       std::clamp(a.rot, l.rot.lo, l.rot.hi)};
        if (c.flex != a.flex || c.abd != a.abd || c.rot != a.rot) {
            worst = std::max({worst, std::fabs(c.flex - a.flex), std::fabs(c.abd - a.abd), std::fabs(c.rot - a.rot)});
            p.rot[j] = anat::joint3(j, c.flex, c.abd, c.rot);
        }
    }
    return worst;
}

namespace pb {

quat pelvis(float pitch, float roll, float yaw) {
    return normalizeSafe(glm::angleAxis(deg2rad(yaw), vec3(0, 1, 0)) * glm::angleAxis(deg2rad(-roll), vec3(0, 0, 1)) *
                         glm::angleAxis(deg2rad(pitch), vec3(1, 0, 0)));
}

void spine(Pose& p, float flex, float bend, float twist) {
    static const int js[3] = {Spine1, Spine2, Spine3};
    static const float wt[3] = {0.4f, 0.3f, 0.3f};
    for (int i = 0; i < 3; ++i) {
        int j = js[i];
        p.rot[j] = normalizeSafe(anat::rot(j, anat::Dof::Flexion, flex * wt[i]) *
                                 anat::rot(j, anat::Dof::LateralBend, bend * wt[i]) *
                                 anat::rot(j, anat::Dof::Rotation, twist * wt[i]));
    }
}

void neck(Pose& p, float flex, float twist, float bend) {
    p.rot[Neck] = normalizeSafe(anat::rot(Neck, anat::Dof::Flexion, 0.6f * flex) *
                                anat::rot(Neck, anat::Dof::LateralBend, 0.6f * bend) *
                                anat::rot(Neck, anat::Dof::Rotation, 0.5f * twist));
    p.rot[Head] = normalizeSafe(anat::rot(Head, anat::Dof::Flexion, 0.4f * flex) *
                                anat::rot(Head, anat::Dof::LateralBend, 0.4f * bend) *
                                anat::rot(Head, anat::Dof::Rotation, 0.5f * twist));
}

void leg(Pose& p, Side s, float hipFlex, float kneeDeg, float ankle, float hipAbd, float hipRot) {
    int hip = sideJoint(s, LeftHip);
    p.rot[hip] = anat::joint3(hip, hipFlex, hipAbd, hipRot);
    p.rot[hip + 3] = anat::rot(hip + 3, anat::Dof::Flexion, kneeDeg);
    p.rot[hip + 6] = anat::rot(hip + 6, anat::Dof::Flexion, ankle);
}

void arm(Pose& p, Side s, const vec3& dir, float elbow, float twist, float wrist) {
    int col = sideJoint(s, LeftCollar), sh = col + 3, el = sh + 2, wr = el + 2;
    vec3 rest(sideSign(s), 0.0f, 0.0f);
    vec3 d = glm::length(dir) > 1e-6f ? glm::normalize(dir) : rest;
    p.rot[col] = quat(1, 0, 0, 0);
    p.rot[sh] = normalizeSafe(glm::angleAxis(deg2rad(twist), d) * between(rest, d));
    p.rot[el] = anat::rot(el, anat::Dof::Flexion, elbow);
    p.rot[wr] = anat::rot(wr, anat::Dof::Flexion, wrist);
}

void footFlat(Pose& p, Side s, float pitch, float heading) { setFootOrientation(p, s, deg2rad(heading), pitch); }

}  // namespace pb
}  // namespace mar::synth::keys
