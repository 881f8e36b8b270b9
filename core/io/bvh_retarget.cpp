#include "core/io/bvh_retarget.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "core/body/mannequin.h"
#include "core/motion/kinematics.h"
#include "core/util/file_io.h"

namespace mar {
namespace {

// ---- names --------------------------------------------------------------------------------------

enum Side : int { kNone = 0, kLeft = 1, kRight = -1 };

// Keyword classes of one joint name.
enum : unsigned {
    kLeg = 1u << 0,      // any leg word
    kKnee = 1u << 1,     // the joint at the knee (its rotation orients the shin)
    kFoot = 1u << 2,     // ankle / foot
    kArm = 1u << 3,      // any arm or hand word
    kForearm = 1u << 4,  // the joint at the elbow
    kHand = 1u << 5,     // wrist / hand
    kHead = 1u << 6,
    kNeck = 1u << 7,
};

std::string lowerAscii(std::string_view s) {
    std::string o(s);
    for (char& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return o;
}
bool has(const std::string& s, const char* w) { return s.find(w) != std::string::npos; }

const std::set<std::string>& bodyWords() {
    static const std::set<std::string> w = {
        "hand", "arm", "forearm", "upperarm", "lowerarm", "shoulder", "shldr", "collar", "clavicle", "humerus", "radius",
        "wrist", "elbow", "hip", "hipjoint", "thigh", "femur", "leg", "upleg", "upperleg", "lowerleg", "knee", "shin",
        "tibia", "calf", "foot", "ankle", "toe", "toes", "toebase", "fingers", "finger", "thumb", "index", "middle",
        "ring", "pinky", "buttock", "eye", "heel", "ball", "fingerbase"};
    return w;
}

struct NameInfo {
    std::vector<std::string> tokens;  // lower-case words without side markers and digits
    std::string key;                  // tokens joined
    int side = kNone;
    unsigned cls = 0;
};

// "mixamorig:LeftUpLeg" -> {left, [up, leg]}; "lhand" -> {left, [hand]}; "UpperArm_R" -> {right, [upper, arm]}.
NameInfo analyseName(std::string_view raw) {
    NameInfo n;
    std::string_view s = raw;
    if (size_t c = s.find_last_of(":|"); c != std::string_view::npos) s.remove_prefix(c + 1);
    std::vector<std::string> parts;
    std::string cur;
    auto flush = [&] {
        if (!cur.empty()) parts.push_back(cur);
        cur.clear();
    };
    for (size_t i = 0; i < s.size(); ++i) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        if (!std::isalnum(c)) {
            flush();
            continue;
        }
        if (!cur.empty()) {
            unsigned char p = static_cast<unsigned char>(cur.back());
            bool up = std::isupper(c), prevLow = std::islower(p), prevUp = std::isupper(p);
            bool nextLow = i + 1 < s.size() && std::islower(static_cast<unsigned char>(s[i + 1]));
            if ((up && prevLow) || (up && prevUp && nextLow) || (std::isdigit(c) != 0) != (std::isdigit(p) != 0)) flush();
        }
        cur += static_cast<char>(c);
    }
    flush();
    for (std::string p : parts) {
        p = lowerAscii(p);
        if (std::isdigit(static_cast<unsigned char>(p[0]))) continue;
        if (p == "mixamorig") continue;
        if (p == "l" || p == "left") {
            n.side = kLeft;
            continue;
        }
        if (p == "r" || p == "right") {
            n.side = kRight;
            continue;
        }
        // Glued markers: "lhand", "rfemur", "leftarm".
        for (auto [pre, sd] : {std::pair<const char*, int>{"left", kLeft}, {"right", kRight}, {"l", kLeft}, {"r", kRight}}) {
            size_t len = std::char_traits<char>::length(pre);
            if (p.size() > len && p.compare(0, len, pre) == 0 && bodyWords().count(p.substr(len))) {
                n.side = sd;
                p = p.substr(len);
                break;
            }
        }
        n.tokens.push_back(p);
        n.key += p;
    }
    const std::string& k = n.key;
    bool tipWord = false;
    for (const std::string& t : n.tokens) tipWord = tipWord || t == "top" || t == "end" || t == "nub" || t == "site";
    for (const char* w : {"leg", "thigh", "knee", "shin", "calf", "foot", "ankle", "toe", "femur", "tibia", "buttock", "hip", "heel"})
        if (has(k, w)) n.cls |= kLeg;
    if (k == "leg" || k == "lowleg" || k == "loleg" || has(k, "knee") || has(k, "shin") || has(k, "calf") || has(k, "tibia") ||
        has(k, "lowerleg"))
        n.cls |= kKnee;
    if (has(k, "foot") || has(k, "ankle")) n.cls |= kFoot;
    for (const char* w : {"arm", "hand", "wrist", "elbow", "shoulder", "shldr", "collar", "clavicle", "humerus", "radius", "finger",
                          "thumb", "palm"})
        if (has(k, w)) n.cls |= kArm;
    if (has(k, "forearm") || has(k, "lowerarm") || has(k, "elbow") || has(k, "radius") || k == "loarm" || k == "lowarm")
        n.cls |= kForearm;
    if (has(k, "hand") || has(k, "wrist") || has(k, "palm")) n.cls |= kHand;
    if (has(k, "head") && !tipWord) n.cls |= kHead;
    if (has(k, "neck")) n.cls |= kNeck;
    // Rigify / the Blender metarig number the trunk: spine.004-.005 are the neck, spine.006 the head.
    for (const char* pre : {"", "DEF-", "ORG-"}) {
        std::string base = std::string(pre) + "spine.00";
        if (raw.size() == base.size() + 1 && raw.substr(0, base.size()) == base) {
            if (raw.back() == '6') n.cls |= kHead;
            if (raw.back() == '4' || raw.back() == '5') n.cls |= kNeck;
        }
    }
    return n;
}

// ---- skeleton topology --------------------------------------------------------------------------

struct Topo {
    const BvhSkeletonData* sk = nullptr;
    std::vector<std::vector<int>> kids;
    std::vector<float> reach;         // longest path length below a joint (file units), End Sites included
    std::vector<NameInfo> names;
    std::vector<unsigned> subCls;     // OR of the classes over the subtree (joint included)
    std::vector<int> subSide;         // sum of side votes over the subtree
    float eps = 1e-6f;                // offsets shorter than this are zero-length

