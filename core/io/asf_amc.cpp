#include "core/io/asf_amc.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>

#include "core/util/file_io.h"

namespace mar {
namespace {

constexpr double kMaxAbs = 1e7;  // larger values are corrupt data, not a body or an angle

std::string lower(std::string_view s) {
    std::string o(s);
    for (char& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return o;
}

// Lines without CR and '#' comments, split into whitespace-separated tokens.
struct Line {
    int number = 0;
    std::vector<std::string_view> tok;
};
std::vector<Line> tokenize(std::string_view text) {
    std::vector<Line> lines;
    size_t pos = 0;
    int n = 0;
    while (pos <= text.size()) {
        size_t e = text.find('\n', pos);
        if (e == std::string_view::npos) e = text.size();
        std::string_view l = text.substr(pos, e - pos);
        ++n;
        if (size_t h = l.find('#'); h != std::string_view::npos) l = l.substr(0, h);
        Line line{n, {}};
        size_t i = 0;
        while (i < l.size()) {
            while (i < l.size() && std::isspace(static_cast<unsigned char>(l[i]))) ++i;
            size_t b = i;
            while (i < l.size() && !std::isspace(static_cast<unsigned char>(l[i]))) ++i;
            if (i > b) line.tok.push_back(l.substr(b, i - b));
        }
        if (!line.tok.empty()) lines.push_back(std::move(line));
        if (e == text.size()) break;
        pos = e + 1;
    }
    return lines;
}

// A finite number (or +-inf when allowInf), |v| <= kMaxAbs.
std::optional<double> number(std::string_view s, bool allowInf = false) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    std::string l = lower(s);
    if (allowInf && (l == "inf" || l == "-inf")) return l[0] == '-' ? -INFINITY : INFINITY;
    double v = 0.0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v) || std::fabs(v) > kMaxAbs) return std::nullopt;
    return v;
}

std::optional<std::array<int, 3>> axisOrder(std::string_view s) {
    if (s.size() != 3) return std::nullopt;
    std::array<int, 3> o{};
    bool seen[3] = {false, false, false};
    for (int i = 0; i < 3; ++i) {
        int a = std::toupper(static_cast<unsigned char>(s[i])) - 'X';
        if (a < 0 || a > 2 || seen[a]) return std::nullopt;
        seen[a] = true;
        o[i] = a;
    }
    return o;
}

std::optional<AsfDof> dofOf(std::string_view s) {
    const std::string l = lower(s);
    static const char* names[] = {"rx", "ry", "rz", "tx", "ty", "tz", "l"};
    for (int i = 0; i < 7; ++i)
        if (l == names[i]) return static_cast<AsfDof>(i);
    return std::nullopt;
}

bool isRotationDof(AsfDof d) { return d == AsfDof::RX || d == AsfDof::RY || d == AsfDof::RZ; }

glm::dquat axisRot(int axis, double deg) {
    glm::dvec3 a(0.0);
    a[axis] = 1.0;
    return glm::angleAxis(glm::radians(deg), a);
}

// Rotations applied in `order` (first listed first): R = R_order[2] R_order[1] R_order[0].
glm::dquat applied(const vec3& deg, const std::array<int, 3>& order) {
    glm::dquat q(1, 0, 0, 0);
    for (int a : order) q = axisRot(a, deg[a]) * q;
    return q;
}

struct AsfParser {
    AsfSkeleton sk;
    std::string err;
    bool fail(const Line& l, const std::string& what) {
        err = "ASF line " + std::to_string(l.number) + ": " + what;
        return false;
    }
    bool vec(const Line& l, size_t from, vec3& out) {
        if (l.tok.size() < from + 3) return fail(l, "'" + std::string(l.tok[0]) + "' needs 3 numbers");
        for (int i = 0; i < 3; ++i) {
            auto v = number(l.tok[from + i]);
            if (!v) return fail(l, "bad number '" + std::string(l.tok[from + i]) + "'");
            out[i] = static_cast<float>(*v);
        }
        return true;
    }
    // Limit pairs "(lo hi)" on the line from token `from`, appended to b.limits.
    bool limits(const Line& l, size_t from, AsfBone& b) {
        std::string joined;
        for (size_t i = from; i < l.tok.size(); ++i) joined += std::string(l.tok[i]) + " ";
        for (char& c : joined)
            if (c == '(' || c == ')') c = ' ';
        std::vector<Line> split = tokenize(joined);  // views into `joined`
        Line parts = split.empty() ? Line{} : split[0];
        if (parts.tok.size() % 2 != 0) return fail(l, "limits come in (min max) pairs");
        for (size_t i = 0; i < parts.tok.size(); i += 2) {
            auto lo = number(parts.tok[i], true), hi = number(parts.tok[i + 1], true);
            if (!lo || !hi) return fail(l, "bad limit '" + std::string(parts.tok[lo ? i + 1 : i]) + "'");
            b.limits.emplace_back(static_cast<float>(*lo), static_cast<float>(*hi));
        }
        if (b.limits.size() > b.dofs.size()) return fail(l, "more limits than dofs for bone '" + b.name + "'");
        return true;
    }

