// Motion metrics: invalid inputs first, then properties a user would check by hand (a still
// body, a 1 m/s walk line, a 90 degree turn, a one-frame pop, a sliding foot, a reversed knee),
// the JSON shape, TEACH transitions, synthesized actions and speed on a long motion.
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/compose/teach.h"
#include "core/metrics/metrics.h"
#include "core/motion/kinematics.h"
#include "core/rig/anatomy.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::metrics;

namespace {

Motion still(int n) {
    Motion m;
    m.frames.assign(static_cast<size_t>(n), Pose::rest(m.skeleton));
    return m;
}

MotionMetrics metricsOrDie(const Motion& m, const MetricsOptions& opt = {}) {
    auto r = computeMetrics(m, opt);
    REQUIRE_MESSAGE(r, r.message());
    return *r;
}

}  // namespace

TEST_CASE("invalid motions and options are rejected with a reason") {
    Motion empty;
    auto r = computeMetrics(empty);
    REQUIRE_FALSE(r);
    CHECK(r.message().find("no frames") != std::string::npos);

    Motion badFps = still(10);
    badFps.fps = 0.0f;
    CHECK_FALSE(computeMetrics(badFps));

    Motion nan = still(10);
    nan.frames[4].rot[LeftElbow] = quat(NAN, 0, 0, 0);
    r = computeMetrics(nan);
    REQUIRE_FALSE(r);
    CHECK(r.message().find("not finite") != std::string::npos);

    Motion nanRoot = still(10);
    nanRoot.frames[2].root.y = INFINITY;
    CHECK_FALSE(computeMetrics(nanRoot));

    Motion m = still(10);
    MetricsOptions opt;
    opt.boundaries = {0};  // a boundary is the first frame of the next action: frame 0 has no previous
    CHECK_FALSE(computeMetrics(m, opt));
    opt.boundaries = {10};
    r = computeMetrics(m, opt);
    REQUIRE_FALSE(r);
    CHECK(r.message().find("outside 1..9") != std::string::npos);
    opt.boundaries = {-3};
    CHECK_FALSE(computeMetrics(m, opt));
    opt.boundaries = {};
    opt.window = -1;
    CHECK_FALSE(computeMetrics(m, opt));
    opt.window = 8;
    opt.maxLimitMessages = -1;
    CHECK_FALSE(computeMetrics(m, opt));
    opt.maxLimitMessages = 5;

    Motion shorter = still(9);
    opt.unblended = &shorter;
    r = computeMetrics(m, opt);
    REQUIRE_FALSE(r);
    CHECK(r.message().find("unblended") != std::string::npos);
    opt.unblended = &nan;
    CHECK_FALSE(computeMetrics(m, opt));

    Motion one = still(1);
    MetricsOptions b1;
    b1.boundaries = {1};
    CHECK_FALSE(computeMetrics(one, b1));

    CHECK(transitionDistanceAt(m, 0) == 0.0f);  // out of range: 0, not a read past the end
    CHECK(transitionDistanceAt(m, 10) == 0.0f);
    CHECK(transitionDistanceAt(empty, 1) == 0.0f);
}

TEST_CASE("a single frame is valid and measures nothing moving") {
    MotionMetrics mm = metricsOrDie(still(1));
    CHECK(mm.frames == 1);
    CHECK(mm.duration == 0.0f);
    CHECK(mm.root.pathLength == 0.0f);
    CHECK(mm.root.meanSpeed == 0.0f);
    CHECK(mm.rootLinearSpeed == 0.0f);
    CHECK(mm.peakAccel.joint == -1);
    CHECK(mm.peakJerk.joint == -1);
    for (float a : mm.partAngularSpeed) CHECK(a == 0.0f);
    // Both renderings cope with the empty peaks.
    CHECK(nlohmann::json::parse(metricsToJson(mm))["dynamics"]["peak_jerk_mps3"]["joint"].is_null());
    CHECK(metricsToText(mm).find("1 frames") != std::string::npos);
}

