// BVH: the reader rejects malformed files with the line at fault, reads real-world variants
// (CRLF, tabs, lowercase keywords, 6 channels per joint), and export -> import of SMPL motions
// gives back the same joint positions for every rotation order and unit.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>

#include "core/io/bvh.h"
#include "core/motion/kinematics.h"
#include "support.h"

using namespace mar;

namespace {

quat randomQuat(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    return normalizeSafe(quat(n(rng), n(rng), n(rng), n(rng)));
}

Motion randomMotion(int frames, unsigned seed, float fps = 30.0f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    Motion m;
    m.fps = fps;
    for (int f = 0; f < frames; ++f) {
        Pose p;
        p.root = vec3(0.5f * u(rng) + 0.02f * f, 0.9f + 0.05f * u(rng), -0.03f * f);
        for (int j = 0; j < kNumJoints; ++j) p.rot[j] = randomQuat(rng);
        m.frames.push_back(p);
    }
    return m;
}

float maxPositionError(const Motion& a, const Motion& b) {
    float worst = 0.0f;
    for (int f = 0; f < a.numFrames(); ++f) {
        JointPositions pa = jointPositions(a.skeleton, a.frames[f]);
        JointPositions pb = jointPositions(b.skeleton, b.frames[f]);
        for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, glm::length(pa[j] - pb[j]));
    }
    return worst;
}

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

std::string errorOf(std::string_view text) {
    Result<BvhClip> r = parseBvh(text);
    return r ? std::string() : r.message();
}

float rotDistance(const quat& a, const quat& b) { return 1.0f - std::fabs(glm::dot(a, b)); }

// A two-joint file with an End Site; `motion` replaces the MOTION section.
std::string smallBvh(const std::string& motion = "MOTION\nFrames: 2\nFrame Time: 0.1\n"
                                                 "1 2 3 10 20 30 40 50 60\n"
                                                 "4 5 6 0 0 0 0 0 0\n") {
    return "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 90 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
           "  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
           "    End Site\n    {\n      OFFSET 0 5 0\n    }\n  }\n}\n" +
           motion;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
    return s;
}

}  // namespace

TEST_CASE("BVH: malformed hierarchies are rejected with the line at fault") {
    struct Case { std::string text; const char* expect; };
    const std::string good = smallBvh();
    const Case cases[] = {
        {"", "BVH line 1: expected HIERARCHY"},
        {"MOTION\n", "expected HIERARCHY"},
        {"HIERARCHY\n", "file ends before any ROOT"},
        {"HIERARCHY\nJOINT a\n{\n", "line 2: JOINT outside any ROOT"},
        {"HIERARCHY\nROOT\n{\n", "line 2: ROOT without a name"},
        {"HIERARCHY\nROOT a\nOFFSET 0 0 0\n", "line 3: expected '{' after joint 'a'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0\n}\n", "line 5: OFFSET of joint 'a' needs 3 finite numbers, found '}'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 x 0\n}\n", "OFFSET of joint 'a' needs 3 finite numbers, found 'x'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 nan 0\n}\n", "needs 3 finite numbers, found 'nan'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 7 Xposition\n}\n", "line 5: CHANNELS count of joint 'a' must be 0 to 6, found '7'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS -1\n}\n", "must be 0 to 6, found '-1'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS three\n}\n", "must be 0 to 6, found 'three'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation\nJOINT b\n", "declares 3 channels but channel 3 is 'JOINT'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 2 Xrotation Wrotation\n}\n", "channel 2 is 'Wrotation'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 2 Xrotation xrotation\n}\n", "lists channel Xrotation twice"},
        {"HIERARCHY\nROOT a\n{\nCHANNELS 0\n}\nMOTION\n", "line 5: joint 'a' has no OFFSET"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nOFFSET 0 0 0\n}\n", "line 5: joint 'a' has two OFFSETs"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nEnd Site\n{\nOFFSET 0 1\n}\n}\n", "End Site OFFSET needs 3 finite numbers"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nEnd Zone\n", "expected 'Site' after 'End'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n}\n}\n", "line 6: unmatched '}'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nROOT b\n", "line 5: ROOT inside joint 'a'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nMOTION\n", "line 5: MOTION before joint 'a' is closed"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nWOBBLE 3\n", "line 5: unexpected 'WOBBLE'"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n}\n", "file ends before the MOTION section"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n", "file ends inside joint 'a'"},
    };
    for (const Case& c : cases) {
        std::string e = errorOf(c.text);
        CAPTURE(c.text);
        CHECK_MESSAGE(contains(e, c.expect), e);
        CHECK(contains(e, "BVH line "));
        CHECK(e.find('\n') == std::string::npos);
    }
    CHECK(errorOf(good).empty());
}

