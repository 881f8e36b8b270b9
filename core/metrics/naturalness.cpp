#include "core/metrics/naturalness.h"

#include <algorithm>
#include <cmath>

#include "core/math/rotation.h"
#include "core/metrics/metrics.h"
#include "core/motion/kinematics.h"
#include "core/skeleton/skeleton.h"

namespace mar::metrics {

namespace {

struct FigureInfo { const char* name; const char* unit; bool upper; float bound; };
constexpr FigureInfo kInfo[kNumFigures] = {
    {"speed", "m/s", false, NAN},          {"speed_var", "+-%", false, NAN},     {"cadence", "st/min", false, NAN},
    {"step_len", "m", false, NAN},         {"pelvis_bob", "cm", false, NAN},     {"pelvis_yaw", "deg", false, NAN},
    {"shoulder_yaw", "deg", false, NAN},   {"arm_swing", "m", false, NAN},       {"knee_peak", "deg", false, NAN},
    {"foot_clear", "m", false, NAN},       {"free_motion", "cm", false, NAN},    {"angvel_p99", "deg/s", false, NAN},
    {"knee_step", "deg/fr", true, 20.0f},  {"foot_slide", "cm/fr", true, 0.5f},  {"penetration", "cm", true, 1.0f},
    {"free_wrist", "cm", false, NAN},      {"head_travel", "cm", false, NAN},    {"pelvis_sway", "cm", false, NAN},
};

// Unwraps a sequence of angles (radians) so consecutive values differ by less than pi.
void unwrap(std::vector<float>& a) {
    for (size_t i = 1; i < a.size(); ++i) {
        float d = a[i] - a[i - 1];
        while (d > kPi) { a[i] -= 2 * kPi; d -= 2 * kPi; }
        while (d < -kPi) { a[i] += 2 * kPi; d += 2 * kPi; }
    }
}

// 5-95% range of a curve after removing its moving-average trend (window w frames).
float detrendedRange(const std::vector<float>& v, int w) {
    std::vector<float> t = movingAverage(v, w), d(v.size());
    for (size_t i = 0; i < v.size(); ++i) d[i] = v[i] - t[i];
    return percentile(d, 0.95f) - percentile(d, 0.05f);
}

float kneeFlexionDeg(const JointPositions& p, int side) {
    vec3 thigh = p[LeftKnee + side] - p[LeftHip + side], shank = p[LeftAnkle + side] - p[LeftKnee + side];
    float lt = glm::length(thigh), ls = glm::length(shank);
    if (lt < 1e-6f || ls < 1e-6f) return 0.0f;
    return rad2deg(std::acos(std::clamp(glm::dot(thigh, shank) / (lt * ls), -1.0f, 1.0f)));
}

// The end joint whose travel stands for a part's motion.
int partEndJoint(Part p) {
    switch (p) {
        case Part::Root: return Pelvis;
        case Part::Spine: return Spine3;
        case Part::Head: return Head;
        case Part::LeftArm: return LeftWrist;
        case Part::RightArm: return RightWrist;
        case Part::LeftLeg: return LeftAnkle;
        case Part::RightLeg: return RightAnkle;
    }
    return Pelvis;
}

}  // namespace

const char* figureName(Figure f) { return kInfo[static_cast<int>(f)].name; }
const char* figureUnit(Figure f) { return kInfo[static_cast<int>(f)].unit; }
bool figureIsUpperBound(Figure f) { return kInfo[static_cast<int>(f)].upper; }
float absoluteBound(Figure f) { return kInfo[static_cast<int>(f)].bound; }

float percentile(std::vector<float> v, float q) {
    v.erase(std::remove_if(v.begin(), v.end(), [](float x) { return !std::isfinite(x); }), v.end());
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    float x = std::clamp(q, 0.0f, 1.0f) * static_cast<float>(v.size() - 1);
    size_t i = static_cast<size_t>(x);
    size_t k = std::min(i + 1, v.size() - 1);
    return v[i] + (v[k] - v[i]) * (x - static_cast<float>(i));
}

std::vector<float> movingAverage(const std::vector<float>& v, int w) {
    std::vector<float> o(v.size());
    int h = std::max(0, w / 2), n = static_cast<int>(v.size());
    for (int i = 0; i < n; ++i) {
        double s = 0.0;
        int c = 0;
        for (int k = std::max(0, i - h); k <= std::min(n - 1, i + h); ++k, ++c) s += v[k];
        o[i] = static_cast<float>(s / c);
    }
    return o;
}

std::vector<int> swingPeaks(const std::vector<float>& h, float minRise, int window) {
    std::vector<int> peaks;
    const int n = static_cast<int>(h.size());
    std::vector<float> base(h.size());
    for (int f = 0; f < n; ++f)
        base[f] = *std::min_element(h.begin() + std::max(0, f - window), h.begin() + std::min(n, f + window + 1));
    int best = -1;
    bool inSwing = false;
    for (int f = 0; f < n; ++f) {
        float r = h[f] - base[f];
        if (!inSwing && r > minRise) {
            inSwing = true;
            best = f;
        }
        if (inSwing) {
            if (h[f] - base[f] > h[best] - base[best]) best = f;
            if (r < 0.5f * minRise) {
                peaks.push_back(best);
                inSwing = false;
            }
        }
    }
    if (inSwing && best > 0 && best < n - 1) peaks.push_back(best);
    return peaks;
}

std::vector<int> stepFrames(const Motion& m, const std::vector<JointPositions>& P) {
    std::vector<int> all;
    const int n = static_cast<int>(P.size());
    for (int a : {LeftAnkle, RightAnkle}) {
        std::vector<float> h(n);
        for (int f = 0; f < n; ++f) h[f] = P[f][a].y;
        for (int p : swingPeaks(movingAverage(h, 3), 0.04f, static_cast<int>(std::lround(0.75f * m.fps)))) all.push_back(p);
    }
    std::sort(all.begin(), all.end());
    // Both ankles peaking together (a jump) is one take-off, not two steps.
    std::vector<int> merged;
    const int close = std::max(1, static_cast<int>(std::lround(0.15f * m.fps)));
    for (int f : all)
        if (merged.empty() || f - merged.back() > close) merged.push_back(f);
    return merged;
}

Figures measureNaturalness(const Motion& m, PartSet freeParts, bool steadyGait) {
    Figures out;
    out.fill(NAN);
    const int n = m.numFrames();
    if (n < 2 || m.fps <= 0) return out;
    auto set = [&](Figure f, float v) { out[static_cast<int>(f)] = v; };
    const float fps = m.fps, dur = static_cast<float>(n - 1) / fps;
    const std::vector<JointPositions> P = motionJointPositions(m);

    // Steps and the stride window (two steps; 1 s without steps).
    std::vector<int> steps = stepFrames(m, P);
    float stepRate = NAN;  // steps/s
    if (steps.size() >= 2 && steps.back() > steps.front())
        stepRate = static_cast<float>(steps.size() - 1) / (static_cast<float>(steps.back() - steps.front()) / fps);
    const int stride = std::max(3, static_cast<int>(std::lround(std::isfinite(stepRate) ? 2.0f * fps / stepRate : fps))) | 1;

    // Root speed: lightly smoothed path, and its variation around the stride average.
    std::vector<float> rx(n), rz(n), ry(n);
    for (int f = 0; f < n; ++f) {
        rx[f] = m.frames[f].root.x;
        rz[f] = m.frames[f].root.z;
        ry[f] = m.frames[f].root.y;
    }
    std::vector<float> sx = movingAverage(rx, 3), sz = movingAverage(rz, 3), v(n, 0.0f);
    float path = 0.0f;
    for (int f = 1; f < n; ++f) path += std::hypot(sx[f] - sx[f - 1], sz[f] - sz[f - 1]);
    const float speed = path / dur;
    set(Figure::Speed, speed);
    for (int f = 0; f < n; ++f) {
        int a = std::max(0, f - 1), b = std::min(n - 1, f + 1);
        v[f] = std::hypot(sx[b] - sx[a], sz[b] - sz[a]) * fps / static_cast<float>(b - a);
    }
    if (std::isfinite(stepRate) && speed > 0.3f) {
        set(Figure::Cadence, 60.0f * stepRate);
        set(Figure::StepLength, speed / stepRate);
        // steadyGait: a start or a stop changes the stride average itself, which is no variation
        // within a stride, and would make a gait that starts from standing incomparable with a
        // captured steady one.
        std::vector<float> trend = movingAverage(v, stride), rel, inner;
        for (int f = stride / 2; f < n - stride / 2; ++f) inner.push_back(trend[f]);
        const float steady = inner.empty() ? 0.0f : percentile(inner, 0.5f);
        // A frame counts when the stride around it is all steady (a stop's last steps are not).
        std::vector<uint8_t> ok(n, 1);
        if (steadyGait)
            for (int f = 0; f < n; ++f) ok[f] = std::fabs(trend[f] - steady) <= 0.15f * steady;
        for (int f = stride / 2; f < n - stride / 2; ++f) {
            bool use = trend[f] > 0.3f;
            for (int k = f - stride / 2; use && k <= f + stride / 2; ++k) use = ok[k] != 0;
            if (use) rel.push_back(v[f] / trend[f] - 1.0f);
        }
        if (rel.size() >= 5) set(Figure::SpeedVariation, 50.0f * (percentile(rel, 0.95f) - percentile(rel, 0.05f)));
    }
    if (steps.size() >= 2) set(Figure::PelvisBob, 100.0f * detrendedRange(ry, std::max(3, static_cast<int>(std::lround(fps))) | 1));

    // Yaw of the pelvis and of the shoulder line around the travel heading (the pelvis heading's
    // stride average), and arm swing in that frame.
    std::vector<float> hp(n), hs(n);
    for (int f = 0; f < n; ++f) {
        hp[f] = headingOf(m.frames[f].rot[0]);
        vec3 l = P[f][LeftShoulder] - P[f][RightShoulder];
        hs[f] = std::atan2(-l.z, l.x);
    }
    unwrap(hp);
    unwrap(hs);
    std::vector<float> travel = movingAverage(hp, stride);
    for (int f = 0; f < n; ++f) {
        // Keep the shoulder heading on the pelvis' branch (both unwrapped independently).
        while (hs[f] - hp[f] > kPi) hs[f] -= 2 * kPi;
        while (hs[f] - hp[f] < -kPi) hs[f] += 2 * kPi;
    }
    std::vector<float> dp(n), ds(n);
    for (int f = 0; f < n; ++f) {
        dp[f] = hp[f] - travel[f];
        ds[f] = hs[f] - travel[f];
    }
    set(Figure::PelvisYaw, rad2deg(percentile(dp, 0.95f) - percentile(dp, 0.05f)));
    set(Figure::ShoulderYaw, rad2deg(percentile(ds, 0.95f) - percentile(ds, 0.05f)));
    auto inTravel = [&](int f, const vec3& w) {  // (lateral, up, forward) of a world offset
        float h = travel[f];
        vec3 fwd(std::sin(h), 0, std::cos(h)), left(std::cos(h), 0, -std::sin(h));
        return vec3(glm::dot(w, left), w.y, glm::dot(w, fwd));
    };
    float swing = 0.0f;
    for (int wj : {LeftWrist, RightWrist}) {
        std::vector<float> fw(n);
        for (int f = 0; f < n; ++f) fw[f] = inTravel(f, P[f][wj] - P[f][Pelvis]).z;
        swing = std::max(swing, percentile(fw, 0.95f) - percentile(fw, 0.05f));
    }
    set(Figure::ArmSwing, swing);

    // Knees: flexion peak and the largest one-frame change.
    std::vector<float> knees;
    float kneeStep = 0.0f;
    for (int s = 0; s < 2; ++s) {
        float prev = kneeFlexionDeg(P[0], s);
        knees.push_back(prev);
        for (int f = 1; f < n; ++f) {
            float k = kneeFlexionDeg(P[f], s);
            knees.push_back(k);
            kneeStep = std::max(kneeStep, std::fabs(k - prev));
            prev = k;
        }
    }
    set(Figure::KneePeak, percentile(knees, 0.99f));
    set(Figure::KneeStepMax, kneeStep);

    // Foot clearance: swing peak heights above the stance level, per ankle.
    std::vector<float> clear;
    const int win = static_cast<int>(std::lround(0.75f * fps));
    for (int a : {LeftAnkle, RightAnkle}) {
        std::vector<float> h(n);
        for (int f = 0; f < n; ++f) h[f] = P[f][a].y;
        h = movingAverage(h, 3);
        for (int p : swingPeaks(h, 0.04f, win))
            clear.push_back(h[p] - *std::min_element(h.begin() + std::max(0, p - win), h.begin() + std::min(n, p + win + 1)));
    }
    if (!clear.empty()) set(Figure::FootClearance, percentile(clear, 0.5f));

    // Parts the action does not drive: how far their end joint travels relative to the pelvis
    // (the root itself: in the world), in the travel frame.
    // 5-95% extent of a joint's path (the pelvis: in the world; others: relative to the pelvis).
    auto extentOf = [&](int j, bool horizontalOnly) {
        std::array<std::vector<float>, 3> c;
        for (int f = 0; f < n; ++f) {
            vec3 w = j == Pelvis ? P[f][Pelvis] - P[0][Pelvis] : P[f][j] - P[f][Pelvis];
            vec3 t = inTravel(f, w);
            for (int k = 0; k < 3; ++k) c[k].push_back(t[k]);
        }
        vec3 ext;
        for (int k = 0; k < 3; ++k) ext[k] = percentile(c[k], 0.95f) - percentile(c[k], 0.05f);
        if (horizontalOnly) ext.y = 0.0f;
        return glm::length(ext);
    };
    if (freeParts) {
        float most = 0.0f, wrist = NAN;
        for (int pi = 0; pi < kNumParts; ++pi) {
            if (!(freeParts & (1u << pi))) continue;
            Part part = static_cast<Part>(pi);
            float e = extentOf(partEndJoint(part), false);
            most = std::max(most, e);
            if (part == Part::LeftArm || part == Part::RightArm) wrist = std::isfinite(wrist) ? std::max(wrist, e) : e;
        }
        set(Figure::FreeMotion, 100.0f * most);
        set(Figure::FreeWrist, 100.0f * wrist);
    }
    set(Figure::HeadTravel, 100.0f * extentOf(Head, false));
    set(Figure::PelvisSway, 100.0f * extentOf(Pelvis, true));

    // Joint angular speed (local rotations, every joint).
    std::vector<float> w;
    w.reserve(static_cast<size_t>(n) * kNumJoints);
    for (int f = 1; f < n; ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            float d = std::fabs(glm::dot(m.frames[f - 1].rot[j], m.frames[f].rot[j]));
            w.push_back(rad2deg(2.0f * std::acos(std::min(1.0f, d))) * fps);
        }
    set(Figure::AngularSpeedP99, percentile(w, 0.99f));

    // Foot slide and penetration with contacts detected from the motion itself.
    Motion bare = m;
    bare.contacts.clear();
    if (auto mm = computeMetrics(bare)) {
        set(Figure::FootSlide, 100.0f * mm->feet.slidePerFrame);
        set(Figure::Penetration, 100.0f * mm->feet.maxPenetration);
    }
    return out;
}

bool figureInRange(Figure f, float ours, const FigureRange& r, float margin) {
    if (!std::isfinite(ours)) return false;
    const float bound = absoluteBound(f);
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return figureIsUpperBound(f) && ours <= bound;
    float widen = margin * std::fabs(0.5f * (r.lo + r.hi));
    if (figureIsUpperBound(f)) return ours <= std::max(r.hi + widen, std::isfinite(bound) ? bound : r.hi + widen);
    return ours >= r.lo - widen && ours <= r.hi + widen;
}

}  // namespace mar::metrics