TEST_CASE("standing still: no slide, no speed, no activity, feet in contact") {
    MotionMetrics mm = metricsOrDie(still(60));
    CHECK(mm.frames == 60);
    CHECK(mm.fps == 30.0f);
    CHECK(mm.duration == doctest::Approx(59.0f / 30.0f));
    CHECK(mm.feet.detected);
    CHECK(mm.feet.slidePerFrame == doctest::Approx(0.0f));
    CHECK(mm.feet.contactRatio[0] == doctest::Approx(1.0f));
    CHECK(mm.feet.contactRatio[1] == doctest::Approx(1.0f));
    CHECK(mm.feet.framesBelowFloor == 0);
    CHECK(mm.root.pathLength == doctest::Approx(0.0f));
    CHECK(mm.root.maxSpeed == doctest::Approx(0.0f));
    CHECK(mm.root.cruiseSpeed == 0.0f);
    CHECK(mm.rootLinearSpeed == doctest::Approx(0.0f));
    CHECK(mm.root.headingChange == doctest::Approx(0.0f));
    CHECK(mm.peakJerk.value == doctest::Approx(0.0f));
    for (float a : mm.partAngularSpeed) CHECK(a == doctest::Approx(0.0f));
    CHECK(mm.limits.violations == 0);
}

TEST_CASE("a root moving at 1 m/s for 3 s: path 3 m, mean and max speed 1 m/s") {
    Motion m = still(91);
    for (int f = 0; f < m.numFrames(); ++f) m.frames[f].root.z += f / 30.0f;
    MotionMetrics mm = metricsOrDie(m);
    CHECK(mm.duration == doctest::Approx(3.0f));
    CHECK(mm.root.pathLength == doctest::Approx(3.0f).epsilon(1e-4));
    CHECK(mm.root.meanSpeed == doctest::Approx(1.0f).epsilon(1e-4));
    CHECK(mm.root.maxSpeed == doctest::Approx(1.0f).epsilon(1e-3));
    CHECK(mm.root.cruiseSpeed == doctest::Approx(1.0f).epsilon(1e-3));
    CHECK(mm.root.netDisplacement == doctest::Approx(3.0f).epsilon(1e-4));
    CHECK(mm.root.displacement.z == doctest::Approx(3.0f).epsilon(1e-4));
    CHECK(mm.rootLinearSpeed == doctest::Approx(1.0f).epsilon(1e-4));
    CHECK(mm.root.headingChange == doctest::Approx(0.0f));
    // Constant velocity: no acceleration anywhere. The pelvis rotation does not change either.
    CHECK(mm.peakAccel.value < 1e-2f);
    CHECK(mm.partAngularSpeed[static_cast<int>(Part::Root)] == doctest::Approx(0.0f));
}

TEST_CASE("heading: a turn to the left reports +90, to the right -90, beyond 180 unwrapped") {
    auto turning = [](float totalDeg) {
        Motion m = still(61);
        for (int f = 0; f < m.numFrames(); ++f) m.frames[f].rot[Pelvis] = yawRotation(deg2rad(totalDeg * f / 60.0f));
        return metricsOrDie(m);
    };
    MotionMetrics left = turning(90.0f);
    CHECK(left.root.headingStart == doctest::Approx(0.0f));
    CHECK(left.root.headingEnd == doctest::Approx(90.0f).epsilon(1e-3));
    CHECK(left.root.headingChange == doctest::Approx(90.0f).epsilon(1e-3));
    // 90 degrees over 2 s: the pelvis turns at 45 deg/s.
    CHECK(left.partAngularSpeed[static_cast<int>(Part::Root)] == doctest::Approx(45.0f).epsilon(1e-2));
    CHECK(left.partAngularSpeed[static_cast<int>(Part::LeftArm)] == doctest::Approx(0.0f));

    CHECK(turning(-90.0f).root.headingChange == doctest::Approx(-90.0f).epsilon(1e-3));
    MotionMetrics spin = turning(450.0f);
    CHECK(spin.root.headingChange == doctest::Approx(450.0f).epsilon(1e-3));
    CHECK(spin.root.headingEnd == doctest::Approx(90.0f).epsilon(1e-3));
}

