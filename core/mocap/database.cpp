#include "core/mocap/database.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/io/asf_amc.h"
#include "core/io/bvh.h"
#include "core/io/bvh_retarget.h"
#include "core/io/motion_file.h"
#include "core/motion/kinematics.h"
#include "core/rig/foot_contact.h"
#include "core/util/file_io.h"
#include "core/util/hash.h"
#include "core/util/page_buffer.h"

namespace mar::mocap {

namespace {

constexpr char kMagic[8] = {'M', 'A', 'R', 'M', 'D', 'B', '\r', '\n'};
constexpr uint32_t kMaxPayload = 1u << 30;       // 1 GiB uncompressed
constexpr size_t kFrameBytes = 12 + kNumJoints * 8 + 1;
constexpr int kFuture[3] = {10, 20, 30};         // 0.33, 0.67, 1.0 s at 30 fps

// Feature groups: [begin, end) and weight (the matcher's priorities, DESIGN §5b). The gait label's
// cost, kGaitMismatchCost (database.h), is added on top of them.
struct Group { int a, b; float w; };
constexpr Group kGroups[] = {{0, 6, 0.75f}, {6, 12, 1.0f}, {12, 15, 1.0f}, {15, 21, 1.0f}, {21, 27, 1.5f}};

vec3 toLocal(const vec3& v, float h) { return yawRotation(-h) * v; }

std::optional<Direction> directionFromName(const std::string& s) {
    for (int d = 0; d <= static_cast<int>(Direction::Out); ++d)
        if (s == directionName(static_cast<Direction>(d))) return static_cast<Direction>(d);
    return std::nullopt;
}

std::optional<Side> mirrorSide(std::optional<Side> s) {
    if (!s || *s == Side::Both) return s;
    return *s == Side::Left ? Side::Right : Side::Left;
}

std::optional<Direction> mirrorDirection(std::optional<Direction> d) {
    if (!d) return d;
    switch (*d) {
        case Direction::Left: return Direction::Right;
        case Direction::Right: return Direction::Left;
        case Direction::Clockwise: return Direction::CounterClockwise;
        case Direction::CounterClockwise: return Direction::Clockwise;
        default: return d;
    }
}

// Little-endian writer / bounds-checked reader.
struct Writer {
    std::string s;
    template <class T>
    void pod(T v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); }
    void bytes(const std::string& b) { s += b; }
};

struct Reader {
    std::string_view d;
    size_t pos = 0;
    bool ok = true;
    size_t left() const { return d.size() - pos; }
    template <class T>
    T pod() {
        T v{};
        if (left() < sizeof v) { ok = false; return v; }
        std::memcpy(&v, d.data() + pos, sizeof v);
        pos += sizeof v;
        return v;
    }
    std::string str(size_t n) {
        if (left() < n) { ok = false; return {}; }
        std::string r(d.substr(pos, n));
        pos += n;
        return r;
    }
};

std::string hex64(uint64_t v) {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
    return b;
}

}  // namespace

Gait gaitOf(const std::string& a) { return a == "walk" ? Gait::Walk : a == "run" || a == "jog" ? Gait::Fast : Gait::None; }

bool isLocomotion(const std::string& a) {
    return a == "walk" || a == "run" || a == "jog" || a == "side_step" || a == "turn" || a == "idle";
}

int Database::numOriginals() const {
    int n = 0;
    for (const Clip& c : clips) n += c.mirrored ? 0 : 1;
    return n;
}

namespace {
void decodeFrames(Clip& c);  // below, next to the reader
}  // namespace

const Clip& Database::clipFrames(int i, Clip& scratch) const {
    const Clip& c = clips[i];
    if (!c.frames.empty()) return c;
    if (c.mirrored && c.source >= 0) {
        Clip orig;
        const Clip& o = clipFrames(c.source, orig);
        scratch = mirrorClip(o);
        scratch.source = c.source;
        return scratch;
    }
    if (!c.packed) return c;
    scratch = c;
    decodeFrames(scratch);
    return scratch;
}

float Database::secondsOf(const std::string& action) const {
    float s = 0;
    for (const Segment& g : segments)
        if (g.action == action && g.quality != Quality::Poor && !clips[g.clip].mirrored) s += g.end - g.start;
    return s;
}

