#include "core/io/bvh.h"

#include "core/util/file_io.h"

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

namespace mar {
namespace {

constexpr std::uintmax_t kMaxFileBytes = 4ull << 30;       // 4 GiB
constexpr long long kMaxValues = 500'000'000;              // channel values in one clip (2 GB)
constexpr const char* kChannelNames[6] = {"Xposition", "Yposition", "Zposition",
                                          "Xrotation", "Yrotation", "Zrotation"};

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (lower(a[i]) != lower(b[i])) return false;
    return true;
}
std::string lowered(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = lower(c);
    return out;
}
bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// A finite number that fits a float. Accepts a leading '+' and forms like ".5" and "1e-3".
bool parseFloat(std::string_view tok, float& out) {
    if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
    if (tok.empty()) return false;
    double d = 0.0;
    auto r = std::from_chars(tok.data(), tok.data() + tok.size(), d);
    if (r.ec != std::errc() || r.ptr != tok.data() + tok.size()) return false;
    if (!std::isfinite(d) || std::fabs(d) > FLT_MAX) return false;
    out = static_cast<float>(d);
    return true;
}
bool parseInt(std::string_view tok, long long& out) {
    if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
    auto r = std::from_chars(tok.data(), tok.data() + tok.size(), out);
    return !tok.empty() && r.ec == std::errc() && r.ptr == tok.data() + tok.size();
}

std::string quoteName(std::string_view s) {
    constexpr size_t kMax = 40;  // keep error lines short even for binary garbage
    std::string out = "'";
    for (char c : s.substr(0, kMax)) out += (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) ? '?' : c;
    if (s.size() > kMax) out += "...";
    return out + "'";
}

// Whitespace tokenizer that knows line numbers; braces are tokens of their own even when glued
// to a word ("Hips{"). Lines end at LF, CRLF or a lone CR.
class Lexer {
public:
    explicit Lexer(std::string_view text) : s_(text) {
        if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 BOM
    }
    int line() const { return line_; }
    bool atEnd() {
        skipSpace();
        return pos_ >= s_.size();
    }
    // Next token, or empty at the end of the text; `tokLine` gets its line.
    std::string_view next() {
        skipSpace();
        tokLine_ = line_;
        if (pos_ >= s_.size()) return {};
        size_t start = pos_;
        if (s_[pos_] == '{' || s_[pos_] == '}') return s_.substr(pos_++, 1);
        while (pos_ < s_.size() && !isSpace(s_[pos_]) && s_[pos_] != '{' && s_[pos_] != '}') ++pos_;
        return s_.substr(start, pos_ - start);
    }
    int tokLine() const { return tokLine_; }
    // The rest of the current line up to a '{' (left for next()), trimmed: joint names may
    // contain spaces.
    std::string_view restOfLineName() {
        while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
        size_t start = pos_;
        while (pos_ < s_.size() && s_[pos_] != '\n' && s_[pos_] != '\r' && s_[pos_] != '{') ++pos_;
        size_t end = pos_;
        while (end > start && isSpace(s_[end - 1])) --end;
        return s_.substr(start, end - start);
    }
    // The rest of the current line (possibly empty) and moves past its line break.
    // Returns false at the end of the text.
    bool nextLine(std::string_view& out) {
        if (pos_ >= s_.size()) return false;
        size_t start = pos_;
        while (pos_ < s_.size() && s_[pos_] != '\n' && s_[pos_] != '\r') ++pos_;
        out = s_.substr(start, pos_ - start);
        lineOfLast_ = line_;
        if (pos_ < s_.size()) {
            if (s_[pos_] == '\r' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '\n') ++pos_;
            ++pos_;
            ++line_;
        }
        return true;
    }
    int lineOfLast() const { return lineOfLast_; }

private:
    void skipSpace() {
        while (pos_ < s_.size() && isSpace(s_[pos_])) {
            if (s_[pos_] == '\n' || (s_[pos_] == '\r' && (pos_ + 1 >= s_.size() || s_[pos_ + 1] != '\n'))) ++line_;
            ++pos_;
        }
    }
    std::string_view s_;
    size_t pos_ = 0;
    int line_ = 1;
    int tokLine_ = 1;
    int lineOfLast_ = 1;
};

Status lineError(int line, const std::string& what) {
    return Status::error(Code::Parse, "BVH line " + std::to_string(line) + ": " + what);
}

std::string describe(std::string_view tok) { return tok.empty() ? "the end of the file" : quoteName(tok); }

// Reads "Frames: N" / "Frame Time: T" in any spacing and case ("Frames:N", "Frames :", ...).
// Returns the value token.
Result<std::string_view> labeledValue(Lexer& lx, std::string_view label, const char* shown) {
    std::string acc;
    int firstLine = 0;
    for (int i = 0; i < 4; ++i) {
        std::string_view t = lx.next();
        if (i == 0) firstLine = lx.tokLine();
        if (t.empty())
            return Status(lineError(lx.line(), std::string("file ends where \"") + shown + "\" was expected"));
        acc += lowered(t);
        size_t colon = acc.find(':');
        if (colon == std::string::npos) {
            if (label.substr(0, acc.size()) != acc) break;
            continue;
        }
        if (acc.substr(0, colon) != label) break;
        // The value may be glued to the colon: "Frames:120".
        if (colon + 1 < acc.size()) return t.substr(t.size() - (acc.size() - colon - 1));
        std::string_view v = lx.next();
        if (v.empty()) return Status(lineError(lx.line(), std::string("file ends after \"") + shown + "\""));
        return v;
    }
    return Status(lineError(firstLine, std::string("expected \"") + shown + "\" here"));
}

Status parseHierarchy(Lexer& lx, BvhClip& clip) {
    std::string_view t = lx.next();
    if (!iequals(t, "HIERARCHY"))
        return lineError(lx.tokLine(), "expected HIERARCHY at the start of a BVH file, found " + describe(t));
    BvhSkeletonData& sk = clip.skel;
    std::vector<int> open;          // joints whose '}' is pending
    std::vector<bool> hasOffset;
    for (;;) {
        t = lx.next();
        int line = lx.tokLine();
        if (t.empty()) {
            if (!open.empty())
                return lineError(line, "file ends inside joint " + quoteName(sk.joints[open.back()].name) + " (missing '}')");
            return lineError(line, sk.joints.empty() ? "file ends before any ROOT joint" : "file ends before the MOTION section");
        }
        if (iequals(t, "ROOT") || iequals(t, "JOINT")) {
            bool root = iequals(t, "ROOT");
            if (root && !open.empty()) return lineError(line, "ROOT inside joint " + quoteName(sk.joints[open.back()].name));
            if (!root && open.empty()) return lineError(line, "JOINT outside any ROOT");
            if (sk.joints.size() >= static_cast<size_t>(kBvhMaxJoints))
                return lineError(line, "more than " + std::to_string(kBvhMaxJoints) + " joints");
            std::string_view name = lx.restOfLineName();
            if (name.empty()) return lineError(line, std::string(root ? "ROOT" : "JOINT") + " without a name");
            std::string_view brace = lx.next();
            if (brace != "{") return lineError(lx.tokLine(), "expected '{' after joint " + quoteName(name) + ", found " + describe(brace));
            BvhJoint j;
            j.name = std::string(name);
            j.parent = open.empty() ? -1 : open.back();
            sk.joints.push_back(std::move(j));
            hasOffset.push_back(false);
            open.push_back(static_cast<int>(sk.joints.size()) - 1);
        } else if (iequals(t, "END")) {
            if (open.empty()) return lineError(line, "End Site outside any joint");
            std::string_view site = lx.next();
            if (!iequals(site, "SITE")) return lineError(lx.tokLine(), "expected 'Site' after 'End', found " + describe(site));
            lx.restOfLineName();  // some exporters name End Sites; the name carries nothing
            if (std::string_view b = lx.next(); b != "{")
                return lineError(lx.tokLine(), "expected '{' after End Site, found " + describe(b));
            if (std::string_view o = lx.next(); !iequals(o, "OFFSET"))
                return lineError(lx.tokLine(), "expected OFFSET in End Site, found " + describe(o));
            vec3 off;
            for (int a = 0; a < 3; ++a) {
                std::string_view v = lx.next();
                if (!parseFloat(v, off[a])) return lineError(lx.tokLine(), "End Site OFFSET needs 3 finite numbers, found " + describe(v));
            }
            if (std::string_view b = lx.next(); b != "}")
                return lineError(lx.tokLine(), "expected '}' to close End Site, found " + describe(b));
            sk.joints[open.back()].endSites.push_back(off);
        } else if (iequals(t, "OFFSET")) {
            if (open.empty()) return lineError(line, "OFFSET outside any joint");
            BvhJoint& j = sk.joints[open.back()];
            if (hasOffset[open.back()]) return lineError(line, "joint " + quoteName(j.name) + " has two OFFSETs");
            for (int a = 0; a < 3; ++a) {
                std::string_view v = lx.next();
                if (!parseFloat(v, j.offset[a]))
                    return lineError(lx.tokLine(), "OFFSET of joint " + quoteName(j.name) + " needs 3 finite numbers, found " + describe(v));
            }
            hasOffset[open.back()] = true;
        } else if (iequals(t, "CHANNELS")) {
            if (open.empty()) return lineError(line, "CHANNELS outside any joint");
            BvhJoint& j = sk.joints[open.back()];
            if (!j.channels.empty()) return lineError(line, "joint " + quoteName(j.name) + " has two CHANNELS lines");
            std::string_view v = lx.next();
            long long n = -1;
            if (!parseInt(v, n) || n < 0 || n > 6)
                return lineError(lx.tokLine(), "CHANNELS count of joint " + quoteName(j.name) + " must be 0 to 6, found " + describe(v));
            unsigned seen = 0;
            for (long long c = 0; c < n; ++c) {
                std::string_view name = lx.next();
                int found = -1;
                for (int k = 0; k < 6; ++k)
                    if (iequals(name, kChannelNames[k])) found = k;
                if (found < 0)
                    return lineError(lx.tokLine(), "joint " + quoteName(j.name) + " declares " + std::to_string(n) +
                                                       " channels but channel " + std::to_string(c + 1) + " is " +
                                                       describe(name) + " (expected Xposition ... Zrotation)");
                if (seen & (1u << found))
                    return lineError(lx.tokLine(), "joint " + quoteName(j.name) + " lists channel " + kChannelNames[found] + " twice");
                seen |= 1u << found;
                j.channels.push_back(static_cast<BvhChannel>(found));
            }
            j.firstChannel = sk.numChannels;
            sk.numChannels += static_cast<int>(n);
        } else if (t == "}") {
            if (open.empty()) return lineError(line, "unmatched '}'");
            if (!hasOffset[open.back()]) return lineError(line, "joint " + quoteName(sk.joints[open.back()].name) + " has no OFFSET");
            open.pop_back();
        } else if (iequals(t, "MOTION")) {
            if (!open.empty())
                return lineError(line, "MOTION before joint " + quoteName(sk.joints[open.back()].name) + " is closed (missing '}')");
            if (sk.joints.empty()) return lineError(line, "MOTION before any ROOT joint");
            return Status::ok();
        } else {
            return lineError(line, "unexpected " + quoteName(t) + " in the HIERARCHY section");
        }
    }
}

Status parseMotion(Lexer& lx, BvhClip& clip) {
    auto framesTok = labeledValue(lx, "frames", "Frames:");
    if (!framesTok) return framesTok.status();
    int framesLine = lx.tokLine();
    long long nFrames = -1;
    if (!parseInt(*framesTok, nFrames) || nFrames < 0)
        return lineError(framesLine, "Frames: needs a non-negative integer, found " + quoteName(*framesTok));
    if (nFrames > kBvhMaxFrames)
        return lineError(framesLine, "Frames: " + std::to_string(nFrames) + " exceeds the limit of " + std::to_string(kBvhMaxFrames));
    const int nc = clip.skel.numChannels;
    if (nFrames * nc > kMaxValues)
        return lineError(framesLine, std::to_string(nFrames) + " frames of " + std::to_string(nc) + " channels is too much data");

    auto timeTok = labeledValue(lx, "frametime", "Frame Time:");
    if (!timeTok) return timeTok.status();
    int timeLine = lx.tokLine();
    float ft = 0.0f;
    if (!parseFloat(*timeTok, ft)) return lineError(timeLine, "Frame Time: needs a finite number, found " + quoteName(*timeTok));
    if (!(ft >= 0.001f) || ft > 60.0f)
        return lineError(timeLine, "Frame Time: " + std::string(*timeTok) + " s is outside [0.001, 60] (1 to 1000 fps)");
    clip.frameTime = ft;

    std::string_view rest;
    if (lx.nextLine(rest) && rest.find_first_not_of(" \t\f\v") != std::string_view::npos)
        return lineError(lx.lineOfLast(), "unexpected text after the Frame Time value");

    clip.channels.reserve(static_cast<size_t>(std::min<long long>(nFrames, 100000)));
    std::string_view line;
    std::vector<float> values;
    while (lx.nextLine(line)) {
        size_t p = 0;
        values.clear();
        int count = 0;
        while (p < line.size()) {
            while (p < line.size() && isSpace(line[p])) ++p;
            if (p >= line.size()) break;
            size_t start = p;
            while (p < line.size() && !isSpace(line[p])) ++p;
            std::string_view tok = line.substr(start, p - start);
            if (count == 0 && clip.numFrames() >= nFrames)
                return lineError(lx.lineOfLast(), "more frame data than the " + std::to_string(nFrames) + " frames declared by Frames:");
            ++count;
            if (count > nc) continue;  // counted for the error message below
            float v;
            if (!parseFloat(tok, v))
                return lineError(lx.lineOfLast(), "frame " + std::to_string(clip.numFrames()) + ", value " + std::to_string(count) +
                                                      " is not a finite number: " + quoteName(tok));
            values.push_back(v);
        }
        if (count == 0) continue;  // blank line
        if (count != nc)
            return lineError(lx.lineOfLast(), "frame " + std::to_string(clip.numFrames()) + " has " + std::to_string(count) +
                                                  " values, expected " + std::to_string(nc) + " (one per declared channel)");
        clip.channels.push_back(values);
    }
    if (nc == 0) clip.channels.assign(static_cast<size_t>(nFrames), {});
    if (clip.numFrames() < nFrames)
        return lineError(lx.line(), "file ends after " + std::to_string(clip.numFrames()) + " of the " + std::to_string(nFrames) +
                                        " frames declared by Frames: (truncated?)");
    return Status::ok();
}

// ---- Euler ------------------------------------------------------------------------------------

glm::dquat axisRotation(int axis, double rad) {
    double h = 0.5 * rad;
    double c = std::cos(h), sn = std::sin(h);
    if (axis == 0) return glm::dquat(c, sn, 0.0, 0.0);  // (w, x, y, z)
    if (axis == 1) return glm::dquat(c, 0.0, sn, 0.0);
    return glm::dquat(c, 0.0, 0.0, sn);
}

int parity(const std::array<int, 3>& o) { return ((o[1] - o[0] + 3) % 3 == 1) ? 1 : -1; }

// ---- writing ----------------------------------------------------------------------------------

// Shortest plain decimal (no exponent: some BVH readers cannot parse one) that reads back as the
// same float; magnitudes below 1e-9 are written as 0.
void appendNumber(std::string& out, float v) {
    if (!(std::fabs(v) >= 1e-9f)) {
        out += '0';
        return;
    }
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
    if (r.ec != std::errc()) {
        out += '0';
        return;
    }
    out.append(buf, r.ptr);
}

void appendVec(std::string& out, const vec3& v) {
    for (int a = 0; a < 3; ++a) {
        if (a) out += ' ';
        appendNumber(out, v[a]);
    }
}

std::array<std::vector<int>, kNumJoints> smplChildren() {
    std::array<std::vector<int>, kNumJoints> ch;
    for (int j = 1; j < kNumJoints; ++j) ch[jointParent(j)].push_back(j);
    return ch;
}

// Euler angles equal in rotation to `e` that are closest to `prev`: each angle unwrapped by
// multiples of 360, and the twin solution (a+180, 180-b, c+180) tried too, so curves in
// animation tools do not jump at ±180 or near gimbal lock.
vec3 continuousEuler(const vec3& e, const vec3& prev) {
    auto unwrap = [&](vec3 c) {
        for (int a = 0; a < 3; ++a) c[a] += 360.0f * std::round((prev[a] - c[a]) / 360.0f);
        return c;
    };
    vec3 c1 = unwrap(e);
    vec3 c2 = unwrap(vec3(e[0] + 180.0f, 180.0f - e[1], e[2] + 180.0f));
    auto dist = [&](const vec3& c) { return std::fabs(c[0] - prev[0]) + std::fabs(c[1] - prev[1]) + std::fabs(c[2] - prev[2]); };
    return dist(c2) < dist(c1) ? c2 : c1;
}

}  // namespace