TEST_CASE("a one-frame pop of 10 cm: peak jerk at the pop, transition distance 0.1 m at it") {
    const int k = 30;
    Motion m = still(61);
    m.frames[k].root.x += 0.1f;
    MetricsOptions opt;
    opt.boundaries = {k, 50};
    MotionMetrics mm = metricsOrDie(m, opt);
    CHECK(std::abs(mm.peakJerk.frame - k) <= 1);
    // Third difference of a 0.1 m spike: 3 * 0.1 m * 30^3.
    CHECK(mm.peakJerk.value == doctest::Approx(3 * 0.1f * 27000.0f).epsilon(1e-3));
    CHECK(mm.peakAccel.frame == k);
    CHECK(mm.peakAccel.value == doctest::Approx(2 * 0.1f * 900.0f).epsilon(1e-3));
    REQUIRE(mm.boundaries.size() == 2);
    // Every joint moved by 10 cm: (24 moved joints / 24) * 0.1.
    CHECK(mm.boundaries[0].frame == k);
    CHECK(mm.boundaries[0].transitionDistanceAfter == doctest::Approx(0.1f).epsilon(1e-3));
    CHECK_FALSE(mm.boundaries[0].transitionDistanceBefore);
    CHECK(std::abs(mm.boundaries[0].jerk.frame - k) <= 1);
    CHECK(mm.boundaries[0].jerk.value == doctest::Approx(mm.peakJerk.value));
    // Far from the pop (outside the window), nothing happens.
    CHECK(mm.boundaries[1].transitionDistanceAfter == doctest::Approx(0.0f));
    CHECK(mm.boundaries[1].jerk.value == doctest::Approx(0.0f));
}

TEST_CASE("a pop that moves only the left hand counts as 1/24 of its displacement") {
    const int k = 20;
    Motion m = still(40);
    for (int f = k; f < m.numFrames(); ++f) m.frames[f].rot[LeftWrist] = axisAngle(vec3(0, 0, 1), deg2rad(60.0f));
    auto a = jointPositions(m.skeleton, m.frames[k - 1]), b = jointPositions(m.skeleton, m.frames[k]);
    int moved = 0;
    for (int j = 0; j < kNumJoints; ++j) moved += glm::length(a[j] - b[j]) > 1e-6f ? 1 : 0;
    REQUIRE(moved == 1);
    float handMove = glm::length(a[LeftHand] - b[LeftHand]);
    REQUIRE(handMove > 0.02f);
    MetricsOptions opt;
    opt.boundaries = {k};
    MotionMetrics mm = metricsOrDie(m, opt);
    CHECK(mm.boundaries[0].transitionDistanceAfter == doctest::Approx(handMove / 24.0f).epsilon(1e-3));
    CHECK(mm.boundaries[0].jerk.joint == LeftHand);
    CHECK(mm.peakJerk.joint == LeftHand);
    // The step shows as jerk centred on the boundary (frames k-1 -> k).
    CHECK(mm.peakJerk.frame == k);
}

TEST_CASE("the unblended motion gives the distance before the blend") {
    Motion blended = still(40), unblended = still(40);
    for (int f = 20; f < 40; ++f) unblended.frames[f].root.z += 0.2f;
    for (int f = 20; f < 40; ++f) blended.frames[f].root.z += 0.2f * std::min(1.0f, (f - 19) / 8.0f);
    MetricsOptions opt;
    opt.boundaries = {20};
    opt.unblended = &unblended;
    MotionMetrics mm = metricsOrDie(blended, opt);
    REQUIRE(mm.boundaries.size() == 1);
    REQUIRE(mm.boundaries[0].transitionDistanceBefore);
    CHECK(*mm.boundaries[0].transitionDistanceBefore == doctest::Approx(0.2f).epsilon(1e-3));
    CHECK(mm.boundaries[0].transitionDistanceAfter == doctest::Approx(0.025f).epsilon(1e-3));
    std::string text = metricsToText(mm);
    CHECK(text.find("0.107") != std::string::npos);  // TEACH's figures printed next to ours
    CHECK(text.find("0.151") != std::string::npos);
    CHECK(text.find("0.200") != std::string::npos);
    CHECK(text.find("0.025") != std::string::npos);
}

