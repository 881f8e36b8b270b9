// ASF/AMC: a small CMU-style skeleton and a 3-frame step written here come back retargeted with
// the expected joint positions (left = +X, knee bending backwards, metres from CMU's 1/0.45 inch);
// degrees and radians, CRLF/tabs/comments give the same result; malformed files fail with a line;
// and every trial in ../shared/data/cmu (AMC and BVH) imports as an upright, grounded figure.
#include <doctest/doctest.h>

#include "synth_checks.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>

#include "core/io/asf_amc.h"
#include "core/io/bvh_retarget.h"
#include "core/io/motion_file.h"
#include "core/motion/kinematics.h"
#include "core/rig/anatomy.h"
#include "support.h"

using namespace mar;
using mar::test::facing;
using mar::test::soleHeight;

namespace {

constexpr float kUnit = 0.0254f / 0.45f;  // metres per CMU length unit

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

std::string num(float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.7g", static_cast<double>(v));
    return b;
}

struct Bone {
    std::string name, parent;
    vec3 dir;
    float lengthM;
    std::string dof;   // "rx ry rz" or ""
    vec3 axis{0.0f};   // degrees, order XYZ
};

// A CMU-like body in metres (converted to CMU units in the file), T-pose, facing +Z, left = +X.
std::vector<Bone> cmuBody() {
    std::vector<Bone> b;
    for (int s : {1, -1}) {
        std::string p = s > 0 ? "l" : "r";
        float x = static_cast<float>(s);
        b.push_back({p + "hipjoint", "root", {x, -0.6f, 0.3f}, 0.10f, ""});
        b.push_back({p + "femur", p + "hipjoint", {0, -1, 0}, 0.42f, "rx ry rz"});
        b.push_back({p + "tibia", p + "femur", {0, -1, 0}, 0.42f, "rx"});
        b.push_back({p + "foot", p + "tibia", {0, -0.3f, 1}, 0.15f, "rx rz"});
        b.push_back({p + "toes", p + "foot", {0, 0, 1}, 0.05f, "rx"});
    }
    b.push_back({"lowerback", "root", {0, 1, 0}, 0.12f, "rx ry rz"});
    b.push_back({"upperback", "lowerback", {0, 1, 0}, 0.12f, "rx ry rz"});
    b.push_back({"thorax", "upperback", {0, 1, 0}, 0.12f, "rx ry rz"});
    b.push_back({"lowerneck", "thorax", {0, 1, 0}, 0.06f, "rx ry rz"});
    b.push_back({"upperneck", "lowerneck", {0, 1, 0}, 0.06f, "rx ry rz"});
    b.push_back({"head", "upperneck", {0, 1, 0}, 0.10f, "rx ry rz"});
    for (int s : {1, -1}) {
        std::string p = s > 0 ? "l" : "r";
        float x = static_cast<float>(s);
        b.push_back({p + "clavicle", "thorax", {x, 0.2f, 0}, 0.17f, "ry rz"});
        b.push_back({p + "humerus", p + "clavicle", {x, 0, 0}, 0.28f, "rx ry rz"});
        // The forearm's frame is turned 90 degrees about Y: its rx bends the elbow about world -Z (+Z on the right).
        b.push_back({p + "radius", p + "humerus", {x, 0, 0}, 0.25f, "rx", {0, x * 90.0f, 0}});
        b.push_back({p + "wrist", p + "radius", {x, 0, 0}, 0.02f, "ry"});
        b.push_back({p + "hand", p + "wrist", {x, 0, 0}, 0.08f, "rx rz"});
    }
    return b;
}

std::string asfText(const std::vector<Bone>& bones, const std::string& angle = "deg") {
    const bool rad = angle == "rad";
    const float a = rad ? glm::pi<float>() / 180.0f : 1.0f;
    std::string s = "# test skeleton\n:version 1.10\n:name test\n:units\n  mass 1.0\n  length 0.45\n  angle " + angle +
                    "\n:documentation\n  made by test_asf_amc\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n"
                    "  orientation 0 0 0\n:bonedata\n";
    int id = 1;
    for (const Bone& b : bones) {
        vec3 d = glm::normalize(b.dir);
        s += "  begin\n    id " + std::to_string(id++) + "\n    name " + b.name + "\n    direction " + num(d.x) + " " + num(d.y) + " " +
             num(d.z) + "\n    length " + num(b.lengthM / kUnit) + "\n    axis " + num(b.axis.x * a) + " " + num(b.axis.y * a) + " " +
             num(b.axis.z * a) + " XYZ\n";
        if (!b.dof.empty()) {
            s += "    dof " + b.dof + "\n    limits";
            int n = static_cast<int>(std::count(b.dof.begin(), b.dof.end(), ' ')) + 1;
            for (int i = 0; i < n; ++i) s += (i ? "\n           " : " ") + std::string("(-180.0 180.0)");
            s += "\n";
        }
        s += "  end\n";
    }
    s += ":hierarchy\n  begin\n";
    std::map<std::string, std::vector<std::string>> kids;
    std::vector<std::string> parents{"root"};
    for (const Bone& b : bones) {
        if (kids.find(b.parent) == kids.end() && b.parent != "root") parents.push_back(b.parent);
        kids[b.parent].push_back(b.name);
    }
    for (const std::string& p : parents) {
        s += "    " + p;
        for (const std::string& k : kids[p]) s += " " + k;
        s += "\n";
    }
    return s + "  end\n";
}

// A 3-frame step: frame 2 lifts the left thigh 30 degrees forward and bends the left knee 60 and
// the left elbow 45 degrees; the root moves 10 cm per frame along +Z at 0.92 m.
std::string amcText(bool radians = false) {
    const float k = radians ? glm::pi<float>() / 180.0f : 1.0f;
    std::string s = ":FULLY-SPECIFIED\n" + std::string(radians ? ":RADIANS\n" : ":DEGREES\n");
    for (int f = 1; f <= 3; ++f) {
        s += std::to_string(f) + "\n";
        s += "root 0 " + num(0.92f / kUnit) + " " + num(0.1f * static_cast<float>(f - 1) / kUnit) + " 0 0 0\n";
        float thigh = f == 2 ? -30.0f : 0.0f, knee = f == 2 ? 60.0f : 0.0f, elbow = f == 2 ? 45.0f : 0.0f;
        s += "lfemur " + num(thigh * k) + " 0 0\nltibia " + num(knee * k) + "\nlradius " + num(elbow * k) + "\n";
        s += "rfemur 0 0 0\nrtibia 0\nlowerback 0 0 0\n";  // the other bones are left out (zero)
    }
    return s;
}

struct Loaded {
    Motion m;
    RetargetReport rep;
};

Loaded load(const std::string& asf, const std::string& amc, float fps = 30.0f) {
    Result<AsfSkeleton> sk = parseAsf(asf);
    REQUIRE_MESSAGE(sk.isOk(), sk.message());
    Result<AmcMotion> mo = parseAmc(amc, *sk);
    REQUIRE_MESSAGE(mo.isOk(), mo.message());
    Result<BvhClip> clip = asfAmcToBvhClip(*sk, *mo, fps);
    REQUIRE_MESSAGE(clip.isOk(), clip.message());
    RetargetOptions ro;
    ro.unitScale = 1.0f;
    Loaded l;
    Result<Motion> m = retargetBvh(*clip, ro, &l.rep);
    REQUIRE_MESSAGE(m.isOk(), m.message());
    l.m = std::move(*m);
    return l;
}

std::string asfError(const std::string& text) {
    Result<AsfSkeleton> r = parseAsf(text);
    return r ? std::string() : r.message();
}
std::string amcError(const std::string& text) {
    Result<AsfSkeleton> sk = parseAsf(asfText(cmuBody()));
    REQUIRE(sk.isOk());
    Result<AmcMotion> r = parseAmc(text, *sk);
    return r ? std::string() : r.message();
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    size_t p = s.find(from);
    REQUIRE_MESSAGE(p != std::string::npos, from);
    return s.replace(p, from.size(), to);
}


}  // namespace

