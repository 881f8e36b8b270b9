// BVH retargeting: foreign skeletons are rejected with the missing part named; our own motions
// exported as CMU- and Mixamo-style BVHs with another rest pose (arms 60 degrees down), other
// units, channel orders and up axis come back with the same bone directions; the real captures in
// the shared data folder import as plausible, upright, grounded figures facing +Z.
#include <doctest/doctest.h>

#include "synth_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include "core/body/mannequin.h"
#include "core/io/bvh_retarget.h"
#include "core/motion/demo_motion.h"
#include "core/motion/kinematics.h"
#include "core/rig/anatomy.h"
#include "support.h"

using namespace mar;
using mar::test::facing;
using mar::test::soleHeight;
using mar::test::meshLows;

namespace {

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }



// A hierarchy from (name, parent, offset) triples, every joint with 3 rotation channels (root 6),
// one End Site on leaves, `frames` frames of zero rotations with the root at its OFFSET.
std::string chainBvh(const std::vector<std::tuple<std::string, int, vec3>>& joints, int frames = 2) {
    std::vector<std::vector<int>> kids(joints.size());
    for (size_t i = 1; i < joints.size(); ++i) kids[std::get<1>(joints[i])].push_back(static_cast<int>(i));
    std::string out = "HIERARCHY\n";
    int channels = 0;
    auto emit = [&](auto&& self, int j) -> void {
        const auto& [name, parent, off] = joints[j];
        out += (parent < 0 ? "ROOT " : "JOINT ") + name + "\n{\nOFFSET " + std::to_string(off.x) + " " + std::to_string(off.y) + " " +
               std::to_string(off.z) + "\n";
        out += parent < 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                          : "CHANNELS 3 Zrotation Xrotation Yrotation\n";
        channels += parent < 0 ? 6 : 3;
        for (int k : kids[j]) self(self, k);
        vec3 e = 0.2f * off;  // End Sites continue the bone
        if (kids[j].empty()) out += "End Site\n{\nOFFSET " + std::to_string(e.x) + " " + std::to_string(e.y) + " " + std::to_string(e.z) + "\n}\n";
        out += "}\n";
    };
    emit(emit, 0);
    out += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n";
    for (int f = 0; f < frames; ++f) {
        const vec3& r = std::get<2>(joints[0]);
        for (int c = 0; c < channels; ++c) out += (c < 3 ? std::to_string(r[c]) : std::string("0")) + " ";
        out += "\n";
    }
    return out;
}

std::string retargetError(const std::string& text) {
    Result<BvhClip> clip = parseBvh(text);
    REQUIRE_MESSAGE(clip.isOk(), clip.message());
    Result<Motion> m = retargetBvh(*clip);
    return m ? std::string() : m.message();
}

// A humanoid in centimetres (T-pose, facing +Z); parts can be left out.
std::vector<std::tuple<std::string, int, vec3>> humanoid(bool legs, bool arms, bool head) {
    std::vector<std::tuple<std::string, int, vec3>> j = {{"Hips", -1, {0, 95, 0}}, {"Spine", 0, {0, 12, 0}}, {"Chest", 1, {0, 25, 0}}};
    if (head) {
        j.push_back({"Neck", 2, {0, 20, 0}});
        j.push_back({"Head", 3, {0, 10, 0}});
    }
    if (arms)
        for (int s : {1, -1}) {
            std::string side = s > 0 ? "Left" : "Right";
            int base = static_cast<int>(j.size());
            j.push_back({side + "Shoulder", 2, {s * 5.0f, 15, 0}});
            j.push_back({side + "Arm", base, {s * 12.0f, 0, 0}});
            j.push_back({side + "ForeArm", base + 1, {s * 27.0f, 0, 0}});
            j.push_back({side + "Hand", base + 2, {s * 25.0f, 0, 0}});
        }
    if (legs)
        for (int s : {1, -1}) {
            std::string side = s > 0 ? "Left" : "Right";
            int base = static_cast<int>(j.size());
            j.push_back({side + "UpLeg", 0, {s * 9.0f, -8, 0}});
            j.push_back({side + "Leg", base, {0, -40, 0}});
            j.push_back({side + "Foot", base + 1, {0, -40, 0}});
            j.push_back({side + "ToeBase", base + 2, {0, -6, 12}});
        }
    return j;
}

// ---- a synthetic foreign BVH made from one of our motions -----------------------------------------

struct ForeignStyle {
    std::array<std::string, kNumJoints> names;
    bool cmuExtras = false;       // zero-length LHipJoint/RHipJoint above the hips, a Neck1 halfway up the neck
    float armsDownDeg = 60.0f;    // rest pose: arms this far below the T-pose
    float unitsPerMetre = 1.0f;
    bool zUp = false;
    std::string order = "ZXY";
};

ForeignStyle cmuStyle() {
    ForeignStyle s;
    s.names = {"Hips", "LeftUpLeg", "RightUpLeg", "LowerBack", "LeftLeg", "RightLeg", "Spine", "LeftFoot",
               "RightFoot", "Spine1", "LeftToeBase", "RightToeBase", "Neck", "LeftShoulder", "RightShoulder", "Head",
               "LeftArm", "RightArm", "LeftForeArm", "RightForeArm", "LeftHand", "RightHand", "LFingers", "RFingers"};
    s.cmuExtras = true;
    s.unitsPerMetre = 100.0f;
    s.order = "ZYX";
    return s;
}