TEST_CASE("a TEACH append: before/after distances match appendTeach's own report") {
    Motion walk = test::synthOrDie(test::spec("walk"));
    Motion wave = test::synthOrDie(test::spec("wave"));
    Motion blended = walk, unblended = walk;
    compose::AppendReport rep = compose::appendTeach(blended, wave);
    compose::appendTeach(unblended, wave, 0);
    REQUIRE(blended.numFrames() == unblended.numFrames());
    MetricsOptions opt;
    opt.boundaries = {rep.boundaryFrame};
    opt.unblended = &unblended;
    MotionMetrics mm = metricsOrDie(blended, opt);
    REQUIRE(mm.boundaries.size() == 1);
    CHECK(mm.boundaries[0].transitionDistanceAfter == doctest::Approx(rep.distanceAfter).epsilon(1e-4));
    CHECK(*mm.boundaries[0].transitionDistanceBefore == doctest::Approx(rep.distanceBefore).epsilon(1e-4));
    CHECK(mm.boundaries[0].transitionDistanceAfter <= *mm.boundaries[0].transitionDistanceBefore + 1e-4f);
}

TEST_CASE("a foot sliding 1 cm per frame while on the floor shows ~1 cm/frame of slide") {
    Motion m = still(60);
    for (int f = 0; f < m.numFrames(); ++f) m.frames[f].root.x += 0.01f * f;  // the whole body skates
    MotionMetrics detected = metricsOrDie(m);
    CHECK(detected.feet.detected);
    CHECK(detected.feet.contactRatio[0] > 0.9f);
    CHECK(detected.feet.slidePerFrame == doctest::Approx(0.01f).epsilon(0.02));
    CHECK(detected.feet.slidePerSecond == doctest::Approx(0.3f).epsilon(0.02));

    // The motion's own contact flags are used when present: only the left foot claims contact.
    m.contacts.assign(m.frames.size(), FootContact{true, false});
    MotionMetrics flagged = metricsOrDie(m);
    CHECK_FALSE(flagged.feet.detected);
    CHECK(flagged.feet.contactRatio[0] == doctest::Approx(1.0f));
    CHECK(flagged.feet.contactRatio[1] == doctest::Approx(0.0f));
    CHECK(flagged.feet.slidePerFrame == doctest::Approx(0.01f).epsilon(0.02));

    // A foot in the air is no contact and no slide.
    Motion lifted = still(60);
    for (int f = 0; f < lifted.numFrames(); ++f) lifted.frames[f].root += vec3(0.01f * f, 0.3f, 0.0f);
    MotionMetrics air = metricsOrDie(lifted);
    CHECK(air.feet.contactRatio[0] == 0.0f);
    CHECK(air.feet.slidePerFrame == 0.0f);
}

TEST_CASE("ground penetration: depth and frames below -1 cm") {
    Motion m = still(30);
    for (int f = 10; f < 15; ++f) m.frames[f].root.y -= 0.05f;
    for (int f = 15; f < 20; ++f) m.frames[f].root.y -= 0.005f;  // within the 1 cm tolerance
    MotionMetrics mm = metricsOrDie(m);
    CHECK(mm.feet.maxPenetration == doctest::Approx(0.05f).epsilon(1e-2));
    CHECK(mm.feet.framesBelowFloor == 5);
    CHECK(mm.root.heightMax - mm.root.heightMin == doctest::Approx(0.05f).epsilon(1e-3));
}