    explicit Topo(const BvhSkeletonData& s) : sk(&s) {
        size_t n = s.joints.size();
        kids.assign(n, {});
        reach.assign(n, 0.0f);
        subCls.assign(n, 0);
        subSide.assign(n, 0);
        for (size_t i = 0; i < n; ++i) {
            names.push_back(analyseName(s.joints[i].name));
            if (s.joints[i].parent >= 0) kids[static_cast<size_t>(s.joints[i].parent)].push_back(static_cast<int>(i));
        }
        for (size_t ii = n; ii-- > 0;) {
            const BvhJoint& j = s.joints[ii];
            for (const vec3& e : j.endSites) reach[ii] = std::max(reach[ii], glm::length(e));
            for (int k : kids[ii]) reach[ii] = std::max(reach[ii], glm::length(s.joints[k].offset) + reach[k]);
            subCls[ii] |= names[ii].cls;
            subSide[ii] += names[ii].side;
            if (j.parent >= 0) {
                subCls[j.parent] |= subCls[ii];
                subSide[j.parent] += subSide[ii];
            }
        }
        float size = 0.0f;
        for (size_t i = 0; i < n; ++i)
            if (s.joints[i].parent < 0) size = std::max(size, reach[i]);
        eps = std::max(1e-6f, 1e-4f * size);
    }
    float len(int j) const { return glm::length(sk->joints[static_cast<size_t>(j)].offset); }
    bool isAncestor(int a, int j) const {
        for (int k = j; k >= 0; k = sk->joints[k].parent)
            if (k == a) return true;
        return false;
    }
    // From j down the longest branch to a leaf.
    std::vector<int> mainChain(int j) const {
        std::vector<int> c{j};
        while (!kids[j].empty()) {
            int best = kids[j][0];
            for (int k : kids[j])
                if (len(k) + reach[k] > len(best) + reach[best]) best = k;
            c.push_back(best);
            j = best;
        }
        return c;
    }
    // Path from a (exclusive) down to its descendant d (inclusive).
    std::vector<int> pathDown(int a, int d) const {
        std::vector<int> p;
        for (int k = d; k >= 0 && k != a; k = sk->joints[k].parent) p.push_back(k);
        std::reverse(p.begin(), p.end());
        return p;
    }
};

// Consecutive chain joints joined by zero-length offsets form a group; the group's last (deepest)
// joint is the one whose rotation orients the next bone.
struct Group {
    int first = 0, last = 0;  // indices into the chain
};
std::vector<Group> groupsOf(const Topo& t, const std::vector<int>& chain) {
    std::vector<Group> g;
    for (size_t i = 0; i < chain.size(); ++i) {
        if (i > 0 && t.len(chain[i]) < t.eps) {
            g.back().last = static_cast<int>(i);
            continue;
        }
        g.push_back({static_cast<int>(i), static_cast<int>(i)});
    }
    return g;
}

// Index of the group holding the first chain joint with class `cls`, or -1.
int anchorGroup(const Topo& t, const std::vector<int>& chain, const std::vector<Group>& groups, unsigned cls) {
    for (size_t gi = 0; gi < groups.size(); ++gi)
        for (int i = groups[gi].first; i <= groups[gi].last; ++i)
            if (t.names[chain[i]].cls & cls) return static_cast<int>(gi);
    return -1;
}

// The group starting the longest pair of consecutive bones (thigh + shin, upper arm + forearm).
int longestPairGroup(const Topo& t, const std::vector<int>& chain, const std::vector<Group>& g) {
    int best = -1;
    float bestLen = 0.0f;
    for (size_t i = 0; i + 2 < g.size(); ++i) {
        float l = t.len(chain[g[i + 1].first]) + t.len(chain[g[i + 2].first]);
        if (l > bestLen) {
            bestLen = l;
            best = static_cast<int>(i);
        }
    }
    return best;
}

struct Mapping {
    std::array<int, kNumJoints> src;  // source joint whose global rotation drives SMPL joint j, -1 = none
    std::string kind;
    std::vector<std::string> warnings;
    Mapping() { src.fill(-1); }
};

const char* sideWord(int s) { return s == kLeft ? "left" : "right"; }

// Maps one limb chain. Joint slots: {root-side extra (collar), upper (hip/shoulder), middle
// (knee/elbow), end (ankle/wrist), tip (toe/hand)}.
Status mapLimb(const Topo& t, int branch, bool leg, int side, Mapping& m) {
    std::vector<int> chain = t.mainChain(branch);
    std::vector<Group> g = groupsOf(t, chain);
    int mid = anchorGroup(t, chain, g, leg ? kKnee : kForearm);
    if (mid < 1) {
        int end = anchorGroup(t, chain, g, leg ? kFoot : kHand);
        mid = end >= 2 ? end - 1 : -1;
    }
    if (mid < 1 || mid + 1 >= static_cast<int>(g.size())) {
        int p = longestPairGroup(t, chain, g);
        mid = p >= 0 ? p + 1 : -1;
    }
    std::string what = std::string(sideWord(side)) + (leg ? " leg" : " arm");
    if (mid < 1 || mid + 1 >= static_cast<int>(g.size()))
        return Status::error("BVH skeleton is not humanoid: cannot find the " + std::string(leg ? "knee" : "elbow") + " of the " +
                             what + " below '" + t.sk->joints[branch].name + "'");
    auto at = [&](int gi) { return chain[g[gi].last]; };
    const bool L = side == kLeft;
    int upper = leg ? (L ? LeftHip : RightHip) : (L ? LeftShoulder : RightShoulder);
    int middle = leg ? (L ? LeftKnee : RightKnee) : (L ? LeftElbow : RightElbow);
    int end = leg ? (L ? LeftAnkle : RightAnkle) : (L ? LeftWrist : RightWrist);
    int tip = leg ? (L ? LeftFoot : RightFoot) : (L ? LeftHand : RightHand);
    m.src[upper] = at(mid - 1);
    m.src[middle] = at(mid);
    m.src[end] = at(mid + 1);
    if (mid + 2 < static_cast<int>(g.size())) m.src[tip] = at(mid + 2);
    if (!leg && mid >= 2) m.src[L ? LeftCollar : RightCollar] = at(mid - 2);
    return Status::ok();
}

// Among `cands`, the left and the right one (by name votes, else by rest X: left = +X).
bool assignSides(const Topo& t, const std::vector<int>& cands, int& left, int& right, bool& guessed) {
    left = right = -1;
    guessed = false;
    std::vector<int> ls, rs;
    for (int c : cands) {
        if (t.subSide[c] > 0) ls.push_back(c);
        if (t.subSide[c] < 0) rs.push_back(c);
    }
    auto longest = [&](const std::vector<int>& v) {
        int b = v[0];
        for (int c : v)
            if (t.reach[c] + t.len(c) > t.reach[b] + t.len(b)) b = c;
        return b;
    };
    if (!ls.empty() && !rs.empty()) {
        left = longest(ls);
        right = longest(rs);
        return true;
    }
    if (cands.size() < 2) return false;
    // No side names: the two longest branches, sorted by the X of their first joint off the axis.
    std::vector<int> v = cands;
    std::sort(v.begin(), v.end(), [&](int a, int b) { return t.reach[a] + t.len(a) > t.reach[b] + t.len(b); });
    auto lateral = [&](int c) {
        std::vector<vec3> rp = t.sk->restPositions();
        for (int k : t.mainChain(c))
            if (std::fabs(rp[k].x - rp[t.sk->joints[c].parent].x) > t.eps) return rp[k].x - rp[t.sk->joints[c].parent].x;
        return 0.0f;
    };
    float a = lateral(v[0]), b = lateral(v[1]);
    if (a == b) return false;
    left = a > b ? v[0] : v[1];
    right = a > b ? v[1] : v[0];
    guessed = true;
    return true;
}

std::string skeletonKind(const BvhSkeletonData& sk) {
    bool smpl = true;
    for (int j = 0; j < kNumJoints && smpl; ++j) smpl = sk.find(jointName(j)) >= 0;
    if (smpl) return "smpl";
    for (const BvhJoint& j : sk.joints)
        if (lowerAscii(j.name).rfind("mixamorig", 0) == 0) return "mixamo";
    if (sk.find("CC_Base_Hip") >= 0) return "cc";  // Reallusion Character Creator / iClone
    if (sk.find("pelvis") >= 0 && sk.find("thigh_l") >= 0 && sk.find("upperarm_l") >= 0) return "unreal";  // UE Mannequin
    for (const BvhJoint& j : sk.joints)  // Rigify deform bones, or the Blender metarig itself
        if (j.name.rfind("DEF-", 0) == 0 || j.name == "spine.001") return "rigify";
    if (sk.find("joint_Root") >= 0 || (sk.find("Toes_L") >= 0 && sk.find("UpperArm_L") >= 0)) return "bandai";
    // CMU conversions: fairmotion/cgspeed (LHipJoint, LowerBack) and the Daz-friendly naming (lButtock, abdomen).
    for (const char* n : {"LHipJoint", "RHipJoint", "LowerBack", "lowerneck", "lButtock", "rButtock"})
        if (sk.find(n) >= 0) return "cmu";
    return "generic";
}

Result<Mapping> mapSkeleton(const BvhSkeletonData& sk) {
    Topo t(sk);
    Mapping m;
    m.kind = skeletonKind(sk);
    unsigned all = 0;
    for (const NameInfo& n : t.names) all |= n.cls;
    std::string missing;
    if (!(all & kLeg)) missing += ", legs (no thigh/upleg, knee/shin/leg or foot/ankle joints)";
    if (!(all & kArm)) missing += ", arms (no shoulder/upperarm, forearm/elbow or hand/wrist joints)";
    if (!(all & kHead)) missing += ", head (no joint named head)";
    if (!missing.empty())
        return Result<Mapping>::error("BVH skeleton is not humanoid: missing " + missing.substr(2) + " among its " +
                                      std::to_string(sk.joints.size()) + " joints");

    auto isLegBranch = [&](int c) { return (t.subCls[c] & kLeg) && !(t.subCls[c] & (kArm | kHead)); };
    auto isUpperBranch = [&](int c) { return (t.subCls[c] & kArm) && (t.subCls[c] & kHead); };
    int pelvis = -1, spineChild = -1;
    std::vector<int> legBranches;
    for (size_t i = 0; i < sk.joints.size() && pelvis < 0; ++i) {
        std::vector<int> legs;
        int up = -1;
        for (int c : t.kids[i]) {
            if (isLegBranch(c)) legs.push_back(c);
            else if (isUpperBranch(c)) up = c;
        }
        if (legs.size() >= 2 && up >= 0) {
            pelvis = static_cast<int>(i);
            spineChild = up;
            legBranches = legs;
        }
    }
    // Character Creator / iClone rigs split the hips: CC_Base_Hip -> CC_Base_Pelvis -> thighs and
    // CC_Base_Hip -> CC_Base_Waist -> spine. A child without leg words of its own that carries two
    // leg branches is such a leg hub; the joint above it is the pelvis and the hub is folded.
    for (size_t i = 0; i < sk.joints.size() && pelvis < 0; ++i) {
        std::vector<int> legs;
        int up = -1;
        for (int c : t.kids[i]) {
            if (isUpperBranch(c)) up = c;
            if (!isLegBranch(c) || (t.names[c].cls & kLeg)) continue;
            std::vector<int> hub;
            for (int g : t.kids[c])
                if (isLegBranch(g)) hub.push_back(g);
            if (hub.size() >= 2 && legs.empty()) legs = hub;
        }
        if (legs.size() >= 2 && up >= 0) {
            pelvis = static_cast<int>(i);
            spineChild = up;
            legBranches = legs;
        }
    }
    if (pelvis < 0) {
        int maxLegs = 0;
        for (size_t i = 0; i < sk.joints.size(); ++i) {
            int n = 0;
            for (int c : t.kids[i]) n += isLegBranch(c) ? 1 : 0;
            maxLegs = std::max(maxLegs, n);
        }
        if (maxLegs < 2)
            return Result<Mapping>::error("BVH skeleton is not humanoid: missing legs (no joint has two leg branches; found " +
                                          std::to_string(maxLegs) + ")");
        return Result<Mapping>::error(
            "BVH skeleton is not humanoid: missing hips (no joint where two legs and a spine with arms and a head branch)");
    }
    m.src[Pelvis] = pelvis;

    int lLeg, rLeg;
    bool guessed = false;
    if (!assignSides(t, legBranches, lLeg, rLeg, guessed))
        return Result<Mapping>::error("BVH skeleton: cannot tell the left leg from the right one below '" + sk.joints[pelvis].name + "'");
    if (guessed) m.warnings.push_back("legs carry no left/right names; sides guessed from the rest pose (left = +X)");
    if (Status s = mapLimb(t, lLeg, true, kLeft, m); !s) return s;
    if (Status s = mapLimb(t, rLeg, true, kRight, m); !s) return s;

    // Chest: the common ancestor of the arm joints; the head must hang below it on another branch.
    int chest = -1;
    std::vector<int> armJoints;
    int head = -1;
    for (size_t i = 0; i < sk.joints.size(); ++i) {
        if (!t.isAncestor(spineChild, static_cast<int>(i))) continue;
        if (t.names[i].cls & kArm) armJoints.push_back(static_cast<int>(i));
        if (head < 0 && (t.names[i].cls & kHead)) head = static_cast<int>(i);
    }
    if (armJoints.empty()) return Result<Mapping>::error("BVH skeleton is not humanoid: missing arms above the hips");
    if (head < 0) return Result<Mapping>::error("BVH skeleton is not humanoid: missing head above the hips");
    chest = armJoints[0];
    for (int a : armJoints)
        while (!t.isAncestor(chest, a)) chest = sk.joints[chest].parent;
    if (!t.isAncestor(chest, head) || chest == head)
        return Result<Mapping>::error("BVH skeleton is not humanoid: missing head (no head joint above the chest '" +
                                      sk.joints[chest].name + "')");
    m.src[Spine3] = chest;
    std::vector<int> neckPath = t.pathDown(chest, head);  // chest's neck child ... head
    std::vector<int> armBranches;
    for (int c : t.kids[chest])
        if ((t.subCls[c] & kArm) && c != neckPath[0]) armBranches.push_back(c);
    int lArm, rArm;
    if (armBranches.size() < 2 || !assignSides(t, armBranches, lArm, rArm, guessed))
        return Result<Mapping>::error("BVH skeleton is not humanoid: missing arms (the chest '" + sk.joints[chest].name + "' has " +
                                      std::to_string(armBranches.size()) + " arm branch(es), two are needed)");
    if (guessed) m.warnings.push_back("arms carry no left/right names; sides guessed from the rest pose (left = +X)");
    if (Status s = mapLimb(t, lArm, false, kLeft, m); !s) return s;
    if (Status s = mapLimb(t, rArm, false, kRight, m); !s) return s;

    // Spine between the hips and the chest: the first two joints drive spine1 and spine2.
    std::vector<int> spine = t.pathDown(pelvis, chest);
    spine.pop_back();
    if (!spine.empty()) m.src[Spine1] = spine[0];
    if (spine.size() >= 2) m.src[Spine2] = spine[1];
    // Neck: the joint orienting the bone that ends at the head; the head: the deepest joint of its group.
    std::vector<Group> ng = groupsOf(t, neckPath);
    int hg = -1;
    for (size_t gi = 0; gi < ng.size(); ++gi)
        for (int i = ng[gi].first; i <= ng[gi].last; ++i)
            if (neckPath[i] == head) hg = static_cast<int>(gi);
    // The head group continues along the main chain only through zero-length joints.
    std::vector<int> headChain = t.mainChain(head);
    int headSrc = head;
    for (size_t i = 1; i < headChain.size() && t.len(headChain[i]) < t.eps; ++i) headSrc = headChain[i];
    m.src[Head] = headSrc;
    if (hg >= 1) m.src[Neck] = neckPath[ng[hg - 1].last];

    return m;
}

// ---- math ---------------------------------------------------------------------------------------

quat arc(const vec3& a, const vec3& b) {
    glm::dvec3 u = glm::normalize(glm::dvec3(a)), v = glm::normalize(glm::dvec3(b));
    double d = glm::dot(u, v);
    if (d > 1.0 - 1e-12) return quat(1, 0, 0, 0);
    if (d < -1.0 + 1e-12) {
        glm::dvec3 axis = glm::cross(u, std::fabs(u.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0));
        return quat(glm::angleAxis(glm::pi<double>(), glm::normalize(axis)));
    }
    glm::dvec3 c = glm::cross(u, v);
    glm::dquat q(1.0 + d, c.x, c.y, c.z);
    return quat(glm::normalize(q));
}

// Rotation mapping +X onto `a` and +Y onto `b` made orthogonal to it.
quat frameOf(const vec3& a, const vec3& b) {
    vec3 x = glm::normalize(a);
    vec3 y = b - glm::dot(b, x) * x;
    if (glm::length(y) < 1e-6f * std::max(1.0f, glm::length(b))) y = glm::cross(x, std::fabs(x.z) < 0.9f ? vec3(0, 0, 1) : vec3(1, 0, 0));
    y = glm::normalize(y);
    vec3 z = glm::cross(x, y);
    return glm::normalize(glm::quat_cast(mat3(x, y, z)));
}

bool usable(const vec3& v) { return glm::length(v) > 1e-7f && isFinite(v); }

// Source FK for one frame (frame < 0: the rest pose), positions in metres. Position channels act
// only on `usePos` joints (the root-to-pelvis path).
void sourceFK(const BvhClip& clip, int frame, float invScale, const std::vector<bool>& usePos, std::vector<quat>& Q,
              std::vector<vec3>& P) {
    const auto& js = clip.skel.joints;
    Q.resize(js.size());
    P.resize(js.size());
    for (size_t i = 0; i < js.size(); ++i) {
        int k = static_cast<int>(i);
        quat r = frame < 0 ? quat(1, 0, 0, 0) : bvhJointRotation(clip, frame, k);
        vec3 tr = (frame >= 0 && usePos[i]) ? bvhJointTranslation(clip, frame, k) : js[i].offset;
        tr *= invScale;
        if (js[i].parent < 0) {
            Q[i] = r;
            P[i] = tr;
        } else {
            size_t p = static_cast<size_t>(js[i].parent);
            Q[i] = glm::normalize(Q[p] * r);
            P[i] = P[p] + Q[p] * tr;
        }
    }
}

// Direction of the one bone below source joint s (its single child or single End Site), in the
// pose given by Q; zero when there is none or several.
vec3 tipDirection(const BvhClip& clip, const std::vector<std::vector<int>>& kids, const std::vector<quat>& Q, int s) {
    const BvhJoint& j = clip.skel.joints[static_cast<size_t>(s)];
    if (kids[s].size() == 1) return Q[s] * clip.skel.joints[kids[s][0]].offset;
    if (kids[s].empty() && j.endSites.size() == 1) return Q[s] * j.endSites[0];
    return vec3(0.0f);
}

std::string axisName(const vec3& v) {
    int a = 0;
    for (int i = 1; i < 3; ++i)
        if (std::fabs(v[i]) > std::fabs(v[a])) a = i;
    std::string s = v[a] < 0 ? "-" : "+";
    return s + static_cast<char>('X' + a);
}

constexpr float kStatureDefault = 1.755f;  // defaultSkeleton(): head joint 1.555 m + 0.2 m to the crown

}  // namespace

Status RetargetOptions::validate() const {
    if (!(unitScale >= 0.0f) || !std::isfinite(unitScale) || unitScale > 1e5f)
        return Status::error("retarget unit scale must be 0 (detect) or in (0, 100000] file units per metre");
    if (!(targetFps >= 0.0f) || targetFps > 1000.0f) return Status::error("retarget target fps must be in (0, 1000] (or 0 to keep the file's)");
    if (referenceFrame < -1) return Status::error("retarget reference frame must be -1 (automatic) or a frame index");
    return Status::ok();
}

Result<HumanoidMapping> mapHumanoidSkeleton(const BvhSkeletonData& sk) {
    try {
        if (sk.joints.empty()) return Result<HumanoidMapping>::error("skeleton has no joints");
        Result<Mapping> m = mapSkeleton(sk);
        if (!m) return m.status();
        return HumanoidMapping{m->src, m->kind, m->warnings};
    } catch (const std::exception& e) {
        return Result<HumanoidMapping>::error(std::string("skeleton mapping failed: ") + e.what());
    }
}

Result<Motion> retargetBvh(const BvhClip& clip, const RetargetOptions& opt, RetargetReport* report) {
    try {
        if (Status s = opt.validate(); !s) return s;
        const BvhSkeletonData& sk = clip.skel;
        if (sk.joints.empty()) return Result<Motion>::error("BVH has no joints");
        Result<Mapping> mapped = mapSkeleton(sk);
        if (!mapped) return mapped.status();
        Mapping map = std::move(*mapped);
        if (clip.numFrames() == 0) return Result<Motion>::error("BVH has no frames (skeleton only); nothing to retarget");
        if (opt.referenceFrame >= clip.numFrames())
            return Result<Motion>::error("retarget reference frame " + std::to_string(opt.referenceFrame) + " is past the last frame (" +
                                         std::to_string(clip.numFrames() - 1) + ")");
        RetargetReport rep;
        rep.skeletonKind = map.kind;
        rep.warnings = map.warnings;
        const auto& src = map.src;
        for (int j = 0; j < kNumJoints; ++j)
            if (src[j] >= 0) rep.mapping[j] = sk.joints[src[j]].name;

        std::vector<std::vector<int>> kids(sk.joints.size());
        for (size_t i = 0; i < sk.joints.size(); ++i)
            if (sk.joints[i].parent >= 0) kids[sk.joints[i].parent].push_back(static_cast<int>(i));

        // Position channels: only on the way from the file's root to the pelvis.
        std::vector<bool> usePos(sk.joints.size(), false);
        for (int k = src[Pelvis]; k >= 0; k = sk.joints[k].parent) usePos[k] = true;
        int ignoredPos = 0;
        for (size_t i = 0; i < sk.joints.size(); ++i) {
            bool pos = false;
            for (BvhChannel c : sk.joints[i].channels) pos = pos || !isRotation(c);
            if (pos && !usePos[i]) ++ignoredPos;
        }
        if (ignoredPos > 0)
            rep.warnings.push_back(std::to_string(ignoredPos) +
                                   " joints below the pelvis carry position channels; only their rotations are used (fixed bone lengths)");
        {
            std::vector<std::string> folded;
            std::vector<bool> isMapped(sk.joints.size(), false);
            for (int s : src)
                if (s >= 0) isMapped[s] = true;
            for (size_t i = 0; i < sk.joints.size(); ++i)
                if (!isMapped[i] && !usePos[i]) folded.push_back(sk.joints[i].name);
            if (!folded.empty()) {
                std::string w = std::to_string(folded.size()) + " source joints have no SMPL counterpart and are folded into the next mapped joint:";
                for (size_t i = 0; i < folded.size() && i < 6; ++i) w += " " + folded[i];
                if (folded.size() > 6) w += " ...";
                rep.warnings.push_back(w);
            }
        }

        // ---- units: stature from bone lengths ---------------------------------------------------------
        const Skeleton& def = defaultSkeleton();
        const auto defRest = def.restPositions();
        auto pathLen = [&](int a, int d) {  // along the source chain from a down to d, file units
            float l = 0.0f;
            for (int k = d; k >= 0 && k != a; k = sk.joints[k].parent) l += glm::length(sk.joints[k].offset);
            return l;
        };
        auto smplPathLen = [&](int a, int d) {
            float l = 0.0f;
            for (int k = d; k >= 0 && k != a; k = jointParent(k)) l += glm::length(def.offsets[k]);
            return l;
        };
        float legSrc = 0.5f * (pathLen(src[LeftHip], src[LeftAnkle]) + pathLen(src[RightHip], src[RightAnkle]));
        float legSmpl = 0.5f * (smplPathLen(LeftHip, LeftAnkle) + smplPathLen(RightHip, RightAnkle));
        float trunkSrc = pathLen(src[Pelvis], src[Head]);
        float trunkSmpl = smplPathLen(Pelvis, Head);
        if (!(legSrc > 0.0f) || !(trunkSrc > 0.0f)) return Result<Motion>::error("BVH skeleton has zero-length legs or spine");
        float statureUnits = (legSrc + trunkSrc) / (legSmpl + trunkSmpl) * kStatureDefault;
        float unit = opt.unitScale;
        if (unit == 0.0f) {
            struct U { float perMetre; const char* name; };
            const U units[] = {{1.0f, "metres"}, {100.0f, "centimetres"}, {1000.0f, "millimetres"}, {39.3701f, "inches"},
                               {17.7165f, "CMU units (1/0.45 inch)"}};
            float best = FLT_MAX;
            for (const U& u : units) {
                float d = std::fabs(std::log(statureUnits / u.perMetre / 1.7f));
                if (d < best) {
                    best = d;
                    unit = u.perMetre;
                }
            }
            float h = statureUnits / unit;
            if (h < 1.0f || h > 2.5f) {
                unit = statureUnits / 1.7f;
                rep.warnings.push_back("unknown length units (stature " + std::to_string(statureUnits) +
                                       " file units); scaled to a 1.7 m figure");
            }
        }
        const float inv = 1.0f / unit;
        rep.unitScale = unit;
        rep.statureM = statureUnits * inv;
        const float scale = opt.scaleSkeleton ? legSrc * inv / legSmpl : 1.0f;
        rep.skeletonScale = scale;

        // ---- source FK for every frame -----------------------------------------------------------------
        const int N = clip.numFrames();
        std::vector<std::vector<quat>> Qf(static_cast<size_t>(N));
        std::vector<std::vector<vec3>> Pf(static_cast<size_t>(N));
        for (int f = 0; f < N; ++f) sourceFK(clip, f, inv, usePos, Qf[f], Pf[f]);

        // ---- up axis: mean head-over-ankles vector -------------------------------------------------------
        vec3 upSum(0.0f);
        for (int f = 0; f < N; ++f) upSum += Pf[f][src[Head]] - 0.5f * (Pf[f][src[LeftAnkle]] + Pf[f][src[RightAnkle]]);
        int upA = 1;
        for (int a = 0; a < 3; ++a)
            if (std::fabs(upSum[a]) > std::fabs(upSum[upA])) upA = a;
        vec3 upSrc(0.0f);
        upSrc[upA] = upSum[upA] < 0.0f ? -1.0f : 1.0f;
        if (!(glm::length(upSum) > 0.0f) || std::fabs(upSum[upA]) < 0.6f * glm::length(upSum)) {
            upSrc = vec3(0, 1, 0);
            rep.warnings.push_back("up axis unclear (the figure is not upright on average); assuming Y up");
        }
        rep.upAxis = axisName(upSrc);
        if (rep.upAxis[0] == '+') rep.upAxis.erase(0, 1);
        const quat Wup = arc(upSrc, vec3(0, 1, 0));  // +Z -> +Y is Rx(-90 deg): a proper rotation, never a swap

        // ---- reference pose: the rest pose when it stands, else a frame --------------------------------
        auto stands = [&](const std::vector<vec3>& P) {
            auto down = [&](int a, int b) {
                vec3 d = P[src[b]] - P[src[a]];
                return usable(d) && glm::dot(glm::normalize(d), upSrc) < -0.7f;
            };
            vec3 sp = P[src[Spine3]] - P[src[Pelvis]];
            return down(LeftHip, LeftKnee) && down(LeftKnee, LeftAnkle) && down(RightHip, RightKnee) && down(RightKnee, RightAnkle) &&
                   usable(sp) && glm::dot(glm::normalize(sp), upSrc) > 0.7f;
        };
        std::vector<quat> Qref;
        std::vector<vec3> Pref;
        if (opt.referenceFrame >= 0) {
            Qref = Qf[opt.referenceFrame];
            Pref = Pf[opt.referenceFrame];
            rep.referencePose = "frame " + std::to_string(opt.referenceFrame);
        } else {
            sourceFK(clip, -1, inv, usePos, Qref, Pref);
            rep.referencePose = "rest";
            if (!stands(Pref)) {
                Qref = Qf[0];
                Pref = Pf[0];
                rep.referencePose = "frame 0";
                rep.warnings.push_back(
                    "the rest pose (zero rotations) is not a standing figure; bone frames calibrated on frame 0, assuming natural "
                    "limb twist there");
            }
        }

        // ---- per-bone corrections C_j -------------------------------------------------------------------
        // G_ref(j): the SMPL joint's global rotation that makes its rest bone point like the source
        // bone in the reference pose (source world frame); C_j = Q_ref(src)^-1 G_ref(j).
        auto S = [&](int j) { return Pref[src[j]]; };
        std::array<quat, kNumJoints> Gref, C;
        Gref.fill(quat(1, 0, 0, 0));
        C.fill(quat(1, 0, 0, 0));
        // The SMPL joint each mapped joint's bone is aimed at (next mapped joint along the chain) or -1 = its tip.
        auto targetOf = [&](int j) -> int {
            switch (j) {
                case LeftHip: return LeftKnee;
                case RightHip: return RightKnee;
                case LeftKnee: return LeftAnkle;
                case RightKnee: return RightAnkle;
                case LeftAnkle: return src[LeftFoot] >= 0 ? LeftFoot : -1;
                case RightAnkle: return src[RightFoot] >= 0 ? RightFoot : -1;
                case LeftCollar: return LeftShoulder;
                case RightCollar: return RightShoulder;
                case LeftShoulder: return LeftElbow;
                case RightShoulder: return RightElbow;
                case LeftElbow: return LeftWrist;
                case RightElbow: return RightWrist;
                case LeftWrist: return src[LeftHand] >= 0 ? LeftHand : -1;
                case RightWrist: return src[RightHand] >= 0 ? RightHand : -1;
                default: return -1;
            }
        };
        auto smplTipDir = [&](int j) -> vec3 {  // SMPL direction of a bone that ends in no joint
            switch (j) {
                case LeftFoot: case RightFoot: return vec3(0, 0, 1);
                case LeftAnkle: return defRest[LeftFoot] - defRest[LeftAnkle];
                case RightAnkle: return defRest[RightFoot] - defRest[RightAnkle];
                case LeftWrist: case LeftHand: return defRest[LeftHand] - defRest[LeftWrist];
                case RightWrist: case RightHand: return defRest[RightHand] - defRest[RightWrist];
                default: return vec3(0.0f);
            }
        };
        // Trunk: the pelvis and the chest take full two-axis frames. Between and above them the
        // source's own bone directions are NOT matched: rigs place their spine and neck joints on
        // differently bent curves (Character Creator's waist bone points ~40 deg forward of its
        // spine, CMU's upper neck ~10 deg back against our neck's 28 deg forward), and matching
        // them passed that rest shape through as rotations (spine1 +30..50 against spine2 -55,
        // head flexion +45). Instead the source trunk in the reference pose is OUR trunk: spine1
        // and spine2 take even shares of the pelvis-to-chest rotation, the neck and the head the
        // chest's, so a source standing in its rest pose gives (near) zero spine/neck/head
        // rotations and the motion is what the source adds to that pose. Folded source joints
        // (CC's NeckTwist01, CMU's lowerneck) reach SMPL through Q(s) of the next mapped joint,
        // so their reference rotation is cancelled by C_j as well.
        {
            quat fs = frameOf(S(LeftHip) - S(RightHip), S(Spine3) - S(Pelvis));
            quat fd = frameOf(defRest[LeftHip] - defRest[RightHip], defRest[Spine3] - defRest[Pelvis]);
            Gref[Pelvis] = glm::normalize(fs * glm::inverse(fd));
            fs = frameOf(S(LeftShoulder) - S(RightShoulder), S(Head) - S(Spine3));
            fd = frameOf(defRest[LeftShoulder] - defRest[RightShoulder], defRest[Head] - defRest[Spine3]);
            Gref[Spine3] = glm::normalize(fs * glm::inverse(fd));
            Gref[Spine1] = glm::normalize(slerpShortest(Gref[Pelvis], Gref[Spine3], 1.0f / 3.0f));
            Gref[Spine2] = glm::normalize(slerpShortest(Gref[Pelvis], Gref[Spine3], 2.0f / 3.0f));
            Gref[Neck] = Gref[Head] = Gref[Spine3];
        }
        for (int j = 0; j < kNumJoints; ++j) {
            int par = jointParent(j);
            if (j == Pelvis || j == Spine1 || j == Spine2 || j == Spine3 || j == Neck || j == Head) {
                // set above
            } else if (src[j] < 0) {
                Gref[j] = Gref[par];
            } else {
                int t = targetOf(j);
                vec3 ds, dd;
                if (t >= 0) {
                    ds = S(t) - S(j);
                    dd = defRest[t] - defRest[j];
                } else {
                    ds = tipDirection(clip, kids, Qref, src[j]);
                    dd = smplTipDir(j);
                }
                Gref[j] = (usable(ds) && usable(dd)) ? glm::normalize(arc(Gref[par] * dd, ds) * Gref[par]) : Gref[par];
            }
            if (src[j] >= 0) C[j] = glm::normalize(glm::inverse(Qref[src[j]]) * Gref[j]);
        }

        // ---- facing at frame 0 ----------------------------------------------------------------------------
        quat W = Wup;
        {
            const auto& P = Pf[0];
            vec3 lat = Wup * ((P[src[LeftHip]] - P[src[RightHip]]) + (P[src[LeftShoulder]] - P[src[RightShoulder]]));
            lat.y = 0.0f;
            vec3 fwd = glm::cross(lat, vec3(0, 1, 0));  // left x up = forward
            float yaw = 0.0f;
            if (glm::length(fwd) > 1e-6f) {
                fwd = glm::normalize(fwd);
                yaw = std::atan2(fwd.x, fwd.z);
                rep.forwardAxis = axisName(glm::inverse(Wup) * fwd);
            } else {
                rep.forwardAxis = "+Z";
                rep.warnings.push_back("facing at frame 0 unclear (hips and shoulders coincide); kept as is");
            }
            if (opt.faceForward) {
                W = glm::normalize(yawRotation(-yaw) * Wup);
                rep.facingYawDeg = rad2deg(-yaw);
            }
        }

        // ---- per-frame SMPL pose --------------------------------------------------------------------------
        Motion m;
        m.fps = clip.fps();
        for (int j = 0; j < kNumJoints; ++j) m.skeleton.offsets[j] = def.offsets[j] * scale;
        const vec3 midHipOffset = 0.5f * (m.skeleton.offsets[LeftHip] + m.skeleton.offsets[RightHip]);
        const int chainJ[] = {Pelvis, Spine1, Spine2, Spine3, Neck, Head};
        m.frames.resize(static_cast<size_t>(N));
        for (int f = 0; f < N; ++f) {
            std::array<quat, kNumJoints> G;
            for (int j = 0; j < kNumJoints; ++j)
                G[j] = src[j] >= 0 ? glm::normalize(W * Qf[f][src[j]] * C[j]) : G[jointParent(j)];
            // Missing spine/neck joints share the bend of the next mapped one evenly.
            int a = Pelvis;
            std::vector<int> run;
            for (int j : chainJ) {
                if (j == Pelvis) continue;
                if (src[j] < 0) {
                    run.push_back(j);
                    continue;
                }
                if (!run.empty()) {
                    quat r = glm::inverse(G[a]) * G[j];
                    quat step = slerpShortest(quat(1, 0, 0, 0), r, 1.0f / static_cast<float>(run.size() + 1));
                    quat g = G[a];
                    for (int u : run) G[u] = g = glm::normalize(g * step);
                    run.clear();
                }
                a = j;
            }
            Pose& p = m.frames[f];
            for (int j = 0; j < kNumJoints; ++j)
                p.rot[j] = j == 0 ? G[0] : glm::normalize(glm::inverse(G[jointParent(j)]) * G[j]);
            vec3 mid = W * (0.5f * (Pf[f][src[LeftHip]] + Pf[f][src[RightHip]]));
            p.root = mid - G[0] * midHipOffset;
        }

        // ---- placement: start above the origin, soles on the floor -------------------------------------
        if (opt.centerRoot) {
            vec3 o = m.frames[0].root;
            for (Pose& p : m.frames) {
                p.root.x -= o.x;
                p.root.z -= o.z;
            }
        }
        if (opt.groundFeet) {
            // The floor is the lowest sole of the frame at the 5th percentile, not the minimum of the
            // first second: converters prepend reference poses (cgspeed, iClone T-poses) at other
            // heights, and brief toe dips through the floor should not lift the whole clip.
            auto percentile5 = [&](std::vector<float> lows) {
                auto at = lows.begin() + (N - 1) / 20;
                std::nth_element(lows.begin(), at, lows.end());
                return *at;
            };
            // Ankle estimate: SMPL ankle/foot joints above their rest heights. It assumes the source's
            // ankle sits as high above its sole as SMPL's, which rigs do not (CMU-style skeletons float,
            // a kneel on a plantar-flexed foot sinks), so it is only the fallback.
            const auto r = m.skeleton.restPositions();
            const int soles[] = {LeftAnkle, RightAnkle, LeftFoot, RightFoot};
            std::vector<float> ankleLows(static_cast<size_t>(N), FLT_MAX);
            for (int f = 0; f < N; ++f) {
                JointPositions jp = jointPositions(m.skeleton, m.frames[f]);
                for (int j : soles) ankleLows[f] = std::min(ankleLows[f], jp[j].y - r[j].y);
            }
            const float ankleLo = percentile5(ankleLows);
            // The soles themselves: the body's foot vertices within 2 cm of the floor at rest (heels,
            // balls, toe tips), skinned every frame. A plantar-flexed foot in a kneel puts its toe
            // tips far below the ball joint, and a rig whose ankle sits higher or lower than SMPL's
            // shifts the joint estimate; the mesh sees both.
            const BodyMesh body = opt.groundFromSoles ? buildMannequin(m.skeleton) : BodyMesh{};
            std::vector<size_t> soleVerts;
            for (size_t v = 0; v < body.numVertices(); ++v) {
                int best = 0;
                for (int k = 1; k < 4; ++k)
                    if (body.weights[v][k] > body.weights[v][best]) best = k;
                const int dom = body.joints[v][best];
                const bool foot = dom == LeftAnkle || dom == RightAnkle || dom == LeftFoot || dom == RightFoot;
                if (foot && body.positions[v].y < 0.02f * scale) soleVerts.push_back(v);
            }
            float lo = ankleLo;
            if (!opt.groundFromSoles) soleVerts.clear();
            if (!soleVerts.empty()) {
                std::vector<float> soleLows(static_cast<size_t>(N), FLT_MAX);
                for (int f = 0; f < N; ++f) {
                    const JointMatrices M = skinningMatrices(m.skeleton, m.frames[f]);
                    for (size_t v : soleVerts) {
                        vec4 p(0.0f);
                        for (int k = 0; k < 4; ++k) p += body.weights[v][k] * (M[body.joints[v][k]] * vec4(body.positions[v], 1.0f));
                        soleLows[f] = std::min(soleLows[f], p.y);
                    }
                }
                lo = percentile5(soleLows);
                rep.groundedFrom = "foot soles";
                rep.groundCorrectionM = lo - ankleLo;
            } else {
                rep.groundedFrom = "ankle joints";
            }
            rep.groundShiftM = -lo;
            for (Pose& p : m.frames) p.root.y -= lo;
        }
        sanitize(m);
        if (report) *report = rep;
        if (opt.targetFps > 0.0f && std::fabs(m.fps - opt.targetFps) > 1e-4f * opt.targetFps) return resample(m, opt.targetFps);
        if (Status s = m.validate(); !s) return s;
        return m;
    } catch (const std::exception& e) {
        return Result<Motion>::error(std::string("BVH retargeting failed: ") + e.what());
    }
}

std::string groundingSummary(const RetargetReport& r) {
    if (r.groundedFrom.empty()) return "feet not grounded";
    char buf[200];
    const float cm = r.groundCorrectionM * 100.0f;
    if (r.groundedFrom == "foot soles" && std::fabs(cm) >= 0.5f)
        std::snprintf(buf, sizeof buf, "feet grounded from the soles and toe tips (root moved %+.1f cm); the ankle joints would have left them %.1f cm %s the floor",
                      r.groundShiftM * 100.0f, std::fabs(cm), cm > 0 ? "above" : "under");
    else
        std::snprintf(buf, sizeof buf, "feet grounded from the %s (root moved %+.1f cm)", r.groundedFrom.c_str(), r.groundShiftM * 100.0f);
    return buf;
}

Result<Motion> importBvhFile(const std::filesystem::path& path, RetargetReport* report, const RetargetOptions& opt) {
    try {
        auto text = readFileText(path, (4ull << 30));
        if (!text) return text.status();
        Result<BvhClip> clip = parseBvh(*text);
        if (!clip) return Result<Motion>::error(path.filename().string() + ": " + clip.message());
        if (skeletonKind(clip->skel) == "smpl") {
            BvhImportOptions io;
            io.unitScale = opt.unitScale;
            io.targetFps = opt.targetFps;
            Result<Motion> direct = bvhToMotion(*clip, io);
            if (direct) {
                if (report) {
                    *report = RetargetReport{};
                    report->skeletonKind = "smpl";
                    for (int j = 0; j < kNumJoints; ++j) report->mapping[j] = jointName(j);
                    report->upAxis = "Y";
                    report->forwardAxis = "+Z";
                    report->referencePose = "rest";
                }
                return direct;
            }
        }
        Result<Motion> m = retargetBvh(*clip, opt, report);
        if (!m) return Result<Motion>::error(path.filename().string() + ": " + m.message());
        return m;
    } catch (const std::exception& e) {
        return Result<Motion>::error("cannot read " + path.string() + ": " + e.what());
    }
}

}  // namespace mar