const char* bvhChannelName(BvhChannel c) {
    int i = static_cast<int>(c);
    return (i >= 0 && i < 6) ? kChannelNames[i] : "?";
}

int BvhSkeletonData::find(std::string_view name) const {
    for (size_t i = 0; i < joints.size(); ++i)
        if (iequals(joints[i].name, name)) return static_cast<int>(i);
    return -1;
}

std::vector<vec3> BvhSkeletonData::restPositions() const {
    std::vector<vec3> p(joints.size());
    for (size_t i = 0; i < joints.size(); ++i)
        p[i] = joints[i].offset + (joints[i].parent >= 0 ? p[joints[i].parent] : vec3(0.0f));
    return p;
}

float BvhClip::fps() const {
    float f = 1.0f / frameTime;
    float r = std::round(f);
    return (r > 0.0f && std::fabs(f - r) <= 2e-4f * f) ? r : f;
}

Result<BvhClip> parseBvh(std::string_view text) {
    try {
        Lexer lx(text);
        BvhClip clip;
        if (Status s = parseHierarchy(lx, clip); !s) return s;
        if (Status s = parseMotion(lx, clip); !s) return s;
        return clip;
    } catch (const std::exception& e) {  // allocation failure on absurd input
        return Result<BvhClip>::error(Code::Parse, std::string("BVH could not be read: ") + e.what());
    }
}

