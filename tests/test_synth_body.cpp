// Body language of the procedural model (issue 12): no pops (joint speed bound), free parts that
// move during gestures without breaking foot contacts, a gait trunk that turns, and seeds that
// change the pose, not only the timing.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "core/metrics/metrics.h"
#include "core/metrics/naturalness.h"
#include "core/mocap/database.h"
#include "core/motion/kinematics.h"
#include "core/plan/catalog.h"
#include "core/rig/anatomy.h"
#include "core/rig/joint_rate.h"
#include "core/synth/synth.h"
#include "support.h"
#include "synth_checks.h"

using namespace mar;
using namespace mar::test;

namespace {

Motion gen(const std::string& id, uint32_t seed, std::optional<float> dur = std::nullopt) {
    return synthOrDie(spec(id), seed, std::nullopt, dur);
}

// Largest distance a joint moves from its first-frame position.
float travel(const std::vector<JointPositions>& J, int joint) {
    float mx = 0.0f;
    for (const auto& j : J) mx = std::max(mx, glm::length(j[joint] - J[0][joint]));
    return mx;
}

float pctile(std::vector<float> v, float p) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(p * (v.size() - 1))];
}

// Gait trunk figures over the middle of a clip: peak-to-peak (5th-95th percentile) yaw of the
// shoulder and hip lines against the direction of travel (deg), wrist swing along it (m), and the
// median within-second root speed variation (+/- fraction of the mean).
struct GaitFigures {
    float shoulderYaw = 0, pelvisYaw = 0, wristSwing = 0, speedVar = 0, kneeMax = 0;
};
GaitFigures gaitFigures(const Motion& m) {
    auto J = motionJointPositions(m);
    const int n = static_cast<int>(J.size()), h = static_cast<int>(0.5f * m.fps);
    auto yaw = [](vec3 line) { return std::atan2(-line.z, line.x); };  // facing = line turned by +90
    auto wrap = [](float a) { return std::remainder(a, 2.0f * kPi); };
    std::vector<float> sh, pv, wr, sp, kn;
    for (int f = std::max(n / 5, h); f < std::min(4 * n / 5, n - h); ++f) {
        vec3 v = J[f + h][Pelvis] - J[f - h][Pelvis];
        v.y = 0;
        float hd = std::atan2(v.x, v.z);
        sh.push_back(rad2deg(wrap(yaw(J[f][LeftShoulder] - J[f][RightShoulder]) - hd)));
        pv.push_back(rad2deg(wrap(yaw(J[f][LeftHip] - J[f][RightHip]) - hd)));
        wr.push_back(glm::dot(J[f][LeftWrist] - J[f][Pelvis], glm::normalize(v)));
        vec3 d = J[f + 1][Pelvis] - J[f - 1][Pelvis];
        d.y = 0;
        sp.push_back(glm::length(d) * m.fps / 2);
        vec3 a = glm::normalize(J[f][LeftKnee] - J[f][LeftHip]), b = glm::normalize(J[f][LeftAnkle] - J[f][LeftKnee]);
        kn.push_back(rad2deg(std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f))));
    }
    GaitFigures g;
    g.shoulderYaw = pctile(sh, 0.95f) - pctile(sh, 0.05f);
    g.pelvisYaw = pctile(pv, 0.95f) - pctile(pv, 0.05f);
    g.wristSwing = pctile(wr, 0.97f) - pctile(wr, 0.03f);
    g.kneeMax = pctile(kn, 0.98f);
    std::vector<float> var;
    const int W = static_cast<int>(m.fps);
    for (size_t i = 0; i + W < sp.size(); i += W / 2) {
        float lo = 1e9f, hi = -1e9f, mu = 0;
        for (int k = 0; k < W; ++k) lo = std::min(lo, sp[i + k]), hi = std::max(hi, sp[i + k]), mu += sp[i + k];
        mu /= W;
        if (mu > 0.1f) var.push_back((hi - lo) / 2 / mu);
    }
    g.speedVar = var.empty() ? 0.0f : pctile(var, 0.5f);
    return g;
}

}  // namespace

