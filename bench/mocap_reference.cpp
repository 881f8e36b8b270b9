// marionette bench --mocap DIR: figures of real captures for comparison with the procedural actions.
#include "app/mocap_reference.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "core/io/bvh_retarget.h"
#include "core/metrics/naturalness.h"
#include "core/motion/kinematics.h"

namespace mar::app {
namespace {

using metrics::percentile;
std::vector<float> smooth(const std::vector<float>& v, int w) { return metrics::movingAverage(v, w); }

float angleBetween(const quat& a, const quat& b) { return 2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(a, b)))); }

std::string fmt(float v, const char* f = "%.2f") {
    if (std::isnan(v)) return "-";
    char b[32];
    std::snprintf(b, sizeof b, f, static_cast<double>(v));
    return b;
}

}  // namespace

MotionFigures measureMotion(const Motion& m) {
    MotionFigures r;
    r.frames = m.numFrames();
    r.fps = m.fps;
    r.duration = m.duration();
    if (m.frames.empty()) return r;
    const int n = m.numFrames();
    std::vector<JointPositions> P = motionJointPositions(m);
    const auto rest = m.skeleton.restPositions();
    auto sole = [&](const JointPositions& p) {
        float lo = FLT_MAX;
        for (int j : {LeftAnkle, RightAnkle, LeftFoot, RightFoot}) lo = std::min(lo, p[j].y - rest[j].y);
        return lo;
    };
    const float crown = 0.2f * glm::length(m.skeleton.offsets[LeftKnee]) / glm::length(defaultSkeleton().offsets[LeftKnee]);
    r.height = P[0][Head].y + crown - sole(P[0]);

    // Root speed.
    std::vector<float> rx(n), rz(n), py(n);
    for (int f = 0; f < n; ++f) {
        rx[f] = m.frames[f].root.x;
        rz[f] = m.frames[f].root.z;
        py[f] = m.frames[f].root.y;
    }
    int w = std::max(1, static_cast<int>(std::lround(0.2f * m.fps))) | 1;
    std::vector<float> sx = smooth(rx, w), sz = smooth(rz, w);
    float path = 0.0f;
    for (int f = 1; f < n; ++f) path += std::hypot(sx[f] - sx[f - 1], sz[f] - sz[f - 1]);
    if (r.duration > 0.0f) {
        r.netSpeed = std::hypot(rx.back() - rx.front(), rz.back() - rz.front()) / r.duration;
        r.pathSpeed = path / r.duration;
    }

    // Steps: swing peaks of either ankle.
    std::vector<int> all = metrics::stepFrames(m, P);
    r.steps = static_cast<int>(all.size());
    if (all.size() >= 2 && all.back() > all.front())
        r.cadence = 60.0f * static_cast<float>(all.size() - 1) / (static_cast<float>(all.back() - all.front()) / m.fps);
    if (r.steps >= 2) {
        std::vector<float> trend = smooth(py, std::max(3, static_cast<int>(std::lround(m.fps))) | 1), d(n);
        for (int f = 0; f < n; ++f) d[f] = py[f] - trend[f];
        r.bobCm = 100.0f * (percentile(d, 0.95f) - percentile(d, 0.05f));
    }

    // Peaks of wrists over shoulders and ankles relative to the pelvis.
    r.wristPeak = {-FLT_MAX, -FLT_MAX};
    r.ankleFloor = {-FLT_MAX, -FLT_MAX};
    for (const auto& p : P) {
        r.wristPeak[0] = std::max(r.wristPeak[0], p[LeftWrist].y - p[LeftShoulder].y);
        r.wristPeak[1] = std::max(r.wristPeak[1], p[RightWrist].y - p[RightShoulder].y);
        r.ankleFloor[0] = std::max(r.ankleFloor[0], p[LeftAnkle].y - p[Pelvis].y);
        r.ankleFloor[1] = std::max(r.ankleFloor[1], p[RightAnkle].y - p[Pelvis].y);
    }

    // Waving: the longest run with a wrist above its shoulder; zero crossings (with hysteresis) of
    // the wrist's lateral velocity relative to the chest, along the pelvis' lateral axis.
    for (int side = 0; side < 2; ++side) {
        int wj = side == 0 ? LeftWrist : RightWrist, sj = side == 0 ? LeftShoulder : RightShoulder;
        int bestA = 0, bestLen = 0;
        for (int f = 0; f < n;) {
            if (P[f][wj].y <= P[f][sj].y) {
                ++f;
                continue;
            }
            int e = f;
            while (e < n && P[e][wj].y > P[e][sj].y) ++e;
            if (e - f > bestLen) {
                bestLen = e - f;
                bestA = f;
            }
            f = e;
        }
        float runS = static_cast<float>(bestLen) / m.fps;
        if (runS < 1.0f) continue;
        std::vector<float> lat(bestLen);
        for (int k = 0; k < bestLen; ++k) {
            int f = bestA + k;
            vec3 axis = m.frames[f].rot[0] * vec3(1, 0, 0);
            lat[k] = glm::dot(P[f][wj] - P[f][Spine3], axis);
        }
        lat = smooth(lat, 3);
        int crossings = 0, sign = 0;
        for (int k = 1; k < bestLen; ++k) {
            float v = (lat[k] - lat[k - 1]) * m.fps;
            int s = v > 0.1f ? 1 : v < -0.1f ? -1 : 0;
            if (s != 0 && sign != 0 && s != sign) ++crossings;
            if (s != 0) sign = s;
        }
        float cycles = 0.5f * static_cast<float>(crossings);
        if (crossings >= 3 && (r.waveSide == 0 || cycles > r.waveCycles)) {
            r.waveSide = side == 0 ? 1 : -1;
            r.waveCycles = cycles;
            r.waveHz = cycles / runS;
        }
    }

    // Activity per part: mean angular speed of the part's local joint rotations.
    for (int pi = 0; pi < kNumParts; ++pi) {
        const auto& js = partJoints(static_cast<Part>(pi));
        double sum = 0.0;
        int cnt = 0;
        for (int j : js)
            for (int f = 1; f < n; ++f, ++cnt) sum += angleBetween(m.frames[f - 1].rot[j], m.frames[f].rot[j]) * m.fps;
        r.partActivity[pi] = cnt > 0 ? rad2deg(static_cast<float>(sum / cnt)) : 0.0f;
    }
    return r;
}