namespace {

// Ankle positions by forward kinematics along the two leg chains only (the features need no more).
std::array<vec3, 2> anklePositions(const Pose& p) {
    const Skeleton& sk = defaultSkeleton();
    std::array<vec3, 2> out;
    for (int s = 0; s < 2; ++s) {
        int hip = LeftHip + s, knee = LeftKnee + s, ankle = LeftAnkle + s;
        quat g = p.rot[0];
        vec3 x = p.root + g * sk.offsets[hip];
        g = g * p.rot[hip];
        x += g * sk.offsets[knee];
        g = g * p.rot[knee];
        out[s] = x + g * sk.offsets[ankle];
    }
    return out;
}

void featuresAt(const Clip& c, const std::vector<std::array<vec3, 2>>& ank, const std::vector<float>& heading, int f, float* out) {
    const int n = c.numFrames();
    auto at = [&](int i) { return std::clamp(i, 0, n - 1); };
    f = at(f);
    int fp = f > 0 ? f - 1 : at(f + 1);
    const Pose& p = c.frames[f];
    float h = heading[f];
    vec3 org(p.root.x, 0, p.root.z);
    float dt = (f > 0 ? 1.0f : -1.0f) * kDefaultFps;  // 1 / frame time; negative when differencing forwards
    int k = 0;
    for (int s = 0; s < 2; ++s) {
        vec3 v = toLocal(ank[f][s] - org, h);
        out[k++] = v.x; out[k++] = v.y; out[k++] = v.z;
    }
    for (int s = 0; s < 2; ++s) {
        vec3 v = toLocal((ank[f][s] - ank[fp][s]) * dt, h);
        out[k++] = v.x; out[k++] = v.y; out[k++] = v.z;
    }
    vec3 hv = toLocal((p.root - c.frames[fp].root) * dt, h);
    out[k++] = hv.x; out[k++] = hv.y; out[k++] = hv.z;
    for (int t : kFuture) {
        vec3 q = toLocal(c.frames[at(f + t)].root - org, h);
        out[k++] = q.x; out[k++] = q.z;
    }
    for (int t : kFuture) {
        float dh = heading[at(f + t)] - h;
        out[k++] = std::sin(dh); out[k++] = std::cos(dh);
    }
}

void clipFeatures(const Clip& c, float* out) {
    std::vector<std::array<vec3, 2>> ank(c.frames.size());
    std::vector<float> heading(c.frames.size());
    for (size_t f = 0; f < c.frames.size(); ++f) {
        ank[f] = anklePositions(c.frames[f]);
        heading[f] = headingOf(c.frames[f].rot[0]);
    }
    for (int f = 0; f < c.numFrames(); ++f) featuresAt(c, ank, heading, f, out + static_cast<size_t>(f) * kFeatureDim);
}

}  // namespace

void rawFeatures(const Clip& c, int f, float* out) {
    std::vector<std::array<vec3, 2>> ank(c.frames.size());
    std::vector<float> heading(c.frames.size());
    for (size_t i = 0; i < c.frames.size(); ++i) {
        ank[i] = anklePositions(c.frames[i]);
        heading[i] = headingOf(c.frames[i].rot[0]);
    }
    featuresAt(c, ank, heading, f, out);
}

Clip mirrorClip(const Clip& c) {
    Clip o;
    o.name = c.name;
    o.source = c.source;
    o.trimmedS = c.trimmedS;
    o.contacts = c.contacts;
    o.frames.resize(c.frames.size());
    o.mirrored = true;
    if (c.frames.empty()) return o;
    float h = headingOf(c.frames[0].rot[0]);
    vec3 org = c.frames[0].root;
    quat inv = yawRotation(-h), fwd = yawRotation(h);
    for (size_t f = 0; f < c.frames.size(); ++f) {
        // To the first frame's canonical frame, reflect across its YZ plane, and back.
        Pose w = c.frames[f];
        Pose can = w;
        can.root = inv * (w.root - vec3(org.x, 0.0f, org.z));
        can.rot[0] = normalizeSafe(inv * w.rot[0]);
        Pose m;
        m.root = vec3(-can.root.x, can.root.y, can.root.z);
        for (int j = 0; j < kNumJoints; ++j) {
            const quat& q = can.rot[mirrorJoint(j)];
            m.rot[j] = quat(q.w, q.x, -q.y, -q.z);
        }
        m.root = fwd * m.root + vec3(org.x, 0.0f, org.z);
        m.rot[0] = normalizeSafe(fwd * m.rot[0]);
        o.frames[f] = m;
    }
    for (auto& ct : o.contacts) std::swap(ct[0], ct[1]);
    return o;
}