TEST_CASE("BVH: malformed MOTION sections are rejected") {
    struct Case { std::string motion; const char* expect; };
    const Case cases[] = {
        {"MOTION\n", "file ends where \"Frames:\" was expected"},
        {"MOTION\nFrame: 2\n", "expected \"Frames:\" here"},
        {"MOTION\nFrames: two\nFrame Time: 0.1\n", "line 17: Frames: needs a non-negative integer, found 'two'"},
        {"MOTION\nFrames: -1\nFrame Time: 0.1\n", "Frames: needs a non-negative integer"},
        {"MOTION\nFrames: 2.5\nFrame Time: 0.1\n", "Frames: needs a non-negative integer"},
        {"MOTION\nFrames: 99999999999\nFrame Time: 0.1\n", "exceeds the limit"},
        {"MOTION\nFrames: 2\nTime: 0.1\n", "expected \"Frame Time:\" here"},
        {"MOTION\nFrames: 2\nFrame Time: 0\n", "line 18: Frame Time: 0 s is outside"},
        {"MOTION\nFrames: 2\nFrame Time: -0.1\n", "is outside"},
        {"MOTION\nFrames: 2\nFrame Time: nan\n", "Frame Time: needs a finite number"},
        {"MOTION\nFrames: 2\nFrame Time:\n", "line 19: file ends after \"Frame Time:\""},
        {"MOTION\nFrames: 2\nFrame Time: x\n", "Frame Time: needs a finite number"},
        {"MOTION\nFrames: 2\nFrame Time: 0.1 x\n", "line 18: unexpected text after the Frame Time value"},
        {"MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3 4 5 6 7 8\n", "line 19: frame 0 has 8 values, expected 9"},
        {"MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3 4 5 6 7 8 9 10\n", "line 19: frame 0 has 10 values, expected 9"},
        {"MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3 4 5 6 7 8 9\n", "file ends after 1 of the 2 frames"},
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8 9\n", "line 20: more frame data than the 1 frames"},
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4 nan 6 7 8 9\n", "line 19: frame 0, value 5 is not a finite number: 'nan'"},
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4 5 inf 7 8 9\n", "value 6 is not a finite number: 'inf'"},
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4 5 1e39 7 8 9\n", "value 6 is not a finite number"},
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4 5 1.#QNAN 7 8 9\n", "not a finite number: '1.#QNAN'"},
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4 5 6,5 7 8 9\n", "not a finite number: '6,5'"},
    };
    for (const Case& c : cases) {
        std::string e = errorOf(smallBvh(c.motion));
        CAPTURE(c.motion);
        CHECK_MESSAGE(contains(e, c.expect), e);
        CHECK(e.find('\n') == std::string::npos);
    }
}

TEST_CASE("BVH: a file truncated anywhere fails with a line, never crashes") {
    Motion m = randomMotion(3, 5);
    std::string text = *motionToBvh(m);
    size_t lastLine = text.rfind('\n', text.size() - 2) + 1;  // start of the last frame line
    int failures = 0;
    for (size_t cut = 0; cut < text.size(); cut += 3) {
        Result<BvhClip> r = parseBvh(std::string_view(text).substr(0, cut));
        if (cut < lastLine) {
            CAPTURE(cut);
            REQUIRE_FALSE(r);
        }
        if (!r) {
            ++failures;
            CHECK(r.code() == Code::Parse);
            CHECK(contains(r.message(), "BVH line "));
        }
    }
    CHECK(failures > 100);
    // A truncated file of our own skeleton is still an error through readBvh.
    auto path = test::outputDir() / "bvh_truncated.bvh";
    std::ofstream(path, std::ios::binary) << text.substr(0, text.size() / 2);
    Result<Motion> r = readBvh(path);
    CHECK(r.code() == Code::Parse);
    CHECK(contains(r.message(), "bvh_truncated.bvh: BVH line"));
}