int runMocapReference(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        std::fprintf(stderr, "marionette: --mocap needs a folder of .bvh files; '%s' is not a folder\n", dir.c_str());
        return 1;
    }
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".bvh" || e.path().extension() == ".BVH") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) {
        std::fprintf(stderr, "marionette: no .bvh files in '%s'\n", dir.c_str());
        return 1;
    }
    struct Row { std::string name; MotionFigures f; };
    std::vector<Row> rows;
    std::printf("mocap reference: %zu BVH files in %s (imported at 30 fps onto SMPL)\n\n", files.size(), dir.c_str());
    for (const fs::path& p : files) {
        RetargetReport rep;
        Result<Motion> m = importBvhFile(p, &rep);
        if (!m) {
            std::printf("%s: not imported: %s\n\n", p.filename().string().c_str(), m.message().c_str());
            continue;
        }
        MotionFigures f = measureMotion(*m);
        rows.push_back({p.stem().string(), f});
        std::printf("%s  [%s, %g units/m, %s up, faced %s (yaw %.0f deg), reference %s]\n", p.filename().string().c_str(),
                    rep.skeletonKind.c_str(), static_cast<double>(rep.unitScale), rep.upAxis.c_str(), rep.forwardAxis.c_str(),
                    static_cast<double>(rep.facingYawDeg), rep.referencePose.c_str());
        std::printf("  %d frames @ %.0f fps, %.2f s; height %.2f m\n", f.frames, static_cast<double>(f.fps), static_cast<double>(f.duration),
                    static_cast<double>(f.height));
        std::printf("  root speed %.2f m/s net, %.2f m/s along the path; %d steps, cadence %s steps/min, pelvis bob %s cm\n",
                    static_cast<double>(f.netSpeed), static_cast<double>(f.pathSpeed), f.steps, fmt(f.cadence, "%.0f").c_str(),
                    fmt(f.bobCm, "%.1f").c_str());
        if (f.waveSide != 0)
            std::printf("  wave: %s wrist, %.2f Hz, %.1f cycles\n", f.waveSide > 0 ? "left" : "right", static_cast<double>(f.waveHz),
                        static_cast<double>(f.waveCycles));
        std::printf("  peaks: wrist over shoulder L %+.2f R %+.2f m; ankle relative to pelvis L %+.2f R %+.2f m\n",
                    static_cast<double>(f.wristPeak[0]), static_cast<double>(f.wristPeak[1]), static_cast<double>(f.ankleFloor[0]),
                    static_cast<double>(f.ankleFloor[1]));
        std::printf("  activity (deg/s):");
        for (int pi = 0; pi < kNumParts; ++pi)
            std::printf(" %s %.0f", partName(static_cast<Part>(pi)), static_cast<double>(f.partActivity[pi]));
        std::printf("\n\n");
    }
    if (rows.empty()) {
        std::fprintf(stderr, "marionette: none of the %zu BVH files in '%s' could be imported\n", files.size(), dir.c_str());
        return 1;
    }
    std::printf("%-40s %6s %5s %6s %6s %6s %5s %5s %5s %6s %6s %6s %6s\n", "clip", "dur_s", "h_m", "v_net", "v_path", "cad", "bob",
                "waveHz", "cyc", "wrL", "wrR", "ankL", "ankR");
    for (const Row& r : rows) {
        const MotionFigures& f = r.f;
        std::printf("%-40s %6.2f %5.2f %6.2f %6.2f %6s %5s %5s %5s %+6.2f %+6.2f %+6.2f %+6.2f\n", r.name.substr(0, 40).c_str(),
                    static_cast<double>(f.duration), static_cast<double>(f.height), static_cast<double>(f.netSpeed),
                    static_cast<double>(f.pathSpeed), fmt(f.cadence, "%.0f").c_str(), fmt(f.bobCm, "%.1f").c_str(),
                    fmt(f.waveHz).c_str(), f.waveSide ? fmt(f.waveCycles, "%.1f").c_str() : "-", static_cast<double>(f.wristPeak[0]),
                    static_cast<double>(f.wristPeak[1]), static_cast<double>(f.ankleFloor[0]), static_cast<double>(f.ankleFloor[1]));
    }
    std::printf("\nmean joint angular speed per part (deg/s)\n%-40s", "clip");
    for (int pi = 0; pi < kNumParts; ++pi) std::printf(" %9s", partName(static_cast<Part>(pi)));
    std::printf("\n");
    for (const Row& r : rows) {
        std::printf("%-40s", r.name.substr(0, 40).c_str());
        for (float a : r.f.partActivity) std::printf(" %9.0f", static_cast<double>(a));
        std::printf("\n");
    }
    return 0;
}

}  // namespace mar::app