void Database::finalize() {
    bool hasMirrors = std::any_of(clips.begin(), clips.end(), [](const Clip& c) { return c.mirrored; });
    bool anyLoco = std::any_of(segments.begin(), segments.end(), [](const Segment& s) { return isLocomotion(s.action); });
    if (!hasMirrors) {
        int n = static_cast<int>(clips.size());
        // Mirrors of clips that motion matching searches are made now (their features are needed);
        // the others only when a segment of theirs is played (clipFrames), which keeps loading fast.
        std::vector<uint8_t> eager(n, anyLoco ? 0 : 1);
        for (const Segment& s : segments)
            if (isLocomotion(s.action) && s.quality != Quality::Poor) eager[s.clip] = 1;
        clips.reserve(2 * clips.size());
        for (int i = 0; i < n; ++i) {
            if (eager[i]) {
                clips.push_back(mirrorClip(clips[i]));
            } else {
                Clip lazy;
                lazy.name = clips[i].name;
                lazy.mirrored = true;
                clips.push_back(std::move(lazy));
            }
            clips.back().source = i;
        }
        size_t ns = segments.size();
        for (size_t i = 0; i < ns; ++i) {
            Segment s = segments[i];
            s.clip += n;
            s.side = mirrorSide(s.side);
            s.direction = mirrorDirection(s.direction);
            segments.push_back(s);
        }
    }
    clipStart.clear(); frameClip.clear(); frameIndex.clear();
    for (int c = 0; c < static_cast<int>(clips.size()); ++c) {
        clipStart.push_back(static_cast<int>(frameClip.size()));
        for (int f = 0; f < clips[c].numFrames(); ++f) { frameClip.push_back(c); frameIndex.push_back(f); }
    }
    const int total = totalFrames();
    // Matchable: inside a locomotion segment (every frame when the library has no such labels),
    // with a third of a second left to play before the clip ends.
    matchable.assign(total, 0);
    for (int g = 0; g < total; ++g) matchable[g] = anyLoco ? 0 : 1;
    for (const Segment& s : segments) {
        if (!isLocomotion(s.action) || s.quality == Quality::Poor) continue;
        int a = std::max(0, static_cast<int>(std::floor(s.start * kDefaultFps)));
        int b = std::min(clips[s.clip].numFrames() - 1, static_cast<int>(std::ceil(s.end * kDefaultFps)));
        for (int f = a; f <= b; ++f) matchable[clipStart[s.clip] + f] = 1;
    }
    for (int g = 0; g < total; ++g)
        if (frameIndex[g] + 10 >= clips[frameClip[g]].numFrames()) matchable[g] = 0;
    frameGait.assign(total, Gait::None);
    for (const Segment& s : segments) {
        Gait k = gaitOf(s.action);
        if (k == Gait::None || s.quality == Quality::Poor) continue;
        int a = std::max(0, static_cast<int>(std::floor(s.start * kDefaultFps)));
        int b = std::min(clips[s.clip].numFrames() - 1, static_cast<int>(std::ceil(s.end * kDefaultFps)));
        for (int f = a; f <= b; ++f) frameGait[clipStart[s.clip] + f] = k;
    }
    features.assign(static_cast<size_t>(total) * kFeatureDim, 0.0f);
    // Playback never leaves the clip it jumped into, so only clips with matchable frames need features.
    for (size_t c = 0; c < clips.size(); ++c) {
        int a = clipStart[c], n = clips[c].numFrames();
        if (std::any_of(matchable.begin() + a, matchable.begin() + a + n, [](uint8_t m) { return m != 0; }))
            clipFeatures(clips[c], &features[static_cast<size_t>(a) * kFeatureDim]);
    }
    // Normalise each group by its standard deviation over the matchable frames, then weight it.
    featureMean.assign(kFeatureDim, 0.0f);
    featureScale.assign(kFeatureDim, 1.0f);
    double cnt = 0;
    std::vector<double> sum(kFeatureDim, 0.0), sq(kFeatureDim, 0.0);
    for (int g = 0; g < total; ++g) {
        if (!matchable[g]) continue;
        cnt += 1;
        for (int k = 0; k < kFeatureDim; ++k) sum[k] += features[static_cast<size_t>(g) * kFeatureDim + k];
    }
    if (cnt < 1) return;
    for (int k = 0; k < kFeatureDim; ++k) featureMean[k] = static_cast<float>(sum[k] / cnt);
    for (int g = 0; g < total; ++g) {
        if (!matchable[g]) continue;
        for (int k = 0; k < kFeatureDim; ++k) {
            double d = features[static_cast<size_t>(g) * kFeatureDim + k] - featureMean[k];
            sq[k] += d * d;
        }
    }
    for (const Group& gr : kGroups) {
        double v = 0;
        for (int k = gr.a; k < gr.b; ++k) v += sq[k] / cnt;
        float sd = static_cast<float>(std::sqrt(v / (gr.b - gr.a)));
        for (int k = gr.a; k < gr.b; ++k) featureScale[k] = gr.w / std::max(sd, 1e-3f);
    }
    for (int g = 0; g < total; ++g)
        for (int k = 0; k < kFeatureDim; ++k) {
            float& x = features[static_cast<size_t>(g) * kFeatureDim + k];
            x = (x - featureMean[k]) * featureScale[k];
        }
    computeBlockBounds();
}