TEST_CASE("a knee bent backwards is a joint-limit violation") {
    Motion m = still(10);
    for (int f = 3; f < 6; ++f) m.frames[f].rot[LeftKnee] = anat::rot(LeftKnee, anat::Dof::Flexion, -30.0f);
    MotionMetrics mm = metricsOrDie(m);
    CHECK(mm.limits.violations == 3);
    CHECK(mm.limits.frames == 3);
    REQUIRE_FALSE(mm.limits.messages.empty());
    CHECK(mm.limits.messages[0].find("frame 3") != std::string::npos);
    CHECK(mm.limits.messages[0].find("left_knee") != std::string::npos);
    // Within the margin: a knee at -3 degrees is not flagged; a normal bend is not either.
    m.frames[3].rot[LeftKnee] = anat::rot(LeftKnee, anat::Dof::Flexion, -3.0f);
    m.frames[4].rot[LeftKnee] = anat::rot(LeftKnee, anat::Dof::Flexion, 60.0f);
    CHECK(metricsOrDie(m).limits.violations == 1);
    MetricsOptions few;
    few.maxLimitMessages = 0;
    CHECK(metricsOrDie(m, few).limits.messages.empty());
}

TEST_CASE("per-part activity only shows the parts that move") {
    Motion m = still(31);
    for (int f = 0; f < m.numFrames(); ++f)
        m.frames[f].rot[RightElbow] = anat::rot(RightElbow, anat::Dof::Flexion, 90.0f * f / 30.0f);  // 90 deg in 1 s
    MotionMetrics mm = metricsOrDie(m);
    // Five right-arm joints, one of them turning at 90 deg/s.
    CHECK(mm.partAngularSpeed[static_cast<int>(Part::RightArm)] == doctest::Approx(90.0f / 5).epsilon(1e-2));
    for (Part p : {Part::Root, Part::Spine, Part::Head, Part::LeftArm, Part::LeftLeg, Part::RightLeg})
        CHECK(mm.partAngularSpeed[static_cast<int>(p)] == doctest::Approx(0.0f));
}

TEST_CASE("JSON output parses and carries the documented keys") {
    Motion m = still(40);
    for (int f = 0; f < m.numFrames(); ++f) m.frames[f].root.z += f / 30.0f;
    MetricsOptions opt;
    opt.boundaries = {25, 10, 25};  // sorted, duplicates dropped
    MotionMetrics mm = metricsOrDie(m, opt);
    nlohmann::json j = nlohmann::json::parse(metricsToJson(mm));
    CHECK(j["frames"] == 40);
    CHECK(j["fps"] == 30.0);
    CHECK(j["duration_s"].get<double>() == doctest::Approx(1.3));
    for (const char* k : {"path_length_m", "mean_speed_mps", "max_speed_mps", "cruise_speed_mps", "net_displacement_m", "displacement_m",
                          "heading_start_deg", "heading_end_deg", "heading_change_deg", "pelvis_height_min_m",
                          "pelvis_height_max_m"})
        CHECK_MESSAGE(j["root"].contains(k), k);
    CHECK(j["root"]["mean_speed_mps"].get<double>() == doctest::Approx(1.0).epsilon(1e-3));
    CHECK(j["root"]["displacement_m"].size() == 3);
    for (const char* k : {"contacts", "contact_ratio", "slide_m_per_frame", "slide_m_per_s", "max_penetration_m", "frames_below_1cm"})
        CHECK_MESSAGE(j["feet"].contains(k), k);
    CHECK(j["feet"]["contacts"] == "detected");
    CHECK(j["feet"]["contact_ratio"].contains("left"));
    CHECK(j["dynamics"]["peak_accel_mps2"].contains("value"));
    CHECK(j["dynamics"]["peak_jerk_mps3"].contains("joint"));
    CHECK(j["limits"]["violations"] == 0);
    CHECK(j["limits"]["messages"].is_array());
    for (const char* p : {"root", "spine", "head", "left_arm", "right_arm", "left_leg", "right_leg"})
        CHECK_MESSAGE(j["activity"]["parts_deg_per_s"].contains(p), p);
    CHECK(j["activity"]["root_linear_speed_mps"].get<double>() == doctest::Approx(1.0).epsilon(1e-3));
    const auto& t = j["transitions"];
    CHECK(t["window"] == 8);
    CHECK(t["reference"]["teach_m"].get<double>() == doctest::Approx(0.107));
    CHECK(t["reference"]["independent_aligned_m"].get<double>() == doctest::Approx(0.151));
    CHECK(t["mean_distance_before_m"].is_null());
    REQUIRE(t["boundaries"].size() == 2);
    CHECK(t["boundaries"][0]["frame"] == 10);
    CHECK(t["boundaries"][1]["frame"] == 25);
    CHECK(t["boundaries"][0]["distance_before_m"].is_null());
    CHECK(t["boundaries"][0]["distance_after_m"].get<double>() == doctest::Approx(1.0 / 30).epsilon(1e-3));
    CHECK(t["boundaries"][0].contains("peak_jerk_mps3"));
}