quat bvhJointRotation(const BvhClip& clip, int frame, int joint) {
    const BvhJoint& j = clip.skel.joints[static_cast<size_t>(joint)];
    const std::vector<float>& v = clip.channels[static_cast<size_t>(frame)];
    glm::dquat q(1.0, 0.0, 0.0, 0.0);
    for (size_t c = 0; c < j.channels.size(); ++c)
        if (isRotation(j.channels[c]))
            q = q * axisRotation(channelAxis(j.channels[c]), glm::radians(static_cast<double>(v[j.firstChannel + c])));
    return quat(glm::normalize(q));
}

vec3 bvhJointTranslation(const BvhClip& clip, int frame, int joint) {
    const BvhJoint& j = clip.skel.joints[static_cast<size_t>(joint)];
    const std::vector<float>& v = clip.channels[static_cast<size_t>(frame)];
    vec3 t = j.offset;
    for (size_t c = 0; c < j.channels.size(); ++c)
        if (!isRotation(j.channels[c])) t[channelAxis(j.channels[c])] = v[j.firstChannel + c];
    return t;
}

std::optional<std::array<int, 3>> parseRotationOrder(std::string_view order) {
    if (order.size() != 3) return std::nullopt;
    std::array<int, 3> o{};
    unsigned seen = 0;
    for (int i = 0; i < 3; ++i) {
        char c = lower(order[i]);
        if (c < 'x' || c > 'z') return std::nullopt;
        o[i] = c - 'x';
        if (seen & (1u << o[i])) return std::nullopt;
        seen |= 1u << o[i];
    }
    return o;
}