TEST_CASE("BVH: randomly corrupted files fail cleanly or give valid motions") {
    const std::string text = *motionToBvh(randomMotion(3, 6));
    std::mt19937 rng(17);
    const std::string alphabet = "0123456789-+.e{}: \t\r\nXYZrotaionpsJOINTEndSite";
    int rejected = 0;
    for (int i = 0; i < 400; ++i) {
        std::string t = text;
        for (int k = 0; k < 1 + i % 4; ++k) t[rng() % t.size()] = alphabet[rng() % alphabet.size()];
        Result<BvhClip> clip = parseBvh(t);
        if (!clip) {
            ++rejected;
            CHECK(clip.code() == Code::Parse);
            continue;
        }
        Result<Motion> m = bvhToMotion(*clip);
        if (m) CHECK(m->validate());
    }
    CHECK(rejected > 100);
}

TEST_CASE("BVH: SMPL conversion rejects foreign skeletons, wrong parents and empty clips") {
    Result<BvhClip> small = parseBvh(smallBvh());
    REQUIRE(small);
    Result<Motion> foreign = bvhToMotion(*small);
    CHECK(foreign.code() == Code::Unsupported);
    CHECK(foreign.message() ==
          "BVH skeleton is not the SMPL skeleton (missing joint pelvis); retargeting foreign skeletons is not supported yet");

    std::string ours = *motionToBvh(randomMotion(2, 1));
    Result<BvhClip> renamed = parseBvh(replaceAll(ours, "JOINT left_elbow", "JOINT left_forearm"));
    REQUIRE(renamed);
    CHECK(contains(bvhToMotion(*renamed).message(), "(missing joint left_elbow)"));

    // Moving spine1 under left_hip keeps the names but breaks the SMPL tree.
    Result<BvhClip> clip = parseBvh(ours);
    REQUIRE(clip);
    BvhClip broken = *clip;
    broken.skel.joints[broken.skel.find("spine1")].parent = broken.skel.find("left_hip");
    CHECK(contains(bvhToMotion(broken).message(), "BVH joint spine1 has parent 'left_hip', but its SMPL parent is pelvis"));

    Result<BvhClip> empty = parseBvh(ours.substr(0, ours.find("Frames:")) + "Frames: 0\nFrame Time: 0.0333333\n");
    REQUIRE_MESSAGE(empty, empty.message());  // a skeleton-only file parses...
    CHECK(empty->numFrames() == 0);
    CHECK(bvhToMotion(*empty).code() == Code::Parse);  // ...but is no motion

    BvhImportOptions badScale;
    badScale.unitScale = -1.0f;
    CHECK(bvhToMotion(*clip, badScale).code() == Code::OutOfRange);
}

TEST_CASE("BVH: export options and invalid motions are rejected") {
    Motion m = randomMotion(2, 1);
    for (const char* order : {"XXY", "XY", "ABC", "XYZW", ""}) {
        BvhExportOptions o;
        o.rotationOrder = order;
        Result<std::string> r = motionToBvh(m, o);
        CHECK(r.code() == Code::InvalidArgument);
    }
    for (float scale : {0.0f, -1.0f, NAN, 1e9f}) {
        BvhExportOptions o;
        o.unitScale = scale;
        CHECK(motionToBvh(m, o).code() == Code::OutOfRange);
    }
    CHECK(motionToBvh(Motion{}).code() == Code::InvalidArgument);
    Motion nan = m;
    nan.frames[1].root.x = NAN;
    CHECK(motionToBvh(nan).code() == Code::InvalidArgument);
    Status s = writeBvh(m, test::outputDir() / "no_such_dir" / "a.bvh");
    CHECK(s.code() == Code::Io);
    CHECK(contains(s.message(), "no_such_dir"));  // names the file
}

