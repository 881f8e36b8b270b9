// Naturalness figures (core/metrics/naturalness.h) on synthetic motions whose figures are known
// by construction: a still body, a "walk" with a modulated speed, a pelvis yaw and bob and
// alternating knee lifts, a sliding stance, a spinning elbow, a knee pop, a nodding head; and
// the in-range rule with its margin and bounds.
#include <doctest/doctest.h>

#include <cmath>

#include "core/metrics/naturalness.h"
#include "core/rig/rig.h"

using namespace mar;
using namespace mar::metrics;

namespace {

float fig(const Figures& f, Figure k) { return f[static_cast<int>(k)]; }

Motion standing(int n) {
    Motion m;
    Pose p = rig::neutralStance(defaultSkeleton());
    m.frames.assign(n, p);
    return m;
}

// 4 s at 30 fps: 1 m/s forward with +-20% at 2 Hz, pelvis yaw +-10 deg at 1 Hz, pelvis 0-4 cm up
// at 2 Hz, each knee flexed up to 60 deg once per 1 s stride (left, then right half a stride later).
Motion synthWalk() {
    Motion m = standing(121);
    const float tau = 2.0f * kPi;
    for (int f = 0; f < m.numFrames(); ++f) {
        float t = f / m.fps;
        Pose& p = m.frames[f];
        p.root.z = t - 0.2f / (tau * 2.0f) * std::cos(tau * 2.0f * t);
        p.root.y += 0.02f * (1.0f + std::sin(tau * 2.0f * t));
        p.rot[0] = yawRotation(deg2rad(10.0f) * std::sin(tau * t)) * p.rot[0];
        for (int s = 0; s < 2; ++s) {
            float ph = std::fmod(t + 0.5f * s, 1.0f);
            float k = ph < 0.4f ? std::sin(kPi * ph / 0.4f) : 0.0f;
            p.rot[LeftKnee + s] = glm::angleAxis(deg2rad(60.0f) * k * k, vec3(1, 0, 0)) * p.rot[LeftKnee + s];
        }
    }
    return m;
}

}  // namespace

TEST_CASE("naturalness: a still body has no gait, no motion of free parts, no slide") {
    Figures f = measureNaturalness(standing(60), partBit(Part::Head) | partBit(Part::LeftArm));
    CHECK(fig(f, Figure::Speed) == doctest::Approx(0.0f).epsilon(1e-4));
    CHECK(std::isnan(fig(f, Figure::Cadence)));
    CHECK(std::isnan(fig(f, Figure::StepLength)));
    CHECK(std::isnan(fig(f, Figure::SpeedVariation)));
    CHECK(std::isnan(fig(f, Figure::FootClearance)));
    CHECK(fig(f, Figure::FreeMotion) < 0.01f);
    CHECK(fig(f, Figure::KneeStepMax) < 0.01f);
    CHECK(fig(f, Figure::AngularSpeedP99) < 0.01f);
    CHECK(fig(f, Figure::FootSlide) < 0.01f);
    CHECK(fig(f, Figure::Penetration) < 0.1f);
    // No free parts named: the figure does not apply.
    CHECK(std::isnan(fig(measureNaturalness(standing(60)), Figure::FreeMotion)));
    // Too short to measure.
    CHECK(std::isnan(fig(measureNaturalness(standing(1)), Figure::Speed)));
}

TEST_CASE("naturalness: a steady gait's speed variation leaves out the start and the stop") {
    // The synthetic walk (+-20% within a stride, 1 m/s), preceded by 1 s of standing that ramps
    // up over 0.5 s and followed by an abrupt stop: what a generated gait looks like, while a
    // captured run is all steady.
    Motion walk = synthWalk(), m = standing(30 + walk.numFrames() + 30);
    const int n = walk.numFrames();
    const float pre = 0.25f;  // metres covered by the ramp (0 -> 1 m/s over 0.5 s)
    for (int f = 0; f < m.numFrames(); ++f) {
        float t = f / m.fps;
        if (f < 30) {
            m.frames[f].root.z = t < 0.5f ? 0.0f : (t - 0.5f) * (t - 0.5f);
        } else {
            const Pose& w = walk.frames[std::min(f - 30, n - 1)];
            if (f - 30 < n) m.frames[f] = w;
            m.frames[f].root.z = pre + w.root.z;
        }
    }
    float all = fig(measureNaturalness(m), Figure::SpeedVariation);
    float steady = fig(measureNaturalness(m, 0, true), Figure::SpeedVariation);
    float ref = fig(measureNaturalness(walk), Figure::SpeedVariation);
    CHECK(all > ref + 5.0f);  // the start and the stop inflate it
    CHECK(steady == doctest::Approx(ref).epsilon(0.15));
}

TEST_CASE("naturalness: the gait figures of a synthetic walk are those it was built with") {
    Figures f = measureNaturalness(synthWalk(), partBit(Part::Head));
    CHECK(fig(f, Figure::Speed) == doctest::Approx(1.0f).epsilon(0.05));
    CHECK(fig(f, Figure::SpeedVariation) > 14.0f);
    CHECK(fig(f, Figure::SpeedVariation) < 22.0f);
    CHECK(fig(f, Figure::Cadence) == doctest::Approx(120.0f).epsilon(0.05));
    CHECK(fig(f, Figure::StepLength) == doctest::Approx(0.5f).epsilon(0.07));
    CHECK(fig(f, Figure::PelvisBob) > 3.2f);
    CHECK(fig(f, Figure::PelvisBob) < 4.2f);
    CHECK(fig(f, Figure::PelvisYaw) > 16.0f);
    CHECK(fig(f, Figure::PelvisYaw) < 21.0f);
    // The spine is still: the shoulder line turns with the pelvis.
    CHECK(fig(f, Figure::ShoulderYaw) == doctest::Approx(fig(f, Figure::PelvisYaw)).epsilon(0.05));
    // 60 deg on top of the stance's own knee bend.
    float stanceKnee = fig(measureNaturalness(standing(10)), Figure::KneePeak);
    CHECK(fig(f, Figure::KneePeak) - stanceKnee > 55.0f);
    CHECK(fig(f, Figure::KneePeak) - stanceKnee <= 60.5f);
    CHECK(fig(f, Figure::FootClearance) > 0.10f);
    // The knee curve rises 60 deg over 6 frames: no one-frame pop.
    CHECK(fig(f, Figure::KneeStepMax) < 20.0f);
    CHECK(fig(f, Figure::FreeMotion) < 3.0f);  // the head only turns with the pelvis
}