    bool run(std::string_view text) {
        std::vector<Line> lines = tokenize(text);
        AsfBone root;
        root.name = "root";
        root.dofs = {AsfDof::TX, AsfDof::TY, AsfDof::TZ, AsfDof::RX, AsfDof::RY, AsfDof::RZ};
        sk.bones.push_back(root);
        std::string section;
        bool inBone = false, sawHierarchy = false, inHierarchy = false, limitsOpen = false;
        std::vector<bool> hasParent(1, false);
        for (const Line& l : lines) {
            std::string k = lower(l.tok[0]);
            if (k[0] == ':') {
                if (inBone) return fail(l, "bone '" + sk.bones.back().name + "' has no 'end'");
                section = k;
                inHierarchy = false;
                limitsOpen = false;
                if (k == ":name") {
                    for (size_t i = 1; i < l.tok.size(); ++i) sk.name += (i > 1 ? " " : "") + std::string(l.tok[i]);
                } else if (k == ":hierarchy") {
                    if (sawHierarchy) return fail(l, "a second :hierarchy");
                    sawHierarchy = true;
                    hasParent.assign(sk.bones.size(), false);
                } else if (k == ":units" || k == ":root" || k == ":bonedata") {
                    if (l.tok.size() > 1) return fail(l, "unexpected text after " + k);
                }
                continue;  // :version, :documentation, :namespace and other headers are ignored
            }
            if (section.empty()) return fail(l, "text before the first ':' section (not an ASF skeleton?)");
            if (section == ":units") {
                if (l.tok.size() < 2) return fail(l, "'" + std::string(l.tok[0]) + "' needs a value");
                if (k == "angle") {
                    std::string u = lower(l.tok[1]);
                    if (u == "deg" || u == "degree" || u == "degrees") sk.degrees = true;
                    else if (u == "rad" || u == "radian" || u == "radians") sk.degrees = false;
                    else return fail(l, "angle unit must be deg or rad, not '" + std::string(l.tok[1]) + "'");
                } else if (k == "mass" || k == "length") {
                    auto v = number(l.tok[1]);
                    if (!v || !(*v > 0.0)) return fail(l, k + " must be a positive number");
                    (k == "mass" ? sk.mass : sk.lengthPerInch) = static_cast<float>(*v);
                }
            } else if (section == ":root") {
                if (k == "order") {
                    sk.bones[0].dofs.clear();
                    for (size_t i = 1; i < l.tok.size(); ++i) {
                        auto d = dofOf(l.tok[i]);
                        if (!d || *d == AsfDof::L) return fail(l, "unknown root channel '" + std::string(l.tok[i]) + "'");
                        if (std::find(sk.bones[0].dofs.begin(), sk.bones[0].dofs.end(), *d) != sk.bones[0].dofs.end())
                            return fail(l, "root channel '" + std::string(l.tok[i]) + "' listed twice");
                        sk.bones[0].dofs.push_back(*d);
                    }
                } else if (k == "axis") {
                    auto o = l.tok.size() == 2 ? axisOrder(l.tok[1]) : std::nullopt;
                    if (!o) return fail(l, "root axis must be a permutation of XYZ");
                    sk.bones[0].axisOrder = *o;
                } else if (k == "position") {
                    if (!vec(l, 1, sk.rootPosition)) return false;
                } else if (k == "orientation") {
                    if (!vec(l, 1, sk.bones[0].axisDeg)) return false;
                }
            } else if (section == ":bonedata") {
                if (k == "begin") {
                    if (inBone) return fail(l, "'begin' inside a bone");
                    if (static_cast<int>(sk.bones.size()) >= kAsfMaxBones) return fail(l, "too many bones");
                    sk.bones.emplace_back();
                    inBone = true;
                    limitsOpen = false;
                    continue;
                }
                if (!inBone) return fail(l, "expected 'begin' in :bonedata, got '" + std::string(l.tok[0]) + "'");
                AsfBone& b = sk.bones.back();
                if (k == "end") {
                    if (b.name.empty()) return fail(l, "bone without a name");
                    if (sk.find(b.name) != static_cast<int>(sk.bones.size()) - 1) return fail(l, "bone '" + b.name + "' defined twice");
                    if (!b.limits.empty() && b.limits.size() != b.dofs.size())
                        return fail(l, "bone '" + b.name + "' has " + std::to_string(b.dofs.size()) + " dofs but " +
                                           std::to_string(b.limits.size()) + " limits");
                    float dl = glm::length(b.direction);
                    if (b.length > 0.0f && !(dl > 1e-9f)) return fail(l, "bone '" + b.name + "' has a zero direction");
                    b.direction = dl > 1e-9f ? b.direction / dl : vec3(0.0f);
                    inBone = false;
                    continue;
                }
                if (limitsOpen && l.tok[0][0] == '(') {
                    if (!limits(l, 0, b)) return false;
                    continue;
                }
                limitsOpen = false;
                if (k == "name") {
                    if (l.tok.size() != 2) return fail(l, "a bone name is one word");
                    b.name = std::string(l.tok[1]);
                    if (lower(b.name) == "root") return fail(l, "a bone may not be called 'root'");
                } else if (k == "direction") {
                    if (!vec(l, 1, b.direction)) return false;
                } else if (k == "length") {
                    auto v = l.tok.size() == 2 ? number(l.tok[1]) : std::nullopt;
                    if (!v || *v < 0.0) return fail(l, "bone length must be a number >= 0");
                    b.length = static_cast<float>(*v);
                } else if (k == "axis") {
                    if (!vec(l, 1, b.axisDeg)) return false;
                    auto o = l.tok.size() == 5 ? axisOrder(l.tok[4]) : std::nullopt;
                    if (!o) return fail(l, "bone axis needs 3 angles and an order (a permutation of XYZ)");
                    b.axisOrder = *o;
                } else if (k == "dof") {
                    b.dofs.clear();
                    for (size_t i = 1; i < l.tok.size(); ++i) {
                        auto d = dofOf(l.tok[i]);
                        if (!d) return fail(l, "unknown dof '" + std::string(l.tok[i]) + "' (rx ry rz tx ty tz l)");
                        if (std::find(b.dofs.begin(), b.dofs.end(), *d) != b.dofs.end())
                            return fail(l, "dof '" + std::string(l.tok[i]) + "' listed twice");
                        b.dofs.push_back(*d);
                    }
                } else if (k == "limits") {
                    b.limits.clear();
                    if (!limits(l, 1, b)) return false;
                    limitsOpen = true;
                }
                // id, bodymass, cofmass and other keys carry nothing the motion needs
            } else if (section == ":hierarchy") {
                if (k == "begin") {
                    inHierarchy = true;
                    continue;
                }
                if (k == "end") {
                    inHierarchy = false;
                    continue;
                }
                if (!inHierarchy) return fail(l, "expected 'begin' in :hierarchy");
                int p = sk.find(l.tok[0]);
                if (p < 0) return fail(l, "unknown bone '" + std::string(l.tok[0]) + "' in :hierarchy");
                for (size_t i = 1; i < l.tok.size(); ++i) {
                    int c = sk.find(l.tok[i]);
                    if (c < 0) return fail(l, "unknown bone '" + std::string(l.tok[i]) + "' in :hierarchy");
                    if (c == 0) return fail(l, "the root cannot be a child");
                    if (hasParent[c]) return fail(l, "bone '" + sk.bones[c].name + "' has two parents");
                    hasParent[c] = true;
                    sk.bones[c].parent = p;
                }
            }
        }
        Line last{lines.empty() ? 0 : lines.back().number, {}};
        if (inBone) return fail(last, "bone '" + sk.bones.back().name + "' has no 'end'");
        if (sk.bones.size() > 1 && !sawHierarchy) {
            err = "ASF has no :hierarchy section (" + std::to_string(sk.bones.size() - 1) + " bones, none connected)";
            return false;
        }
        return finish();
    }