TEST_CASE("BVH: Euler angles compose in channel order and decompose for every order") {
    // Channel order Zrotation Xrotation Yrotation means R = Rz * Rx * Ry.
    Result<BvhClip> clip = parseBvh(smallBvh());
    REQUIRE(clip);
    quat root = bvhJointRotation(*clip, 0, 0);
    quat expect = axisAngle(vec3(0, 0, 1), deg2rad(10)) * axisAngle(vec3(1, 0, 0), deg2rad(20)) * axisAngle(vec3(0, 1, 0), deg2rad(30));
    CHECK(rotDistance(root, expect) < 1e-6f);
    quat spine = bvhJointRotation(*clip, 0, 1);  // Zrotation Yrotation Xrotation
    expect = axisAngle(vec3(0, 0, 1), deg2rad(40)) * axisAngle(vec3(0, 1, 0), deg2rad(50)) * axisAngle(vec3(1, 0, 0), deg2rad(60));
    CHECK(rotDistance(spine, expect) < 1e-6f);
    CHECK(bvhJointTranslation(*clip, 0, 0) == vec3(1, 2, 3));   // position channels replace OFFSET
    CHECK(bvhJointTranslation(*clip, 1, 1) == vec3(0, 10, 0));  // no position channels: OFFSET

    std::mt19937 rng(3);
    const char* orders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
    for (const char* name : orders) {
        auto o = parseRotationOrder(name);
        REQUIRE(o);
        std::string orderName = name;
        CAPTURE(orderName);
        for (int i = 0; i < 200; ++i) {
            quat q = randomQuat(rng);
            vec3 e = quatToEulerDegrees(q, *o);
            CHECK(std::fabs(e[1]) <= 90.0f + 1e-4f);
            CHECK(rotDistance(eulerDegreesToQuat(e, *o), q) < 1e-6f);
        }
        // Gimbal lock: middle angle ±90 degrees.
        for (float mid : {90.0f, -90.0f}) {
            quat q = eulerDegreesToQuat(vec3(35.0f, mid, -20.0f), *o);
            vec3 e = quatToEulerDegrees(q, *o);
            CHECK(std::isfinite(e[0]));
            CHECK(rotDistance(eulerDegreesToQuat(e, *o), q) < 1e-6f);
        }
    }
    CHECK(parseRotationOrder("zxy") == parseRotationOrder("ZXY"));
}

TEST_CASE("BVH: export -> import keeps joint positions for every rotation order and unit") {
    Motion m = randomMotion(25, 42);
    for (int j = 1; j < kNumJoints; ++j) m.skeleton.offsets[j] *= 0.93f;  // a non-default body
    const char* orders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
    for (const char* order : orders) {
        for (float scale : {1.0f, 100.0f}) {
            std::string orderName = order;
            CAPTURE(orderName);
            CAPTURE(scale);
            BvhExportOptions o;
            o.rotationOrder = order;
            o.unitScale = scale;
            Result<std::string> text = motionToBvh(m, o);
            REQUIRE_MESSAGE(text, text.message());
            Result<BvhClip> clip = parseBvh(*text);
            REQUIRE_MESSAGE(clip, clip.message());
            CHECK(clip->skel.joints.size() == kNumJoints);
            CHECK(clip->skel.numChannels == 6 + 3 * (kNumJoints - 1));
            CHECK(clip->fps() == 30.0f);
            // Root convention: OFFSET = rest pelvis, position channels = Pose.root (both scaled).
            CHECK(glm::length(clip->skel.joints[0].offset - m.skeleton.offsets[0] * scale) < 1e-5f * scale);
            CHECK(glm::length(bvhJointTranslation(*clip, 7, 0) - m.frames[7].root * scale) < 1e-5f * scale);
            // End Sites on the five leaves, the head's 0.2 m up.
            int ends = 0;
            for (const BvhJoint& j : clip->skel.joints) ends += static_cast<int>(j.endSites.size());
            CHECK(ends == 5);
            REQUIRE(clip->skel.joints[clip->skel.find("head")].endSites.size() == 1);
            CHECK(clip->skel.joints[clip->skel.find("head")].endSites[0].y == doctest::Approx(0.2f * scale));

            Result<Motion> back = bvhToMotion(*clip);  // unit detected from the skeleton height
            REQUIRE_MESSAGE(back, back.message());
            CHECK(back->fps == 30.0f);
            REQUIRE(back->numFrames() == m.numFrames());
            CHECK(maxPositionError(m, *back) < 1e-5f);
            for (int j = 0; j < kNumJoints; ++j) CHECK(glm::length(back->skeleton.offsets[j] - m.skeleton.offsets[j]) < 1e-6f);
        }
    }
    // The explicit unit overrides detection.
    BvhExportOptions cm;
    cm.unitScale = 100.0f;
    BvhImportOptions asMetres;
    asMetres.unitScale = 1.0f;
    Result<Motion> huge = bvhToMotion(*parseBvh(*motionToBvh(m, cm)), asMetres);
    REQUIRE(huge);
    CHECK(huge->frames[0].root.y == doctest::Approx(m.frames[0].root.y * 100.0f).epsilon(1e-5));
}