void Database::computeBlockBounds() {
    const int total = totalFrames(), blocks = (total + kMatchBlock - 1) / kMatchBlock;
    const int groups = (blocks + kMatchGroup - 1) / kMatchGroup;
    blockLo.assign(static_cast<size_t>(blocks) * kBoxStride, 1e30f);
    blockHi.assign(static_cast<size_t>(blocks) * kBoxStride, -1e30f);
    blockAny.assign(blocks, 0);
    groupLo.assign(static_cast<size_t>(groups) * kBoxStride, 1e30f);
    groupHi.assign(static_cast<size_t>(groups) * kBoxStride, -1e30f);
    groupAny.assign(groups, 0);
    blockFeatures.assign(static_cast<size_t>(blocks) * kFeatureDim * kMatchBlock, 0.0f);
    for (int g = 0; g < total; ++g) {
        const size_t b = static_cast<size_t>(g / kMatchBlock), i = static_cast<size_t>(g % kMatchBlock);
        for (int k = 0; k < kFeatureDim; ++k) blockFeatures[(b * kFeatureDim + k) * kMatchBlock + i] = feature(g)[k];
    }
    for (int g = 0; g < total; ++g) {
        if (!matchable[g]) continue;
        const size_t b = static_cast<size_t>(g / kMatchBlock), s = b / kMatchGroup;
        blockAny[b] = groupAny[s] = 1;
        for (int k = 0; k < kFeatureDim; ++k) {
            blockLo[b * kBoxStride + k] = std::min(blockLo[b * kBoxStride + k], feature(g)[k]);
            blockHi[b * kBoxStride + k] = std::max(blockHi[b * kBoxStride + k], feature(g)[k]);
            groupLo[s * kBoxStride + k] = std::min(groupLo[s * kBoxStride + k], feature(g)[k]);
            groupHi[s * kBoxStride + k] = std::max(groupHi[s * kBoxStride + k], feature(g)[k]);
        }
    }
    // The padding: an empty gap (lo = hi = 0 against the query's 0).
    for (int b = 0; b < blocks; ++b)
        for (int k = kFeatureDim; k < kBoxStride; ++k) blockLo[b * kBoxStride + k] = blockHi[b * kBoxStride + k] = 0.0f;
    for (int s = 0; s < groups; ++s)
        for (int k = kFeatureDim; k < kBoxStride; ++k) groupLo[s * kBoxStride + k] = groupHi[s * kBoxStride + k] = 0.0f;
}

std::string serializeDatabase(const Database& db) {
    // Index (stored plainly, so a model can answer covers() without decoding frames): clip names
    // and frame counts, the segment table. Payload (zlib): the frames.
    Writer ix, w;
    std::vector<int> index(db.clips.size(), -1);
    uint32_t n = 0;
    for (size_t i = 0; i < db.clips.size(); ++i)
        if (!db.clips[i].mirrored) index[i] = static_cast<int>(n++);
    uint32_t ns = 0;
    for (const Segment& s : db.segments) ns += index[s.clip] >= 0 ? 1 : 0;
    ix.pod(n);
    ix.pod(ns);
    for (size_t ci = 0; ci < db.clips.size(); ++ci) {
        if (db.clips[ci].mirrored) continue;
        Clip scratch;
        const Clip& c = db.clipFrames(static_cast<int>(ci), scratch);
        std::string name = c.name.substr(0, 65535);
        ix.pod(static_cast<uint16_t>(name.size()));
        ix.bytes(name);
        ix.pod(static_cast<uint32_t>(c.frames.size()));
        for (size_t f = 0; f < c.frames.size(); ++f) {
            const Pose& p = c.frames[f];
            for (int k = 0; k < 3; ++k) w.pod(static_cast<int32_t>(std::lround(std::clamp(p.root[k], -1e6f, 1e6f) * 1000.0f)));
            for (const quat& q0 : p.rot) {
                // Already unit within the quantisation step: written as is, so a loaded database
                // re-serialises to the same bytes (and hash).
                float len = glm::length(q0);
                quat q = std::isfinite(len) && std::fabs(len - 1.0f) < 1e-3f ? q0 : normalizeSafe(q0);
                if (q.w < 0) q = -q;
                for (float v : {q.w, q.x, q.y, q.z}) w.pod(static_cast<int16_t>(std::lround(std::clamp(v, -1.0f, 1.0f) * 32767.0f)));
            }
            uint8_t bits = 0;
            if (f < c.contacts.size()) bits = (c.contacts[f][0] ? 1 : 0) | (c.contacts[f][1] ? 2 : 0);
            w.pod(bits);
        }
    }
    for (const Segment& s : db.segments) {
        if (index[s.clip] < 0) continue;
        ix.pod(static_cast<uint32_t>(index[s.clip]));
        ix.pod(s.start);
        ix.pod(s.end);
        std::string a = s.action.substr(0, 255);
        ix.pod(static_cast<uint8_t>(a.size()));
        ix.bytes(a);
        ix.pod(static_cast<int8_t>(s.side ? static_cast<int>(*s.side) : -1));
        ix.pod(static_cast<int8_t>(s.direction ? static_cast<int>(*s.direction) : -1));
        ix.pod(static_cast<uint8_t>(s.quality));
    }
    const std::string& payload = w.s;
    uLongf cap = compressBound(payload.size());
    std::string comp(cap, '\0');
    if (compress2(reinterpret_cast<Bytef*>(comp.data()), &cap, reinterpret_cast<const Bytef*>(payload.data()), payload.size(), 9) != Z_OK)
        return {};
    comp.resize(cap);
    Fnv1a h;
    h.bytes(ix.s.data(), ix.s.size());
    h.bytes(payload.data(), payload.size());
    Writer out;
    out.s.append(kMagic, sizeof kMagic);
    out.pod(kMdbVersion);
    out.pod(static_cast<uint32_t>(ix.s.size()));
    out.pod(static_cast<uint32_t>(payload.size()));
    out.pod(static_cast<uint32_t>(comp.size()));
    out.pod(h.h);
    out.bytes(ix.s);
    out.bytes(comp);
    return out.s;
}