    // Reachability from the root (cycles and unlisted bones fail), then order parents first.
    bool finish() {
        const size_t n = sk.bones.size();
        std::vector<std::vector<int>> kids(n);
        for (size_t i = 1; i < n; ++i)
            if (sk.bones[i].parent >= 0) kids[sk.bones[i].parent].push_back(static_cast<int>(i));
        std::vector<int> order;
        std::vector<int> stack{0};
        while (!stack.empty()) {
            int b = stack.back();
            stack.pop_back();
            order.push_back(b);
            for (auto it = kids[b].rbegin(); it != kids[b].rend(); ++it) stack.push_back(*it);
        }
        if (order.size() != n) {
            std::vector<bool> seen(n, false);
            for (int b : order) seen[b] = true;
            for (size_t i = 0; i < n; ++i) {
                if (seen[i]) continue;
                // Up the parents: a bone without one was left out of :hierarchy, else it is a cycle.
                int k = static_cast<int>(i);
                for (size_t step = 0; step < n && sk.bones[k].parent >= 0; ++step) k = sk.bones[k].parent;
                err = "ASF bone '" + sk.bones[i].name + "' is not connected to the root (" +
                      (sk.bones[k].parent < 0 ? "'" + sk.bones[k].name + "' is missing from :hierarchy" : std::string("cycle in :hierarchy")) + ")";
                return false;
            }
        }
        std::vector<int> newIndex(n);
        for (size_t i = 0; i < n; ++i) newIndex[order[i]] = static_cast<int>(i);
        std::vector<AsfBone> sorted;
        for (int b : order) {
            sorted.push_back(std::move(sk.bones[b]));
            if (sorted.back().parent >= 0) sorted.back().parent = newIndex[sorted.back().parent];
        }
        sk.bones = std::move(sorted);
        if (!sk.degrees) {
            const float k = static_cast<float>(180.0 / glm::pi<double>());
            for (AsfBone& b : sk.bones) {
                b.axisDeg *= k;
                for (size_t d = 0; d < b.limits.size() && d < b.dofs.size(); ++d)
                    if (isRotationDof(b.dofs[d])) b.limits[d] = {b.limits[d].first * k, b.limits[d].second * k};
            }
            sk.degrees = true;  // every angle is now in degrees
        }
        return true;
    }
};

}  // namespace