TEST_CASE("BVH: files round trip through writeBvh/readBvh, with CRLF and odd whitespace") {
    Motion m = randomMotion(12, 8);
    auto path = test::outputDir() / "bvh_roundtrip.bvh";
    REQUIRE(writeBvh(m, path));
    Result<Motion> back = readBvh(path);
    REQUIRE_MESSAGE(back, back.message());
    CHECK(maxPositionError(m, *back) < 1e-5f);

    std::string text = *motionToBvh(m);
    std::string crlf = replaceAll(text, "\n", "\r\n");
    Result<BvhClip> a = parseBvh(crlf);
    REQUIRE_MESSAGE(a, a.message());
    Result<Motion> ma = bvhToMotion(*a);
    REQUIRE(ma);
    CHECK(maxPositionError(m, *ma) < 1e-5f);
    // Lowercase keywords, tabs and spaces mixed, values wrapped oddly within lines, old Mac CR.
    std::string odd = replaceAll(replaceAll(replaceAll(text, "\t", " \t "), "JOINT", "joint"), "End Site", "end  site");
    odd = replaceAll(replaceAll(odd, "Frame Time:", "frame time :"), "HIERARCHY", "hierarchy");
    odd = replaceAll(replaceAll(odd, " ", "  "), "\n", "\r");
    Result<BvhClip> b = parseBvh(odd);
    REQUIRE_MESSAGE(b, b.message());
    Result<Motion> mb = bvhToMotion(*b);
    REQUIRE(mb);
    CHECK(maxPositionError(m, *mb) < 1e-5f);
    // Joint names are matched case-insensitively.
    Result<BvhClip> upper = parseBvh(replaceAll(replaceAll(text, "left_knee", "LEFT_KNEE"), "ROOT pelvis", "ROOT Pelvis"));
    REQUIRE(upper);
    CHECK(bvhToMotion(*upper));
}