namespace {
void decodeFrames(Clip& c) {
    if (!c.packed || !c.frames.empty()) return;
    const char* p = c.packed.get() + c.packedOffset;
    c.frames.resize(c.stored);
    c.contacts.resize(c.stored);
    for (int f = 0; f < c.stored; ++f, p += kFrameBytes) {
        Pose& q = c.frames[f];
        int32_t r[3];
        std::memcpy(r, p, 12);
        q.root = vec3(r[0], r[1], r[2]) / 1000.0f;
        int16_t v[kNumJoints * 4];
        std::memcpy(v, p + 12, sizeof v);
        for (int j = 0; j < kNumJoints; ++j)
            q.rot[j] = quat(v[j * 4] / 32767.0f, v[j * 4 + 1] / 32767.0f, v[j * 4 + 2] / 32767.0f, v[j * 4 + 3] / 32767.0f);
        uint8_t bits = static_cast<uint8_t>(p[kFrameBytes - 1]);
        c.contacts[f] = {(bits & 1) != 0, (bits & 2) != 0};
    }
}
}  // namespace

namespace {
// The squared lengths (sums of four squared int16) that pass |sqrt(sq) / 32767 - 1| <= 1e-3 in
// double: an interval, the test being monotone in sq. Found once with that very expression, so the
// integer range check decides every frame exactly as the expression would.
struct UnitRange { int64_t lo, hi; };
UnitRange unitRange() {
    auto ok = [](int64_t sq) { return !(std::fabs(std::sqrt(static_cast<double>(sq)) / 32767.0 - 1.0) > 1e-3); };
    auto edge = [&](int64_t in, int64_t out) {  // ok(in) && !ok(out): the last ok from in toward out
        while (in - out > 1 || out - in > 1) {
            int64_t mid = in + (out - in) / 2;
            (ok(mid) ? in : out) = mid;
        }
        return in;
    };
    const int64_t unit = int64_t{32767} * 32767;
    return {edge(unit, 0), edge(unit, int64_t{4} * 32768 * 32768)};
}

// Every packed frame: unit rotations and contact flags; "" or the first problem.
std::string checkFrames(std::string_view payload) {
    static const UnitRange range = unitRange();
    const char* p = payload.data();
    for (size_t at = 0; at < payload.size(); at += kFrameBytes) {
        int16_t v[kNumJoints * 4];
        std::memcpy(v, p + at + 12, sizeof v);
        bool unit = true;
        for (int j = 0; j < kNumJoints; ++j) {
            int64_t sq = 0;
            for (int k = 0; k < 4; ++k) sq += int32_t{v[j * 4 + k]} * v[j * 4 + k];
            unit &= sq >= range.lo && sq <= range.hi;
        }
        if (!unit) return "motion database: a non-unit rotation in frame " + std::to_string(at / kFrameBytes);
        if (static_cast<uint8_t>(p[at + kFrameBytes - 1]) > 3) return "motion database: bad contact flags";
    }
    return {};
}

constexpr size_t kHeaderBytes = sizeof kMagic + 4 * sizeof(uint32_t) + sizeof(uint64_t);

// `fileSize`: the size of the whole file when `bytes` holds only its header and index (an
// index-only read that never touches the frames); 0 when `bytes` is the whole file.
Result<Database> parseDatabaseBytes(std::string_view bytes, bool indexOnly, uint64_t fileSize) {
    using R = Result<Database>;
    Reader hd{bytes};
    if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        return R::error("not a Marionette motion database (.mdb)");
    hd.pos = sizeof kMagic;
    uint32_t version = hd.pod<uint32_t>(), ixBytes = hd.pod<uint32_t>(), raw = hd.pod<uint32_t>(), comp = hd.pod<uint32_t>();
    uint64_t hash = hd.pod<uint64_t>();
    if (!hd.ok) return R::error("motion database: truncated header");
    if (version != kMdbVersion) return R::error("motion database: unsupported version " + std::to_string(version));
    if (fileSize) {
        if (ixBytes > hd.left() || fileSize != kHeaderBytes + static_cast<uint64_t>(ixBytes) + comp)
            return R::error("motion database: section sizes do not match the file");
    } else if (ixBytes > hd.left() || comp != hd.left() - ixBytes) {
        return R::error("motion database: section sizes do not match the file");
    }
    // zlib cannot expand more than ~1032:1; a larger claim is a hostile header.
    if (raw > kMaxPayload || raw / 1032 > comp) return R::error("motion database: implausible payload size");
    std::string_view ixView = bytes.substr(hd.pos, ixBytes);
    std::string_view compView = bytes.substr(hd.pos + ixBytes);
    Reader r{ixView};
    Database db;
    db.hash = hex64(hash);
    uint32_t n = r.pod<uint32_t>(), ns = r.pod<uint32_t>();
    if (!r.ok || n > r.left() / 6 || ns > r.left() / 16) return R::error("motion database: bad clip or segment count");
    std::vector<uint32_t> frames(n);
    uint64_t totalFrames = 0;
    db.clips.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
        uint16_t len = r.pod<uint16_t>();
        db.clips[i].name = r.str(len);
        frames[i] = r.pod<uint32_t>();
        totalFrames += frames[i];
        if (!r.ok || frames[i] == 0) return R::error("motion database: clip " + std::to_string(i) + " is truncated or empty");
    }
    if (totalFrames * kFrameBytes != raw) return R::error("motion database: frame counts do not match the payload size");
    for (uint32_t i = 0; i < ns; ++i) {
        Segment s;
        uint32_t clip = r.pod<uint32_t>();
        s.start = r.pod<float>();
        s.end = r.pod<float>();
        s.action = r.str(r.pod<uint8_t>());
        int8_t side = r.pod<int8_t>(), dir = r.pod<int8_t>();
        uint8_t q = r.pod<uint8_t>();
        if (!r.ok) return R::error("motion database: truncated segment table");
        if (clip >= n || !std::isfinite(s.start) || !std::isfinite(s.end) || s.start < 0 || s.end < s.start || side < -1 || side > 2 ||
            dir < -1 || dir > static_cast<int>(Direction::Out) || q > 3 || s.action.empty())
            return R::error("motion database: bad segment " + std::to_string(i));
        s.clip = static_cast<int>(clip);
        if (side >= 0) s.side = static_cast<Side>(side);
        if (dir >= 0) s.direction = static_cast<Direction>(dir);
        s.quality = static_cast<Quality>(q);
        db.segments.push_back(std::move(s));
    }
    if (r.left() != 0) return R::error("motion database: trailing bytes in the index");
    if (indexOnly) return db;  // the frames (and the checksum) are read when the model first needs them
    std::shared_ptr<char[]> buf = allocatePageBuffer(raw);  // uninitialised: zlib fills it
    if (!buf) return R::error("motion database: out of memory");
    uLongf got = raw;
    if (uncompress(reinterpret_cast<Bytef*>(buf.get()), &got, reinterpret_cast<const Bytef*>(compView.data()), comp) != Z_OK ||
        got != raw)
        return R::error("motion database: corrupt compressed data");
    std::string_view payload(buf.get(), raw);
    // The checksum is one serial multiply chain over every byte; it runs beside the frame checks
    // (and is still the first error reported).
    uint64_t sum = 0;
    auto checksum = [&] {
        Fnv1a h;
        h.bytes(ixView.data(), ixView.size());
        h.bytes(payload.data(), payload.size());
        sum = h.h;
    };
    std::jthread summer;  // joins on every way out
    try {
        summer = std::jthread(checksum);
    } catch (const std::system_error&) {
        checksum();  // no thread to be had: in line
    }
    std::string bad = checkFrames(payload);
    if (summer.joinable()) summer.join();
    if (sum != hash) return R::error("motion database: checksum mismatch");
    if (!bad.empty()) return R::error(bad);
    // Decode only the clips motion matching searches (the others when a segment of theirs is
    // played: Database::clipFrames).
    std::shared_ptr<const char[]> packed = buf;
    bool anyLoco = std::any_of(db.segments.begin(), db.segments.end(), [](const Segment& s) { return isLocomotion(s.action); });
    std::vector<uint8_t> eager(n, anyLoco ? 0 : 1);
    for (const Segment& s : db.segments)
        if (isLocomotion(s.action) && s.quality != Quality::Poor) eager[s.clip] = 1;
    size_t off = 0;
    for (uint32_t i = 0; i < n; ++i) {
        Clip& c = db.clips[i];
        c.stored = static_cast<int>(frames[i]);
        c.packed = packed;
        c.packedOffset = off;
        off += static_cast<size_t>(frames[i]) * kFrameBytes;
        if (eager[i]) decodeFrames(c);
    }
    db.finalize();
    return db;
}
}  // namespace

