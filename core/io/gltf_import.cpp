// The one translation unit that compiles tinygltf's implementation (images and stb disabled).
#define TINYGLTF_IMPLEMENTATION
#include "core/io/tinygltf.h"

#include "core/io/gltf_import.h"

#include "core/io/bvh.h"
#include "core/io/bvh_retarget.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <string>

namespace mar {
namespace {

using R = Result<Motion>;
constexpr double kMaxSeconds = 3600.0;
constexpr float kOutFps = 30.0f;

uint32_t getU32(const uint8_t* p) {
    uint32_t v;
    std::memcpy(&v, p, 4);  // GLB is little-endian, as is every platform we build for
    return v;
}

std::string firstLine(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
    size_t nl = s.find('\n');
    if (nl != std::string::npos) s = s.substr(0, nl);
    return s;
}

// Rigid transform of a node (glTF allows scale; we accept only ~unit scale).
struct Rigid {
    quat r{1, 0, 0, 0};
    vec3 t{0.0f};
};
Rigid compose(const Rigid& a, const Rigid& b) { return {a.r * b.r, a.t + a.r * b.t}; }

std::optional<int> smplJointFromNodeName(std::string n) {
    size_t colon = n.rfind(':');
    if (colon != std::string::npos) n = n.substr(colon + 1);
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const char* pre : {"m_avg_", "f_avg_", "smpl_"})
        if (n.rfind(pre, 0) == 0) n = n.substr(std::strlen(pre));
    if (n.rfind("l_", 0) == 0) n = "left_" + n.substr(2);
    else if (n.rfind("r_", 0) == 0) n = "right_" + n.substr(2);
    return jointFromName(n);
}

struct Loaded {
    const tinygltf::Model& m;

    // Reads an accessor as floats (components per element = `comps`), checking every range.
    Result<std::vector<float>> floats(int index, int type, int comps, const std::string& what) const {
        using RF = Result<std::vector<float>>;
        if (index < 0 || index >= int(m.accessors.size())) return RF::error(Code::Corrupt, what + ": accessor index out of range");
        const tinygltf::Accessor& a = m.accessors[index];
        if (a.sparse.isSparse) return RF::error(Code::Unsupported, what + ": sparse accessors are not supported");
        if (a.type != type) return RF::error(Code::Corrupt, what + ": accessor has the wrong type");
        int csize = 0;
        switch (a.componentType) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: csize = 4; break;
            case TINYGLTF_COMPONENT_TYPE_BYTE: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: csize = 1; break;
            case TINYGLTF_COMPONENT_TYPE_SHORT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: csize = 2; break;
            default: return RF::error(Code::Unsupported, what + ": unsupported accessor component type");
        }
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized)
            return RF::error(Code::Corrupt, what + ": integer accessor must be normalized");
        if (a.bufferView < 0 || a.bufferView >= int(m.bufferViews.size())) return RF::error(Code::Corrupt, what + ": accessor has no valid buffer view");
        const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
        if (v.buffer < 0 || v.buffer >= int(m.buffers.size())) return RF::error(Code::Corrupt, what + ": buffer view has no valid buffer");
        const auto& buf = m.buffers[v.buffer].data;
        const uint64_t elem = uint64_t(csize) * comps;
        const uint64_t stride = v.byteStride ? uint64_t(v.byteStride) : elem;
        const uint64_t count = a.count;
        if (count == 0) return RF::error(Code::Corrupt, what + ": accessor is empty");
        if (stride < elem || stride > 252) return RF::error(Code::Corrupt, what + ": invalid byte stride");
        if (count > (uint64_t(1) << 28)) return RF::error(Code::Corrupt, what + ": accessor count " + std::to_string(count) + " is too large");
        if (uint64_t(v.byteOffset) + v.byteLength > buf.size()) return RF::error(Code::Corrupt, what + ": buffer view exceeds its buffer");
        const uint64_t need = uint64_t(a.byteOffset) + stride * (count - 1) + elem;
        if (need > v.byteLength) return RF::error(Code::Corrupt, what + ": accessor (count " + std::to_string(count) + ") exceeds its buffer view");
        const uint8_t* base = buf.data() + v.byteOffset + a.byteOffset;
        std::vector<float> out(count * comps);
        for (uint64_t i = 0; i < count; ++i)
            for (int c = 0; c < comps; ++c) {
                const uint8_t* p = base + i * stride + uint64_t(c) * csize;
                float x = 0.0f;
                switch (a.componentType) {
                    case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&x, p, 4); break;
                    case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t s; std::memcpy(&s, p, 1); x = std::max(s / 127.0f, -1.0f); break; }
                    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: x = *p / 255.0f; break;
                    case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t s; std::memcpy(&s, p, 2); x = std::max(s / 32767.0f, -1.0f); break; }
                    default: { uint16_t s; std::memcpy(&s, p, 2); x = s / 65535.0f; break; }
                }
                if (!std::isfinite(x)) return RF::error(Code::Corrupt, what + ": contains NaN or infinite values");
                out[i * comps + c] = x;
            }
        return out;
    }
};