TEST_CASE("ASF/AMC: a CMU-style step retargets with the expected joint positions") {
    Loaded l = load(asfText(cmuBody()), amcText());
    const Motion& m = l.m;
    CHECK(l.rep.skeletonKind == "cmu");
    CHECK(l.rep.upAxis == "Y");
    CHECK(l.rep.referencePose == "rest");
    CHECK(l.rep.mapping[LeftHip] == "lfemur");
    CHECK(l.rep.mapping[LeftKnee] == "ltibia");
    CHECK(l.rep.mapping[RightElbow] == "rradius");
    CHECK(l.rep.mapping[Spine3] == "thorax");
    REQUIRE(m.numFrames() == 3);
    CHECK(m.fps == 30.0f);
    std::vector<JointPositions> P = motionJointPositions(m);
    // Units: 0.42 + 0.42 m of leg in CMU units comes back as an 0.84 m SMPL leg, and the root
    // moves 10 cm per frame forward.
    const auto& o = m.skeleton.offsets;
    CHECK(glm::length(o[LeftKnee]) + glm::length(o[LeftAnkle]) == doctest::Approx(0.84f).epsilon(0.01));
    CHECK(P[2][Pelvis].z - P[0][Pelvis].z == doctest::Approx(0.2f).epsilon(0.01));
    CHECK(std::fabs(P[2][Pelvis].x - P[0][Pelvis].x) < 1e-3f);
    // Rest frame: left is +X, facing +Z, upright, soles on the floor.
    CHECK(P[0][LeftHip].x > P[0][RightHip].x + 0.1f);
    CHECK(P[0][LeftWrist].x > 0.5f);
    CHECK(facing(P[0]).z > 0.99f);
    CHECK(P[0][Head].y > P[0][Pelvis].y + 0.4f);
    CHECK(std::fabs(soleHeight(m, P[0])) < 1e-3f);
    CHECK(P[0][LeftKnee].y == doctest::Approx(P[0][RightKnee].y).epsilon(1e-3));
    // Frame 2: the left thigh swings forward, the shin hangs back from the knee, the left knee is
    // raised; the right leg stays straight.
    const JointPositions& p = P[1];
    vec3 thigh = glm::normalize(p[LeftKnee] - p[LeftHip]), shin = glm::normalize(p[LeftAnkle] - p[LeftKnee]);
    CHECK(thigh.z == doctest::Approx(std::sin(deg2rad(30.0f))).epsilon(0.02));
    CHECK(shin.z == doctest::Approx(std::sin(deg2rad(-30.0f))).epsilon(0.02));  // 30 forward, then 60 back
    CHECK(p[LeftKnee].y > p[RightKnee].y + 0.03f);
    CHECK(glm::normalize(p[RightAnkle] - p[RightKnee]).y < -0.99f);
    // The elbow bends about the forearm's turned frame: the left wrist drops 45 degrees.
    vec3 fore = glm::normalize(p[LeftWrist] - p[LeftElbow]);
    CHECK(fore.y == doctest::Approx(-std::sin(deg2rad(45.0f))).epsilon(0.03));
    CHECK(fore.x > 0.6f);
    CHECK(glm::normalize(P[0][LeftWrist] - P[0][LeftElbow]).y == doctest::Approx(0.0f).epsilon(0.02));
}