int AsfSkeleton::find(std::string_view n) const {
    const std::string l = lower(n);
    for (size_t i = 0; i < bones.size(); ++i)
        if (lower(bones[i].name) == l) return static_cast<int>(i);
    return -1;
}

Result<AsfSkeleton> parseAsf(std::string_view text) {
    try {
        AsfParser p;
        if (!p.run(text)) return Result<AsfSkeleton>::error(p.err);
        return std::move(p.sk);
    } catch (const std::exception& e) {
        return Result<AsfSkeleton>::error(std::string("ASF parse failed: ") + e.what());
    }
}

Result<AmcMotion> parseAmc(std::string_view text, const AsfSkeleton& skel) {
    try {
        AmcMotion m;
        for (const AsfBone& b : skel.bones) {
            m.firstValue.push_back(m.valuesPerFrame);
            m.valuesPerFrame += static_cast<int>(b.dofs.size());
        }
        std::optional<bool> degrees;  // from :DEGREES / :RADIANS
        std::vector<bool> seen;
        auto fail = [](const Line& l, const std::string& what) {
            return Result<AmcMotion>::error("AMC line " + std::to_string(l.number) + ": " + what);
        };
        std::vector<Line> lines = tokenize(text);
        for (const Line& l : lines) {
            std::string_view t0 = l.tok[0];
            if (t0[0] == ':') {
                std::string k = lower(t0);
                if (k == ":degrees" || k == ":radians") {
                    if (!m.frames.empty()) return fail(l, "angle unit given after the first frame");
                    degrees = k == ":degrees";
                }
                continue;  // :FULLY-SPECIFIED and other headers
            }
            if (l.tok.size() == 1 && std::isdigit(static_cast<unsigned char>(t0[0]))) {
                int fn = 0;
                auto [p, ec] = std::from_chars(t0.data(), t0.data() + t0.size(), fn);
                if (ec != std::errc() || p != t0.data() + t0.size()) return fail(l, "bad frame number '" + std::string(t0) + "'");
                if (!m.frameNumbers.empty() && fn <= m.frameNumbers.back())
                    return fail(l, "frame " + std::to_string(fn) + " follows frame " + std::to_string(m.frameNumbers.back()));
                if (m.numFrames() >= kAmcMaxFrames) return fail(l, "too many frames");
                m.frameNumbers.push_back(fn);
                m.frames.emplace_back(static_cast<size_t>(m.valuesPerFrame), 0.0f);
                seen.assign(skel.bones.size(), false);
                continue;
            }
            if (m.frames.empty()) return fail(l, "bone values before the first frame number");
            int b = skel.find(t0);
            if (b < 0) return fail(l, "unknown bone '" + std::string(t0) + "' (not in the ASF skeleton)");
            if (seen[b]) return fail(l, "bone '" + std::string(t0) + "' given twice in frame " + std::to_string(m.frameNumbers.back()));
            seen[b] = true;
            const AsfBone& bone = skel.bones[b];
            if (l.tok.size() - 1 != bone.dofs.size())
                return fail(l, "bone '" + bone.name + "' has " + std::to_string(bone.dofs.size()) + " dofs but " +
                                   std::to_string(l.tok.size() - 1) + " values");
            const bool deg = degrees.value_or(skel.degrees);
            for (size_t i = 0; i < bone.dofs.size(); ++i) {
                auto v = number(l.tok[i + 1]);
                if (!v) return fail(l, "bad value '" + std::string(l.tok[i + 1]) + "' for bone '" + bone.name + "'");
                double x = *v;
                if (isRotationDof(bone.dofs[i]) && !deg) x = glm::degrees(x);
                m.frames.back()[m.firstValue[b] + i] = static_cast<float>(x);
            }
        }
        if (m.frames.empty()) return Result<AmcMotion>::error("AMC has no frames");
        return m;
    } catch (const std::exception& e) {
        return Result<AmcMotion>::error(std::string("AMC parse failed: ") + e.what());
    }
}

