// JSON and text renderings of MotionMetrics (key list in metrics.h).
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "core/metrics/metrics.h"
#include "core/rig/joint_rate.h"

namespace mar::metrics {
namespace {

using nlohmann::json;

// Six significant digits: enough for every figure here, and keeps floats from printing as
// 0.10700000077486038. Non-finite values become null rather than invalid JSON.
json num(float v) {
    if (!std::isfinite(v)) return nullptr;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", static_cast<double>(v));
    return std::strtod(buf, nullptr);
}

json peakJson(const Peak& p) {
    json j;
    j["value"] = num(p.value);
    j["joint"] = p.joint >= 0 ? json(jointName(p.joint)) : json(nullptr);
    j["frame"] = p.frame >= 0 ? json(p.frame) : json(nullptr);
    return j;
}

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return buf;
}

std::string row(const char* label, const std::string& value) { return format("  %-28s %s\n", label, value.c_str()); }

std::string peakText(const Peak& p, const char* unit) {
    if (p.joint < 0) return "-";
    return format("%.1f %s at %s, frame %d", static_cast<double>(p.value), unit, jointName(p.joint), p.frame);
}

std::string peakCell(const Peak& p) {
    if (p.joint < 0) return "-";
    return format("%.1f %s@%d", static_cast<double>(p.value), jointName(p.joint), p.frame);
}

}  // namespace

std::string metricsToJson(const MotionMetrics& m) {
    json j;
    j["frames"] = m.frames;
    j["fps"] = num(m.fps);
    j["duration_s"] = num(m.duration);

    const RootMetrics& r = m.root;
    j["root"] = {
        {"path_length_m", num(r.pathLength)},
        {"mean_speed_mps", num(r.meanSpeed)},
        {"max_speed_mps", num(r.maxSpeed)},
        {"cruise_speed_mps", num(r.cruiseSpeed)},
        {"net_displacement_m", num(r.netDisplacement)},
        {"displacement_m", json::array({num(r.displacement.x), num(r.displacement.y), num(r.displacement.z)})},
        {"heading_start_deg", num(r.headingStart)},
        {"heading_end_deg", num(r.headingEnd)},
        {"heading_change_deg", num(r.headingChange)},
        {"pelvis_height_min_m", num(r.heightMin)},
        {"pelvis_height_max_m", num(r.heightMax)},
    };

    const FootMetrics& f = m.feet;
    j["feet"] = {
        {"contacts", f.detected ? "detected" : "motion"},
        {"contact_ratio", {{"left", num(f.contactRatio[0])}, {"right", num(f.contactRatio[1])}}},
        {"slide_m_per_frame", num(f.slidePerFrame)},
        {"slide_m_per_s", num(f.slidePerSecond)},
        {"max_penetration_m", num(f.maxPenetration)},
        {"frames_below_1cm", f.framesBelowFloor},
    };

    j["dynamics"] = {{"peak_accel_mps2", peakJson(m.peakAccel)},
                     {"peak_jerk_mps3", peakJson(m.peakJerk)},
                     {"max_joint_step_deg", peakJson(m.maxJointStep)},
                     {"joint_step_bound_deg", num(m.jointStepBoundDeg)},
                     {"joint_step_flagged", m.jointStepFlagged}};
    j["limits"] = {{"violations", m.limits.violations}, {"frames", m.limits.frames}, {"messages", m.limits.messages}};

    json parts = json::object();
    for (int p = 0; p < kNumParts; ++p) parts[partName(static_cast<Part>(p))] = num(m.partAngularSpeed[p]);
    j["activity"] = {{"parts_deg_per_s", parts}, {"root_linear_speed_mps", num(m.rootLinearSpeed)}};

    json bs = json::array();
    double sumAfter = 0, sumBefore = 0;
    int nBefore = 0;
    for (const BoundaryMetrics& b : m.boundaries) {
        json e;
        e["frame"] = b.frame;
        e["distance_after_m"] = num(b.transitionDistanceAfter);
        e["distance_before_m"] = b.transitionDistanceBefore ? num(*b.transitionDistanceBefore) : json(nullptr);
        e["peak_accel_mps2"] = peakJson(b.accel);
        e["peak_jerk_mps3"] = peakJson(b.jerk);
        bs.push_back(e);
        sumAfter += b.transitionDistanceAfter;
        if (b.transitionDistanceBefore) {
            sumBefore += *b.transitionDistanceBefore;
            ++nBefore;
        }
    }
    const size_t nb = m.boundaries.size();
    j["transitions"] = {
        {"window", m.window},
        {"reference", {{"teach_m", num(kTeachTransitionDistance)}, {"independent_aligned_m", num(kTeachIndependentDistance)}}},
        {"mean_distance_after_m", nb ? num(static_cast<float>(sumAfter / nb)) : json(nullptr)},
        {"mean_distance_before_m", nBefore ? num(static_cast<float>(sumBefore / nBefore)) : json(nullptr)},
        {"boundaries", bs},
    };
    return j.dump();
}