TEST_CASE("synthesized actions measure in sane ranges") {
    for (uint32_t seed : {1u, 2u}) {
        ActionSpec walkSpec = test::spec("walk");
        walkSpec.params.count = 8;
        MotionMetrics walk = metricsOrDie(test::synthOrDie(walkSpec, seed));
        INFO("walk seed " << seed << "\n" << metricsToText(walk));
        CHECK(walk.root.cruiseSpeed > 1.0f);
        CHECK(walk.root.cruiseSpeed < 1.6f);
        CHECK(walk.root.meanSpeed < walk.root.cruiseSpeed);  // starting and stopping are slower
        CHECK(walk.root.pathLength > 3.0f);
        CHECK(std::fabs(walk.root.headingChange) < 15.0f);
        CHECK(walk.limits.violations == 0);
        CHECK_FALSE(walk.feet.detected);  // generators fill contacts
        CHECK(walk.feet.slidePerFrame < test::kMaxFootSlide);
        CHECK(walk.feet.maxPenetration < test::kMaxPenetration);
        CHECK(walk.feet.contactRatio[0] > 0.3f);
        CHECK(walk.feet.contactRatio[1] > 0.3f);
        CHECK(walk.partAngularSpeed[static_cast<int>(Part::LeftLeg)] > 10.0f);
        CHECK(walk.peakJerk.value < test::kMaxJerk);

        MotionMetrics jump = metricsOrDie(test::synthOrDie(test::spec("jump"), seed));
        INFO("jump seed " << seed << "\n" << metricsToText(jump));
        CHECK(jump.limits.violations == 0);
        CHECK(jump.root.heightMax - jump.root.heightMin > 0.15f);
        CHECK(jump.feet.maxPenetration < test::kMaxPenetration);

        Motion waveMotion = test::synthOrDie(test::spec("wave"), seed);
        MotionMetrics wave = metricsOrDie(waveMotion);
        CHECK(wave.limits.violations == 0);
        CHECK(wave.root.pathLength < 0.2f);
        // Waving is an arm action: the arms are far busier than the legs.
        float arms = std::max(wave.partAngularSpeed[static_cast<int>(Part::LeftArm)],
                              wave.partAngularSpeed[static_cast<int>(Part::RightArm)]);
        CHECK(arms > 3.0f * wave.partAngularSpeed[static_cast<int>(Part::LeftLeg)]);
    }
}

// Its time is a figure of `marionette bench`, not a test: timings fail under load.
TEST_CASE("a 10-minute motion with a boundary every cycle is measured whole") {
    Motion walk = test::synthOrDie(test::spec("walk"));
    Motion m;
    m.frames.reserve(18001);
    while (m.numFrames() < 18001)
        for (const Pose& p : walk.frames)
            if (m.numFrames() < 18001) m.frames.push_back(p);
    MetricsOptions opt;
    for (int b = walk.numFrames(); b < m.numFrames(); b += walk.numFrames()) opt.boundaries.push_back(b);
    REQUIRE(opt.boundaries.size() > 100);
    MotionMetrics mm = metricsOrDie(m, opt);
    CHECK(mm.frames == 18001);
    CHECK(mm.boundaries.size() == opt.boundaries.size());
}