quat eulerDegreesToQuat(const vec3& a, const std::array<int, 3>& o) {
    glm::dquat q = axisRotation(o[0], glm::radians(static_cast<double>(a[0]))) *
                   axisRotation(o[1], glm::radians(static_cast<double>(a[1]))) *
                   axisRotation(o[2], glm::radians(static_cast<double>(a[2])));
    return quat(glm::normalize(q));
}

vec3 quatToEulerDegrees(const quat& qf, const std::array<int, 3>& o) {
    glm::dquat q = glm::normalize(glm::dquat(qf));
    glm::dmat3 m = glm::mat3_cast(q);
    auto R = [&](int r, int c) { return m[c][r]; };  // GLM is column-major
    const int i = o[0], j = o[1], k = o[2];
    const double s = parity(o);
    // For R = R_i(a) R_j(b) R_k(c): R(i,k) = s sin b, and the i row / k column hold a and c.
    double sb = s * R(i, k);
    double cb = std::hypot(R(i, i), R(i, j));
    double b = std::atan2(sb, cb), a, c;
    if (cb > 1e-9) {
        a = std::atan2(-s * R(j, k), R(k, k));
        c = std::atan2(-s * R(i, j), R(i, i));
    } else {  // gimbal lock: only a ± c is defined; put it all in a
        c = 0.0;
        a = std::atan2(s * R(k, j), R(j, j));
    }
    return vec3(static_cast<float>(glm::degrees(a)), static_cast<float>(glm::degrees(b)), static_cast<float>(glm::degrees(c)));
}