TEST_CASE("ASF/AMC: a bent rest neck with a turned head axis is the rest, and head motion arrives about that axis") {
    // CMU-like rest shape (subject 64: lower neck 10 degrees forward, upper neck 10 back, head 4
    // back; the back slightly bent), and a head frame turned 180 degrees about Y, so its rx is a
    // rotation about world -X: +25 lifts the chin. Frames 1 and 3 stand at rest.
    std::vector<Bone> b = cmuBody();
    for (Bone& x : b) {
        if (x.name == "lowerback") x.dir = {0, 1, 0.08f};
        if (x.name == "upperback") x.dir = {0, 1, -0.1f};
        if (x.name == "lowerneck") x.dir = {0, 1, 0.18f};
        if (x.name == "upperneck") x.dir = {0, 1, -0.18f};
        if (x.name == "head") x.dir = {0, 1, -0.07f}, x.axis = {0, 180, 0};
    }
    std::string amc = ":FULLY-SPECIFIED\n:DEGREES\n";
    for (int f = 1; f <= 3; ++f)
        amc += std::to_string(f) + "\nroot 0 " + num(0.92f / kUnit) + " 0 0 0 0\nhead " + (f == 2 ? "25" : "0") + " 0 0\n";
    Loaded l = load(asfText(b), amc);
    CHECK(l.rep.referencePose == "rest");
    CHECK(l.rep.mapping[Neck] == "upperneck");
    CHECK(l.rep.mapping[Head] == "head");
    REQUIRE(l.m.numFrames() == 3);
    auto angle = [](const quat& q) { return rad2deg(2.0f * std::acos(std::min(1.0f, std::fabs(q.w)))); };
    for (int f : {0, 2}) {
        CAPTURE(f);
        for (int j : {Spine1, Spine2, Spine3, Neck, Head}) {
            CAPTURE(jointName(j));
            CHECK(angle(l.m.frames[f].rot[j]) < 5.0f);
        }
        JointPositions p = jointPositions(l.m.skeleton, l.m.frames[f]);
        CHECK(glm::normalize(p[Neck] - p[Pelvis]).y > std::cos(deg2rad(8.0f)));
        CHECK(facing(p).z > 0.99f);
    }
    anat::Angles h = anat::decompose(Head, l.m.frames[1].rot[Head]);
    CHECK(h.flex == doctest::Approx(-25.0f).epsilon(0.1));  // extension
    CHECK(std::fabs(h.abd) < 2.0f);
    CHECK(angle(l.m.frames[1].rot[Neck]) < 2.0f);
}