TEST_CASE("BVH: 6 channels per joint, names with spaces, several roots") {
    const std::string text =
        "HIERARCHY\r\nROOT joint_Root\r\n{\r\n\tOFFSET 0 0 0\r\n"
        "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n"
        "\tJOINT Left Up Leg{\r\n\t\tOFFSET 10 -5 0\r\n"
        "\t\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\r\n"
        "\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 -40 0\r\n\t\t}\r\n\t}\r\n}\r\n"
        "ROOT Prop\r\n{\r\n\tOFFSET 1 1 1\r\n\tCHANNELS 0\r\n}\r\n"
        "MOTION\r\nFrames:2\r\nFrame Time: .0083333\r\n"
        "0 90 0 0 0 0 11 -5 0.5 90 0 0\r\n"
        "1 90 0 0 0 0 10 -5 0 0 0 0\r\n\r\n";
    Result<BvhClip> r = parseBvh(text);
    REQUIRE_MESSAGE(r, r.message());
    const BvhSkeletonData& sk = r->skel;
    REQUIRE(sk.joints.size() == 3);
    CHECK(sk.joints[1].name == "Left Up Leg");
    CHECK(sk.joints[1].parent == 0);
    CHECK(sk.joints[2].parent == -1);
    CHECK(sk.joints[1].channels.size() == 6);
    CHECK(sk.joints[1].channels[3] == BvhChannel::Yrotation);
    CHECK(sk.joints[1].firstChannel == 6);
    CHECK(sk.numChannels == 12);
    CHECK(sk.find("left up leg") == 1);
    REQUIRE(sk.joints[1].endSites.size() == 1);
    CHECK(sk.joints[1].endSites[0] == vec3(0, -40, 0));
    CHECK(r->fps() == 120.0f);
    CHECK(bvhJointTranslation(*r, 0, 1) == vec3(11, -5, 0.5f));
    CHECK(rotDistance(bvhJointRotation(*r, 0, 1), axisAngle(vec3(0, 1, 0), kPi / 2)) < 1e-6f);
    CHECK(r->skel.restPositions()[1] == vec3(10, -5, 0));

    // Our SMPL skeleton with 6 channels on every joint: non-root positions are ignored.
    Motion m = randomMotion(4, 9);
    std::string ours = *motionToBvh(m);
    std::istringstream in(ours);
    std::string line, six;
    bool inMotion = false;
    while (std::getline(in, line)) {
        if (line == "MOTION") inMotion = true;
        bool values = inMotion && !line.empty() && (std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-');
        if (!inMotion && line.find("CHANNELS 3") != std::string::npos) {
            line.replace(line.find("CHANNELS 3"), 10, "CHANNELS 6 Xposition Yposition Zposition");
        } else if (values) {
            // 3 position values (deliberately wrong bone lengths) before each joint's angles.
            std::istringstream vals(line);
            std::vector<std::string> v((std::istream_iterator<std::string>(vals)), std::istream_iterator<std::string>());
            REQUIRE(v.size() == 6 + 3 * (kNumJoints - 1));
            line = v[0] + " " + v[1] + " " + v[2] + " " + v[3] + " " + v[4] + " " + v[5];
            for (size_t k = 6; k < v.size(); k += 3) line += " 7 7 7 " + v[k] + " " + v[k + 1] + " " + v[k + 2];
        }
        six += line + "\n";
    }
    Result<BvhClip> sixClip = parseBvh(six);
    REQUIRE_MESSAGE(sixClip, sixClip.message());
    CHECK(sixClip->skel.numChannels == 6 * kNumJoints);
    Result<Motion> back = bvhToMotion(*sixClip);
    REQUIRE_MESSAGE(back, back.message());
    CHECK(maxPositionError(m, *back) < 1e-5f);
}

TEST_CASE("BVH: a 120 fps file is resampled to 30 fps over the same duration") {
    const int frames = 241;  // 2 s at 120 fps
    Motion m;
    m.fps = 120.0f;
    for (int f = 0; f < frames; ++f) {
        float t = f / 120.0f;
        Pose p;
        p.root = vec3(0.0f, 0.95f, 1.3f * t);
        p.rot[LeftKnee] = axisAngle(vec3(1, 0, 0), 0.8f * std::sin(6.0f * t));
        p.rot[Pelvis] = axisAngle(vec3(0, 1, 0), 0.5f * t);
        m.frames.push_back(p);
    }
    Result<Motion> back = bvhToMotion(*parseBvh(*motionToBvh(m)));
    REQUIRE_MESSAGE(back, back.message());
    CHECK(back->fps == 30.0f);
    CHECK(back->numFrames() == 61);
    CHECK(back->duration() == doctest::Approx(m.duration()).epsilon(1e-6));
    for (int f = 0; f < back->numFrames(); ++f) {
        JointPositions a = jointPositions(back->skeleton, back->frames[f]);
        JointPositions b = jointPositions(m.skeleton, m.frames[4 * f]);
        for (int j = 0; j < kNumJoints; ++j) CHECK(glm::length(a[j] - b[j]) < 1e-4f);
    }
    BvhImportOptions keep;
    keep.targetFps = 0.0f;
    Result<Motion> kept = bvhToMotion(*parseBvh(*motionToBvh(m)), keep);
    REQUIRE(kept);
    CHECK(kept->fps == 120.0f);
    CHECK(kept->numFrames() == frames);
}

TEST_CASE("BVH: real CMU and Bandai Namco files parse; their skeletons are reported as foreign") {
    auto data = test::sharedDataDir();
    if (!data || !std::filesystem::is_directory(*data / "bvh")) {
        MESSAGE("skipped: ../shared/data/bvh is absent");
        return;
    }
    // index.tsv gives each file's frame count and rate.
    std::map<std::string, std::pair<int, float>> index;
    std::ifstream idx(*data / "bvh" / "index.tsv");
    std::string line;
    std::getline(idx, line);
    while (std::getline(idx, line)) {
        std::vector<std::string> cols;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, '\t');) cols.push_back(c);
        if (cols.size() >= 11) index[cols[0]] = {std::stoi(cols[8]), std::stof(cols[9])};
    }
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(*data / "bvh")) {
        if (e.path().extension() != ".bvh") continue;
        ++files;
        std::ifstream in(e.path(), std::ios::binary);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        Result<BvhClip> clip = parseBvh(text);
        CAPTURE(e.path().filename().string());
        REQUIRE_MESSAGE(clip, clip.message());
        CHECK(clip->skel.joints.size() >= 20);
        if (auto it = index.find(e.path().filename().string()); it != index.end()) {
            CHECK(clip->numFrames() == it->second.first);
            CHECK(clip->fps() == doctest::Approx(it->second.second));
        }
        Result<Motion> m = readBvh(e.path());
        REQUIRE_FALSE(m);
        CHECK(contains(m.message(), "BVH skeleton is not the SMPL skeleton (missing joint"));
    }
    CHECK(files >= 10);
}