Result<Database> parseDatabase(std::string_view bytes, bool indexOnly) { return parseDatabaseBytes(bytes, indexOnly, 0); }

Status writeDatabase(const Database& db, const std::filesystem::path& path) {
    std::string bytes = serializeDatabase(db);
    if (bytes.empty()) return Status::error("motion database: compression failed");
    return writeFileAtomic(path, bytes);
}

Result<Database> readDatabase(const std::filesystem::path& path, bool indexOnly) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return Result<Database>::error("cannot read motion database '" + path.string() + "'");
    std::streamoff size = in.tellg();
    if (size < 0 || size > static_cast<std::streamoff>(kMaxPayload)) return Result<Database>::error("motion database '" + path.string() + "' is too large");
    if (indexOnly && size >= static_cast<std::streamoff>(kHeaderBytes)) {
        // Only the header and the index: start-up of every command stays far from the 9 MB of frames.
        std::string head(kHeaderBytes, '\0');
        in.seekg(0);
        if (!in.read(head.data(), kHeaderBytes)) return Result<Database>::error("cannot read motion database '" + path.string() + "'");
        uint32_t ixBytes = 0;
        std::memcpy(&ixBytes, head.data() + sizeof kMagic + sizeof(uint32_t), sizeof ixBytes);
        if (ixBytes <= static_cast<uint64_t>(size) - kHeaderBytes) {
            head.resize(kHeaderBytes + ixBytes);
            if (!in.read(head.data() + kHeaderBytes, ixBytes)) return Result<Database>::error("cannot read motion database '" + path.string() + "'");
            auto r = parseDatabaseBytes(head, true, static_cast<uint64_t>(size));
            if (!r) return Result<Database>::error(path.filename().string() + ": " + r.message());
            return r;
        }
    }
    std::shared_ptr<char[]> bytes = allocatePageBuffer(static_cast<size_t>(size));  // uninitialised: read fills it
    if (!bytes) return Result<Database>::error("motion database '" + path.string() + "': out of memory");
    in.seekg(0);
    if (!in.read(bytes.get(), size)) return Result<Database>::error("cannot read motion database '" + path.string() + "'");
    auto r = parseDatabase(std::string_view(bytes.get(), static_cast<size_t>(size)), indexOnly);
    if (!r) return Result<Database>::error(path.filename().string() + ": " + r.message());
    return r;
}