TEST_CASE("ASF/AMC: radians, CRLF, tabs, comments and unknown headers read the same") {
    Loaded a = load(asfText(cmuBody()), amcText());
    Loaded b = load(asfText(cmuBody(), "rad"), amcText(true));
    std::string crlfAsf = asfText(cmuBody()), crlfAmc = amcText();
    auto crlf = [](const std::string& s) {
        std::string o;
        for (char c : s) {
            if (c == '\n') o += "  \t\r";
            o += c == ' ' ? '\t' : c;
        }
        return o;
    };
    crlfAsf = replaced(crlf(crlfAsf), ":name\ttest", ":name Walk Skeleton\r\n:namespace WALK\r\n# Copyright\r\n:whatever 1 2");
    crlfAmc = "#!OML:ASF test.asf\r\n# comment\r\n" + crlf(crlfAmc);
    Loaded c = load(crlfAsf, crlfAmc);
    REQUIRE(a.m.numFrames() == b.m.numFrames());
    REQUIRE(a.m.numFrames() == c.m.numFrames());
    for (int f = 0; f < a.m.numFrames(); ++f) {
        JointPositions pa = jointPositions(a.m.skeleton, a.m.frames[f]);
        JointPositions pb = jointPositions(b.m.skeleton, b.m.frames[f]);
        JointPositions pc = jointPositions(c.m.skeleton, c.m.frames[f]);
        for (int j = 0; j < kNumJoints; ++j) {
            CHECK(glm::length(pa[j] - pb[j]) < 1e-4f);
            CHECK(glm::length(pa[j] - pc[j]) < 1e-6f);
        }
    }
    // The ASF's own unit conversions.
    Result<AsfSkeleton> sk = parseAsf(asfText(cmuBody(), "rad"));
    REQUIRE(sk.isOk());
    CHECK(sk->metresPerUnit() == doctest::Approx(kUnit));
    int r = sk->find("LRADIUS");
    REQUIRE(r > 0);
    CHECK(sk->bones[r].axisDeg.y == doctest::Approx(90.0f).epsilon(1e-4));
    CHECK(sk->bones[r].limits.size() == 1);
    CHECK(sk->bones[sk->bones[r].parent].name == "lhumerus");
}