ForeignStyle mixamoStyle() {
    ForeignStyle s;
    const char* n[kNumJoints] = {"Hips", "LeftUpLeg", "RightUpLeg", "Spine", "LeftLeg", "RightLeg", "Spine1", "LeftFoot",
                                 "RightFoot", "Spine2", "LeftToeBase", "RightToeBase", "Neck", "LeftShoulder", "RightShoulder",
                                 "Head", "LeftArm", "RightArm", "LeftForeArm", "RightForeArm", "LeftHand", "RightHand",
                                 "LeftHandMiddle1", "RightHandMiddle1"};
    for (int j = 0; j < kNumJoints; ++j) s.names[j] = std::string("mixamorig:") + n[j];
    s.zUp = true;
    s.order = "XYZ";
    return s;
}

bool inLeftArm(int j) { return j == LeftShoulder || j == LeftElbow || j == LeftWrist || j == LeftHand; }
bool inRightArm(int j) { return j == RightShoulder || j == RightElbow || j == RightWrist || j == RightHand; }

void appendVec(std::string& out, const vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.7g %.7g %.7g", static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z));
    out += buf;
}

// Writes `m` as a BVH whose rest pose has the arms `armsDownDeg` below the T-pose: the arm
// offsets are rotated and every arm joint's rotation is compensated, so posed world positions are
// those of `m` (times the units, turned to Z up when asked).
std::string foreignBvh(const Motion& m, const ForeignStyle& st) {
    struct J { std::string name; int parent; int smpl; vec3 offset; std::vector<vec3> ends; };
    const float a = deg2rad(st.armsDownDeg);
    const quat downL = axisAngle(vec3(0, 0, 1), -a), downR = axisAngle(vec3(0, 0, 1), a);
    auto restRot = [&](int j) { return inLeftArm(j) ? downL : inRightArm(j) ? downR : quat(1, 0, 0, 0); };
    const auto& off = m.skeleton.offsets;
    std::vector<J> js;
    std::array<int, kNumJoints> at{};
    std::array<std::vector<int>, kNumJoints> kids;
    for (int j = 1; j < kNumJoints; ++j) kids[jointParent(j)].push_back(j);
    auto add = [&](auto&& self, int j, int parentIdx) -> void {
        int par = jointParent(j);
        vec3 o = j == 0 ? off[0] : off[j];
        // Offsets live in the parent's rest frame: a rotated parent (arm joints) rotates them.
        if (par >= 0) o = restRot(par) * o;
        if (st.cmuExtras && (j == LeftHip || j == RightHip)) {
            js.push_back({j == LeftHip ? "LHipJoint" : "RHipJoint", parentIdx, -1, vec3(0.0f), {}});
            parentIdx = static_cast<int>(js.size()) - 1;
        }
        if (st.cmuExtras && j == Head) {
            js.push_back({"Neck1", parentIdx, -1, 0.5f * o, {}});
            parentIdx = static_cast<int>(js.size()) - 1;
            o *= 0.5f;
        }
        js.push_back({st.names[j], parentIdx, j, o, {}});
        int me = static_cast<int>(js.size()) - 1;
        at[j] = me;
        if (kids[j].empty()) {
            vec3 e = j == Head ? vec3(0, 0.2f, 0) : (j == LeftFoot || j == RightFoot) ? vec3(0, 0, 0.05f) : 0.1f * glm::normalize(off[j]);
            js[me].ends.push_back(restRot(j) * e);
        }
        for (int k : kids[j]) self(self, k, me);
    };
    add(add, 0, -1);

    const quat M = st.zUp ? axisAngle(vec3(1, 0, 0), deg2rad(90.0f)) : quat(1, 0, 0, 0);  // Y up -> Z up
    const float u = st.unitsPerMetre;
    const auto order = *parseRotationOrder(st.order);
    std::string rc;
    for (int ax : order) rc += std::string(" ") + static_cast<char>('X' + ax) + "rotation";

    std::string out = "HIERARCHY\n";
    std::vector<std::vector<int>> jk(js.size());
    for (size_t i = 1; i < js.size(); ++i) jk[js[i].parent].push_back(static_cast<int>(i));
    auto emit = [&](auto&& self, int i) -> void {
        out += (i == 0 ? "ROOT " : "JOINT ") + js[i].name + "\n{\n\tOFFSET ";
        appendVec(out, M * js[i].offset * u);
        out += std::string("\n\tCHANNELS ") + (i == 0 ? "6 Xposition Yposition Zposition" : "3") + rc + "\n";
        for (int k : jk[i]) self(self, k);
        for (const vec3& e : js[i].ends) {
            out += "\tEnd Site\n\t{\n\t\tOFFSET ";
            appendVec(out, M * e * u);
            out += "\n\t}\n";
        }
        out += "}\n";
    };
    emit(emit, 0);
    out += "MOTION\nFrames: " + std::to_string(m.numFrames()) + "\nFrame Time: " + std::to_string(1.0 / m.fps) + "\n";
    for (const Pose& p : m.frames) {
        auto G = globalRotations(p);
        std::vector<quat> Q(js.size());
        for (size_t i = 0; i < js.size(); ++i) {
            int s = js[i].smpl;
            // Source global = ours, less the rest rotation its offsets already carry; extras follow their parent.
            Q[i] = s >= 0 ? M * G[s] * glm::inverse(restRot(s)) * glm::inverse(M) : Q[js[i].parent];
        }
        appendVec(out, M * p.root * u);
        for (size_t i = 0; i < js.size(); ++i) {
            quat local = js[i].parent < 0 ? Q[i] : glm::inverse(Q[js[i].parent]) * Q[i];
            out += ' ';
            appendVec(out, quatToEulerDegrees(local, order));
        }
        out += "\r\n";  // CRLF, as many exporters write
    }
    return out;
}

