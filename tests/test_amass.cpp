// AMASS-style SMPL(+H) .npz import/export (DESIGN §3, §4.7).
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "core/io/amass_npz.h"
#include "core/io/motion_file.h"
#include "core/format/npz.h"
#include "core/motion/demo_motion.h"
#include "core/motion/kinematics.h"
#include "support.h"

using namespace mar;

namespace {

// A synthetic AMASS capture in Z up: standing upright (rot0 = heading * Rx(+90°)), raising the
// left arm (left_shoulder about its local +Z, which lifts +X towards +Y in SMPL's template).
struct Synth {
    int frames = 121;
    double fps = 120.0;
    int width = 156;
    double headingZ = 0.0;     // extra rotation about world +Z (radians)
    vec3 pelvisZup{0.3f, 0.2f, 0.95f};
    const char* rateKey = "mocap_framerate";
    bool genderBytes = false;
};

NpzArchive synthArchive(const Synth& s) {
    std::vector<double> poses(size_t(s.frames) * s.width, 0.0), trans(size_t(s.frames) * 3);
    quat up = axisAngle(vec3(1, 0, 0), kPi / 2);
    quat root = axisAngle(vec3(0, 0, 1), float(s.headingZ)) * up;
    vec3 rv0 = toRotationVector(root);
    for (int f = 0; f < s.frames; ++f) {
        double t = f / s.fps;
        for (int c = 0; c < 3; ++c) poses[size_t(f) * s.width + c] = rv0[c];
        poses[size_t(f) * s.width + 16 * 3 + 2] = 1.4 * t / ((s.frames - 1) / s.fps);  // up to ~80°
        vec3 tr = s.pelvisZup - kAmassDefaultJ0;
        for (int c = 0; c < 3; ++c) trans[size_t(f) * 3 + c] = tr[c];
    }
    NpzArchive a;
    a["poses"] = NpyArray::fromDoubles({size_t(s.frames), size_t(s.width)}, poses);
    a["trans"] = NpyArray::fromDoubles({size_t(s.frames), 3}, trans);
    a[s.rateKey] = NpyArray::fromDoubles({}, {s.fps});
    a["betas"] = NpyArray::fromDoubles({16}, std::vector<double>(16, 0.0));
    a["gender"] = s.genderBytes ? NpyArray::fromBytes("male") : NpyArray::fromString("female");
    return a;
}

std::filesystem::path writeArchive(const std::string& name, const NpzArchive& a) {
    auto p = test::outputDir() / name;
    REQUIRE(writeNpz(p, a, true));
    return p;
}

}  // namespace