TEST_CASE("no one-frame joint change above the action's bound in any catalog action x 3 seeds") {
    for (const ActionInfo& a : actionCatalog().actions())
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            CAPTURE(a.id);
            CAPTURE(seed);
            Motion m = gen(a.id, seed);
            rig::JointStep s = rig::largestJointStep(m);
            CAPTURE(s.joint);
            CAPTURE(s.frame);
            CHECK(s.deg <= rig::jointStepFlagDeg(a.jointRateDeg));  // strikes have their own, higher bound
        }
}

TEST_CASE("the rate limiter spreads a pop, leaves smooth motion untouched; metrics flag the pop") {
    Motion m;
    m.fps = 30.0f;
    m.skeleton = defaultSkeleton();
    for (int f = 0; f < 40; ++f) {
        Pose p = rig::neutralStance(m.skeleton);
        float knee = f < 20 ? 56.0f : 7.0f;  // the running knee snapping straight at strike
        p.rot[RightKnee] = anat::rot(RightKnee, anat::Dof::Flexion, knee);
        p.rot[LeftElbow] = anat::rot(LeftElbow, anat::Dof::Flexion, 20.0f + 0.5f * f);  // slow: must stay
        m.frames.push_back(p);
    }
    rig::JointStep before = rig::largestJointStep(m);
    CHECK(before.joint == RightKnee);
    CHECK(before.frame == 20);
    CHECK(before.deg == doctest::Approx(49.0f).epsilon(0.01));
    auto met = metrics::computeMetrics(m);
    REQUIRE(met);
    CHECK(met->jointStepFlagged);
    CHECK(met->maxJointStep.joint == RightKnee);
    CHECK(metrics::metricsToText(*met).find("POP") != std::string::npos);

    Motion smooth = m;
    rig::limitJointRates(smooth);
    CHECK(rig::largestJointStep(smooth).deg <= rig::RateLimits{}.stepDeg + 0.5f);
    for (int f = 0; f < 40; ++f) CHECK(smooth.frames[f].rot[LeftElbow] == m.frames[f].rot[LeftElbow]);
    // The change is spread, not removed: the knee still ends straight and starts bent.
    CHECK(smooth.frames[0].rot[RightKnee] == m.frames[0].rot[RightKnee]);
    CHECK(smooth.frames[39].rot[RightKnee] == m.frames[39].rot[RightKnee]);
    auto after = metrics::computeMetrics(smooth);
    REQUIRE(after);
    CHECK_FALSE(after->jointStepFlagged);
}

TEST_CASE("free parts move during one-arm gestures (neck, other hand) while the feet stay planted") {
    for (const char* id : {"wave", "point", "raise_arm"})
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            CAPTURE(id);
            CAPTURE(seed);
            auto J = motionJointPositions(gen(id, seed));
            // Real right-hand waves: neck 2-17 cm, other hand 3-16 cm.
            float neck = travel(J, Neck), other = travel(J, LeftWrist);
            CHECK(neck > 0.02f);
            CHECK(neck < 0.17f);
            CHECK(other > 0.03f);
            CHECK(other < 0.16f);
            CHECK(travel(J, LeftAnkle) < 0.01f);
            CHECK(travel(J, RightAnkle) < 0.01f);
            CHECK(travel(J, LeftFoot) < 0.01f);
            CHECK(travel(J, RightFoot) < 0.01f);
        }
}

TEST_CASE("kick: the arms move for balance (relative to the trunk)") {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        Motion m = gen("kick", seed);
        auto J = motionJointPositions(m);
        float arm = 0.0f;
        for (size_t f = 0; f < J.size(); ++f) {
            quat inv = glm::inverse(m.frames[f].rot[Pelvis]), inv0 = glm::inverse(m.frames[0].rot[Pelvis]);
            for (int w : {LeftWrist, RightWrist})
                arm = std::max(arm, glm::length(inv * (J[f][w] - J[f][Pelvis]) - inv0 * (J[0][w] - J[0][Pelvis])));
        }
        CHECK(arm > 0.1f);
    }
}