// Random poses around an upright stance (each joint within ~35 degrees), walking forward slowly.
Motion uprightRandomMotion(int frames, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.0f, 0.35f);
    Motion m;
    for (int f = 0; f < frames; ++f) {
        Pose p;
        p.root = vec3(0.01f * f, 0.93f, 0.02f * f);
        for (int j = 0; j < kNumJoints; ++j) p.rot[j] = fromRotationVector(vec3(n(rng), n(rng), n(rng)));
        p.rot[0] = fromRotationVector(0.3f * vec3(n(rng), n(rng), n(rng)));
        m.frames.push_back(p);
    }
    return m;
}

float angleDeg(const vec3& a, const vec3& b) {
    return rad2deg(std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f)));
}
float angleDeg(const quat& a, const quat& b) { return rad2deg(2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(a, b))))); }

void checkRoundTrip(const Motion& orig, const ForeignStyle& st, const char* kind) {
    std::string text = foreignBvh(orig, st);
    Result<BvhClip> clip = parseBvh(text);
    REQUIRE_MESSAGE(clip.isOk(), clip.message());
    RetargetReport rep;
    Result<Motion> rt = retargetBvh(*clip, {}, &rep);
    REQUIRE_MESSAGE(rt.isOk(), rt.message());
    CHECK(rep.skeletonKind == kind);
    CHECK(rep.unitScale == doctest::Approx(st.unitsPerMetre));
    CHECK(rep.upAxis == (st.zUp ? "Z" : "Y"));
    CHECK(rep.referencePose == "rest");
    CHECK(rep.mapping.size() == static_cast<size_t>(kNumJoints));
    CHECK(rep.mapping[LeftShoulder] == st.names[LeftShoulder]);
    CHECK(rep.skeletonScale == doctest::Approx(1.0f).epsilon(1e-3));
    REQUIRE(rt->numFrames() == orig.numFrames());

    // Compare in our world: the importer turned the clip about +Y to face +Z.
    const quat yaw = yawRotation(deg2rad(rep.facingYawDeg));
    float worstDir = 0.0f, worstRot = 0.0f, worstRoot = 0.0f;
    for (int f = 0; f < orig.numFrames(); ++f) {
        JointPositions pa = jointPositions(orig.skeleton, orig.frames[f]);
        JointPositions pb = jointPositions(rt->skeleton, rt->frames[f]);
        auto ga = globalRotations(orig.frames[f]);
        auto gb = globalRotations(rt->frames[f]);
        for (int j = 1; j < kNumJoints; ++j) {
            int p = jointParent(j);
            worstDir = std::max(worstDir, angleDeg(yaw * (pa[j] - pa[p]), pb[j] - pb[p]));
        }
        for (int j = 0; j < kNumJoints; ++j) worstRot = std::max(worstRot, angleDeg(yaw * ga[j], gb[j]));
        vec3 da = yaw * (orig.frames[f].root - orig.frames[0].root), db = rt->frames[f].root - rt->frames[0].root;
        worstRoot = std::max(worstRoot, glm::length(da - db));
    }
    CHECK(worstDir < 2.0f);
    // Full orientations also agree up to the twist about the arm bones that the shortest-arc rest
    // correction leaves (the arm bones are not quite perpendicular to the 60-degree rest rotation).
    CHECK(worstRot < 6.0f);
    CHECK(worstRoot < 0.01f);
    // Placement: starts above the origin with the lowest sole of the first second on the floor.
    CHECK(std::fabs(rt->frames[0].root.x) < 1e-4f);
    CHECK(std::fabs(rt->frames[0].root.z) < 1e-4f);
}

// ---- measurements on imported clips -------------------------------------------------------------


float pathLength(const std::vector<JointPositions>& P, int j) {
    float l = 0.0f;
    for (size_t f = 1; f < P.size(); ++f) l += glm::length(P[f][j] - P[f - 1][j]);
    return l;
}

}  // namespace

TEST_CASE("BVH retarget: skeletons that are not humanoid are rejected, naming what is missing") {
    CHECK(contains(retargetError(chainBvh({{"a", -1, {0, 0, 0}}, {"b", 0, {0, 10, 0}}, {"c", 1, {0, 10, 0}}})), "missing legs"));
    CHECK(contains(retargetError(chainBvh(humanoid(false, true, true))), "missing legs"));
    CHECK(contains(retargetError(chainBvh(humanoid(true, false, true))), "missing arms"));
    CHECK(contains(retargetError(chainBvh(humanoid(true, true, false))), "missing head"));
    // One leg only.
    auto oneLeg = humanoid(true, true, true);
    oneLeg.resize(oneLeg.size() - 4);
    CHECK(contains(retargetError(chainBvh(oneLeg)), "legs"));
    for (const std::string& e : {retargetError(chainBvh(humanoid(false, true, true))), retargetError(chainBvh(oneLeg))}) {
        CHECK(contains(e, "not humanoid"));
        CHECK(e.find('\n') == std::string::npos);
    }
    // The complete humanoid passes; without frames it is refused.
    CHECK(retargetError(chainBvh(humanoid(true, true, true))).empty());
    CHECK(contains(retargetError(chainBvh(humanoid(true, true, true), 0)), "no frames"));

    // Bad options.
    Result<BvhClip> clip = parseBvh(chainBvh(humanoid(true, true, true)));
    REQUIRE(clip.isOk());
    RetargetOptions o;
    o.unitScale = -1.0f;
    CHECK(contains(retargetBvh(*clip, o).message(), "unit scale"));
    o = {};
    o.targetFps = NAN;
    CHECK(!retargetBvh(*clip, o).isOk());
    o = {};
    o.referenceFrame = 5;
    CHECK(contains(retargetBvh(*clip, o).message(), "reference frame"));

    // Files: missing, garbage, truncated.
    auto dir = test::outputDir() / "bvh_retarget";
    std::filesystem::create_directories(dir);
    CHECK(contains(importBvhFile(dir / "does_not_exist.bvh").message(), "cannot read"));
    {
        std::ofstream(dir / "garbage.bvh", std::ios::binary) << "\x01\x02 not a bvh \xff";
    }
    Result<Motion> g = importBvhFile(dir / "garbage.bvh");
    CHECK(!g.isOk());
    CHECK(contains(g.message(), "garbage.bvh: BVH line 1"));
    std::string full = chainBvh(humanoid(true, true, true), 3);
    {
        std::ofstream(dir / "truncated.bvh", std::ios::binary) << full.substr(0, full.size() - 20);
    }
    CHECK(contains(importBvhFile(dir / "truncated.bvh").message(), "truncated"));
}