Result<BvhClip> asfAmcToBvhClip(const AsfSkeleton& skel, const AmcMotion& motion, float fps) {
    try {
        if (!(fps > 0.0f) || fps > 1000.0f) return Result<BvhClip>::error("AMC fps must be in (0, 1000]");
        if (skel.bones.empty()) return Result<BvhClip>::error("ASF has no root");
        if (static_cast<int>(motion.firstValue.size()) != static_cast<int>(skel.bones.size()))
            return Result<BvhClip>::error("AMC motion was read for another skeleton");
        const float mpu = skel.metresPerUnit();
        const std::array<int, 3> zxy{2, 0, 1};
        BvhClip clip;
        clip.frameTime = 1.0f / fps;
        std::vector<bool> rotates(skel.bones.size(), false), hasChild(skel.bones.size(), false);
        for (size_t i = 0; i < skel.bones.size(); ++i) {
            for (AsfDof d : skel.bones[i].dofs) rotates[i] = rotates[i] || isRotationDof(d);
            if (skel.bones[i].parent >= 0) hasChild[skel.bones[i].parent] = true;
        }
        for (size_t i = 0; i < skel.bones.size(); ++i) {
            const AsfBone& b = skel.bones[i];
            BvhJoint j;
            j.name = b.name;
            j.parent = b.parent;
            if (b.parent < 0) j.offset = skel.rootPosition * mpu;
            else if (b.parent > 0) j.offset = skel.bones[b.parent].direction * skel.bones[b.parent].length * mpu;
            j.firstChannel = clip.skel.numChannels;
            if (i == 0) j.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
            if (i == 0 || rotates[i]) {
                j.channels.push_back(BvhChannel::Zrotation);
                j.channels.push_back(BvhChannel::Xrotation);
                j.channels.push_back(BvhChannel::Yrotation);
            }
            clip.skel.numChannels += static_cast<int>(j.channels.size());
            if (!hasChild[i] && i > 0) j.endSites.push_back(b.direction * b.length * mpu);
            clip.skel.joints.push_back(std::move(j));
        }
        // C and C^-1 of every bone.
        std::vector<glm::dquat> C, Ci;
        for (const AsfBone& b : skel.bones) {
            C.push_back(applied(b.axisDeg, b.axisOrder));
            Ci.push_back(glm::inverse(C.back()));
        }
        clip.channels.reserve(motion.frames.size());
        for (const std::vector<float>& vals : motion.frames) {
            std::vector<float> out(static_cast<size_t>(clip.skel.numChannels), 0.0f);
            for (size_t i = 0; i < skel.bones.size(); ++i) {
                const AsfBone& b = skel.bones[i];
                const BvhJoint& j = clip.skel.joints[i];
                glm::dquat M(1, 0, 0, 0);
                vec3 t = skel.rootPosition;
                for (size_t d = 0; d < b.dofs.size(); ++d) {
                    double v = vals[motion.firstValue[i] + d];
                    switch (b.dofs[d]) {
                        case AsfDof::RX: M = axisRot(0, v) * M; break;
                        case AsfDof::RY: M = axisRot(1, v) * M; break;
                        case AsfDof::RZ: M = axisRot(2, v) * M; break;
                        case AsfDof::TX: t.x = static_cast<float>(v); break;
                        case AsfDof::TY: t.y = static_cast<float>(v); break;
                        case AsfDof::TZ: t.z = static_cast<float>(v); break;
                        case AsfDof::L: break;
                    }
                }
                int c = j.firstChannel;
                if (i == 0) {
                    for (int a = 0; a < 3; ++a) out[c++] = t[a] * mpu;
                }
                if (i == 0 || rotates[i]) {
                    vec3 e = quatToEulerDegrees(quat(glm::normalize(C[i] * M * Ci[i])), zxy);
                    for (int a = 0; a < 3; ++a) out[c++] = e[a];
                }
            }
            clip.channels.push_back(std::move(out));
        }
        return clip;
    } catch (const std::exception& e) {
        return Result<BvhClip>::error(std::string("ASF/AMC conversion failed: ") + e.what());
    }
}