Result<Rigid> nodeRest(const tinygltf::Node& n, const std::string& what) {
    using RR = Result<Rigid>;
    Rigid r;
    auto finite = [](const std::vector<double>& v) {
        return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && std::abs(x) < 1e6; });
    };
    if (!finite(n.matrix) || !finite(n.translation) || !finite(n.rotation) || !finite(n.scale))
        return RR::error(Code::Corrupt, what + ": non-finite or huge transform");
    if (n.matrix.size() == 16) {
        mat3 b;
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) b[c][k] = float(n.matrix[c * 4 + k]);
        for (int c = 0; c < 3; ++c)
            if (std::abs(glm::length(b[c]) - 1.0f) > 1e-3f) return RR::error(Code::Unsupported, what + ": scaled nodes are not supported");
        if (glm::determinant(b) < 0.0f) return RR::error(Code::Unsupported, what + ": mirrored nodes are not supported");
        r.r = normalizeSafe(glm::quat_cast(b));
        r.t = vec3(float(n.matrix[12]), float(n.matrix[13]), float(n.matrix[14]));
        return r;
    }
    if (n.translation.size() == 3) r.t = vec3(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]));
    if (n.rotation.size() == 4)
        r.r = normalizeSafe(quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3)
        for (double s : n.scale)
            if (std::abs(s - 1.0) > 1e-3) return RR::error(Code::Unsupported, what + ": scaled nodes are not supported");
    return r;
}

// A sampled animation channel.
struct Track {
    std::vector<float> times;
    std::vector<float> values;  // comps per key (CUBICSPLINE: only the values are kept)
    int comps = 0;
    bool step = false;
};

void sampleTrack(const Track& tr, double t, float* out) {
    const auto& T = tr.times;
    size_t n = T.size();
    size_t k = 0;
    float a = 0.0f;
    if (t <= T.front()) k = 0;
    else if (t >= T.back()) k = n - 1;
    else {
        k = std::min(size_t(std::upper_bound(T.begin(), T.end(), float(t)) - T.begin()), n - 1) - 1;
        float d = T[k + 1] - T[k];
        a = (!tr.step && d > 0.0f) ? std::clamp(float((t - T[k]) / d), 0.0f, 1.0f) : 0.0f;
    }
    const float* v0 = &tr.values[k * tr.comps];
    const float* v1 = &tr.values[std::min(k + 1, n - 1) * tr.comps];
    if (tr.comps == 4) {
        quat q0 = normalizeSafe(quat(v0[3], v0[0], v0[1], v0[2]));
        quat q1 = normalizeSafe(quat(v1[3], v1[0], v1[1], v1[2]));
        quat q = a > 0.0f ? slerpShortest(q0, q1, a) : q0;
        out[0] = q.w, out[1] = q.x, out[2] = q.y, out[3] = q.z;  // w-first for the caller
    } else {
        for (int c = 0; c < tr.comps; ++c) out[c] = v0[c] + (v1[c] - v0[c]) * a;
    }
}

Result<Track> loadTrack(const Loaded& L, const tinygltf::AnimationSampler& s, int comps, const std::string& what) {
    using RT = Result<Track>;
    Track tr;
    tr.comps = comps;
    auto in = L.floats(s.input, TINYGLTF_TYPE_SCALAR, 1, what + " times");
    if (!in) return in.status();
    tr.times = std::move(*in);
    for (size_t i = 1; i < tr.times.size(); ++i)
        if (!(tr.times[i] >= tr.times[i - 1])) return RT::error(Code::Corrupt, what + ": key times are not increasing");
    auto out = L.floats(s.output, comps == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, comps, what + " values");
    if (!out) return out.status();
    const size_t nk = tr.times.size();
    if (s.interpolation == "CUBICSPLINE") {
        if (out->size() != nk * 3 * comps) return RT::error(Code::Corrupt, what + ": CUBICSPLINE output count must be 3x the key count");
        tr.values.resize(nk * comps);
        for (size_t k = 0; k < nk; ++k)
            std::copy_n(out->begin() + (k * 3 + 1) * comps, comps, tr.values.begin() + k * comps);
    } else {
        if (out->size() != nk * comps) return RT::error(Code::Corrupt, what + ": output count differs from the key count");
        tr.values = std::move(*out);
        tr.step = s.interpolation == "STEP";
    }
    return tr;
}