TEST_CASE("BVH retarget: names of CMU, Bandai, Mixamo and generic rigs map onto SMPL joints") {
    // Generic lower-case names with .L/.R, _l/_r and l/r prefixes, and an unmapped extra joint.
    std::vector<std::tuple<std::string, int, vec3>> j = {
        {"root", -1, {0, 0, 0}},        {"pelvis", 0, {0, 0.95f, 0}}, {"spine_01", 1, {0, 0.12f, 0}}, {"chest", 2, {0, 0.25f, 0}},
        {"neck", 3, {0, 0.2f, 0}},      {"head", 4, {0, 0.1f, 0}},    {"clavicle.L", 3, {0.05f, 0.15f, 0}},
        {"upperarm.L", 6, {0.12f, 0, 0}}, {"lowerarm.L", 7, {0.27f, 0, 0}}, {"hand.L", 8, {0.25f, 0, 0}},
        {"clavicle.R", 3, {-0.05f, 0.15f, 0}}, {"upperarm.R", 10, {-0.12f, 0, 0}}, {"lowerarm.R", 11, {-0.27f, 0, 0}},
        {"hand.R", 12, {-0.25f, 0, 0}}, {"thigh_l", 1, {0.09f, -0.08f, 0}}, {"calf_l", 14, {0, -0.4f, 0}},
        {"foot_l", 15, {0, -0.4f, 0}},  {"ball_l", 16, {0, -0.06f, 0.12f}}, {"thigh_r", 1, {-0.09f, -0.08f, 0}},
        {"calf_r", 18, {0, -0.4f, 0}},  {"foot_r", 19, {0, -0.4f, 0}}, {"ball_r", 20, {0, -0.06f, 0.12f}},
    };
    Result<BvhClip> clip = parseBvh(chainBvh(j));
    REQUIRE(clip.isOk());
    RetargetReport rep;
    Result<Motion> m = retargetBvh(*clip, {}, &rep);
    REQUIRE_MESSAGE(m.isOk(), m.message());
    CHECK(rep.skeletonKind == "generic");
    CHECK(rep.unitScale == 1.0f);
    const std::map<int, std::string> expect = {
        {Pelvis, "pelvis"},          {Spine1, "spine_01"},       {Spine3, "chest"},         {Neck, "neck"},
        {Head, "head"},              {LeftCollar, "clavicle.L"}, {LeftShoulder, "upperarm.L"}, {LeftElbow, "lowerarm.L"},
        {LeftWrist, "hand.L"},       {RightCollar, "clavicle.R"}, {RightElbow, "lowerarm.R"}, {LeftHip, "thigh_l"},
        {LeftKnee, "calf_l"},        {LeftAnkle, "foot_l"},      {LeftFoot, "ball_l"},      {RightHip, "thigh_r"},
        {RightKnee, "calf_r"},       {RightFoot, "ball_r"}};
    for (const auto& [joint, name] : expect) {
        CAPTURE(jointName(joint));
        CHECK(rep.mapping[joint] == name);
    }
    CHECK(rep.mapping.count(Spine2) == 0);  // only one spine joint below the chest
    // The T-pose at rest stands upright, facing +Z, on the floor, with spine2 sharing the bend.
    JointPositions p = jointPositions(m->skeleton, m->frames[0]);
    CHECK(p[Head].y > p[Pelvis].y + 0.4f);
    CHECK(p[LeftWrist].x > 0.5f);
    CHECK(p[RightWrist].x < -0.5f);
    CHECK(std::fabs(soleHeight(*m, p)) < 1e-3f);
}

TEST_CASE("BVH retarget: our motion through a CMU-style BVH (cm, arms-down rest, CRLF) comes back") {
    checkRoundTrip(uprightRandomMotion(40, 11), cmuStyle(), "cmu");
    checkRoundTrip(demoMotion(2.0f), cmuStyle(), "cmu");
}

TEST_CASE("BVH retarget: our motion through a Mixamo-style Z-up BVH comes back") {
    checkRoundTrip(demoMotion(3.0f), mixamoStyle(), "mixamo");
    ForeignStyle s = mixamoStyle();
    s.armsDownDeg = -20.0f;  // arms above the T-pose, another rotation order
    s.order = "YXZ";
    checkRoundTrip(uprightRandomMotion(30, 5), s, "mixamo");
}

TEST_CASE("BVH retarget: a clip on our own skeleton goes through the exact importer") {
    Motion d = demoMotion(1.0f);
    auto dir = test::outputDir() / "bvh_retarget";
    std::filesystem::create_directories(dir);
    REQUIRE(writeBvh(d, dir / "own.bvh", {}).isOk());
    RetargetReport rep;
    Result<Motion> m = importBvhFile(dir / "own.bvh", &rep);
    REQUIRE_MESSAGE(m.isOk(), m.message());
    CHECK(rep.skeletonKind == "smpl");
    REQUIRE(m->numFrames() == d.numFrames());
    JointPositions a = jointPositions(d.skeleton, d.frames[10]), b = jointPositions(m->skeleton, m->frames[10]);
    for (int j = 0; j < kNumJoints; ++j) CHECK(glm::length(a[j] - b[j]) < 1e-4f);
}