TEST_CASE("AMASS import rejects invalid and hostile files") {
    CHECK(readAmassNpz(test::outputDir() / "no_such_amass.npz").code() == Code::Io);
    {
        auto p = test::outputDir() / "amass_not_zip.npz";
        std::ofstream(p) << "definitely not a zip archive";
        CHECK(readAmassNpz(p).code() == Code::Corrupt);
    }
    Synth s;
    auto expectError = [&](const std::string& name, NpzArchive a, const char* needle) {
        auto r = readAmassNpz(writeArchive(name, a));
        REQUIRE_FALSE(r);
        CHECK_MESSAGE(r.message().find(needle) != std::string::npos, r.message());
    };
    {
        NpzArchive a = synthArchive(s);
        a.erase("poses");
        expectError("amass_no_poses.npz", a, "poses");
    }
    {
        NpzArchive a = synthArchive(s);
        a.erase("trans");
        expectError("amass_no_trans.npz", a, "trans");
    }
    {
        NpzArchive a = synthArchive(s);
        a["poses"] = NpyArray::fromDoubles({10, 10}, std::vector<double>(100, 0.0));
        expectError("amass_bad_width.npz", a, "poses");
    }
    {
        NpzArchive a = synthArchive(s);
        a["trans"] = NpyArray::fromDoubles({5, 3}, std::vector<double>(15, 0.0));
        expectError("amass_trans_count.npz", a, "trans");
    }
    {
        NpzArchive a = synthArchive(s);
        a.erase("mocap_framerate");
        expectError("amass_no_rate.npz", a, "frame rate");
    }
    {
        NpzArchive a = synthArchive(s);
        a["mocap_framerate"] = NpyArray::fromDoubles({}, {0.0});
        expectError("amass_zero_rate.npz", a, "frame rate");
    }
    {
        NpzArchive a = synthArchive(s);
        a["mocap_framerate"] = NpyArray::fromDoubles({}, {0.01});  // 121 frames = 3.3 hours
        expectError("amass_too_long.npz", a, "hour");
    }
    {
        NpzArchive a = synthArchive(s);
        auto v = a["poses"].toDoubles();
        REQUIRE(v);
        (*v)[5 * 156 + 7] = std::numeric_limits<double>::quiet_NaN();
        a["poses"] = NpyArray::fromDoubles({121, 156}, *v);
        expectError("amass_nan.npz", a, "frame 5");
    }
    {
        NpzArchive a = synthArchive(s);
        auto v = a["trans"].toDoubles();
        REQUIRE(v);
        (*v)[3] = std::numeric_limits<double>::infinity();
        a["trans"] = NpyArray::fromDoubles({121, 3}, *v);
        expectError("amass_inf_trans.npz", a, "trans");
    }
    {
        NpzArchive a = synthArchive(s);
        a["poses"] = NpyArray::fromString("not numbers");
        expectError("amass_string_poses.npz", a, "poses");
    }
    Motion none;
    CHECK_FALSE(writeAmassNpz(none, test::outputDir() / "amass_empty.npz"));
}

TEST_CASE("AMASS export layout and exact round trip") {
    Motion m = demoMotion(2.0f);
    auto p = test::outputDir() / "amass_roundtrip.npz";
    REQUIRE(writeAmassNpz(m, p));
    auto arc = readNpz(p);
    REQUIRE(arc);
    const NpzArchive& a = *arc;
    REQUIRE(a.count("poses"));
    CHECK(a.at("poses").dtype == "f8");
    CHECK(a.at("poses").shape == std::vector<size_t>{size_t(m.numFrames()), 156});
    CHECK(a.at("trans").shape == std::vector<size_t>{size_t(m.numFrames()), 3});
    CHECK(a.at("betas").shape == std::vector<size_t>{16});
    CHECK(a.at("mocap_framerate").toDoubles()->at(0) == doctest::Approx(30.0));
    CHECK(a.at("gender").kind == 'U');
    CHECK(*a.at("gender").asString() == "neutral");
    auto poses = a.at("poses").toDoubles();
    REQUIRE(poses);
    double handSum = 0.0;
    for (int f = 0; f < m.numFrames(); ++f)
        for (int c = 22 * 3; c < 156; ++c) handSum += std::abs((*poses)[size_t(f) * 156 + c]);
    CHECK(handSum == 0.0);
    // Z up in the file: the pelvis height is trans.z + J0.z.
    auto trans = a.at("trans").toDoubles();
    REQUIRE(trans);
    CHECK((*trans)[2] + kAmassDefaultJ0.z == doctest::Approx(m.frames[0].root.y).epsilon(1e-5));

    auto back = readAmassNpz(p);
    REQUIRE_MESSAGE(back, back.message());
    REQUIRE(back->numFrames() == m.numFrames());
    CHECK(back->fps == 30.0f);
    double worst = 0.0;
    for (int f = 0; f < m.numFrames(); ++f) {
        auto x = jointPositions(m.skeleton, m.frames[f]);
        auto y = jointPositions(back->skeleton, back->frames[f]);
        for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, double(glm::length(x[j] - y[j])));
    }
    CHECK(worst < 1e-4);

    // Through the extension registry.
    auto p2 = test::outputDir() / "amass_registry.npz";
    REQUIRE(writeMotionFile(m, p2));
    auto back2 = readMotionFile(p2);
    REQUIRE_MESSAGE(back2, back2.message());
    CHECK(back2->numFrames() == m.numFrames());
}