TEST_CASE("naturalness: a sliding stance, a spinning elbow, a knee pop and a nodding head are measured") {
    Motion slide = standing(60);
    for (int f = 0; f < slide.numFrames(); ++f) slide.frames[f].root.x += 0.015f * f;  // 0.45 m/s, feet on the floor
    CHECK(fig(measureNaturalness(slide), Figure::FootSlide) == doctest::Approx(1.5f).epsilon(0.1));

    Motion elbow = standing(60);
    for (int f = 0; f < elbow.numFrames(); ++f)
        elbow.frames[f].rot[LeftElbow] = glm::angleAxis(deg2rad(3.0f * f), vec3(0, 1, 0)) * elbow.frames[f].rot[LeftElbow];
    // One joint of 24 at 90 deg/s is more than 1% of the samples.
    CHECK(fig(measureNaturalness(elbow), Figure::AngularSpeedP99) == doctest::Approx(90.0f).epsilon(0.02));

    Motion pop = standing(30);
    for (int f = 10; f < pop.numFrames(); ++f)
        pop.frames[f].rot[LeftKnee] = glm::angleAxis(deg2rad(40.0f), vec3(1, 0, 0)) * pop.frames[f].rot[LeftKnee];
    CHECK(fig(measureNaturalness(pop), Figure::KneeStepMax) == doctest::Approx(40.0f).epsilon(0.02));

    Motion nod = standing(60);
    for (int f = 0; f < nod.numFrames(); ++f)
        nod.frames[f].rot[Neck] = glm::angleAxis(deg2rad(20.0f) * std::sin(f / 5.0f), vec3(1, 0, 0)) * nod.frames[f].rot[Neck];
    float moved = fig(measureNaturalness(nod, partBit(Part::Head)), Figure::FreeMotion);
    CHECK(moved > 3.0f);
    CHECK(moved < 30.0f);
    // The nod is not a free part's motion when only the arms are free.
    CHECK(fig(measureNaturalness(nod, partBit(Part::LeftArm) | partBit(Part::RightArm)), Figure::FreeMotion) < 0.5f);
}

TEST_CASE("naturalness: in range with the margin, bounds for the less-is-better figures") {
    FigureRange r{10.0f, 20.0f, 2};
    CHECK(figureInRange(Figure::PelvisYaw, 8.6f, r, 0.1f));   // widened by 0.1 * 15
    CHECK_FALSE(figureInRange(Figure::PelvisYaw, 8.4f, r, 0.1f));
    CHECK(figureInRange(Figure::PelvisYaw, 21.4f, r, 0.1f));
    CHECK_FALSE(figureInRange(Figure::PelvisYaw, 21.6f, r, 0.1f));
    CHECK_FALSE(figureInRange(Figure::PelvisYaw, NAN, r, 0.1f));
    CHECK_FALSE(figureInRange(Figure::PelvisYaw, 15.0f, FigureRange{}, 0.1f));  // no reference: not judged in
    // Upper bounds: small is always fine; above the widened real maximum and the absolute bound is out.
    FigureRange knee{14.0f, 31.0f, 3};
    CHECK(figureIsUpperBound(Figure::KneeStepMax));
    CHECK(figureInRange(Figure::KneeStepMax, 2.0f, knee, 0.0f));
    CHECK(figureInRange(Figure::KneeStepMax, 31.0f, knee, 0.0f));
    CHECK_FALSE(figureInRange(Figure::KneeStepMax, 32.0f, knee, 0.0f));
    CHECK(figureInRange(Figure::FootSlide, 0.4f, FigureRange{}, 0.15f));  // the 0.5 cm/frame bound
    CHECK_FALSE(figureInRange(Figure::FootSlide, 0.6f, FigureRange{0.1f, 0.2f, 1}, 0.15f));
    CHECK(std::string(figureName(Figure::ShoulderYaw)) == "shoulder_yaw");
}

TEST_CASE("naturalness: percentile, moving average and swing peaks") {
    CHECK(percentile({3, 1, 2, 4, 5}, 0.5f) == doctest::Approx(3.0f));
    CHECK(percentile({0, 10}, 0.25f) == doctest::Approx(2.5f));
    CHECK(std::isnan(percentile({}, 0.5f)));
    auto a = movingAverage({0, 3, 0, 3, 0}, 3);
    CHECK(a[2] == doctest::Approx(2.0f));
    CHECK(a[0] == doctest::Approx(1.5f));  // clamped at the end: mean of two
    std::vector<float> h(90, 0.0f);
    for (int f = 10; f < 20; ++f) h[f] = 0.1f * std::sin(kPi * (f - 10) / 10.0f);
    for (int f = 50; f < 60; ++f) h[f] = 0.02f;  // below the 4 cm rise
    auto peaks = swingPeaks(h, 0.04f, 20);
    REQUIRE(peaks.size() == 1);
    CHECK(peaks[0] == 15);
}