TEST_CASE("BVH retarget: real captures import as plausible figures") {
    // MARIONETTE_SHARED_DATA points at shared/data from a checkout that has no ../shared beside it.
    std::optional<std::filesystem::path> data = test::sharedDataDir();
    if (const char* env = std::getenv("MARIONETTE_SHARED_DATA")) data = env;
    if (!data || !std::filesystem::is_directory(*data / "bvh")) {
        MESSAGE("shared BVH data not found; skipping the real-capture checks");
        return;
    }
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(*data / "bvh"))
        if (e.path().extension() == ".bvh") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    CHECK(files.size() >= 13);
    auto dir = test::outputDir() / "bvh_retarget";
    std::filesystem::create_directories(dir);
    for (const auto& path : files) {
        const std::string name = path.stem().string();
        CAPTURE(name);
        RetargetReport rep;
        Result<Motion> r = importBvhFile(path, &rep);
        REQUIRE_MESSAGE(r.isOk(), r.message());
        const Motion& m = *r;
        CHECK(m.fps == 30.0f);
        CHECK(m.validate().isOk());
        CHECK(rep.skeletonKind == (name.rfind("cmu", 0) == 0 ? "cmu" : "bandai"));
        CHECK(rep.upAxis == "Y");
        std::vector<JointPositions> P = motionJointPositions(m);

        // Height of the standing figure at the start: head joint plus the crown (0.2 m at our scale).
        float height = P[0][Head].y + 0.2f * rep.skeletonScale - soleHeight(m, P[0]);
        CHECK(height > 1.4f);
        CHECK(height < 2.1f);
        // Feet on the ground: the lowest sole over the clip within a few cm of the floor.
        float lo = FLT_MAX;
        for (const auto& p : P) lo = std::min(lo, soleHeight(m, p));
        CHECK(lo > -0.05f);
        CHECK(lo < 0.03f);
        // Grounded from the mannequin's soles (as `marionette import` does): its lowest vertex on the
        // floor at the 5th percentile of the clip (within 1.5 cm: every 5th frame is sampled here,
        // the importer grounds before resampling to 30 fps), never more than 8 cm under (toe dips).
        RetargetOptions soleOpt;
        soleOpt.groundFromSoles = true;
        RetargetReport soleRep;
        Result<Motion> soled = importBvhFile(path, &soleRep, soleOpt);
        REQUIRE(soled.isOk());
        std::vector<float> lows = meshLows(*soled, 5);
        CHECK(*std::min_element(lows.begin(), lows.end()) > -0.08f);
        std::nth_element(lows.begin(), lows.begin() + (lows.size() - 1) / 20, lows.end());
        CHECK(std::fabs(lows[(lows.size() - 1) / 20]) < 0.015f);
        CHECK(soleRep.groundedFrom == "foot soles");
        MESSAGE(name << ": " << groundingSummary(soleRep));
        // Facing +Z at the start.
        CHECK(angleDeg(facing(P[0]), vec3(0, 0, 1)) < 30.0f);

        vec3 disp = m.frames.back().root - m.frames.front().root;
        bool walk = contains(name, "walk_") || contains(name, "08_01") || contains(name, "131_01") || contains(name, "131_02");
        if (walk) {
            CHECK(disp.z > 1.0f);
            CHECK(disp.z > 2.0f * std::fabs(disp.x));
        }
        if (contains(name, "walk-back")) {
            CHECK(disp.z < -0.5f);
            CHECK(-disp.z > 2.0f * std::fabs(disp.x));
        }
        if (contains(name, "wave-right-hand")) {
            CHECK(pathLength(P, RightWrist) > 2.0f * pathLength(P, LeftWrist));
            int above = 0;
            for (const auto& p : P) above += p[RightWrist].y > p[RightShoulder].y ? 1 : 0;
            CHECK(above > static_cast<int>(P.size()) / 3);
            for (const auto& p : P) CHECK(p[LeftWrist].y < p[LeftShoulder].y);
        }
        if (contains(name, "raise-up-left-hand")) {
            float best = -FLT_MAX, other = -FLT_MAX;
            for (const auto& p : P) {
                best = std::max(best, p[LeftWrist].y - p[Head].y);
                other = std::max(other, p[RightWrist].y - p[Head].y);
            }
            CHECK(best > 0.0f);
            CHECK(other < -0.3f);
        }
    }
}