TEST_CASE("gait trunk: walking turns the pelvis and shoulders, swings the arms, surges; running differs from jogging") {
    for (uint32_t seed = 1; seed <= 2; ++seed) {
        CAPTURE(seed);
        GaitFigures w = gaitFigures(gen("walk", seed, 6.0f));
        CHECK(w.shoulderYaw > 8.0f);
        CHECK(w.shoulderYaw < 18.0f);
        CHECK(w.pelvisYaw > 14.0f);
        CHECK(w.pelvisYaw < 21.0f);
        CHECK(w.wristSwing > 0.48f);
        CHECK(w.wristSwing < 0.7f);
        CHECK(w.speedVar > 0.18f);
        CHECK(w.speedVar < 0.35f);
        GaitFigures r = gaitFigures(gen("run", seed, 6.0f)), j = gaitFigures(gen("jog", seed, 6.0f));
        CHECK(r.shoulderYaw > 18.0f);      // real running ~28 deg
        CHECK(r.kneeMax > j.kneeMax + 8.0f);  // the run folds the heel up more than the jog
    }
}

TEST_CASE("seeds choose a different posture, not only a different timing") {
    // Time-averaged neck position relative to the feet: timing alone would not move it.
    std::vector<vec3> mean;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        auto J = motionJointPositions(gen("wave", seed));
        vec3 acc(0.0f);
        for (const auto& j : J) acc += j[Neck] - 0.5f * (j[LeftAnkle] + j[RightAnkle]);
        mean.push_back(acc / static_cast<float>(J.size()));
    }
    float best = 0.0f;
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b) best = std::max(best, glm::length(mean[a] - mean[b]));
    CHECK(best > 0.01f);
}

namespace {

// A one-arm gesture and the figures of its real Bandai capture (`bench --naturalness`): the other
// wrist's path extent, the head's (both relative to the pelvis) and the pelvis' sway, cm.
struct GestureRef {
    const char* action;
    Side side;
    std::optional<Direction> dir;
    const char* clip;  // ../shared/data/bvh
    float wrist, head, sway;
    float pelvisYaw;  // deg, the hips' turn; NaN where ours does not reach it yet (a hand going up)
};
const GestureRef kGestureRefs[] = {
    {"wave", Side::Right, std::nullopt, "bandai2_wave-right-hand_normal_001.bvh", 5.12f, 2.44f, 1.95f, 1.91f},
    {"raise_arm", Side::Left, Direction::Up, "bandai2_raise-up-left-hand_normal_001.bvh", 3.66f, 3.07f, 1.64f, NAN},
};

metrics::Figures gestureFigures(const Motion& m, const GestureRef& g) {
    const ActionInfo* info = actionCatalog().find(g.action);
    REQUIRE(info);
    return metrics::measureNaturalness(m, kAllParts & ~actionCatalog().partsFor(*info, g.side));
}

float figureOf(const metrics::Figures& f, metrics::Figure k) { return f[static_cast<int>(k)]; }

}  // namespace

TEST_CASE("gestures: the free parts (and a wave's hip turn) move within the real capture's range on seeds 1-3 (wave, raise a hand)") {
    using metrics::Figure;
    for (const GestureRef& g : kGestureRefs)
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            CAPTURE(g.action);
            CAPTURE(seed);
            ActionSpec s = spec(g.action);
            s.params.side = g.side;
            s.params.direction = g.dir;
            metrics::Figures f = gestureFigures(synthOrDie(s, seed), g);
            // The bench's range: the real value widened by 15% either side.
            for (auto [k, real] : {std::pair{Figure::FreeWrist, g.wrist}, {Figure::HeadTravel, g.head}, {Figure::PelvisSway, g.sway},
                                   {Figure::PelvisYaw, g.pelvisYaw}}) {
                if (std::isnan(real)) continue;
                CAPTURE(metrics::figureName(k));
                CHECK(figureOf(f, k) >= 0.85f * real);
                CHECK(figureOf(f, k) <= 1.15f * real);
            }
        }
}