bool refuseRead(std::vector<unsigned char>*, std::string* err, const std::string& f, void*) {
    if (err) *err = "external file '" + f + "' is not read (only self-contained .glb files are supported)";
    return false;
}
bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing is disabled";
    return false;
}
bool noFile(const std::string&, void*) { return false; }
std::string sameName(const std::string& s, void*) { return s; }
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;  // images are irrelevant to motion
}

// The skin joints as a BVH clip for the retargeter: offsets are world rest deltas, rotations the
// world rotation relative to the rest world rotation (BVH's zero-rotation rest pose), ZXY degrees;
// joints with a moving translation (and the top joint) also get position channels.
Result<BvhClip> foreignClip(const tinygltf::Model& model, const tinygltf::Skin& skin, const std::vector<int>& parent,
                            const std::vector<int>& order, int nf, const std::function<void(int, std::vector<Rigid>&)>& sample) {
    const int nn = int(model.nodes.size());
    std::vector<char> isJoint(nn, 0);
    if (nf < 1) return Result<BvhClip>::error(Code::Unsupported, "glTF animation has no frames");
    for (int n : skin.joints) isJoint[n] = 1;
    BvhClip clip;
    clip.frameTime = 1.0f / kOutFps;
    std::vector<int> jointOf(nn, -1), nodeOf;
    std::vector<Rigid> rest(nn), W(nn);
    sample(-1, rest);  // f < 0: rest pose
    for (int n : order) {
        if (!isJoint[n]) continue;
        int p = parent[n];
        while (p >= 0 && !isJoint[p]) p = parent[p];
        BvhJoint j;
        j.name = model.nodes[n].name.empty() ? "node" + std::to_string(n) : model.nodes[n].name;
        j.parent = p >= 0 ? jointOf[p] : -1;
        j.offset = rest[n].t - (p >= 0 ? rest[p].t : vec3(0.0f));
        jointOf[n] = int(clip.skel.joints.size());
        nodeOf.push_back(n);
        clip.skel.joints.push_back(j);
    }
    if (clip.skel.joints.empty()) return Result<BvhClip>::error(Code::Unsupported, "glTF skin has no joints");
    // Two passes over the frames (sampled twice rather than held: an hour of a 100-joint rig is large).
    const size_t nj = clip.skel.joints.size();
    std::vector<char> moves(nj, 0);
    for (size_t k = 0; k < nj; ++k) moves[k] = clip.skel.joints[k].parent < 0;
    for (int f = 0; f < nf; ++f) {
        sample(f, W);
        for (size_t k = 0; k < nj; ++k) {
            if (moves[k]) continue;
            const int n = nodeOf[k], p = nodeOf[clip.skel.joints[k].parent];
            const vec3 d = glm::inverse(W[p].r) * (W[n].t - W[p].t);
            moves[k] = glm::length(d - glm::inverse(rest[p].r) * (rest[n].t - rest[p].t)) > 1e-5f;
        }
    }
    int ch = 0;
    for (size_t k = 0; k < nj; ++k) {
        BvhJoint& j = clip.skel.joints[k];
        j.firstChannel = ch;
        if (moves[k]) j.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
        for (BvhChannel c : {BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation}) j.channels.push_back(c);
        ch += int(j.channels.size());
    }
    clip.skel.numChannels = ch;
    const std::array<int, 3> zxy{2, 0, 1};
    clip.channels.assign(nf, std::vector<float>(ch, 0.0f));
    std::vector<quat> Q(nj);
    for (int f = 0; f < nf; ++f) {
        sample(f, W);
        auto& row = clip.channels[f];
        for (size_t k = 0; k < nj; ++k) {
            const BvhJoint& j = clip.skel.joints[k];
            const int n = nodeOf[k];
            Q[k] = normalizeSafe(W[n].r * glm::inverse(rest[n].r));
            const quat qp = j.parent >= 0 ? Q[j.parent] : quat(1, 0, 0, 0);
            int c = j.firstChannel;
            if (moves[k]) {
                const vec3 t = j.parent >= 0 ? glm::inverse(qp) * (W[n].t - W[nodeOf[j.parent]].t) : W[n].t;
                row[c++] = t.x, row[c++] = t.y, row[c++] = t.z;
            }
            const vec3 e = quatToEulerDegrees(normalizeSafe(glm::inverse(qp) * Q[k]), zxy);
            row[c++] = e.x, row[c++] = e.y, row[c++] = e.z;  // Z, X, Y as the channels are listed
        }
    }
    return clip;
}