namespace {

// A Character Creator (iClone) style rig in centimetres: CC_Base_Hip holds CC_Base_Pelvis (the
// thighs) and CC_Base_Waist (the spine) side by side, zero-length twist and share bones, and, for
// zUp, an RL_BoneRoot above the hip with everything turned to Z up. Frame 1 bends the left knee
// by kneeDeg (rotation about +X).
std::string ccBvh(bool zUp, float kneeDeg) {
    struct J { std::string name; int parent; vec3 off; };
    std::vector<J> js;
    auto add = [&](const std::string& n, int p, vec3 o) {
        js.push_back({n, p, o});
        return static_cast<int>(js.size()) - 1;
    };
    int root = zUp ? add("RL_BoneRoot", -1, {0, 0, 0}) : -1;
    int hip = add("CC_Base_Hip", root, {0, 95, 0});
    int pelvis = add("CC_Base_Pelvis", hip, {0, 0, 0});
    int knee[2] = {0, 0};
    for (int s : {1, -1}) {
        std::string p = s > 0 ? "CC_Base_L_" : "CC_Base_R_";
        int th = add(p + "Thigh", pelvis, {s * 9.0f, -5, 0});
        add(p + "ThighTwist01", th, {0, 0, 0});
        int ca = add(p + "Calf", th, {0, -42, 0});
        knee[s > 0 ? 0 : 1] = ca;
        add(p + "KneeShareBone", ca, {0, 0, 0});
        int ft = add(p + "Foot", ca, {0, -42, 0});
        add(p + "ToeBase", ft, {0, -6, 13});
    }
    int waist = add("CC_Base_Waist", hip, {0, 6, 0});
    int s1 = add("CC_Base_Spine01", waist, {0, 12, 0});
    int s2 = add("CC_Base_Spine02", s1, {0, 14, 0});
    int n1 = add("CC_Base_NeckTwist01", s2, {0, 20, 0});
    int n2 = add("CC_Base_NeckTwist02", n1, {0, 5, 0});
    int head = add("CC_Base_Head", n2, {0, 5, 0});
    add("CC_Base_L_Eye", head, {3, 8, 8});
    for (int s : {1, -1}) {
        std::string p = s > 0 ? "CC_Base_L_" : "CC_Base_R_";
        int cl = add(p + "Clavicle", s2, {s * 3.0f, 16, 0});
        int ua = add(p + "Upperarm", cl, {s * 14.0f, 0, 0});
        add(p + "UpperarmTwist01", ua, {0, 0, 0});
        int fa = add(p + "Forearm", ua, {s * 27.0f, 0, 0});
        int hd = add(p + "Hand", fa, {s * 25.0f, 0, 0});
        add(p + "Mid1", hd, {s * 9.0f, 0, 0});
        add(p + "Breast", s2, {s * 9.0f, 5, 10});
    }
    const quat toZ = axisAngle(vec3(1, 0, 0), deg2rad(90.0f));  // Y up -> Z up, a proper rotation
    std::vector<std::vector<int>> kids(js.size());
    for (size_t i = 0; i < js.size(); ++i)
        if (js[i].parent >= 0) kids[js[i].parent].push_back(static_cast<int>(i));
    std::string out = "HIERARCHY\n";
    int channels = 0;
    std::vector<int> first(js.size(), 0);
    auto emit = [&](auto&& self, int j) -> void {
        vec3 o = zUp ? toZ * js[j].off : js[j].off;
        out += std::string(js[j].parent < 0 ? "ROOT " : "JOINT ") + js[j].name + "\n{\nOFFSET ";
        appendVec(out, o);
        out += js[j].parent < 0 ? "\nCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                                : "\nCHANNELS 3 Zrotation Yrotation Xrotation\n";
        first[j] = channels;
        channels += js[j].parent < 0 ? 6 : 3;
        for (int k : kids[j]) self(self, k);
        if (kids[j].empty()) out += "End Site\n{\nOFFSET 0 0 0\n}\n";
        out += "}\n";
    };
    emit(emit, 0);
    out += "MOTION\nFrames: 2\nFrame Time: 0.0333333\n";
    for (int f = 0; f < 2; ++f) {
        std::vector<float> v(static_cast<size_t>(channels), 0.0f);
        for (int a = 0; a < 3; ++a) v[a] = (zUp ? vec3(0.0f) : js[0].off)[a];
        if (f == 1) v[first[knee[0]] + 2] = kneeDeg;  // Xrotation is the third channel
        for (float x : v) out += std::to_string(x) + " ";
        out += "\n";
    }
    return out;
}

}  // namespace

TEST_CASE("BVH retarget: Character Creator rigs (split hip, pelvis and waist; RL_BoneRoot Z up)") {
    std::vector<std::vector<JointPositions>> results;
    for (bool zUp : {false, true}) {
        CAPTURE(zUp);
        Result<BvhClip> clip = parseBvh(ccBvh(zUp, 60.0f));
        REQUIRE_MESSAGE(clip.isOk(), clip.message());
        RetargetReport rep;
        Result<Motion> m = retargetBvh(*clip, {}, &rep);
        REQUIRE_MESSAGE(m.isOk(), m.message());
        CHECK(rep.skeletonKind == "cc");
        CHECK(rep.upAxis == (zUp ? "Z" : "Y"));
        CHECK(rep.unitScale == doctest::Approx(100.0f));
        CHECK(rep.mapping[Pelvis] == "CC_Base_Hip");
        CHECK(rep.mapping[LeftHip] == "CC_Base_L_Thigh");
        CHECK(rep.mapping[RightKnee] == "CC_Base_R_Calf");
        CHECK(rep.mapping[LeftAnkle] == "CC_Base_L_Foot");
        CHECK(rep.mapping[LeftFoot] == "CC_Base_L_ToeBase");
        CHECK(rep.mapping[Spine1] == "CC_Base_Waist");
        CHECK(rep.mapping[Spine2] == "CC_Base_Spine01");
        CHECK(rep.mapping[Spine3] == "CC_Base_Spine02");
        CHECK(rep.mapping[Neck] == "CC_Base_NeckTwist02");
        CHECK(rep.mapping[Head] == "CC_Base_Head");
        CHECK(rep.mapping[LeftCollar] == "CC_Base_L_Clavicle");
        CHECK(rep.mapping[LeftShoulder] == "CC_Base_L_Upperarm");
        CHECK(rep.mapping[RightElbow] == "CC_Base_R_Forearm");
        CHECK(rep.mapping[RightWrist] == "CC_Base_R_Hand");
        REQUIRE(m->numFrames() == 2);
        std::vector<JointPositions> P = motionJointPositions(*m);
        CHECK(P[0][LeftHip].x > P[0][RightHip].x + 0.1f);  // left is +X
        CHECK(facing(P[0]).z > 0.99f);
        CHECK(P[0][Head].y > P[0][Pelvis].y + 0.4f);
        CHECK(std::fabs(soleHeight(*m, P[0])) < 1e-3f);
        // The knee bends backwards: the left shin points 60 degrees behind straight down.
        vec3 shin = glm::normalize(P[1][LeftAnkle] - P[1][LeftKnee]);
        CHECK(shin.z == doctest::Approx(-std::sin(deg2rad(60.0f))).epsilon(0.02));
        CHECK(glm::normalize(P[1][RightAnkle] - P[1][RightKnee]).y < -0.99f);
        results.push_back(P);
    }
    // Z up with RL_BoneRoot gives the same figure as Y up.
    for (size_t f = 0; f < results[0].size(); ++f)
        for (int j = 0; j < kNumJoints; ++j) CHECK(glm::length(results[0][f][j] - results[1][f][j]) < 1e-3f);
}