Status applyLabels(Database& db, std::string_view text, int* unmatched) {
    auto j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return Status::error("labels: not JSON");
    if (j.value("format", "") != "marionette-mocap-labels") return Status::error("labels: format is not 'marionette-mocap-labels'");
    if (!j.contains("segments") || !j["segments"].is_array()) return Status::error("labels: no 'segments' array");
    std::map<std::string, int> byName;
    for (int i = 0; i < static_cast<int>(db.clips.size()); ++i)
        if (!db.clips[i].mirrored) byName[db.clips[i].name] = i;
    int miss = 0;
    for (const auto& s : j["segments"]) {
        if (!s.is_object() || !s.contains("trial") || !s["trial"].is_string() || !s.contains("action") || !s["action"].is_string() ||
            !s.contains("start") || !s["start"].is_number() || !s.contains("end") || !s["end"].is_number())
            return Status::error("labels: a segment lacks trial, action, start or end");
        auto it = byName.find(s["trial"].get<std::string>());
        if (it == byName.end()) { ++miss; continue; }
        const Clip& c = db.clips[it->second];
        Segment g;
        g.clip = it->second;
        g.action = s["action"].get<std::string>();
        float dur = c.numFrames() > 0 ? (c.numFrames() - 1) / kDefaultFps : 0.0f;
        g.start = std::clamp(s["start"].get<float>() - c.trimmedS, 0.0f, dur);
        g.end = std::clamp(s["end"].get<float>() - c.trimmedS, 0.0f, dur);
        if (!(g.end > g.start) || g.action.empty()) continue;
        if (s.contains("side") && s["side"].is_string()) {
            std::string v = s["side"];
            if (v == "left") g.side = Side::Left;
            else if (v == "right") g.side = Side::Right;
            else if (v == "both") g.side = Side::Both;
        }
        if (s.contains("direction") && s["direction"].is_string()) g.direction = directionFromName(s["direction"].get<std::string>());
        std::string q = s.contains("quality") && s["quality"].is_string() ? s["quality"].get<std::string>() : "ok";
        g.quality = q == "good" ? Quality::Good : q == "poor" ? Quality::Poor : Quality::Ok;
        db.segments.push_back(std::move(g));
    }
    if (unmatched) *unmatched = miss;
    return Status::ok();
}

std::map<std::string, TrialInfo> readTrials(const std::filesystem::path& p) {
    std::map<std::string, TrialInfo> out;
    std::ifstream in(p);
    std::string line;
    int fpsCol = -1, descCol = -1;
    bool header = true;
    while (std::getline(in, line)) {
        std::vector<std::string> cols;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, '\t')) cols.push_back(c);
        if (header) {
            for (int i = 0; i < static_cast<int>(cols.size()); ++i) {
                if (cols[i] == "fps") fpsCol = i;
                if (cols[i] == "description") descCol = i;
            }
            header = false;
            continue;
        }
        if (cols.empty()) continue;
        TrialInfo t;
        if (fpsCol >= 0 && fpsCol < static_cast<int>(cols.size())) t.fps = std::strtof(cols[fpsCol].c_str(), nullptr);
        if (descCol >= 0 && descCol < static_cast<int>(cols.size())) t.description = cols[descCol];
        out[cols[0]] = t;
    }
    return out;
}

namespace {

// A whole-trial label from the description when the label file has none for the trial.
std::string actionFromDescription(std::string d) {
    for (char& ch : d) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    auto has = [&](const char* w) { return d.find(w) != std::string::npos; };
    if (has("dribble") || has("terrain") || has("playground")) return "";
    if (has("walk")) return "walk";
    if (has("run") || has("jog")) return "run";
    if (has("jump")) return "jump";
    if (has("kick")) return "kick";
    if (has("punch")) return "punch";
    if (has("dance")) return "dance";
    return "";
}

// Reference (T-) pose: both upper arms and forearms near horizontal, arms spread.
bool isTPose(const Pose& p) {
    auto j = jointPositions(defaultSkeleton(), p);
    for (int s = 0; s < 2; ++s) {
        vec3 up = j[LeftElbow + s] - j[LeftShoulder + s], lo = j[LeftWrist + s] - j[LeftElbow + s];
        if (std::fabs(up.y) > 0.3f * glm::length(up) || std::fabs(lo.y) > 0.3f * glm::length(lo)) return false;
        if (std::fabs(j[LeftWrist + s].x - j[Spine3].x) < 0.45f) return false;
    }
    return true;
}

Result<Motion> importOne(const std::filesystem::path& p, float fpsOverride) {
    std::string ext = fileExtension(p);
    RetargetOptions ro;
    if (ext == "amc") {
        AsfAmcImportOptions o;
        o.fps = fpsOverride > 0 ? fpsOverride : 120.0f;
        return importAsfAmc(p, {}, o);
    }
    if (ext == "bvh" && fpsOverride > 0) {
        auto text = readFileText(p, 512ull << 20);
        if (!text) return text.status();
        auto clip = parseBvh(*text);
        if (!clip) return clip.status();
        clip->frameTime = 1.0f / fpsOverride;
        return retargetBvh(*clip, ro);
    }
    auto m = readMotionFile(p);
    if (!m) return m;
    if (std::fabs(m->fps - kDefaultFps) > 1e-3f) return resample(*m, kDefaultFps);
    return m;
}

}  // namespace

