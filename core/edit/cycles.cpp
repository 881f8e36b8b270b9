#include "core/edit/cycles.h"

#include <algorithm>
#include <cmath>

#include "core/motion/kinematics.h"
#include "core/rig/foot_contact.h"
#include "core/rig/rig.h"

namespace mar::edit {
namespace {

int median(std::vector<int> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

Cycles fromFlights(const Motion& m, const std::vector<FrameSpan>& fl) {
    Cycles c;
    const int n = m.numFrames();
    c.signal = "flight";
    c.count = static_cast<int>(fl.size());
    std::vector<int> gaps;
    for (size_t k = 1; k < fl.size(); ++k) gaps.push_back(fl[k].begin - fl[k - 1].begin);
    if (fl.size() >= 2) {
        int p = median(gaps);
        c.period = static_cast<float>(p);
        std::vector<int> mids;
        for (size_t k = 1; k < fl.size(); ++k) mids.push_back((fl[k - 1].end + fl[k].begin) / 2);
        // Extend by one period at either end when that still lies in the clip (the first and
        // last jumps then also form cycles; the seam check picks the cleanest anyway).
        if (mids.front() - p > 0) c.bounds.push_back(mids.front() - p);
        c.bounds.insert(c.bounds.end(), mids.begin(), mids.end());
        if (mids.back() + p < n - 1) c.bounds.push_back(mids.back() + p);
        for (size_t k = 0; k < fl.size(); ++k) {
            int a = k == 0 ? std::max(0, fl[k].begin - p / 2) : mids[k - 1];
            int b = k + 1 == fl.size() ? std::min(n, fl[k].end + p / 2) : mids[k];
            c.occurrences.push_back({a, b});
        }
    } else {
        // One jump: from where the pelvis leaves its start height (the crouch) to where it is back
        // at its end height after the landing dip.
        const FrameSpan& f = fl.front();
        float y0 = m.frames.front().root.y, y1 = m.frames.back().root.y;
        int a = f.begin;
        while (a > 0 && m.frames[a].root.y < y0 - 0.01f) --a;
        int lo = f.end;
        for (int k = f.end; k < n; ++k)
            if (m.frames[k].root.y < m.frames[lo].root.y) lo = k;
        int b = lo;
        while (b < n - 1 && m.frames[b].root.y < y1 - 0.01f) ++b;
        c.bounds = {a, b};
        c.period = static_cast<float>(b - a);
        c.occurrences.push_back({a, b + 1});
    }
    return c;
}

Cycles fromGait(const Motion& m) {
    Cycles c;
    const int n = m.numFrames();
    vec3 d = m.frames.back().root - m.frames.front().root;
    if (glm::length(vec2(d.x, d.z)) < 0.3f) return c;
    std::vector<FootContact> con = m.hasContacts() ? m.contacts : rig::detectContacts(m);
    std::vector<int> onsets;
    for (int f = 1; f < n; ++f)
        if (con[f][0] && !con[f - 1][0]) onsets.push_back(f);
    if (onsets.size() < 2) return c;
    c.signal = "gait";
    c.bounds = onsets;
    c.count = static_cast<int>(onsets.size()) - 1;
    std::vector<int> gaps;
    for (size_t k = 1; k < onsets.size(); ++k) {
        gaps.push_back(onsets[k] - onsets[k - 1]);
        c.occurrences.push_back({onsets[k - 1], onsets[k]});
    }
    c.period = static_cast<float>(median(gaps));
    return c;
}

// Per-frame features: end effectors relative to the pelvis in its heading frame, pelvis height.
std::vector<std::vector<float>> features(const Motion& m, PartSet parts) {
    std::vector<int> js;
    if (!parts) parts = kAllParts;
    if (parts & partBit(Part::LeftArm)) js.push_back(LeftWrist);
    if (parts & partBit(Part::RightArm)) js.push_back(RightWrist);
    if (parts & partBit(Part::LeftLeg)) js.push_back(LeftAnkle);
    if (parts & partBit(Part::RightLeg)) js.push_back(RightAnkle);
    if (parts & partBit(Part::Head)) js.push_back(Head);
    if (parts & partBit(Part::Spine)) js.push_back(Neck);
    bool root = parts & partBit(Part::Root);
    std::vector<std::vector<float>> x;
    x.reserve(m.frames.size());
    for (const Pose& p : m.frames) {
        auto j = jointPositions(m.skeleton, p);
        quat inv = yawRotation(-headingOf(p.rot[0]));
        std::vector<float> v;
        for (int k : js) {
            vec3 r = inv * (j[k] - j[Pelvis]);
            v.insert(v.end(), {r.x, r.y, r.z});
        }
        if (root) v.push_back(p.root.y);
        x.push_back(std::move(v));
    }
    return x;
}

// Subtracts a centred moving average of `w` frames (edge-clamped) from every dimension.
std::vector<std::vector<float>> detrend(const std::vector<std::vector<float>>& x, int a, int b, int w) {
    std::vector<std::vector<float>> y(x.begin() + a, x.begin() + b);
    const int n = b - a, dims = y.empty() ? 0 : static_cast<int>(y[0].size()), h = std::max(1, w / 2);
    for (int f = 0; f < n; ++f)
        for (int d = 0; d < dims; ++d) {
            double s = 0;
            for (int k = -h; k <= h; ++k) s += x[std::clamp(a + f + k, a, b - 1)][d];
            y[f][d] = x[a + f][d] - static_cast<float>(s / (2 * h + 1));
        }
    return y;
}

Cycles fromOscillation(const Motion& m, PartSet parts) {
    Cycles c;
    const int n = m.numFrames();
    auto x = features(m, parts);
    if (x.empty() || x[0].empty()) return c;
    const int dims = static_cast<int>(x[0].size());
    auto dist = [&](int f, int g) {
        float s = 0;
        for (int d = 0; d < dims; ++d) s += (x[f][d] - x[g][d]) * (x[f][d] - x[g][d]);
        return std::sqrt(s);
    };
    float maxDev = 0;
    for (int f = 0; f < n; ++f) maxDev = std::max(maxDev, dist(f, 0));
    if (maxDev < 0.05f) return c;
    int a = 0, b = n - 1;
    while (a < n && dist(a, 0) < 0.5f * maxDev) ++a;
    while (b > a && dist(b, 0) < 0.5f * maxDev) --b;
    ++b;
    // The raise into and out of the movement is no repetition: skip its tail at both ends.
    int trim = std::min(8, (b - a) / 6);
    a += trim;
    b -= trim;
    if (b - a < 12) return c;
    auto y = detrend(x, a, b, 31);
    const int len = b - a;
    std::vector<float> r(len / 2 + 1, 0.0f);
    float best = 0;
    for (int lag = 5; lag <= len / 2; ++lag) {
        double s = 0, e0 = 0, e1 = 0;
        for (int f = 0; f + lag < len; ++f)
            for (int d = 0; d < dims; ++d) {
                s += y[f][d] * y[f + lag][d];
                e0 += y[f][d] * y[f][d];
                e1 += y[f + lag][d] * y[f + lag][d];
            }
        r[lag] = e0 > 1e-12 && e1 > 1e-12 ? static_cast<float>(s / std::sqrt(e0 * e1)) : 0.0f;
        best = std::max(best, r[lag]);
    }
    int period = 0;
    for (int lag = 6; lag < len / 2; ++lag)
        if (r[lag] >= r[lag - 1] && r[lag] >= r[lag + 1] && r[lag] > 0.4f && r[lag] >= 0.85f * best) {
            period = lag;
            break;
        }
    if (!period) return c;
    y = detrend(x, a, b, period | 1);
    int dim = 0;
    float var = -1;
    for (int d = 0; d < dims; ++d) {
        double v = 0;
        for (const auto& row : y) v += row[d] * row[d];
        if (v > var) var = static_cast<float>(v), dim = d;
    }
    // Extremes of the dominant coordinate, at least 0.6 periods apart; the kind (maxima or
    // minima) farther from the start pose counts the repetitions.
    const int win = std::max(2, period / 3);
    std::vector<int> maxima, minima;
    for (int f = 0; f < len; ++f) {
        bool mx = true, mn = true;
        for (int k = std::max(0, f - win); k <= std::min(len - 1, f + win); ++k) {
            if (y[k][dim] > y[f][dim]) mx = false;
            if (y[k][dim] < y[f][dim]) mn = false;
        }
        if (mx && (maxima.empty() || f - maxima.back() > 0.6f * period)) maxima.push_back(f);
        if (mn && (minima.empty() || f - minima.back() > 0.6f * period)) minima.push_back(f);
    }
    auto spread = [&](const std::vector<int>& e) {
        double s = 0;
        for (int f : e) s += std::fabs(x[a + f][dim] - x[0][dim]);
        return e.empty() ? 0.0 : s / e.size();
    };
    const std::vector<int>& ext = spread(maxima) >= spread(minima) ? maxima : minima;
    if (ext.size() < 2) return c;
    c.signal = "oscillation";
    c.period = static_cast<float>(period);
    c.count = static_cast<int>(ext.size());
    for (int f : ext) c.bounds.push_back(a + f);
    for (size_t k = 0; k < ext.size(); ++k) {
        int lo = k == 0 ? std::max(0, c.bounds[k] - period / 2) : (c.bounds[k - 1] + c.bounds[k]) / 2;
        int hi = k + 1 == ext.size() ? std::min(n, c.bounds[k] + period / 2) : (c.bounds[k] + c.bounds[k + 1]) / 2;
        c.occurrences.push_back({lo, hi});
    }
    return c;
}

// A single action that returns to its start pose (a squat, a bow): the whole movement is one
// repetition, from just before it leaves the start pose to just after it settles.
Cycles fromWholeAction(const Motion& m) {
    Cycles c;
    const int n = m.numFrames();
    const float cosLim = std::cos(deg2rad(3.0f) / 2.0f);
    auto differs = [&](const Pose& a, const Pose& b, float lim) {
        if (glm::length(a.root - b.root) > 0.02f) return true;
        for (int j = 1; j < kNumJoints; ++j)
            if (std::fabs(glm::dot(a.rot[j], b.rot[j])) < lim) return true;
        return std::fabs(glm::dot(removeYaw(a.rot[0]), removeYaw(b.rot[0]))) < lim;
    };
    // Returning: every joint back within 10 cm of where it started (relative to the pelvis; a
    // foot may end turned out, which the seam fade absorbs).
    {
        auto ja = jointPositions(m.skeleton, m.frames.front()), jb = jointPositions(m.skeleton, m.frames.back());
        if (std::fabs(ja[0].y - jb[0].y) > 0.05f) return c;
        quat ia = yawRotation(-headingOf(m.frames.front().rot[0])), ib = yawRotation(-headingOf(m.frames.back().rot[0]));
        for (int j = 1; j < kNumJoints; ++j)
            if (glm::length(ia * (ja[j] - ja[0]) - ib * (jb[j] - jb[0])) > 0.10f) return c;
    }
    int a = 0, b = n - 1;
    while (a < n - 1 && !differs(m.frames[a + 1], m.frames.front(), cosLim)) ++a;
    while (b > 0 && !differs(m.frames[b - 1], m.frames.back(), cosLim)) --b;
    if (b - a < 8) return c;
    c.signal = "action";
    c.count = 1;
    c.bounds = {a, b};
    c.period = static_cast<float>(b - a);
    c.occurrences.push_back({a, b + 1});
    return c;
}

}  // namespace

std::vector<FrameSpan> flightPhases(const Motion& m, float minClearance, int minFrames) {
    std::vector<FrameSpan> out;
    const int n = m.numFrames();
    for (int f = 0; f < n;) {
        if (rig::lowestSole(m.skeleton, m.frames[f]) <= minClearance) {
            ++f;
            continue;
        }
        int e = f;
        while (e < n && rig::lowestSole(m.skeleton, m.frames[e]) > minClearance) ++e;
        if (e - f >= minFrames) out.push_back({f, e});
        f = e;
    }
    return out;
}

Cycles detectCycles(const Motion& m, PartSet parts) {
    if (m.numFrames() < 8) return {};
    bool legs = !parts || (parts & kLegsAndRoot);
    if (legs) {
        auto fl = flightPhases(m);
        // Running also has flight phases, but it travels: count its gait cycles instead.
        vec3 d = m.frames.back().root - m.frames.front().root;
        float travel = glm::length(vec2(d.x, d.z));
        if (!fl.empty() && (travel < 0.3f * static_cast<float>(fl.size()) + 1.0f || fl.size() <= 6))
            return fromFlights(m, fl);
        Cycles g = fromGait(m);
        if (g.count > 0) return g;
    }
    Cycles o = fromOscillation(m, parts);
    if (o.count > 0) return o;
    return fromWholeAction(m);
}

}  // namespace mar::edit