Result<Motion> motionFromModel(const tinygltf::Model& model) {
    Loaded L{model};
    const int nn = int(model.nodes.size());
    if (model.skins.empty()) return R::error(Code::Unsupported, "glTF has no skin (no skeleton to read a motion from)");
    const tinygltf::Skin& skin = model.skins[0];

    // Parent links; a node with two parents or a cycle is invalid glTF.
    std::vector<int> parent(nn, -1);
    for (int i = 0; i < nn; ++i)
        for (int c : model.nodes[i].children) {
            if (c < 0 || c >= nn) return R::error(Code::Corrupt, "glTF node " + std::to_string(i) + " has an invalid child index");
            if (parent[c] != -1 || c == i) return R::error(Code::Corrupt, "glTF node hierarchy is not a tree");
            parent[c] = i;
        }
    {  // every node must hang below a root: otherwise the hierarchy has a cycle
        std::vector<int> stack;
        size_t seen = 0;
        for (int i = 0; i < nn; ++i)
            if (parent[i] < 0) stack.push_back(i);
        while (!stack.empty()) {
            int n = stack.back();
            stack.pop_back();
            ++seen;
            for (int c : model.nodes[n].children) stack.push_back(c);
        }
        if (seen != size_t(nn)) return R::error(Code::Corrupt, "glTF node hierarchy has a cycle");
    }
    std::array<int, kNumJoints> jnode;
    jnode.fill(-1);
    for (int n : skin.joints) {
        if (n < 0 || n >= nn) return R::error(Code::Corrupt, "glTF skin has an invalid joint node index");
        auto j = smplJointFromNodeName(model.nodes[n].name);
        if (!j) continue;
        if (jnode[*j] != -1) return R::error(Code::Corrupt, std::string("glTF skin has two nodes for joint '") + jointName(*j) + "'");
        jnode[*j] = n;
    }
    // A rig without the SMPL names (Mixamo, Unreal, CC_Base_, Rigify, ...): every skin joint is
    // read and the BVH retargeter maps it.
    int missing = -1;
    for (int j = 0; j < 22 && missing < 0; ++j)
        if (jnode[j] < 0) missing = j;
    const bool foreign = missing >= 0;

    // Nodes whose transforms matter: the joints and all their ancestors, ordered top-down.
    std::vector<int> order;
    std::vector<char> inSet(nn, 0);
    std::vector<int> wanted;
    if (foreign) wanted = skin.joints;
    else for (int j = 0; j < kNumJoints; ++j) if (jnode[j] >= 0) wanted.push_back(jnode[j]);
    for (int start : wanted) {
        std::vector<int> chain;
        for (int n = start, steps = 0; n >= 0 && !inSet[n]; n = parent[n], ++steps) {
            if (steps > nn) return R::error(Code::Corrupt, "glTF node hierarchy has a cycle");
            chain.push_back(n);
            inSet[n] = 1;
        }
        // Each chain hangs below nodes already in `order`, so appending it reversed keeps top-down.
        order.insert(order.end(), chain.rbegin(), chain.rend());
    }
    // Each SMPL joint's nearest joint ancestor must be its SMPL parent.
    std::vector<int> jointOfNode(nn, -1);
    for (int j = 0; j < kNumJoints; ++j)
        if (jnode[j] >= 0) jointOfNode[jnode[j]] = j;
    for (int j = 1; j < kNumJoints && !foreign; ++j) {
        if (jnode[j] < 0) continue;
        int n = parent[jnode[j]];
        while (n >= 0 && jointOfNode[n] < 0) n = parent[n];
        int want = jointParent(j);
        if (n < 0 || jointOfNode[n] != want)
            return R::error(Code::Corrupt, std::string("glTF joint '") + jointName(j) + "' is not a descendant of '" + jointName(want) + "'");
    }
    std::vector<Rigid> restLocal(nn);
    for (int n : order) {
        auto r = nodeRest(model.nodes[n], "glTF node '" + model.nodes[n].name + "'");
        if (!r) return r.status();
        restLocal[n] = *r;
    }
    std::vector<char> isPelvisChain(nn, 0);
    for (int n = jnode[0]; n >= 0; n = parent[n]) isPelvisChain[n] = 1;

    // Tracks of the first animation on relevant nodes.
    std::vector<int> rotTrack(nn, -1), trTrack(nn, -1);
    std::vector<Track> tracks;
    double t0 = 0.0, t1 = 0.0;
    bool any = false;
    if (!model.animations.empty()) {
        const tinygltf::Animation& an = model.animations[0];
        for (const auto& ch : an.channels) {
            if (ch.target_node < 0 || ch.target_node >= nn) return R::error(Code::Corrupt, "glTF animation channel targets an invalid node");
            if (!inSet[ch.target_node]) continue;
            bool rot = ch.target_path == "rotation";
            bool tr = ch.target_path == "translation" && (isPelvisChain[ch.target_node] || foreign);
            if (!rot && !tr) continue;
            if (ch.sampler < 0 || ch.sampler >= int(an.samplers.size()))
                return R::error(Code::Corrupt, "glTF animation channel has an invalid sampler index");
            auto t = loadTrack(L, an.samplers[ch.sampler], rot ? 4 : 3,
                               "glTF animation of '" + model.nodes[ch.target_node].name + "'");
            if (!t) return t.status();
            double a = t->times.front(), b = t->times.back();
            t0 = any ? std::min(t0, a) : a;
            t1 = any ? std::max(t1, b) : b;
            any = true;
            (rot ? rotTrack : trTrack)[ch.target_node] = int(tracks.size());
            tracks.push_back(std::move(*t));
        }
    }
    if (t1 - t0 > kMaxSeconds) return R::error(Code::OutOfRange, "glTF animation is longer than one hour");
    const int nf = any ? int(std::lround((t1 - t0) * kOutFps)) + 1 : 1;

    auto worlds = [&](bool animated, double t, std::vector<Rigid>& W) {
        for (int n : order) {
            Rigid loc = restLocal[n];
            if (animated) {
                float v[4];
                if (rotTrack[n] >= 0) {
                    sampleTrack(tracks[rotTrack[n]], t, v);
                    loc.r = quat(v[0], v[1], v[2], v[3]);
                }
                if (trTrack[n] >= 0) {
                    sampleTrack(tracks[trTrack[n]], t, v);
                    loc.t = vec3(v[0], v[1], v[2]);
                }
            }
            W[n] = parent[n] >= 0 ? compose(W[parent[n]], loc) : loc;
        }
    };

    std::vector<Rigid> W(nn);
    worlds(false, 0.0, W);
    if (foreign) {
        auto clip = foreignClip(model, skin, parent, order, nf, [&](int f, std::vector<Rigid>& w) {
            worlds(any && f >= 0, f >= 0 ? std::min(t0 + f / double(kOutFps), t1) : 0.0, w);
        });
        if (!clip) return clip.status();
        RetargetOptions opt;
        opt.unitScale = 1.0f;      // glTF is in metres
        opt.faceForward = false;   // keep the file's placement and facing
        opt.centerRoot = false;
        auto m = retargetBvh(*clip, opt);
        if (!m) return R::error(m.code(), "glTF skin has no SMPL joint names ('" + std::string(jointName(missing)) +
                                "' missing) and cannot be retargeted: " + m.message());
        return m;
    }
    std::array<vec3, kNumJoints> restPos;
    std::array<quat, kNumJoints> restRotInv;
    const auto defRest = defaultSkeleton().restPositions();
    for (int j = 0; j < kNumJoints; ++j) {
        if (jnode[j] >= 0) {
            restPos[j] = W[jnode[j]].t;
            restRotInv[j] = glm::inverse(W[jnode[j]].r);
        } else {  // a missing hand: the default hand offset from the wrist
            int p = jointParent(j);
            restPos[j] = restPos[p] + (defRest[j] - defRest[p]);
            restRotInv[j] = quat(1, 0, 0, 0);
        }
    }

    Motion out;
    out.fps = kOutFps;
    out.skeleton = Skeleton::fromRestPositions(restPos);
    out.frames.resize(nf);
    for (int f = 0; f < nf; ++f) {
        double t = std::min(t0 + f / double(kOutFps), t1);
        worlds(any, t, W);
        std::array<quat, kNumJoints> Q;
        Pose& p = out.frames[f];
        for (int j = 0; j < kNumJoints; ++j) {
            // Rotation relative to the rest pose in world-aligned joint frames (SMPL convention).
            Q[j] = jnode[j] >= 0 ? normalizeSafe(W[jnode[j]].r * restRotInv[j]) : Q[jointParent(j)];
            p.rot[j] = j == 0 ? Q[0] : normalizeSafe(glm::inverse(Q[jointParent(j)]) * Q[j]);
        }
        p.root = W[jnode[0]].t;
    }
    sanitize(out);
    if (Status s = out.validate(); !s) return R::error(s.code(), "glTF motion is invalid: " + s.message());
    return out;
}

}  // namespace