Result<Motion> importLibraryClip(const std::filesystem::path& p, float fps, int* leadDropped, int* dropped) {
    auto m = importOne(p, fps);
    if (!m) return m;
    if (m->frames.size() < 2) return Result<Motion>::error("too short");
    // Onto the default skeleton: positions scaled by the size ratio (feet stay on y = 0).
    float k = defaultSkeleton().offsets[0].y / std::max(1e-3f, m->skeleton.offsets[0].y);
    int a = 0, b = m->numFrames() - 1;
    while (a < b && isTPose(m->frames[a])) ++a;
    while (b > a && isTPose(m->frames[b])) --b;
    if (leadDropped) *leadDropped = a;
    if (dropped) *dropped = a + (m->numFrames() - 1 - b);
    Motion trimmed;
    trimmed.fps = kDefaultFps;
    for (int f = a; f <= b; ++f) {
        Pose q = m->frames[f];
        q.root *= k;
        trimmed.frames.push_back(q);
    }
    sanitize(trimmed);
    trimmed.contacts = rig::detectContacts(trimmed);
    return trimmed;
}

Result<Database> buildDatabase(const std::filesystem::path& dir, const BuildOptions& opt, BuildReport* report) {
    using R = Result<Database>;
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return R::error("'" + dir.string() + "' is not a folder");
    BuildReport rep;
    fs::path trialsPath = !opt.trials.empty() ? opt.trials : dir / "trials.tsv";
    auto trials = fs::exists(trialsPath, ec) ? readTrials(trialsPath) : std::map<std::string, TrialInfo>{};
    std::vector<fs::path> files;
    for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        std::string ext = fileExtension(it->path());
        if (ext == "bvh" || ext == "amc" || ext == "npz") files.push_back(it->path());
    }
    std::sort(files.begin(), files.end());
    Database db;
    for (const fs::path& p : files) {
        std::string stem = p.stem().string();
        if (std::find(opt.exclude.begin(), opt.exclude.end(), stem) != opt.exclude.end()) { ++rep.excluded; continue; }
        float fps = trials.count(stem) ? trials[stem].fps : 0.0f;
        int dropped = 0, lead = 0;
        auto m = importLibraryClip(p, fps, &lead, &dropped);
        if (!m) {
            ++rep.skipped;
            rep.warnings.push_back(p.filename().string() + ": " + m.message());
            continue;
        }
        Motion trimmed = std::move(*m);
        Clip c;
        c.name = stem;
        rep.droppedFrames += dropped;
        c.trimmedS = lead / kDefaultFps;
        c.frames = std::move(trimmed.frames);
        c.contacts = std::move(trimmed.contacts);
        db.clips.push_back(std::move(c));
        ++rep.imported;
        if (opt.progress) opt.progress(p.filename().string() + ": " + std::to_string(db.clips.back().numFrames()) + " frames");
    }
    if (db.clips.empty()) return R::error("no motion files could be imported from '" + dir.string() + "'");
    if (!opt.labels.empty()) {
        auto text = readFileText(opt.labels, 64ull << 20);
        if (!text) return text.status();
        int miss = 0;
        if (Status s = applyLabels(db, *text, &miss); !s) return s;
        if (miss) rep.warnings.push_back(std::to_string(miss) + " label segments name trials not in the library");
    }
    std::vector<uint8_t> labelled(db.clips.size(), 0);
    for (const Segment& s : db.segments) labelled[s.clip] = 1;
    for (size_t i = 0; i < db.clips.size(); ++i) {
        if (labelled[i]) { ++rep.labelled; continue; }
        auto it = trials.find(db.clips[i].name);
        std::string act = it == trials.end() ? "" : actionFromDescription(it->second.description);
        if (act.empty()) continue;
        Segment s;
        s.clip = static_cast<int>(i);
        s.start = 0;
        s.end = (db.clips[i].numFrames() - 1) / kDefaultFps;
        s.action = act;
        s.quality = Quality::Auto;
        db.segments.push_back(s);
        ++rep.autoLabelled;
    }
    // The hash (identity) is that of the stored bytes: round trip through the serialiser.
    auto back = parseDatabase(serializeDatabase(db));
    if (!back) return back.status();
    if (report) *report = rep;
    return back;
}

}  // namespace mar::mocap