namespace {

// A Character Creator-like rig (cm, Y up) whose spine and neck are bent at rest the way iClone's
// are: the short waist bone points 40 degrees forward, Spine02 leans back over it, the neck
// twist bones zigzag. bendInFrames moves that bend from the OFFSETs into every frame's
// rotations (straight offsets, waist +30, Spine01 -45, Spine02 +15, NeckTwist01 +20, head -20
// degrees about X) and folds the legs up in the zero pose (thighs turned 180 degrees about Z in
// every frame), as the real files do, so frame 0 is the reference. The figure stands still;
// frame 2 (of 3) adds `waistDeg` of forward bend at the waist.
std::string bentCcBvh(bool bendInFrames, float waistDeg) {
    struct J { std::string name; int parent; vec3 off; vec3 rotDeg; };  // rotDeg: X, Y, Z of every frame
    std::vector<J> js;
    auto add = [&](const std::string& n, int p, vec3 o, vec3 r = vec3(0.0f)) {
        js.push_back({n, p, o, r});
        return static_cast<int>(js.size()) - 1;
    };
    auto tilted = [](float len, float deg) { return vec3(0, len * std::cos(deg2rad(deg)), len * std::sin(deg2rad(deg))); };
    const bool F = bendInFrames;
    int hip = add("CC_Base_Hip", -1, {0, 95, 0});
    int pelvis = add("CC_Base_Pelvis", hip, {0, 0, 0});
    for (int s : {1, -1}) {
        std::string p = s > 0 ? "CC_Base_L_" : "CC_Base_R_";
        float up = F ? -1.0f : 1.0f;  // folded: the leg offsets point up, the thigh's 180 degrees turn them down
        int th = add(p + "Thigh", pelvis, {s * 9.0f, -5, 0}, F ? vec3(0, 0, 180) : vec3(0.0f));
        int ca = add(p + "Calf", th, {0, -42 * up, 0});
        int ft = add(p + "Foot", ca, {0, -42 * up, 0});
        add(p + "ToeBase", ft, {0, -6 * up, 13});
    }
    int waist = add("CC_Base_Waist", hip, {0, 6, 0}, F ? vec3(30, 0, 0) : vec3(0.0f));
    int s1 = add("CC_Base_Spine01", waist, F ? vec3(0, 9, 0) : tilted(9, 40), F ? vec3(-45, 0, 0) : vec3(0.0f));
    int s2 = add("CC_Base_Spine02", s1, F ? vec3(0, 14, 0) : tilted(14, -25), F ? vec3(15, 0, 0) : vec3(0.0f));
    int n1 = add("CC_Base_NeckTwist01", s2, {0, 22, 0}, F ? vec3(20, 0, 0) : vec3(0.0f));
    int n2 = add("CC_Base_NeckTwist02", n1, F ? vec3(0, 5, 0) : tilted(5, 30));
    int head = add("CC_Base_Head", n2, F ? vec3(0, 5, 0) : tilted(5, -30), F ? vec3(-20, 0, 0) : vec3(0.0f));
    add("CC_Base_FacialBone", head, {0, 8, 0});
    for (int s : {1, -1}) {
        std::string p = s > 0 ? "CC_Base_L_" : "CC_Base_R_";
        int cl = add(p + "Clavicle", s2, {s * 3.0f, 16, 0});
        int ua = add(p + "Upperarm", cl, {s * 14.0f, 0, 0});
        int fa = add(p + "Forearm", ua, {s * 27.0f, 0, 0});
        add(p + "Hand", fa, {s * 25.0f, 0, 0});
    }
    std::vector<std::vector<int>> kids(js.size());
    for (size_t i = 1; i < js.size(); ++i) kids[js[i].parent].push_back(static_cast<int>(i));
    std::string out = "HIERARCHY\n";
    std::vector<int> first(js.size(), 0);
    int channels = 0;
    auto emit = [&](auto&& self, int j) -> void {
        out += std::string(j == 0 ? "ROOT " : "JOINT ") + js[j].name + "\n{\nOFFSET " + std::to_string(js[j].off.x) + " " +
               std::to_string(js[j].off.y) + " " + std::to_string(js[j].off.z) + "\n";
        out += j == 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n" : "CHANNELS 3 Zrotation Yrotation Xrotation\n";
        first[j] = channels;
        channels += j == 0 ? 6 : 3;
        for (int k : kids[j]) self(self, k);
        if (kids[j].empty()) out += "End Site\n{\nOFFSET 0 5 0\n}\n";
        out += "}\n";
    };
    emit(emit, 0);
    out += "MOTION\nFrames: 3\nFrame Time: 0.0333333\n";
    for (int f = 0; f < 3; ++f) {
        std::vector<float> v(static_cast<size_t>(channels), 0.0f);
        for (int a = 0; a < 3; ++a) v[a] = js[0].off[a];
        for (size_t j = 0; j < js.size(); ++j) {
            int c = first[j] + (j == 0 ? 3 : 0);
            vec3 r = js[j].rotDeg;
            if (f == 2 && static_cast<int>(j) == waist) r.x += waistDeg;
            v[c] = r.z, v[c + 1] = r.y, v[c + 2] = r.x;
        }
        for (float x : v) out += std::to_string(x) + " ";
        out += "\n";
    }
    return out;
}

float angleDeg(const quat& q) { return rad2deg(2.0f * std::acos(std::min(1.0f, std::fabs(q.w)))); }

}  // namespace