TEST_CASE("ASF/AMC: malformed files are rejected with a clear error") {
    const std::string asf = asfText(cmuBody());
    CHECK(contains(asfError(replaced(asf, ":hierarchy", ":nothing")), "no :hierarchy"));
    CHECK(contains(asfError(replaced(asf, "    lfemur ltibia\n", "    lfemur ltibia\n    ltibia lfemur\n")), "two parents"));
    CHECK(contains(asfError(replaced(asf, "root lhipjoint", "root")), "not connected to the root"));
    // A cycle: the thigh hangs from its own shin.
    CHECK(contains(asfError(replaced(replaced(asf, "root lhipjoint", "root"), "    lfemur ltibia\n", "    lfemur ltibia\n    ltibia lhipjoint\n")),
                   "cycle"));
    CHECK(contains(asfError(replaced(asf, "root lhipjoint", "root lhipjoint nosuchbone")), "unknown bone 'nosuchbone'"));
    CHECK(contains(asfError(replaced(asf, "dof rx ry rz", "dof rx rq rz")), "unknown dof 'rq'"));
    CHECK(contains(asfError(replaced(asf, "0 0 0 XYZ", "0 0 0 XXZ")), "permutation"));
    CHECK(contains(asfError(replaced(asf, "length 0.45", "length -1")), "positive"));
    CHECK(contains(asfError(replaced(asf, "direction 0 1 0", "direction 0 nan 0")), "bad number"));
    CHECK(contains(asfError(replaced(asf, "direction 0 1 0", "direction 0 1e30 0")), "bad number"));
    CHECK(contains(asfError(replaced(asf, "name lfemur", "name lhipjoint")), "defined twice"));
    CHECK(contains(asfError(replaced(asf, "(-180.0 180.0)\n", "(-180.0 180.0) (1 2)\n")), "more limits"));
    CHECK(contains(asfError(asf.substr(0, asf.find(":hierarchy") - 6)), "no 'end'"));
    CHECK(asfError(asf).empty());

    const std::string amc = amcText();
    CHECK(amcError(amc).empty());
    CHECK(contains(amcError(replaced(amc, "ltibia 0", "lshin 0")), "unknown bone 'lshin'"));
    CHECK(contains(amcError(replaced(amc, "ltibia 0", "ltibia 0 0")), "1 dofs but 2 values"));
    CHECK(contains(amcError(replaced(amc, "ltibia 0", "ltibia nan")), "bad value"));
    CHECK(contains(amcError(replaced(amc, "ltibia 0", "ltibia 1e300")), "bad value"));
    CHECK(contains(amcError(replaced(amc, "ltibia 0", "ltibia 0\nltibia 0")), "given twice"));
    CHECK(contains(amcError(replaced(amc, "\n3\n", "\n1\n")), "follows frame"));
    CHECK(contains(amcError(replaced(amc, ":DEGREES\n1\n", ":DEGREES\nroot 0 0 0 0 0 0\n1\n")), "before the first frame"));
    CHECK(contains(amcError(":FULLY-SPECIFIED\n:DEGREES\n"), "no frames"));
    CHECK(contains(amcError(amc + ":RADIANS\n"), "after the first frame"));
    std::string garbage = "1\nroot 0 0 0 0 0 0\n";
    garbage += '\0';
    garbage += "\xff\n";
    CHECK(contains(amcError(garbage), "unknown bone"));
}

TEST_CASE("ASF/AMC: truncated and corrupted files never crash") {
    const std::string asf = asfText(cmuBody()), amc = amcText();
    Result<AsfSkeleton> sk = parseAsf(asf);
    REQUIRE(sk.isOk());
    int asfOk = 0, amcOk = 0;
    for (size_t n = 0; n < asf.size(); n += 5) asfOk += parseAsf(asf.substr(0, n)).isOk() ? 1 : 0;
    for (size_t n = 0; n < amc.size(); n += 3) {
        Result<AmcMotion> m = parseAmc(amc.substr(0, n), *sk);
        if (!m) continue;
        ++amcOk;
        Result<BvhClip> clip = asfAmcToBvhClip(*sk, *m, 120.0f);
        REQUIRE(clip.isOk());
        CHECK(clip->numFrames() == m->numFrames());
    }
    std::mt19937 rng(7);
    const char junk[] = {' ', '\n', '(', ')', '-', '9', 'e', ':', '#', 'x', '\0', '\r'};
    for (int t = 0; t < 300; ++t) {
        std::string a = asf, b = amc;
        for (int k = 0; k < 4; ++k) {
            a[rng() % a.size()] = junk[rng() % sizeof junk];
            b[rng() % b.size()] = junk[rng() % sizeof junk];
        }
        Result<AsfSkeleton> s2 = parseAsf(a);
        if (!s2) CHECK_FALSE(s2.message().empty());
        Result<AmcMotion> m2 = parseAmc(b, s2 ? *s2 : *sk);
        if (m2) CHECK(asfAmcToBvhClip(s2 ? *s2 : *sk, *m2, 120.0f).isOk());
        else CHECK_FALSE(m2.message().empty());
    }
    // Prefixes ending before the first bone still describe a skeleton (a root alone); most do not.
    CHECK(asfOk < static_cast<int>(asf.size() / 5));
    CHECK(amcOk > 0);
}