TEST_CASE("gestures: the reference figures are those of the real Bandai clips") {
    std::optional<std::filesystem::path> data;
    if (const char* env = std::getenv("MARIONETTE_SHARED_DATA")) data = std::filesystem::path(env);
    else data = test::sharedDataDir();
    if (!data || !std::filesystem::is_regular_file(*data / "bvh" / kGestureRefs[0].clip)) {
        MESSAGE("skipped: ../shared/data/bvh is absent (or set MARIONETTE_SHARED_DATA)");
        return;
    }
    for (const GestureRef& g : kGestureRefs) {
        CAPTURE(g.clip);
        auto m = mocap::importLibraryClip(*data / "bvh" / g.clip);
        REQUIRE(m);
        metrics::Figures f = gestureFigures(*m, g);
        CHECK(figureOf(f, metrics::Figure::FreeWrist) == doctest::Approx(g.wrist).epsilon(0.01));
        CHECK(figureOf(f, metrics::Figure::HeadTravel) == doctest::Approx(g.head).epsilon(0.01));
        CHECK(figureOf(f, metrics::Figure::PelvisSway) == doctest::Approx(g.sway).epsilon(0.01));
        if (!std::isnan(g.pelvisYaw)) CHECK(figureOf(f, metrics::Figure::PelvisYaw) == doctest::Approx(g.pelvisYaw).epsilon(0.01));
    }
}

TEST_CASE("bow: a hip hinge over planted feet, the back flatter than a curl, seeded styles (seeds 1-3)") {
    // Real bow (Bandai): the pelvis tips forward and shifts back ~6 cm, the trunk ~34 deg.
    auto pitchDeg = [](const quat& g) {  // forward tilt of a bone frame's up axis from vertical
        vec3 up = g * vec3(0, 1, 0);
        return rad2deg(std::atan2(up.z, up.y));
    };
    std::vector<float> hinges;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        Motion m = gen("bow", seed);
        auto J = motionJointPositions(m);
        int deep = 0;
        float most = -1e9f;
        for (int f = 0; f < m.numFrames(); ++f) {
            float tilt = pitchDeg(globalRotations(m.frames[f])[Spine3]);
            if (tilt > most) most = tilt, deep = f;
        }
        auto g = globalRotations(m.frames[deep]);
        const float hip = pitchDeg(g[Pelvis]);
        // The pelvis carries most of the bow, the spine adds the rest (a curl is all spine).
        CHECK(hip > 15.0f);
        CHECK(hip > 0.5f * most);
        CHECK(most > 30.0f);
        CHECK(most < 75.0f);
        // Trunk line pelvis -> neck about 34 deg from vertical (the real bow), not folded over.
        vec3 trunk = J[deep][Neck] - J[deep][Pelvis];
        float trunkDeg = rad2deg(std::atan2(trunk.z, trunk.y));
        CHECK(trunkDeg > 25.0f);
        CHECK(trunkDeg < 55.0f);
        // The pelvis shifts back, the feet stay where they stood.
        CHECK(J[deep][Pelvis].z < J[0][Pelvis].z - 0.04f);
        for (int a : {LeftAnkle, RightAnkle})
            for (const auto& j : J) CHECK(glm::length(j[a] - J[0][a]) < 0.005f);
        hinges.push_back(hip);
    }
    // Seeds choose how much of the bow comes from the hips.
    CHECK(*std::max_element(hinges.begin(), hinges.end()) - *std::min_element(hinges.begin(), hinges.end()) > 2.0f);
}