TEST_CASE("BVH retarget: a rig's bent rest spine and neck are its rest, not a bend (CC_Base-like, offsets or frames)") {
    for (bool inFrames : {false, true}) {
        CAPTURE(inFrames);
        Result<BvhClip> clip = parseBvh(bentCcBvh(inFrames, 20.0f));
        REQUIRE_MESSAGE(clip.isOk(), clip.message());
        RetargetReport rep;
        Result<Motion> m = retargetBvh(*clip, {}, &rep);
        REQUIRE_MESSAGE(m.isOk(), m.message());
        CHECK(rep.skeletonKind == "cc");
        CHECK(rep.referencePose == (inFrames ? "frame 0" : "rest"));
        CHECK(rep.mapping[Spine1] == "CC_Base_Waist");
        CHECK(rep.mapping[Neck] == "CC_Base_NeckTwist02");
        REQUIRE(m->numFrames() == 3);
        std::vector<JointPositions> P = motionJointPositions(*m);
        for (int f = 0; f < 2; ++f) {  // standing still
            CAPTURE(f);
            for (int j : {Spine1, Spine2, Spine3, Neck, Head}) {
                CAPTURE(jointName(j));
                CHECK(angleDeg(m->frames[f].rot[j]) < 5.0f);
            }
            // Upright: the pelvis level, the chest above it, facing +Z.
            CHECK(angleDeg(m->frames[f].rot[Pelvis]) < 5.0f);
            CHECK(glm::normalize(P[f][Neck] - P[f][Pelvis]).y > std::cos(deg2rad(8.0f)));
            CHECK(facing(P[f]).z > 0.99f);
            CHECK(glm::normalize(P[f][LeftAnkle] - P[f][LeftKnee]).y < -0.99f);
        }
        // What the source adds to its rest still arrives: 20 degrees of forward bend at the waist
        // is spine1 flexion, the joints above it keep their rest.
        anat::Angles a = anat::decompose(Spine1, m->frames[2].rot[Spine1]);
        CHECK(a.flex == doctest::Approx(20.0f).epsilon(0.1));
        CHECK(std::fabs(a.abd) < 2.0f);
        CHECK(angleDeg(m->frames[2].rot[Spine2]) < 5.0f);
        CHECK(angleDeg(m->frames[2].rot[Head]) < 5.0f);
    }
}

// Grounding from the soles: a figure on tiptoe (ankles plantar-flexed 60 degrees, toes in the
// air below the balls) on a rig whose ankle sits 10.8 cm above its toe tip, named like the CRLF
// "mocapbank" files (Hips/Chest/Chest2). The joint estimate (ankle and ball above their rest
// heights) would sink the toe tips under the floor; the mesh's soles land on it.
TEST_CASE("BVH retarget: feet are grounded from the soles and toe tips and the report says what was corrected") {
    auto joints = humanoid(true, true, true);
    std::get<0>(joints[1]) = "Chest";
    std::get<0>(joints[2]) = "Chest2";
    std::get<2>(joints[0]) = vec3(0, 100, 0);
    std::vector<int> ankles;
    for (size_t i = 0; i < joints.size(); ++i) {
        auto& [name, parent, off] = joints[i];
        if (name.find("Leg") != std::string::npos && name.find("Up") == std::string::npos) off = vec3(0, -38, 0);
        if (name.find("Foot") != std::string::npos) { off = vec3(0, -37, 0); ankles.push_back(int(i)); }
        if (name.find("ToeBase") != std::string::npos) off = vec3(0, -9, 10);
    }
    for (bool tiptoe : {false, true}) {
        CAPTURE(tiptoe);
        std::string text = chainBvh(joints, 3);
        Result<BvhClip> parsed = parseBvh(text);
        REQUIRE_MESSAGE(parsed.isOk(), parsed.message());
        BvhClip clip = *parsed;
        if (tiptoe)
            for (auto& frame : clip.channels)
                for (int a : ankles)  // channels Zrotation Xrotation Yrotation: X is the second
                    frame[clip.skel.joints[a].firstChannel + 1] = 60.0f;
        std::string crlf;  // the same file with CRLF line ends parses alike
        for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
        REQUIRE(parseBvh(crlf).isOk());
        RetargetOptions opt;
        opt.groundFromSoles = true;
        RetargetReport rep;
        Result<Motion> m = retargetBvh(clip, opt, &rep);
        REQUIRE_MESSAGE(m.isOk(), m.message());
        CHECK(rep.groundedFrom == "foot soles");
        for (float lo : meshLows(*m)) CHECK(std::fabs(lo) < 0.005f);
        const std::string line = groundingSummary(rep);
        CAPTURE(line);
        CHECK(contains(line, "soles"));
        if (tiptoe) {
            // The joint estimate would have left the toe tips centimetres under the floor; the report says so.
            CHECK(rep.groundCorrectionM < -0.01f);
            CHECK(contains(line, "under the floor"));
        }
    }
}