TEST_CASE("ASF/AMC: files, the skeleton found beside the motion, and the format registry") {
    namespace fs = std::filesystem;
    const fs::path dir = test::outputDir() / "asf_amc";
    fs::remove_all(dir);
    fs::create_directories(dir / "one");
    fs::create_directories(dir / "two");
    auto write = [](const fs::path& p, const std::string& s) {
        std::ofstream o(p, std::ios::binary);
        o << s;
    };
    write(dir / "one" / "skel.asf", asfText(cmuBody()));
    write(dir / "one" / "07_03.amc", amcText());
    write(dir / "two" / "07.ASF", asfText(cmuBody()));
    write(dir / "two" / "08.asf", "not a skeleton");
    write(dir / "two" / "007_03.amc", amcText());
    write(dir / "two" / "09_01.amc", amcText());

    auto a = findAsfFor(dir / "one" / "07_03.amc");
    REQUIRE(a.isOk());
    CHECK(a->filename() == "skel.asf");
    auto b = findAsfFor(dir / "two" / "007_03.amc");  // by subject number: 007 = 07
    REQUIRE_MESSAGE(b.isOk(), b.message());
    CHECK(b->filename() == "07.ASF");
    auto c = findAsfFor(dir / "two" / "09_01.amc");
    REQUIRE_FALSE(c.isOk());
    CHECK(contains(c.message(), "--asf"));

    // Through the registry (120 fps default, resampled to 30): 3 frames at 120 fps span 1/60 s.
    Result<Motion> viaRegistry = readMotionFile(dir / "one" / "07_03.amc");
    REQUIRE_MESSAGE(viaRegistry.isOk(), viaRegistry.message());
    CHECK(viaRegistry->fps == 30.0f);
    CHECK(viaRegistry->numFrames() == 2);  // at 30 fps 3 frames would span 1/15 s
    AsfAmcImportOptions o;
    o.fps = 30.0f;
    RetargetReport rep;
    Result<Motion> explicitAsf = importAsfAmc(dir / "two" / "09_01.amc", dir / "two" / "07.ASF", o, &rep);
    REQUIRE_MESSAGE(explicitAsf.isOk(), explicitAsf.message());
    CHECK(explicitAsf->numFrames() == 3);
    CHECK(rep.unitScale == 1.0f);
    Result<Motion> bad = importAsfAmc(dir / "two" / "09_01.amc", dir / "two" / "08.asf", o);
    REQUIRE_FALSE(bad.isOk());
    CHECK(contains(bad.message(), "08.asf: ASF line 1"));
    CHECK_FALSE(readMotionFile(dir / "two" / "07.ASF").isOk());
    o.fps = 0.0f;
    CHECK_FALSE(importAsfAmc(dir / "one" / "07_03.amc", {}, o).isOk());
}