Result<Motion> bvhToMotion(const BvhClip& clip, const BvhImportOptions& opt) {
    const BvhSkeletonData& sk = clip.skel;
    std::array<int, kNumJoints> idx{};
    for (int j = 0; j < kNumJoints; ++j) {
        idx[j] = sk.find(jointName(j));
        if (idx[j] < 0)
            return Result<Motion>::error(Code::Unsupported, std::string("BVH skeleton is not the SMPL skeleton (missing joint ") + jointName(j) +
                                         "); retargeting foreign skeletons is not supported yet");
    }
    for (int j = 1; j < kNumJoints; ++j) {
        int p = sk.joints[idx[j]].parent;
        if (p != idx[jointParent(j)])
            return Result<Motion>::error(Code::Unsupported, std::string("BVH joint ") + jointName(j) + " has parent " +
                                         (p < 0 ? std::string("none") : quoteName(sk.joints[p].name)) + ", but its SMPL parent is " +
                                         jointName(jointParent(j)));
    }
    if (clip.numFrames() == 0) return Result<Motion>::error(Code::Parse, "BVH has no frames (motion has no frames)");
    if (!(opt.unitScale >= 0.0f) || !std::isfinite(opt.unitScale))
        return Result<Motion>::error(Code::OutOfRange, "BVH import unit scale must be positive (or 0 to detect)");
    if (!(opt.targetFps >= 0.0f) || opt.targetFps > 1000.0f)
        return Result<Motion>::error(Code::OutOfRange, "BVH import target fps must be in (0, 1000] (or 0 to keep the file's)");

    std::vector<vec3> rest = sk.restPositions();
    float scale = opt.unitScale;
    if (scale == 0.0f) {
        vec3 lo(FLT_MAX), hi(-FLT_MAX);
        for (const vec3& p : rest) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        vec3 ext = hi - lo;
        float size = std::max({ext.x, ext.y, ext.z});
        scale = size > 500.0f ? 1000.0f : size > 10.0f ? 100.0f : 1.0f;
    }
    const float inv = 1.0f / scale;

    // Path from the file's root down to the pelvis (usually just the pelvis).
    std::vector<int> path;
    for (int k = idx[Pelvis]; k >= 0; k = sk.joints[k].parent) path.push_back(k);
    std::reverse(path.begin(), path.end());

    Motion m;
    m.fps = clip.fps();
    m.skeleton.offsets[0] = rest[idx[Pelvis]] * inv;
    for (int j = 1; j < kNumJoints; ++j) m.skeleton.offsets[j] = sk.joints[idx[j]].offset * inv;
    m.frames.resize(clip.channels.size());
    for (int f = 0; f < clip.numFrames(); ++f) {
        Pose& p = m.frames[f];
        vec3 pos(0.0f);
        quat rot(1, 0, 0, 0);
        for (int k : path) {
            pos += rot * bvhJointTranslation(clip, f, k);
            rot = rot * bvhJointRotation(clip, f, k);
        }
        p.root = pos * inv;
        p.rot[0] = rot;
        for (int j = 1; j < kNumJoints; ++j) p.rot[j] = bvhJointRotation(clip, f, idx[j]);
    }
    sanitize(m);
    if (opt.targetFps > 0.0f && std::fabs(m.fps - opt.targetFps) > 1e-4f * opt.targetFps) return resample(m, opt.targetFps);
    if (Status s = m.validate(); !s) return s;
    return m;
}