TEST_CASE("AMASS Z-up 120 fps capture imports Y-up at 30 fps, left stays left") {
    // Upright AMASS body (rot0 = Rx(+90°)) faces -Y in Z up -> +Z here, left = +X.
    Synth s;
    auto r = readAmassNpz(writeArchive("amass_synth.npz", synthArchive(s)));
    REQUIRE_MESSAGE(r, r.message());
    const Motion& m = *r;
    CHECK(m.fps == 30.0f);
    CHECK(m.numFrames() == 31);  // 121 frames at 120 fps = 1 s
    CHECK(m.duration() == doctest::Approx(1.0));
    // root = R (trans + J0) with R = Rx(-90°): (x, y, z) -> (x, z, -y).
    CHECK(m.frames[0].root.x == doctest::Approx(0.3));
    CHECK(m.frames[0].root.y == doctest::Approx(0.95));
    CHECK(m.frames[0].root.z == doctest::Approx(-0.2));
    CHECK(std::abs(headingOf(m.frames[0].rot[0])) < 1e-3);
    // Upright: the pelvis' local up stays world up.
    CHECK(glm::dot(m.frames[0].rot[0] * vec3(0, 1, 0), vec3(0, 1, 0)) > 0.999f);
    auto first = jointPositions(m.skeleton, m.frames.front());
    auto last = jointPositions(m.skeleton, m.frames.back());
    for (int j : {LeftAnkle, RightAnkle, LeftFoot, RightFoot}) {
        CHECK(first[j].y > -0.05f);
        CHECK(first[j].y < 0.15f);
    }
    CHECK(first[Head].y > first[Pelvis].y + 0.4f);
    // The left arm rises on our +X side; the right arm stays down at shoulder height.
    CHECK(last[LeftWrist].x > last[Pelvis].x + 0.1f);
    CHECK(last[LeftWrist].y > last[LeftShoulder].y + 0.3f);
    CHECK(std::abs(last[RightWrist].y - last[RightShoulder].y) < 0.05f);
    CHECK(last[RightWrist].x < last[Pelvis].x - 0.3f);
    // Halfway in time, the raise is halfway (resampled by time, not by stride).
    Pose mid = m.frames[15];
    CHECK(toRotationVector(mid.rot[LeftShoulder]).z == doctest::Approx(0.7).epsilon(0.02));
}

TEST_CASE("AMASS heading is kept; variants of the layout") {
    // Facing +Y in Z up maps to facing -Z here; the character's left is then world -X.
    Synth s;
    s.headingZ = kPi;
    s.width = 72;  // SMPL 24-joint layout
    s.rateKey = "mocap_frame_rate";
    s.genderBytes = true;
    s.fps = 60.0;
    s.frames = 61;
    auto r = readAmassNpz(writeArchive("amass_synth_plusY.npz", synthArchive(s)));
    REQUIRE_MESSAGE(r, r.message());
    CHECK(r->numFrames() == 31);
    CHECK(std::abs(std::abs(headingOf(r->frames[0].rot[0])) - kPi) < 1e-3);
    auto last = jointPositions(r->skeleton, r->frames.back());
    CHECK(last[LeftWrist].x < last[Pelvis].x - 0.1f);
    CHECK(last[LeftWrist].y > last[LeftShoulder].y + 0.3f);

    Synth s66;
    s66.width = 66;
    s66.rateKey = "fps";
    s66.fps = 30.0;
    s66.frames = 10;
    auto r66 = readAmassNpz(writeArchive("amass_synth_66.npz", synthArchive(s66)));
    REQUIRE_MESSAGE(r66, r66.message());
    CHECK(r66->numFrames() == 10);
}
