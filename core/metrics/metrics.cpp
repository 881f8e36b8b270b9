#include "core/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/compose/teach.h"
#include "core/motion/kinematics.h"
#include "core/rig/anatomy.h"
#include "core/rig/joint_rate.h"
#include "core/rig/rig.h"

namespace mar::metrics {
namespace {

constexpr float kBelowFloor = -0.01f;  // a sole point deeper than 1 cm counts as a penetrating frame
constexpr float kMovingSpeed = 0.1f;   // m/s: slower than this over a second is standing (sway, weight shift)

float horizontal(const vec3& d) { return std::sqrt(d.x * d.x + d.z * d.z); }

float wrapDeg(float d) {
    while (d > 180.0f) d -= 360.0f;
    while (d <= -180.0f) d += 360.0f;
    return d;
}

// Angle of the rotation taking a to b (radians, [0, pi]); atan2 stays accurate for tiny angles.
float rotationBetween(const quat& a, const quat& b) {
    quat d = glm::conjugate(a) * b;
    float s = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return 2.0f * std::atan2(s, std::fabs(d.w));
}

void keepMax(Peak& p, float v, int joint, int frame) {
    if (v > p.value || p.joint < 0) p = {v, joint, frame};
}

RootMetrics rootMetrics(const Motion& m) {
    RootMetrics r;
    const int n = m.numFrames();
    const auto& fr = m.frames;
    r.heightMin = r.heightMax = fr[0].root.y;
    float heading = wrapDeg(rad2deg(headingOf(fr[0].rot[Pelvis])));
    r.headingStart = heading;
    for (int f = 1; f < n; ++f) {
        r.pathLength += horizontal(fr[f].root - fr[f - 1].root);
        r.heightMin = std::min(r.heightMin, fr[f].root.y);
        r.heightMax = std::max(r.heightMax, fr[f].root.y);
        float h = wrapDeg(rad2deg(headingOf(fr[f].rot[Pelvis])));
        r.headingChange += wrapDeg(h - heading);
        heading = h;
    }
    r.headingEnd = heading;
    for (int f = 0; f < n && n > 1; ++f) {
        int a = std::max(0, f - 1), b = std::min(n - 1, f + 1);
        r.maxSpeed = std::max(r.maxSpeed, horizontal(fr[b].root - fr[a].root) * m.fps / (b - a));
    }
    // Cruise speed: median of the speed over one-second windows (a gait cycle, so the per-step
    // surge cancels) while moving, which leaves out starting, stopping and standing.
    const int half = std::max(1, static_cast<int>(std::lround(0.5f * m.fps)));
    std::vector<float> cruise;
    for (int f = half; f + half < n; ++f) {
        float v = horizontal(fr[f + half].root - fr[f - half].root) * m.fps / (2 * half);
        if (v > kMovingSpeed) cruise.push_back(v);
    }
    if (!cruise.empty()) {
        auto mid = cruise.begin() + static_cast<std::ptrdiff_t>(cruise.size() / 2);
        std::nth_element(cruise.begin(), mid, cruise.end());
        r.cruiseSpeed = *mid;
    }
    r.displacement = fr[n - 1].root - fr[0].root;
    r.netDisplacement = horizontal(r.displacement);
    float dur = m.duration();
    r.meanSpeed = dur > 0.0f ? r.pathLength / dur : 0.0f;
    return r;
}

FootMetrics footMetrics(const Motion& m, const std::vector<JointPositions>& pos, const MetricsOptions& opt) {
    FootMetrics out;
    const int n = m.numFrames();
    std::vector<FootContact> contacts;
    if (m.hasContacts()) {
        contacts = m.contacts;
        out.slidePerFrame = rig::meanFootSlide(m);
    } else {
        out.detected = true;
        contacts = rig::detectContacts(m, opt.contact);
        Motion flagged = m;  // meanFootSlide reads the flags from the motion
        flagged.contacts = contacts;
        out.slidePerFrame = rig::meanFootSlide(flagged);
    }
    out.slidePerSecond = out.slidePerFrame * m.fps;
    for (int side = 0; side < 2; ++side) {
        int c = 0;
        for (const FootContact& fc : contacts) c += fc[side] ? 1 : 0;
        out.contactRatio[side] = static_cast<float>(c) / static_cast<float>(n);
    }
    out.maxPenetration = rig::maxPenetration(m);
    for (int f = 0; f < n; ++f) {
        auto g = globalRotations(m.frames[f]);
        for (Side sd : {Side::Left, Side::Right}) {
            rig::SolePoints sp = rig::solePoints(m.skeleton, pos[f], g, sd);
            if (std::min(sp.heel.y, sp.toe.y) < kBelowFloor) {
                ++out.framesBelowFloor;
                break;
            }
        }
    }
    return out;
}

LimitMetrics limitMetrics(const Motion& m, int keep) {
    LimitMetrics out;
    for (int f = 0; f < m.numFrames(); ++f) {
        bool any = false;
        for (int j = 1; j < kNumJoints; ++j) {
            std::string v = anat::limitViolation(j, m.frames[f].rot[j], 5.0f);
            if (v.empty()) continue;
            any = true;
            ++out.violations;
            if (static_cast<int>(out.messages.size()) < keep) out.messages.push_back("frame " + std::to_string(f) + ": " + v);
        }
        out.frames += any ? 1 : 0;
    }
    return out;
}

Peak windowPeak(const std::vector<Peak>& perFrame, int lo, int hi) {
    Peak p;
    lo = std::max(lo, 0);
    hi = std::min(hi, static_cast<int>(perFrame.size()) - 1);
    for (int f = lo; f <= hi; ++f)
        if (perFrame[f].joint >= 0) keepMax(p, perFrame[f].value, perFrame[f].joint, perFrame[f].frame);
    return p;
}

Status checkOptions(const Motion& m, const MetricsOptions& opt) {
    if (Status s = m.validate(); !s) return s;
    if (opt.window < 0 || opt.window > 1000)
        return Status::error("metrics window must be 0..1000 frames, got " + std::to_string(opt.window));
    if (opt.maxLimitMessages < 0) return Status::error("maxLimitMessages must not be negative");
    const int n = m.numFrames();
    for (int b : opt.boundaries) {
        if (n < 2) return Status::error("a motion of one frame has no boundaries (got boundary " + std::to_string(b) + ")");
        if (b < 1 || b > n - 1)
            return Status::error("boundary frame " + std::to_string(b) + " is outside 1.." + std::to_string(n - 1) +
                                 " (the first frame of the next action, in a motion of " + std::to_string(n) + " frames)");
    }
    if (opt.unblended) {
        if (Status s = opt.unblended->validate(); !s) return Status::error("unblended motion: " + s.message());
        if (opt.unblended->numFrames() != n)
            return Status::error("unblended motion has " + std::to_string(opt.unblended->numFrames()) + " frames, the motion " +
                                 std::to_string(n));
    }
    return Status::ok();
}

MotionMetrics compute(const Motion& m, const MetricsOptions& opt) {
    MotionMetrics out;
    const int n = m.numFrames();
    const float fps = m.fps;
    out.frames = n;
    out.fps = fps;
    out.duration = m.duration();
    out.window = opt.window;

    const std::vector<JointPositions> pos = motionJointPositions(m);
    out.root = rootMetrics(m);
    out.feet = footMetrics(m, pos, opt);
    out.limits = limitMetrics(m, opt.maxLimitMessages);

    // Per-frame peaks over joints; the whole-motion and boundary peaks are maxima of these.
    // Differences are grouped so that equal positions cancel exactly (a still body reads 0).
    std::vector<Peak> accelAt(n), jerkAt(n);
    const float fps2 = fps * fps, fps3 = fps2 * fps;
    for (int f = 1; f + 1 < n; ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            float a = glm::length((pos[f + 1][j] - pos[f][j]) - (pos[f][j] - pos[f - 1][j])) * fps2;
            keepMax(accelAt[f], a, j, f);
        }
    for (int f = 2; f + 1 < n; ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            float k = glm::length((pos[f + 1][j] - pos[f - 2][j]) - 3.0f * (pos[f][j] - pos[f - 1][j])) * fps3;
            keepMax(jerkAt[f], k, j, f);
        }
    out.peakAccel = windowPeak(accelAt, 0, n - 1);
    out.peakJerk = windowPeak(jerkAt, 0, n - 1);
    out.jointStepBoundDeg = opt.jointStepBoundDeg;
    if (rig::JointStep js = rig::largestJointStep(m); js.joint >= 0) {
        out.maxJointStep = {js.deg, js.joint, js.frame};
        out.jointStepFlagged = js.deg > opt.jointStepBoundDeg;
    }

    if (n > 1) {
        for (int p = 0; p < kNumParts; ++p) {
            const std::vector<int>& joints = partJoints(static_cast<Part>(p));
            double sum = 0.0;
            for (int f = 1; f < n; ++f)
                for (int j : joints) sum += rotationBetween(m.frames[f - 1].rot[j], m.frames[f].rot[j]);
            size_t count = static_cast<size_t>(n - 1) * joints.size();
            out.partAngularSpeed[p] = count ? rad2deg(static_cast<float>(sum / count)) * fps : 0.0f;
        }
        double path3 = 0.0;
        for (int f = 1; f < n; ++f) path3 += glm::length(m.frames[f].root - m.frames[f - 1].root);
        out.rootLinearSpeed = static_cast<float>(path3) / out.duration;
    }

    std::vector<int> bs = opt.boundaries;
    std::sort(bs.begin(), bs.end());
    bs.erase(std::unique(bs.begin(), bs.end()), bs.end());
    for (int b : bs) {
        BoundaryMetrics bm;
        bm.frame = b;
        bm.transitionDistanceAfter = transitionDistanceAt(m, b);
        if (opt.unblended) bm.transitionDistanceBefore = transitionDistanceAt(*opt.unblended, b);
        bm.accel = windowPeak(accelAt, b - opt.window, b + opt.window);
        bm.jerk = windowPeak(jerkAt, b - opt.window, b + opt.window);
        out.boundaries.push_back(bm);
    }
    return out;
}

}  // namespace

float transitionDistanceAt(const Motion& m, int b) {
    if (b < 1 || b >= m.numFrames()) return 0.0f;
    return compose::transitionDistance(m.skeleton, m.frames[b - 1], m.frames[b]);
}

Result<MotionMetrics> computeMetrics(const Motion& m, const MetricsOptions& opt) {
    try {
        if (Status s = checkOptions(m, opt); !s) return s;
        return compute(m, opt);
    } catch (const std::exception& e) {
        return Result<MotionMetrics>::error(std::string("metrics failed: ") + e.what());
    }
}

}  // namespace mar::metrics