Result<Motion> readBvh(const std::filesystem::path& path, const BvhImportOptions& opt) {
    try {
        auto text = readFileText(path, kMaxFileBytes);
        if (!text) return text.status();
        Result<BvhClip> clip = parseBvh(*text);
        if (!clip) return Result<Motion>::error(clip.code(), path.filename().string() + ": " + clip.message());
        Result<Motion> m = bvhToMotion(*clip, opt);
        if (!m) return Result<Motion>::error(m.code(), path.filename().string() + ": " + m.message());
        return m;
    } catch (const std::exception& e) {
        return Result<Motion>::error(Code::Io, "cannot read " + path.string() + ": " + e.what());
    }
}

Status BvhExportOptions::validate() const {
    if (!parseRotationOrder(rotationOrder))
        return Status::error(Code::InvalidArgument, "BVH rotation order must be a permutation of XYZ (e.g. ZXY), got " + quoteName(rotationOrder));
    if (!(unitScale > 0.0f) || unitScale > 1e4f)
        return Status::error(Code::OutOfRange, "BVH unit scale must be in (0, 10000] (1 = metres, 100 = centimetres)");
    return Status::ok();
}

Result<std::string> motionToBvh(const Motion& m, const BvhExportOptions& opt) {
    if (Status s = opt.validate(); !s) return s;
    if (Status s = m.validate(); !s) return s;
    try {
        const std::array<int, 3> order = *parseRotationOrder(opt.rotationOrder);
        const float scale = opt.unitScale;
        std::string rotChannels;
        for (int a : order) rotChannels += std::string(" ") + static_cast<char>('X' + a) + "rotation";

        const auto children = smplChildren();
        std::vector<int> dfs;  // file order of the joints = order of their values in a frame
        std::string out = "HIERARCHY\n";
        auto emit = [&](auto&& self, int j, int depth) -> void {
            std::string ind(static_cast<size_t>(depth), '\t');
            dfs.push_back(j);
            out += ind + (j == 0 ? "ROOT " : "JOINT ") + jointName(j) + "\n" + ind + "{\n";
            out += ind + "\tOFFSET ";
            appendVec(out, m.skeleton.offsets[j] * scale);
            out += "\n" + ind + "\tCHANNELS " + (j == 0 ? "6 Xposition Yposition Zposition" : "3") + rotChannels + "\n";
            for (int c : children[j]) self(self, c, depth + 1);
            if (children[j].empty()) {
                vec3 tip(0.0f, 0.2f, 0.0f);  // head: joint sits ~0.2 m below the crown
                if (j != Head) {
                    float len = glm::length(m.skeleton.offsets[j]);
                    tip = len > 1e-6f ? m.skeleton.offsets[j] / len * 0.1f : vec3(0.0f, 0.1f, 0.0f);
                }
                out += ind + "\tEnd Site\n" + ind + "\t{\n" + ind + "\t\tOFFSET ";
                appendVec(out, tip * scale);
                out += "\n" + ind + "\t}\n";
            }
            out += ind + "}\n";
        };
        emit(emit, 0, 0);

        char buf[64];
        std::snprintf(buf, sizeof buf, "%.8f", 1.0 / static_cast<double>(m.fps));
        out += "MOTION\nFrames: " + std::to_string(m.frames.size()) + "\nFrame Time: " + buf + "\n";
        std::array<vec3, kNumJoints> prev{};
        for (size_t f = 0; f < m.frames.size(); ++f) {
            const Pose& p = m.frames[f];
            appendVec(out, p.root * scale);
            for (int j : dfs) {
                vec3 e = quatToEulerDegrees(p.rot[j], order);
                if (f > 0) e = continuousEuler(e, prev[j]);
                prev[j] = e;
                out += ' ';
                appendVec(out, e);
            }
            out += '\n';
        }
        return out;
    } catch (const std::exception& e) {
        return Result<std::string>::error(Code::Internal, std::string("BVH export failed: ") + e.what());
    }
}

Status writeBvh(const Motion& m, const std::filesystem::path& path, const BvhExportOptions& opt) {
    Result<std::string> text = motionToBvh(m, opt);
    if (!text) return Status::error(text.code(), "cannot write " + path.string() + ": " + text.message());
    try {
        return writeFileAtomic(path, *text);
    } catch (const std::exception& e) {
        return Status::error(Code::Io, "cannot write " + path.string() + ": " + e.what());
    }
}

}  // namespace mar