std::string metricsToText(const MotionMetrics& m) {
    auto d = [](float v) { return static_cast<double>(v); };
    const RootMetrics& r = m.root;
    const FootMetrics& f = m.feet;
    std::string s;
    s += format("motion: %d frames at %g fps, %.2f s\n", m.frames, d(m.fps), d(m.duration));

    s += "root\n";
    s += row("path length (horizontal)", format("%.3f m", d(r.pathLength)));
    s += row("speed mean / max", format("%.3f / %.3f m/s", d(r.meanSpeed), d(r.maxSpeed)));
    s += row("cruise speed (1 s windows)", format("%.3f m/s", d(r.cruiseSpeed)));
    s += row("net displacement", format("%.3f m  (x %+.3f, y %+.3f, z %+.3f)", d(r.netDisplacement), d(r.displacement.x),
                                        d(r.displacement.y), d(r.displacement.z)));
    s += row("heading start / end", format("%.1f / %.1f deg", d(r.headingStart), d(r.headingEnd)));
    s += row("heading change", format("%+.1f deg (+ = left)", d(r.headingChange)));
    s += row("pelvis height", format("%.3f .. %.3f m", d(r.heightMin), d(r.heightMax)));

    s += format("feet (contacts %s)\n", f.detected ? "detected" : "from the motion");
    s += row("contact ratio left / right", format("%.0f%% / %.0f%%", d(100 * f.contactRatio[0]), d(100 * f.contactRatio[1])));
    s += row("slide during contact", format("%.4f m/frame  (%.3f m/s)", d(f.slidePerFrame), d(f.slidePerSecond)));
    s += row("ground penetration", format("max %.3f m, %d frames below -1 cm", d(f.maxPenetration), f.framesBelowFloor));

    s += "dynamics\n";
    s += row("peak acceleration", peakText(m.peakAccel, "m/s^2"));
    s += row("peak jerk", peakText(m.peakJerk, "m/s^3"));
    s += row("largest one-frame change", peakText(m.maxJointStep, "deg") +
                                             (m.jointStepFlagged ? format("  POP (over %.0f deg/frame)", d(m.jointStepBoundDeg)) : ""));

    s += "joint limits\n";
    s += row("violations (5 deg margin)", format("%d in %d frames", m.limits.violations, m.limits.frames));
    for (const std::string& msg : m.limits.messages) s += "    " + msg + "\n";

    s += "activity (mean angular speed)\n";
    for (int p = 0; p < kNumParts; ++p) s += row(partName(static_cast<Part>(p)), format("%.1f deg/s", d(m.partAngularSpeed[p])));
    s += row("root linear speed", format("%.3f m/s", d(m.rootLinearSpeed)));

    s += format("transitions (window +/-%d frames; TEACH reports %.3f m, independent generation + alignment %.3f m)\n",
                m.window, d(kTeachTransitionDistance), d(kTeachIndependentDistance));
    if (m.boundaries.empty()) {
        s += "  none given (--boundaries f1,f2,...)\n";
        return s;
    }
    s += format("  %7s  %10s  %10s  %-30s  %s\n", "frame", "before (m)", "after (m)", "peak accel (m/s^2)", "peak jerk (m/s^3)");
    double sumA = 0, sumB = 0;
    int nB = 0;
    for (const BoundaryMetrics& b : m.boundaries) {
        std::string before = b.transitionDistanceBefore ? format("%.3f", d(*b.transitionDistanceBefore)) : "-";
        s += format("  %7d  %10s  %10.3f  %-30s  %s\n", b.frame, before.c_str(), d(b.transitionDistanceAfter),
                    peakCell(b.accel).c_str(), peakCell(b.jerk).c_str());
        sumA += b.transitionDistanceAfter;
        if (b.transitionDistanceBefore) {
            sumB += *b.transitionDistanceBefore;
            ++nB;
        }
    }
    std::string meanB = nB ? format("%.3f", sumB / nB) : "-";
    s += format("  %7s  %10s  %10.3f  (TEACH %.3f m, independent generation + alignment %.3f m)\n", "mean", meanB.c_str(),
                sumA / static_cast<double>(m.boundaries.size()), d(kTeachTransitionDistance), d(kTeachIndependentDistance));
    return s;
}

}  // namespace mar::metrics