TEST_CASE("CMU data: every ASF/AMC and BVH trial imports as an upright, grounded figure") {
    // MARIONETTE_SHARED_DATA points at shared/data from a checkout that has no ../shared beside it.
    std::filesystem::path dir;
    if (const char* env = std::getenv("MARIONETTE_SHARED_DATA")) dir = std::filesystem::path(env) / "cmu";
    else if (auto data = test::sharedDataDir()) dir = *data / "cmu";
    if (dir.empty() || !std::filesystem::is_directory(dir)) {
        MESSAGE("skipped: ../shared/data/cmu is absent (or set MARIONETTE_SHARED_DATA)");
        return;
    }
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
        std::string ext = fileExtension(e.path());
        if (ext == "amc" || ext == "bvh") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    CHECK(files.size() >= 171);
    // trials.tsv: trial -> (fps, description); the AMC rate comes from it.
    std::map<std::string, std::pair<float, std::string>> trials;
    {
        std::ifstream tsv(dir / "trials.tsv");
        std::string line;
        std::getline(tsv, line);
        while (std::getline(tsv, line)) {
            std::vector<std::string> col;
            for (size_t a = 0, b; a <= line.size(); a = b + 1) {
                b = std::min(line.find('\t', a), line.size());
                col.push_back(line.substr(a, b - a));
            }
            if (col.size() > 8) trials[col[0]] = {std::strtof(col[3].c_str(), nullptr), col[8]};
        }
    }
    int ok = 0, amc = 0, cc = 0, flatFloor = 0, walks = 0;
    for (const auto& path : files) {
        const std::string name = path.stem().string();
        CAPTURE(name);
        RetargetReport rep;
        AsfAmcImportOptions ao;
        if (auto t = trials.find(name); t != trials.end() && t->second.first > 0.0f) ao.fps = t->second.first;
        Result<Motion> r = fileExtension(path) == "amc" ? importAsfAmc(path, {}, ao, &rep) : importBvhFile(path, &rep);
        CHECK_MESSAGE(r.isOk(), r.message());
        if (!r) continue;
        const Motion& m = *r;
        REQUIRE(m.numFrames() > 0);
        CHECK(m.validate().isOk());
        CHECK(m.fps == 30.0f);
        std::vector<JointPositions> P = motionJointPositions(m);
        bool finite = true;
        float headOverPelvis = 0.0f, lo = FLT_MAX;
        for (const auto& p : P) {
            for (const vec3& v : p) finite = finite && std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
            headOverPelvis += (p[Head].y - p[Pelvis].y) / static_cast<float>(P.size());
            lo = std::min(lo, soleHeight(m, p));
        }
        CHECK(finite);
        CHECK(headOverPelvis > 0.3f);  // upright on average
        // Grounded: on the 5th-percentile frame the lowest sole is on the floor (measured at 30 fps,
        // grounded at the source rate), and on the median frame a foot is within 10 cm of it
        // (golf swings roll onto the toes for a while, the feet of 64_* dip 7 cm below the stance).
        std::vector<float> soles;
        for (const auto& p : P) soles.push_back(soleHeight(m, p));
        std::sort(soles.begin(), soles.end());
        CHECK(std::fabs(soles[(soles.size() - 1) / 20]) < 0.01f);
        // Not on a flat floor: the playground (01, climbing and sitting) and uneven terrain (03).
        bool flat = name.rfind("01_", 0) != 0 && name.rfind("03_", 0) != 0;
        if (flat) CHECK(soles[soles.size() / 2] < 0.1f);
        // Where a foot is on the clip's lowest floor, the pelvis stands at a human height above it.
        std::vector<float> pelvisUp;
        for (const auto& p : P)
            if (soleHeight(m, p) < lo + 0.03f) pelvisUp.push_back(p[Pelvis].y - lo);
        std::nth_element(pelvisUp.begin(), pelvisUp.begin() + pelvisUp.size() / 2, pelvisUp.end());
        const float standing = pelvisUp[pelvisUp.size() / 2];
        const float restPelvis = m.skeleton.restPositions()[Pelvis].y;  // above the soles at rest
        CHECK(standing > 0.6f);
        CHECK(standing < 1.3f);
        CHECK(standing / restPelvis > 0.6f);  // martial-arts walks go low; nobody stands on tiptoe
        CHECK(standing / restPelvis < 1.1f);
        CHECK(lo < 0.03f);
        // Playground climbing (01), uneven terrain (03) and a few dances and golf swings step lower
        // than that floor; the rest stay within a few cm of it.
        flatFloor += lo > -0.05f ? 1 : 0;
        // Walks go forward along the facing of the first frame (+Z).
        const auto info = trials.find(name);
        const std::string desc = info != trials.end() ? info->second.second : "";
        if (desc.size() >= 4 && desc.compare(desc.size() - 4, 4, "walk") == 0) {
            vec3 disp = P.back()[Pelvis] - P.front()[Pelvis];
            CHECK(disp.z > 1.0f);
            CHECK(disp.z > 2.0f * std::fabs(disp.x));
            ++walks;
        }
        CHECK(facing(P[0]).z > std::cos(deg2rad(30.0f)));
        CHECK(rep.statureM > 1.4f);
        CHECK(rep.statureM < 2.1f);
        ok += 1;
        amc += fileExtension(path) == "amc" ? 1 : 0;
        cc += rep.skeletonKind == "cc" ? 1 : 0;
    }
    MESSAGE("CMU trials imported: " << ok << " of " << files.size() << " (" << amc << " AMC, " << cc << " Character Creator BVH); "
                                     << flatFloor << " within 5 cm of the floor over the whole clip; " << walks << " walks checked");
    CHECK(flatFloor > ok * 9 / 10);
    CHECK(ok == static_cast<int>(files.size()));
}