Result<std::filesystem::path> findAsfFor(const std::filesystem::path& amcPath) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path dir = amcPath.parent_path();
    if (dir.empty()) dir = ".";
    std::vector<fs::path> asfs;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (lower(it->path().extension().string()) == ".asf" && it->is_regular_file(ec)) asfs.push_back(it->path());
    if (ec) return Result<fs::path>::error("cannot list " + dir.string() + ": " + ec.message());
    std::sort(asfs.begin(), asfs.end());
    if (asfs.size() == 1) return asfs[0];
    // Subject prefix of the trial name: "07_03" -> "07"; numbers compare by value (07 = 7 = 007).
    auto key = [](std::string s) {
        s = lower(s.substr(0, s.find('_')));
        bool digits = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
        if (digits) s = std::to_string(std::strtol(s.c_str(), nullptr, 10));
        return s;
    };
    const std::string want = key(amcPath.stem().string());
    std::vector<fs::path> match;
    for (const fs::path& a : asfs)
        if (key(a.stem().string()) == want) match.push_back(a);
    if (match.size() == 1) return match[0];
    if (asfs.empty()) return Result<fs::path>::error("no .asf skeleton next to " + amcPath.string() + " (pass --asf SKELETON.asf)");
    return Result<fs::path>::error(std::to_string(asfs.size()) + " .asf skeletons in " + dir.string() + " and " +
                                   (match.empty() ? "none" : "several") + " named like the subject '" + want +
                                   "' (pass --asf SKELETON.asf)");
}

Result<Motion> importAsfAmc(const std::filesystem::path& amcPath, const std::filesystem::path& asfPath,
                            const AsfAmcImportOptions& opt, RetargetReport* report) {
    try {
        std::filesystem::path asf = asfPath;
        if (asf.empty()) {
            auto found = findAsfFor(amcPath);
            if (!found) return found.status();
            asf = *found;
        }
        auto asfText = readFileText(asf, (1ull << 30));
        if (!asfText) return asfText.status();
        Result<AsfSkeleton> skel = parseAsf(*asfText);
        if (!skel) return Result<Motion>::error(asf.filename().string() + ": " + skel.message());
        auto amcText = readFileText(amcPath, (4ull << 30));
        if (!amcText) return amcText.status();
        Result<AmcMotion> mot = parseAmc(*amcText, *skel);
        if (!mot) return Result<Motion>::error(amcPath.filename().string() + ": " + mot.message());
        Result<BvhClip> clip = asfAmcToBvhClip(*skel, *mot, opt.fps);
        if (!clip) return clip.status();
        RetargetOptions ro = opt.retarget;
        if (ro.unitScale == 0.0f && skel->lengthPerInch > 0.0f) ro.unitScale = 1.0f;  // the clip is in metres
        Result<Motion> m = retargetBvh(*clip, ro, report);
        if (!m) return Result<Motion>::error(amcPath.filename().string() + ": " + m.message());
        return m;
    } catch (const std::exception& e) {
        return Result<Motion>::error("cannot read " + amcPath.string() + ": " + e.what());
    }
}

}  // namespace mar