Result<Motion> readGlbFromMemory(std::span<const uint8_t> bytes) {
    try {
        if (bytes.size() > kGltfMaxFileBytes) return R::error(Code::Io, "glTF file is larger than 1 GiB");
        tinygltf::TinyGLTF loader;
        tinygltf::FsCallbacks fs{&noFile, &sameName, &refuseRead, &refuseWrite, nullptr};
        loader.SetFsCallbacks(fs);
        loader.SetImageLoader(&skipImage, nullptr);
        tinygltf::Model model;
        std::string err, warn;
        bool ok = false;
        if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
            if (bytes.size() < 20) return R::error(Code::Corrupt, "GLB file is truncated (no header)");
            const uint8_t* p = bytes.data();
            if (getU32(p + 4) != 2) return R::error(Code::Unsupported, "GLB version " + std::to_string(getU32(p + 4)) + " is not supported (need 2)");
            const uint64_t len = getU32(p + 8);
            if (len > bytes.size()) return R::error(Code::Corrupt, "GLB file is truncated (header says " + std::to_string(len) +
                                                    " bytes, file has " + std::to_string(bytes.size()) + ")");
            if (len < 20) return R::error(Code::Corrupt, "GLB header length is invalid");
            const uint64_t jsonLen = getU32(p + 12);
            if (getU32(p + 16) != 0x4E4F534Au) return R::error(Code::Corrupt, "GLB first chunk is not JSON");
            if (20 + jsonLen > len) return R::error(Code::Corrupt, "GLB JSON chunk exceeds the file");
            uint64_t off = (20 + jsonLen + 3) & ~uint64_t(3);
            if (off + 8 <= len) {
                const uint64_t binLen = getU32(p + off);
                if (off + 8 + binLen > len) return R::error(Code::Corrupt, "GLB binary chunk exceeds the file (truncated?)");
            }
            ok = loader.LoadBinaryFromMemory(&model, &err, &warn, p, static_cast<unsigned int>(len), "");
        } else {
            size_t i = 0;
            while (i < bytes.size() && std::isspace(bytes[i])) ++i;
            if (i == bytes.size() || bytes[i] != '{')
                return R::error(Code::Parse, "not a glTF file (no 'glTF' magic and not JSON)");
            std::string s(bytes.begin(), bytes.end());
            ok = loader.LoadASCIIFromString(&model, &err, &warn, s.c_str(), static_cast<unsigned int>(s.size()), "");
        }
        if (!ok) return R::error(Code::Parse, "cannot parse glTF: " + (err.empty() ? std::string("unknown error") : firstLine(err)));
        return motionFromModel(model);
    } catch (const std::exception& e) {
        return R::error(Code::Corrupt, std::string("cannot read glTF: ") + e.what());
    }
}

Result<Motion> readGlb(const std::filesystem::path& path) {
    std::error_code ec;
    auto size = std::filesystem::file_size(path, ec);
    if (ec) return R::error(Code::Io, "cannot read '" + path.string() + "': " + ec.message());
    if (size > kGltfMaxFileBytes) return R::error(Code::Io, "'" + path.string() + "' is larger than 1 GiB");
    std::ifstream f(path, std::ios::binary);
    if (!f) return R::error(Code::Io, "cannot open '" + path.string() + "'");
    std::vector<uint8_t> data(size);
    f.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(size));
    if (!f) return R::error(Code::Io, "cannot read '" + path.string() + "'");
    auto r = readGlbFromMemory(data);
    if (!r) return R::error(r.code(), path.filename().string() + ": " + r.message());
    return r;
}

}  // namespace mar
