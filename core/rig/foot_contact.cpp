#include "core/rig/foot_contact.h"

#include <algorithm>
#include <cmath>

#include "core/rig/anatomy.h"
#include "core/rig/leg_fk.h"
#include "core/rig/rig.h"

namespace mar::rig {
namespace {

struct FootTrack {
    std::vector<SolePoints> sole;  // per frame
};

std::array<FootTrack, 2> trackFeet(const Motion& m) {
    std::array<FootTrack, 2> t;
    t[0].sole.reserve(m.frames.size());
    t[1].sole.reserve(m.frames.size());
    JointPositions j;
    std::array<quat, kNumJoints> g;
    for (const Pose& p : m.frames) {
        legChainFK(m.skeleton, p, j, g);
        t[0].sole.push_back(solePoints(m.skeleton, j, g, Side::Left));
        t[1].sole.push_back(solePoints(m.skeleton, j, g, Side::Right));
    }
    return t;
}

}  // namespace

std::vector<FootContact> detectContacts(const Motion& m, const ContactOptions& opt) {
    std::vector<FootContact> c(m.frames.size(), FootContact{false, false});
    if (m.frames.empty()) return c;
    auto tracks = trackFeet(m);
    for (int side = 0; side < 2; ++side) {
        const auto& s = tracks[side].sole;
        for (size_t f = 0; f < s.size(); ++f) {
            size_t a = f == 0 ? 0 : f - 1, b = std::min(f + 1, s.size() - 1);
            float dt = (b - a) / m.fps;
            float low = std::min(s[f].heel.y, s[f].toe.y);
            // Speed of the stiller sole point, heel or toe (a heel-off roll keeps the toe still);
            // each compared with itself, never heel with toe.
            auto hs = [](const vec3& p, const vec3& q) { return glm::length(glm::vec2(q.x - p.x, q.z - p.z)); };
            float d = std::min(hs(s[a].heel, s[b].heel), hs(s[a].toe, s[b].toe));
            float speed = dt > 0 ? d / dt : 0.0f;
            c[f][side] = low < opt.maxHeight && speed < opt.maxSpeed;
        }
        // Drop contacts shorter than minFrames.
        for (size_t f = 0; f < c.size();) {
            if (!c[f][side]) { ++f; continue; }
            size_t e = f;
            while (e < c.size() && c[e][side]) ++e;
            if (static_cast<int>(e - f) < opt.minFrames)
                for (size_t k = f; k < e; ++k) c[k][side] = false;
            f = e;
        }
    }
    return c;
}

float lockFeet(Motion& m, int blendFrames, const std::vector<uint8_t>* only, bool keepLevel) {
    if (m.frames.empty()) return 0.0f;
    if (!m.hasContacts()) m.contacts = detectContacts(m);
    const int n = m.numFrames();
    float total = 0.0f;
    int count = 0;
    for (int side = 0; side < 2; ++side) {
        Side sd = side == 0 ? Side::Left : Side::Right;
        int ankle = sd == Side::Left ? LeftAnkle : RightAnkle;
        // Desired ankle offset per frame (zero outside contacts, blended after them).
        std::vector<vec3> offset(n, vec3(0.0f));
        std::vector<float> weight(n, 0.0f);
        for (int f = 0; f < n;) {
            if (!m.contacts[f][side]) { ++f; continue; }
            int e = f;
            while (e < n && m.contacts[e][side]) ++e;
            // Pin heel and toe where the contact starts. Each frame the lower of the two is the
            // contact point: it is held at its pin horizontally and its height brought to the
            // floor (a heel rising in a roll-off then pivots on the pinned toe, never dragging
            // the toe under the floor).
            SolePoints s0 = solePoints(m.skeleton, m.frames[f], sd);
            vec3 heelPin = s0.heel, toePin = s0.toe;
            const float level = keepLevel ? std::min(s0.heel.y, s0.toe.y) : 0.0f;
            vec3 lastOff(0.0f);
            for (int k = f; k < e; ++k) {
                SolePoints s = solePoints(m.skeleton, m.frames[k], sd);
                bool heel = s.heel.y <= s.toe.y + 0.005f;
                vec3 cur = heel ? s.heel : s.toe;
                vec3 pin = heel ? heelPin : toePin;
                vec3 off = pin - cur;
                off.y = level - std::min(s.heel.y, s.toe.y);
                offset[k] = off;
                weight[k] = 1.0f;
                lastOff = off;
            }
            for (int k = e; k < std::min(n, e + blendFrames); ++k) {
                if (m.contacts[k][side]) break;
                float w = 1.0f - static_cast<float>(k - e + 1) / (blendFrames + 1);
                offset[k] = lastOff;
                weight[k] = std::max(weight[k], w);
            }
            f = e;
        }
        for (int f = 0; f < n; ++f) {
            if (weight[f] <= 0.0f) continue;
            if (only && (f >= static_cast<int>(only->size()) || !(*only)[f])) continue;
            vec3 off = offset[f] * weight[f];
            if (glm::length(off) < 5e-4f) continue;
            Pose& p = m.frames[f];
            JointPositions j;
            std::array<quat, kNumJoints> g;
            legChainFK(m.skeleton, p, j, g);
            quat footG = g[ankle];
            // Keep the leg's own twist: the pole that reproduces the knee hinge's current
            // world axis (pole = leg axis x hinge), defined even for a straight leg.
            int hip = ankle - 6;
            vec3 legAxis = j[ankle] - j[hip];
            vec3 hinge = g[hip] * anat::axis(ankle - 3, anat::Dof::Flexion);
            vec3 kneeDir = glm::length(legAxis) > 1e-6f ? glm::cross(glm::normalize(legAxis), hinge) : footG * vec3(0, 0, 1);
            if (glm::length(kneeDir) < 1e-4f) kneeDir = footG * vec3(0, 0, 1);
            legIK(m.skeleton, p, sd, j[ankle] + off, glm::normalize(kneeDir));
            // Keep the foot's world orientation through the IK change.
            legChainFK(m.skeleton, p, j, g);
            p.rot[ankle] = normalizeSafe(glm::inverse(g[ankle - 3]) * footG);
            total += glm::length(off);
            ++count;
        }
    }
    return count ? total / count : 0.0f;
}

void clampToGround(Motion& m) {
    for (Pose& p : m.frames) {
        float low = lowestSole(m.skeleton, p);
        if (low < 0.0f) p.root.y -= low;
    }
}

void clampToGround(Motion& m, const std::vector<float>& floor) {
    for (size_t f = 0; f < m.frames.size(); ++f) {
        Pose& p = m.frames[f];
        float ground = f < floor.size() ? floor[f] : 0.0f;
        float low = lowestSole(m.skeleton, p);
        if (low < ground) p.root.y += ground - low;
    }
}

namespace {
// Deeper than a real capture's sole penetration (up to 5.75 cm in the dev walks): a floor of its own.
constexpr float kOwnFloorDepth = 0.10f;
}  // namespace

std::vector<float> ownGround(const Motion& m) {
    std::vector<float> low(m.frames.size());
    float lowest = 0.0f;
    for (size_t f = 0; f < low.size(); ++f) {
        low[f] = std::min(0.0f, lowestSole(m.skeleton, m.frames[f]));
        lowest = std::min(lowest, low[f]);
    }
    if (lowest > -kOwnFloorDepth) low.clear();
    return low;
}

float startFloor(const Skeleton& s, const Pose& start) {
    const float low = lowestSole(s, start);
    return low < -kOwnFloorDepth ? low : 0.0f;
}

float meanFootSlide(const Motion& m) {
    if (m.numFrames() < 2) return 0.0f;
    std::vector<FootContact> c = m.hasContacts() ? m.contacts : detectContacts(m);
    auto tracks = trackFeet(m);
    double sum = 0;
    int n = 0;
    for (int side = 0; side < 2; ++side)
        for (int f = 1; f < m.numFrames(); ++f)
            if (c[f][side] && c[f - 1][side]) {
                const SolePoints& a = tracks[side].sole[f - 1];
                const SolePoints& b = tracks[side].sole[f];
                // The stiller of heel and toe is the one on the floor (a rolling foot pivots on it).
                float dh = glm::length(glm::vec2(b.heel.x - a.heel.x, b.heel.z - a.heel.z));
                float dt = glm::length(glm::vec2(b.toe.x - a.toe.x, b.toe.z - a.toe.z));
                sum += std::min(dh, dt);
                ++n;
            }
    return n ? static_cast<float>(sum / n) : 0.0f;
}

float maxPenetration(const Motion& m) {
    float worst = 0.0f;
    for (const Pose& p : m.frames) worst = std::max(worst, -lowestSole(m.skeleton, p));
    return worst;
}

}  // namespace mar::rig
