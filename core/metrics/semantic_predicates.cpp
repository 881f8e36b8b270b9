#include "core/metrics/semantic_predicates.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "core/math/rotation.h"
#include "core/motion/kinematics.h"

namespace mar::metrics {
namespace {

float wrapDeg(float d) {
    while (d > 180.0f) d -= 360.0f;
    while (d <= -180.0f) d += 360.0f;
    return d;
}

std::vector<float> smooth3(const std::vector<float>& v) {
    std::vector<float> o(v);
    for (size_t i = 1; i + 1 < v.size(); ++i) o[i] = (v[i - 1] + v[i] + v[i + 1]) / 3.0f;
    return o;
}

// Direction reversals of a signal whose swing since the last extreme is at least `min`.
int reversals(const std::vector<float>& v, float min) {
    if (v.empty()) return 0;
    int n = 0, dir = 0;
    float lo = v[0], hi = v[0];
    for (float x : v) {
        hi = std::max(hi, x);
        lo = std::min(lo, x);
        if (dir >= 0 && hi - x >= min) {  // fell from a maximum
            if (dir > 0) ++n;
            dir = -1;
            lo = x;
        } else if (dir <= 0 && x - lo >= min) {  // rose from a minimum
            if (dir < 0) ++n;
            dir = 1;
            hi = x;
        }
    }
    return n;
}

}  // namespace

namespace {
SemanticFeatures features(const Motion& m, bool halves);
}

SemanticFeatures semanticFeatures(const Motion& m) { return features(m, true); }

namespace {

SemanticFeatures features(const Motion& m, bool halves) {
    SemanticFeatures r;
    const int n = m.numFrames();
    if (n == 0) return r;
    r.duration = m.duration();
    const std::vector<JointPositions> P = motionJointPositions(m);
    const auto rest = m.skeleton.restPositions();
    const int soleJ[2][2] = {{LeftAnkle, LeftFoot}, {RightAnkle, RightFoot}};
    float restFloor = FLT_MAX;
    for (auto& s : soleJ)
        for (int j : s) restFloor = std::min(restFloor, rest[j].y);
    r.standHeight = std::max(0.3f, rest[Pelvis].y - restFloor);

    // Soles: the lower of ankle and foot joint above where it is when standing.
    std::vector<std::array<float, 2>> sole(n);
    std::vector<float> lowest(n);
    for (int f = 0; f < n; ++f) {
        for (int s = 0; s < 2; ++s) {
            float lo = FLT_MAX;
            for (int j : soleJ[s]) lo = std::min(lo, P[f][j].y - (rest[j].y - restFloor));
            sole[f][s] = lo;
        }
        lowest[f] = std::min(sole[f][0], sole[f][1]);
    }
    // The floor is where the lower sole is at the start (captures are not always at y = 0); a
    // body that starts in the air is taken to start on the floor.
    const int head = std::min(n, 3);
    const float floorY = std::accumulate(lowest.begin(), lowest.begin() + head, 0.0f) / static_cast<float>(head);
    for (auto& s : sole) s = {s[0] - floorY, s[1] - floorY};

    // Heading (unwrapped) and the start frame.
    std::vector<float> heading(n);
    float h = rad2deg(headingOf(m.frames[0].rot[Pelvis]));
    heading[0] = h;
    for (int f = 1; f < n; ++f) {
        float hf = rad2deg(headingOf(m.frames[f].rot[Pelvis]));
        heading[f] = heading[f - 1] + wrapDeg(hf - h);
        h = hf;
    }
    r.turn = heading[n - 1] - heading[0];
    const float h0 = deg2rad(heading[0]);
    const vec3 fwdAxis(std::sin(h0), 0, std::cos(h0)), leftAxis(std::cos(h0), 0, -std::sin(h0));
    auto ground = [&](int f) { return vec3(P[f][Pelvis].x, 0, P[f][Pelvis].z); };
    vec3 d = ground(n - 1) - ground(0);
    r.fwd = glm::dot(d, fwdAxis);
    r.left = glm::dot(d, leftAxis);
    r.net = glm::length(d);
    for (int f = 1; f < n; ++f) r.path += glm::length(ground(f) - ground(f - 1));
    // Cruise speed: the fastest one-second stretch (the whole clip when shorter), so the start
    // and stop of a short run do not hide how fast it went.
    const int w1 = std::clamp(static_cast<int>(std::lround(m.fps)), 1, std::max(1, n - 1));
    for (int f = 0; f + w1 < n; ++f) r.speed = std::max(r.speed, glm::length(ground(f + w1) - ground(f)) * m.fps / static_cast<float>(w1));

    // Pelvis height: low, crouched, dips, flights.
    std::vector<float> ph(n);
    for (int f = 0; f < n; ++f) ph[f] = (P[f][Pelvis].y - floorY) / r.standHeight;
    r.low = *std::min_element(ph.begin(), ph.end());
    r.lowMetres = r.low * r.standHeight;
    int crouched = 0;
    bool inDip = false;
    for (int f = 0; f < n; ++f) {
        if (ph[f] < 0.8f) ++crouched;
        if (!inDip && ph[f] < 0.85f) {
            inDip = true;
            ++r.dips;
        } else if (inDip && ph[f] > 0.92f) {
            inDip = false;
        }
    }
    r.crouched = static_cast<float>(crouched) / static_cast<float>(n);
    // Airborne: both soles above the local floor (the lowest sole within +-0.5 s, so captures
    // whose floor drifts do not fly) for >= 0.1 s, with the pelvis up near standing height and
    // above its usual level (a run's short float with bent knees is not a jump).
    const int minAir = std::max(2, static_cast<int>(std::lround(0.1f * m.fps)));
    const int win = std::max(1, static_cast<int>(std::lround(0.5f * m.fps)));
    std::vector<float> localFloor(n), phLocal(n);
    for (int f = 0; f < n; ++f) {
        localFloor[f] = *std::min_element(lowest.begin() + std::max(0, f - win), lowest.begin() + std::min(n, f + win + 1)) - floorY;
        phLocal[f] = ph[f] - localFloor[f] / r.standHeight;
    }
    std::vector<float> phSorted = phLocal;
    std::sort(phSorted.begin(), phSorted.end());
    const float liftOff = std::max(0.95f, phSorted[phSorted.size() / 2] + 0.04f);
    auto airborne = [&](int f) { return std::min(sole[f][0], sole[f][1]) > localFloor[f] + kFlightSole; };
    for (int f = 0; f < n;) {
        if (!airborne(f)) {
            ++f;
            continue;
        }
        int e = f;
        float top = 0.0f;
        while (e < n && airborne(e)) top = std::max(top, phLocal[e++]);
        if (e - f >= minAir && top >= liftOff) ++r.flights;
        f = e;
    }

    // Arms and feet in the body frame (pelvis position and heading of each frame).
    std::array<vec3, 2> wrist0{};
    r.wristHead = r.wristShoulder = r.wristPelvis = r.foot = {-FLT_MAX, -FLT_MAX};
    r.bothWristsHead = r.bothWristsShoulder = r.bothWristsPelvis = -FLT_MAX;
    std::array<std::vector<float>, 2> lateral;
    std::array<std::vector<vec3>, 2> bodyWrist;
    const int wristJ[2] = {LeftWrist, RightWrist}, shoulderJ[2] = {LeftShoulder, RightShoulder}, ankleJ[2] = {LeftAnkle, RightAnkle};
    float tilt0 = 0.0f;
    for (int f = 0; f < n; ++f) {
        quat unyaw = yawRotation(-deg2rad(heading[f]));
        std::array<float, 3> lower = {FLT_MAX, FLT_MAX, FLT_MAX};
        for (int s = 0; s < 2; ++s) {
            vec3 w = P[f][wristJ[s]];
            vec3 q = unyaw * (w - P[f][Pelvis]);
            bodyWrist[s].push_back(q);
            if (f == 0) wrist0[s] = q;
            r.handTravel[s] = std::max(r.handTravel[s], glm::length(q - wrist0[s]));
            lateral[s].push_back(q.x);
            float a = w.y - P[f][Head].y, b = w.y - P[f][shoulderJ[s]].y, c = w.y - P[f][Pelvis].y;
            r.wristHead[s] = std::max(r.wristHead[s], a);
            r.wristShoulder[s] = std::max(r.wristShoulder[s], b);
            r.wristPelvis[s] = std::max(r.wristPelvis[s], c);
            lower = {std::min(lower[0], a), std::min(lower[1], b), std::min(lower[2], c)};
            r.foot[s] = std::max(r.foot[s], P[f][ankleJ[s]].y - P[f][Pelvis].y);
            if (sole[f][1 - s] < 0.03f) r.lift[s] = std::max(r.lift[s], sole[f][s]);
        }
        r.bothWristsHead = std::max(r.bothWristsHead, lower[0]);
        r.bothWristsShoulder = std::max(r.bothWristsShoulder, lower[1]);
        r.bothWristsPelvis = std::max(r.bothWristsPelvis, lower[2]);
        vec3 trunk = glm::normalize(P[f][Neck] - P[f][Pelvis]);
        float tilt = rad2deg(std::acos(std::clamp(trunk.y, -1.0f, 1.0f)));
        if (f == 0) tilt0 = tilt;
        r.tilt = std::max(r.tilt, tilt - tilt0);
    }
    for (int s = 0; s < 2; ++s) r.cycles[s] = reversals(smooth3(lateral[s]), 0.04f) / 2;
    // The place each wrist holds longest (most frames within kHeldRadius, at least a third of the
    // clip), and how far it goes from there between its first and last visit.
    constexpr float kHeldRadius = 0.08f;
    for (int s = 0; s < 2; ++s) {
        r.handHeldTravel[s] = r.handTravel[s];
        const std::vector<vec3>& q = bodyWrist[s];
        int best = -1, bestCount = 0;
        for (int c = 0; c < n; c += 2) {
            int k = 0;
            for (int f = 0; f < n; ++f) k += glm::length(q[f] - q[c]) <= kHeldRadius;
            if (k > bestCount) best = c, bestCount = k;
        }
        if (best < 0 || 3 * bestCount < n) continue;
        int a = 0, b = n - 1;
        while (glm::length(q[a] - q[best]) > kHeldRadius) ++a;
        while (glm::length(q[b] - q[best]) > kHeldRadius) --b;
        float most = 0.0f;
        for (int f = a; f <= b; ++f) most = std::max(most, glm::length(q[f] - q[best]));
        r.handHeldTravel[s] = most;
    }

    // Foot speed and tempo.
    const int footJ[4] = {LeftAnkle, RightAnkle, LeftFoot, RightFoot};
    for (int j : footJ) {
        std::vector<float> x(n), y(n), z(n);
        for (int f = 0; f < n; ++f) x[f] = P[f][j].x, y[f] = P[f][j].y, z[f] = P[f][j].z;
        x = smooth3(x), y = smooth3(y), z = smooth3(z);
        for (int f = 1; f + 1 < n; ++f) {
            float v = std::sqrt((x[f + 1] - x[f - 1]) * (x[f + 1] - x[f - 1]) + (y[f + 1] - y[f - 1]) * (y[f + 1] - y[f - 1]) +
                                (z[f + 1] - z[f - 1]) * (z[f + 1] - z[f - 1])) * 0.5f * m.fps;
            r.footSpeed = std::max(r.footSpeed, v);
        }
    }
    double sum = 0.0;
    for (int f = 1; f < n; ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            quat q = glm::conjugate(m.frames[f - 1].rot[j]) * m.frames[f].rot[j];
            float s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
            sum += 2.0 * std::atan2(s, std::fabs(q.w));
        }
    if (n > 1) r.tempo = rad2deg(static_cast<float>(sum / ((n - 1) * kNumJoints))) * m.fps;
    if (halves && n >= 8) {
        Motion a = m, b = m;
        a.frames.resize(n / 2);
        b.frames.erase(b.frames.begin(), b.frames.begin() + n / 2);
        a.contacts.clear(), b.contacts.clear();
        r.halves = {features(a, false), features(b, false)};
    }
    return r;
}

}  // namespace

namespace {

int sideIndex(const std::string& s) { return s == "L" ? 0 : s == "R" ? 1 : s == "both" ? 2 : -1; }

// The figure a measure names; false when the name is unknown.
bool measureValue(const std::string& name, const SemanticFeatures& f, float& out) {
    if (name.size() > 3 && name[0] == 'h' && (name[1] == '1' || name[1] == '2') && name[2] == '.') {
        static const SemanticFeatures none;
        size_t i = static_cast<size_t>(name[1] - '1');
        return measureValue(name.substr(3), f.halves.size() == 2 ? f.halves[i] : none, out);
    }
    auto simple = [&](const char* n, float v) {
        if (name != n) return false;
        out = v;
        return true;
    };
    if (simple("fwd", f.fwd) || simple("back", -f.fwd) || simple("left", f.left) || simple("right", -f.left) ||
        simple("net", f.net) || simple("path", f.path) || simple("turn", f.turn) || simple("aturn", std::fabs(f.turn)) ||
        simple("flights", static_cast<float>(f.flights)) || simple("dips", static_cast<float>(f.dips)) || simple("low", f.low) ||
        simple("crouched", f.crouched) || simple("tilt", f.tilt) || simple("speed", f.speed) ||
        simple("footspeed", f.footSpeed) || simple("tempo", f.tempo) || simple("duration", f.duration) || simple("lowm", f.lowMetres))
        return true;
    auto colon = name.find(':');
    if (colon == std::string::npos) return false;
    std::string kind = name.substr(0, colon), rest = name.substr(colon + 1);
    if (kind == "wrist") {
        auto dash = rest.find('-');
        if (dash == std::string::npos) return false;
        int s = sideIndex(rest.substr(0, dash));
        std::string ref = rest.substr(dash + 1);
        if (s < 0) return false;
        const auto& v = ref == "head" ? f.wristHead : ref == "shoulder" ? f.wristShoulder : f.wristPelvis;
        if (ref != "head" && ref != "shoulder" && ref != "pelvis") return false;
        float both = ref == "head" ? f.bothWristsHead : ref == "shoulder" ? f.bothWristsShoulder : f.bothWristsPelvis;
        out = s == 2 ? both : v[s];
        return true;
    }
    int s = sideIndex(rest);
    if (s < 0 || s == 2) return false;
    if (kind == "cycles") out = static_cast<float>(f.cycles[s]);
    else if (kind == "lift") out = f.lift[s];
    else if (kind == "foot") out = f.foot[s];
    else return false;
    return true;
}

bool compare(float a, const std::string& op, float b) {
    if (op == ">=") return a >= b;
    if (op == "<=") return a <= b;
    if (op == ">") return a > b;
    if (op == "<") return a < b;
    return std::fabs(a - b) < 1e-3f;  // "==", on counts
}

std::string format(const char* f, double a, const std::string& op, double b) {
    char buf[128];
    std::snprintf(buf, sizeof buf, f, a, op.c_str(), b);
    return buf;
}

}  // namespace

Result<std::vector<Predicate>> parsePredicates(const std::string& text) {
    std::vector<Predicate> out;
    std::stringstream all(text);
    std::string one;
    while (std::getline(all, one, ';')) {
        std::stringstream ss(one);
        std::vector<std::string> tok;
        for (std::string t; ss >> t;) tok.push_back(t);
        if (tok.empty()) continue;
        Predicate p;
        for (size_t i = 0; i < tok.size(); ++i) p.text += (i ? " " : "") + tok[i];
        auto bad = [&](const std::string& why) {
            return Result<std::vector<Predicate>>::error(Code::InvalidArgument, "predicate '" + p.text + "': " + why);
        };
        if (tok[0] == "hand") {
            if (tok.size() != 2 || sideIndex(tok[1]) < 0) return bad("use hand L|R|both");
            p.measure = "hand";
            p.arg = tok[1];
            out.push_back(p);
            continue;
        }
        if (tok.size() != 3) return bad("use MEASURE OP VALUE");
        std::string m = tok[0];
        if (m.size() > 2 && (m[0] == 'd' || m[0] == 'r') && m[1] == '.') {
            p.relation = m[0];
            m = m.substr(2);
        }
        float probe = 0;
        if (!measureValue(m, SemanticFeatures{}, probe)) return bad("unknown measure '" + m + "'");
        if (tok[1] != ">=" && tok[1] != "<=" && tok[1] != "==" && tok[1] != ">" && tok[1] != "<") return bad("unknown operator");
        char* end = nullptr;
        p.value = std::strtof(tok[2].c_str(), &end);
        if (!end || *end != '\0') return bad("value is not a number");
        p.measure = m;
        p.op = tok[1];
        out.push_back(p);
    }
    if (out.empty()) return Result<std::vector<Predicate>>::error(Code::InvalidArgument, "no predicate in '" + text + "'");
    return out;
}

PredicateOutcome evaluatePredicate(const Predicate& p, const SemanticFeatures& f, const SemanticFeatures* source) {
    PredicateOutcome o;
    if (p.measure == "hand") {
        float l = f.handTravel[0], r = f.handTravel[1];
        if (p.arg == "both") {
            o.measured = std::min(l, r);
            o.pass = l >= kHandMoves && r >= kHandMoves && std::max(l, r) <= 2.5f * std::min(l, r);
        } else {
            float mine = p.arg == "L" ? l : r, other = p.arg == "L" ? r : l;
            o.measured = mine;
            int me = p.arg == "L" ? 0 : 1;
            bool held = f.handHeldTravel[1 - me] <= 0.5f * mine;  // the other hand only takes up a guard
            o.pass = mine >= kHandMoves && (other <= 0.5f * mine || held);
        }
        o.detail = "hand " + p.arg + ": travel L " + format("%.2f%s%.2f", l, " R ", r) + ", from its held place L " +
                   format("%.2f%s%.2f", f.handHeldTravel[0], " R ", f.handHeldTravel[1]);
        return o;
    }
    float v = 0;
    measureValue(p.measure, f, v);
    if (p.relation) {
        if (!source) {
            o.detail = p.text + ": no source motion";
            return o;
        }
        float s = 0;
        measureValue(p.measure, *source, s);
        v = p.relation == 'd' ? v - s : (std::fabs(s) > 1e-6f ? v / s : 0.0f);
    }
    o.measured = v;
    o.pass = compare(v, p.op, p.value);
    o.detail = std::string(p.relation ? std::string(1, p.relation) + "." : "") + p.measure + " " + format("%.2f %s %.2f", v, p.op, p.value);
    return o;
}

}  // namespace mar::metrics
