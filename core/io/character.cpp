#include "core/io/tinygltf.h"

#include "core/io/character.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/io/bvh_retarget.h"
#include "core/io/fbx_writer.h"
#include "core/io/gltf_accessor.h"
#include "core/io/gltf_import.h"
#include "core/motion/kinematics.h"

namespace mar {
namespace {

mat4 trs(const vec3& t, const quat& r, const vec3& s) {
    return glm::translate(mat4(1.0f), t) * glm::mat4_cast(r) * glm::scale(mat4(1.0f), s);
}

// Rotation part of a matrix with (uniform or not) scale removed.
quat rotationOf(const mat4& m) {
    mat3 r(m);
    for (int i = 0; i < 3; ++i) {
        float l = glm::length(r[i]);
        if (l > 1e-12f) r[i] /= l;
    }
    return glm::normalize(glm::quat_cast(r));
}

vec3 posOf(const mat4& m) { return vec3(m[3]); }

quat arc(const vec3& a, const vec3& b) {
    vec3 x = glm::normalize(a), y = glm::normalize(b);
    float d = glm::dot(x, y);
    if (d < -0.999999f) {
        vec3 ax = glm::cross(x, std::fabs(x.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 1, 0));
        return glm::angleAxis(3.14159265f, glm::normalize(ax));
    }
    vec3 c = glm::cross(x, y);
    return glm::normalize(quat(1.0f + d, c.x, c.y, c.z));
}

// Rotation mapping +X onto `a` and +Y onto `b` made orthogonal to it.
quat frameOf(const vec3& a, const vec3& b) {
    vec3 x = glm::normalize(a);
    vec3 y = b - glm::dot(b, x) * x;
    if (glm::length(y) < 1e-6f) y = glm::cross(x, std::fabs(x.z) < 0.9f ? vec3(0, 0, 1) : vec3(1, 0, 0));
    y = glm::normalize(y);
    return glm::normalize(glm::quat_cast(mat3(x, y, glm::cross(x, y))));
}

bool usable(const vec3& v) { return glm::length(v) > 1e-6f && std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Floats of a FLOAT accessor of `comps` components, checked against its view and buffer.
bool readFloats(const tinygltf::Model& m, int index, int comps, std::vector<float>& out) {
    if (index < 0 || index >= static_cast<int>(m.accessors.size())) return false;
    const tinygltf::Accessor& a = m.accessors[index];
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size()))
        return false;
    const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
    if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) return false;
    const auto& data = m.buffers[v.buffer].data;
    size_t elem = 4u * comps, stride = v.byteStride ? v.byteStride : elem;
    size_t start = v.byteOffset + a.byteOffset;
    if (a.count == 0 || v.byteOffset + v.byteLength > data.size() || a.byteOffset + stride * (a.count - 1) + elem > v.byteLength) return false;
    out.resize(a.count * comps);
    for (size_t i = 0; i < a.count; ++i) std::memcpy(&out[i * comps], data.data() + start + i * stride, elem);
    return true;
}

// Any accessor of `comps` components as floats (normalized integers scaled to [0, 1]).
bool readAny(const tinygltf::Model& m, int index, int comps, std::vector<float>& out) {
    if (index < 0 || index >= static_cast<int>(m.accessors.size())) return false;
    const tinygltf::Accessor& a = m.accessors[index];
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) return tinygltf::GetNumComponentsInType(a.type) == comps && readFloats(m, index, comps, out);
    if (tinygltf::GetNumComponentsInType(a.type) != comps || a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size())) return false;
    size_t cs = 0;
    double maxv = 1.0;
    switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: cs = 1; maxv = 255.0; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: cs = 2; maxv = 65535.0; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: cs = 4; maxv = 4294967295.0; break;
        default: return false;
    }
    const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
    if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) return false;
    const auto& data = m.buffers[v.buffer].data;
    size_t elem = cs * comps, stride = v.byteStride ? v.byteStride : elem;
    size_t start = v.byteOffset + a.byteOffset;
    if (a.count == 0 || v.byteOffset + v.byteLength > data.size() || a.byteOffset + stride * (a.count - 1) + elem > v.byteLength) return false;
    out.resize(a.count * comps);
    for (size_t i = 0; i < a.count; ++i)
        for (int k = 0; k < comps; ++k) {
            const uint8_t* p = data.data() + start + i * stride + k * cs;
            uint32_t x = cs == 1 ? *p : cs == 2 ? uint32_t(p[0] | p[1] << 8) : uint32_t(p[0] | p[1] << 8 | p[2] << 16) | uint32_t(p[3]) << 24;
            out[i * comps + k] = a.normalized ? static_cast<float>(x / maxv) : static_cast<float>(x);
        }
    return true;
}

// The skinned triangle primitives of the meshes on nodes using skin 0 (all meshes when no node names
// a skin), appended into one mesh.
Status readSkinnedMesh(const tinygltf::Model& m, size_t numJoints, CharacterMesh& out) {
    std::vector<int> meshes;
    for (const auto& nd : m.nodes)
        if (nd.mesh >= 0 && nd.mesh < static_cast<int>(m.meshes.size()) && nd.skin == 0) meshes.push_back(nd.mesh);
    if (meshes.empty())
        for (size_t i = 0; i < m.meshes.size(); ++i) meshes.push_back(static_cast<int>(i));
    std::sort(meshes.begin(), meshes.end());
    meshes.erase(std::unique(meshes.begin(), meshes.end()), meshes.end());
    for (int mi : meshes)
        for (const auto& p : m.meshes[mi].primitives) {
            if (p.mode != -1 && p.mode != TINYGLTF_MODE_TRIANGLES) continue;
            auto at = [&](const char* k) { auto it = p.attributes.find(k); return it == p.attributes.end() ? -1 : it->second; };
            if (at("JOINTS_0") < 0 || at("WEIGHTS_0") < 0) continue;
            std::vector<float> pos, nrm, jn, wt, idx;
            if (!readAny(m, at("POSITION"), 3, pos) || !readAny(m, at("JOINTS_0"), 4, jn) || !readAny(m, at("WEIGHTS_0"), 4, wt))
                return Status::error("character glTF: bad skinned primitive (positions, joints or weights)");
            const size_t nv = pos.size() / 3;
            if (jn.size() != 4 * nv || wt.size() != 4 * nv) return Status::error("character glTF: skinned primitive attributes differ in length");
            const bool hasN = at("NORMAL") >= 0 && readAny(m, at("NORMAL"), 3, nrm) && nrm.size() == pos.size();
            if (p.indices >= 0) {
                if (!readAny(m, p.indices, 1, idx)) return Status::error("character glTF: bad triangle indices");
            } else {
                for (size_t i = 0; i < nv; ++i) idx.push_back(static_cast<float>(i));
            }
            const uint32_t base = static_cast<uint32_t>(out.positions.size());
            if (hasN != !out.normals.empty() && base > 0) out.normals.clear();  // mixed: drop normals
            for (size_t i = 0; i < nv; ++i) {
                out.positions.emplace_back(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
                if (hasN && (base == 0 || !out.normals.empty())) out.normals.emplace_back(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
                std::array<int, 4> j{};
                std::array<float, 4> w{};
                for (int k = 0; k < 4; ++k) {
                    j[k] = static_cast<int>(jn[4 * i + k]);
                    w[k] = wt[4 * i + k];
                    if (w[k] > 0.0f && (j[k] < 0 || static_cast<size_t>(j[k]) >= numJoints)) return Status::error("character glTF: vertex joint out of range");
                }
                out.joints.push_back(j);
                out.weights.push_back(w);
            }
            for (size_t t = 0; t + 2 < idx.size(); t += 3)
                for (int k = 0; k < 3; ++k) {
                    const uint32_t v = static_cast<uint32_t>(idx[t + k]);
                    if (v >= nv) return Status::error("character glTF: triangle index out of range");
                    out.indices.push_back(base + v);
                }
        }
    if (!out.normals.empty() && out.normals.size() != out.positions.size()) out.normals.clear();
    return Status();
}

// SMPL child whose direction orients joint j's bone (-1: leaf, inherits its parent's reference).
int boneChild(int j) {
    switch (j) {
        case LeftHip: return LeftKnee;      case RightHip: return RightKnee;
        case LeftKnee: return LeftAnkle;    case RightKnee: return RightAnkle;
        case LeftAnkle: return LeftFoot;    case RightAnkle: return RightFoot;
        case Spine1: return Spine2;         case Spine2: return Spine3;
        case Neck: return Head;
        case LeftCollar: return LeftShoulder;   case RightCollar: return RightShoulder;
        case LeftShoulder: return LeftElbow;    case RightShoulder: return RightElbow;
        case LeftElbow: return LeftWrist;       case RightElbow: return RightWrist;
        case LeftWrist: return LeftHand;        case RightWrist: return RightHand;
        default: return -1;
    }
}

// Maps the skin joints onto SMPL (as a BVH-like skeleton: parents first, offsets = world rest deltas).
}  // namespace

Status mapCharacter(Character& c) {
    const int n = static_cast<int>(c.nodes.size());
    for (int i : c.order) {
        const CharacterNode& cn = c.nodes[i];
        mat4 local = trs(cn.t, cn.r, cn.s);
        c.nodes[i].world = cn.parent >= 0 ? c.nodes[cn.parent].world * local : local;
    }
    std::vector<int> inSkin(n, -1);
    for (int j : c.skinJoints) inSkin[j] = 0;
    BvhSkeletonData sk;
    std::vector<int> nodeOf;
    std::vector<int> skIndex(n, -1);
    for (int i : c.order) {
        if (inSkin[i] < 0) continue;
        int p = c.nodes[i].parent;
        while (p >= 0 && inSkin[p] < 0) p = c.nodes[p].parent;
        BvhJoint bj;
        bj.name = c.nodes[i].name.empty() ? "node" + std::to_string(i) : c.nodes[i].name;
        bj.parent = p >= 0 ? skIndex[p] : -1;
        bj.offset = posOf(c.nodes[i].world) - (p >= 0 ? posOf(c.nodes[p].world) : vec3(0.0f));
        skIndex[i] = static_cast<int>(sk.joints.size());
        sk.joints.push_back(bj);
        nodeOf.push_back(i);
    }
    auto mapped = mapHumanoidSkeleton(sk);
    if (!mapped) return Status::error("character: " + mapped.message());
    c.kind = mapped->kind;
    c.warnings = mapped->warnings;
    for (int j = 0; j < kNumJoints; ++j) c.smplToNode[j] = mapped->src[j] >= 0 ? nodeOf[mapped->src[j]] : -1;
    if (c.hips() < 0) return Status::error("character: no joint maps onto the hips");
    if (!(posOf(c.nodes[c.hips()].world).y > 0.0f)) return Status::error("character: the hips are not above the floor (y = 0) at rest");
    // Bandai-style rigs fold up at zero rotation: bones are still matched one by one, but the
    // pelvis and chest frames assume an upright trunk.
    const int head = c.smplToNode[Head];
    if (head >= 0 && !(posOf(c.nodes[head].world).y > posOf(c.nodes[c.hips()].world).y))
        c.warnings.push_back("the character's rest pose is not upright (head not above the hips): check the result");
    return Status();
}

namespace {

Result<Character> fromModel(std::shared_ptr<tinygltf::Model> model) {
    using R = Result<Character>;
    const tinygltf::Model& m = *model;
    Character c;
    const int n = static_cast<int>(m.nodes.size());
    c.nodes.resize(n);
    for (int i = 0; i < n; ++i) {
        const tinygltf::Node& nd = m.nodes[i];
        CharacterNode& cn = c.nodes[i];
        cn.name = nd.name;
        if (nd.matrix.size() == 16) {
            mat4 mm;
            for (int k = 0; k < 16; ++k) glm::value_ptr(mm)[k] = static_cast<float>(nd.matrix[k]);
            cn.t = posOf(mm);
            cn.s = vec3(glm::length(vec3(mm[0])), glm::length(vec3(mm[1])), glm::length(vec3(mm[2])));
            cn.r = rotationOf(mm);
        } else {
            if (nd.translation.size() == 3) cn.t = vec3(nd.translation[0], nd.translation[1], nd.translation[2]);
            if (nd.rotation.size() == 4)
                cn.r = glm::normalize(quat(static_cast<float>(nd.rotation[3]), static_cast<float>(nd.rotation[0]),
                                           static_cast<float>(nd.rotation[1]), static_cast<float>(nd.rotation[2])));
            if (nd.scale.size() == 3) cn.s = vec3(nd.scale[0], nd.scale[1], nd.scale[2]);
        }
        for (int ch : nd.children) {
            if (ch < 0 || ch >= n || c.nodes[ch].parent >= 0 || ch == i) return R::error("character glTF: node hierarchy is not a tree (node " + std::to_string(ch) + ")");
            c.nodes[ch].parent = i;
        }
    }
    // Parents before children; a cycle leaves nodes unvisited.
    std::vector<int> state(n, 0);
    std::function<void(int)> visit = [&](int i) {
        state[i] = 1;
        c.order.push_back(i);
        for (int ch : m.nodes[i].children) if (!state[ch]) visit(ch);
    };
    for (int i = 0; i < n; ++i) if (c.nodes[i].parent < 0) visit(i);
    if (static_cast<int>(c.order.size()) != n) return R::error("character glTF: node hierarchy has a cycle");
    for (int i : c.order) {
        const CharacterNode& cn = c.nodes[i];
        mat4 local = trs(cn.t, cn.r, cn.s);
        c.nodes[i].world = cn.parent >= 0 ? c.nodes[cn.parent].world * local : local;
    }

    if (m.skins.empty() || m.skins[0].joints.empty()) return R::error("character glTF has no skin (a rigged, skinned character is needed)");
    const tinygltf::Skin& skin = m.skins[0];
    for (int j : skin.joints)
        if (j < 0 || j >= n) return R::error("character glTF: skin joint index out of range");
    c.skinJoints = skin.joints;
    c.inverseBind.assign(skin.joints.size(), mat4(1.0f));
    if (skin.inverseBindMatrices >= 0) {
        std::vector<float> f;
        if (!readFloats(m, skin.inverseBindMatrices, 16, f) || f.size() != 16 * skin.joints.size())
            return R::error("character glTF: bad inverse bind matrices");
        for (size_t k = 0; k < skin.joints.size(); ++k) std::memcpy(glm::value_ptr(c.inverseBind[k]), &f[16 * k], 64);
    }
    for (const auto& mesh : m.meshes)
        for (const auto& p : mesh.primitives)
            if (p.attributes.count("JOINTS_0") && p.attributes.count("WEIGHTS_0")) ++c.skinnedPrimitives;
    if (c.skinnedPrimitives == 0) return R::error("character glTF has a skin but no mesh with JOINTS_0/WEIGHTS_0");
    if (Status st = readSkinnedMesh(m, c.skinJoints.size(), c.mesh); !st) return R::error(st.message());

    if (Status st = mapCharacter(c); !st) return R::error(st.message());
    c.format = "glb";
    c.model = std::move(model);
    return c;
}

}  // namespace

Result<Character> readCharacterGlbFromMemory(std::span<const uint8_t> bytes) {
    try {
        if (bytes.size() > kGltfMaxFileBytes) return Result<Character>::error("character glb is too large");
        auto model = std::make_shared<tinygltf::Model>();
        tinygltf::TinyGLTF loader;
        std::string err, warn;
        if (!loader.LoadBinaryFromMemory(model.get(), &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size())))
            return Result<Character>::error("character glb: " + (err.empty() ? std::string("cannot parse") : err.substr(0, err.find('\n'))));
        return fromModel(std::move(model));
    } catch (const std::exception& e) {
        return Result<Character>::error(std::string("character glb: ") + e.what());
    }
}

Result<Character> readCharacterGlb(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return Result<Character>::error("cannot open character '" + path.string() + "'");
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    auto c = readCharacterGlbFromMemory(bytes);
    if (!c) return Result<Character>::error(path.filename().string() + ": " + c.message());
    return c;
}

Result<CharacterAnimation> retargetToCharacter(const Motion& m, const Character& c, bool footIk) {
    using R = Result<CharacterAnimation>;
    if (Status s = m.validate(); !s) return R::error("cannot retarget: " + s.message());
    if (c.hips() < 0) return R::error("cannot retarget: character has no hips");
    const auto& map = c.smplToNode;
    const auto ours = m.skeleton.restPositions();
    auto cpos = [&](int j) { return posOf(c.nodes[map[j]].world); };
    auto mappedPair = [&](int a, int b) { return map[a] >= 0 && map[b] >= 0; };

    // Gref: SMPL global rotations laying our rest bones along the character's.
    std::array<quat, kNumJoints> gref;
    for (int j = 0; j < kNumJoints; ++j) {
        quat parent = j == 0 ? quat(1, 0, 0, 0) : gref[kJointParents[j]];
        gref[j] = parent;
        if (map[j] < 0) continue;
        if (j == Pelvis || j == Spine3) {
            int l = j == Pelvis ? LeftHip : (map[LeftShoulder] >= 0 ? LeftShoulder : LeftCollar);
            int r = j == Pelvis ? RightHip : (map[RightShoulder] >= 0 ? RightShoulder : RightCollar);
            int up = j == Pelvis ? (map[Spine1] >= 0 ? Spine1 : map[Spine2] >= 0 ? Spine2 : Spine3) : (map[Neck] >= 0 ? Neck : Head);
            if (mappedPair(l, r) && map[up] >= 0) {
                vec3 lat = cpos(l) - cpos(r), upv = cpos(up) - cpos(j);
                vec3 olat = ours[l] - ours[r], oup = ours[up] - ours[j];
                if (usable(lat) && usable(upv)) gref[j] = frameOf(lat, upv) * glm::inverse(frameOf(olat, oup));
            }
            continue;
        }
        int ch = boneChild(j);
        if (ch < 0 || map[ch] < 0) continue;
        vec3 d = cpos(ch) - cpos(j), od = ours[ch] - ours[j];
        if (!usable(d) || !usable(od)) continue;
        gref[j] = arc(parent * od, d) * parent;
    }
    std::vector<int> smplOfNode(c.nodes.size(), -1);
    for (int j = kNumJoints - 1; j >= 0; --j)
        if (map[j] >= 0) smplOfNode[map[j]] = j;  // several SMPL joints on one node: the shallowest drives it
    std::vector<quat> restWorldRot(c.nodes.size());
    for (size_t i = 0; i < c.nodes.size(); ++i) restWorldRot[i] = rotationOf(c.nodes[i].world);

    CharacterAnimation a;
    a.fps = m.fps;
    const int hips = c.hips();
    const vec3 hipsRest = posOf(c.nodes[hips].world);
    a.legRatio = hipsRest.y / ours[Pelvis].y;
    std::vector<int> slot(c.nodes.size(), -1);
    for (int i : c.order)
        if (smplOfNode[i] >= 0) {
            slot[i] = static_cast<int>(a.nodes.size());
            a.nodes.push_back(i);
        }
    a.local.assign(a.nodes.size(), std::vector<quat>(m.numFrames()));
    a.hipsLocal.resize(m.numFrames());
    // Foot IK per leg (hip, knee, ankle nodes, all distinct): the ankle's target is ours scaled by
    // the leg ratio about the root, its height measured from the character's own rest ankle height
    // (so a foot flat on our floor is flat on the character's when its foot is taller or shorter),
    // and never so low that a foot node goes under the floor.
    struct Leg { int h, k, a, ankle; float restAnkleY; std::vector<int> foot; };
    std::vector<Leg> legs;
    for (auto [hj, kj, aj] : {std::array{LeftHip, LeftKnee, LeftAnkle}, std::array{RightHip, RightKnee, RightAnkle}}) {
        Leg l{map[hj], map[kj], map[aj], aj, 0.0f, {}};
        if (l.h < 0 || l.k < 0 || l.a < 0 || l.h == l.k || l.k == l.a || l.h == l.a || l.h == hips) continue;  // the hips node must not swing the body
        l.restAnkleY = posOf(c.nodes[l.a].world).y;
        for (int i : c.order)  // the ankle's subtree (order lists parents first)
            for (int q = c.nodes[i].parent; q >= 0; q = c.nodes[q].parent)
                if (q == l.a) { l.foot.push_back(i); break; }
        if (footIk) legs.push_back(std::move(l));
    }
    a.ikLegs = static_cast<int>(legs.size());
    std::vector<quat> world(c.nodes.size());
    std::vector<mat4> worldM(c.nodes.size());
    std::vector<quat> want(c.nodes.size());  // world rotations of the mapped nodes
    for (int f = 0; f < m.numFrames(); ++f) {
        const Pose& p = m.frames[f];
        auto g = globalRotations(p);
        const vec3 hipsTarget = hipsRest + a.legRatio * (p.root - ours[Pelvis]);
        // Forward kinematics with the mapped nodes at their wanted world rotations.
        auto fk = [&]() {
            for (int i : c.order) {
                const CharacterNode& cn = c.nodes[i];
                const mat4 parentM = cn.parent >= 0 ? worldM[cn.parent] : mat4(1.0f);
                quat pw = cn.parent >= 0 ? world[cn.parent] : quat(1, 0, 0, 0);
                if (smplOfNode[i] < 0) {
                    world[i] = cn.parent >= 0 ? glm::normalize(pw * cn.r) : restWorldRot[i];
                    worldM[i] = cn.parent >= 0 ? parentM * trs(cn.t, cn.r, cn.s) : cn.world;
                    continue;
                }
                world[i] = want[i];
                quat local = glm::normalize(glm::inverse(pw) * world[i]);
                vec3 t = i == hips ? vec3(glm::inverse(parentM) * vec4(hipsTarget, 1.0f)) : cn.t;
                worldM[i] = parentM * trs(t, local, cn.s);
            }
        };
        for (int i : c.order)
            if (smplOfNode[i] >= 0) want[i] = glm::normalize(g[smplOfNode[i]] * glm::inverse(gref[smplOfNode[i]]) * restWorldRot[i]);
        fk();
        if (!legs.empty()) {
            const auto oj = jointPositions(m.skeleton, p);
            const vec3 left = legs.size() == 2 ? posOf(worldM[legs[0].h]) - posOf(worldM[legs[1].h]) : vec3(0.0f);
            for (size_t s = 0; s < legs.size(); ++s) {
                const Leg& l = legs[s];
                const vec3 H = posOf(worldM[l.h]), K = posOf(worldM[l.k]), A = posOf(worldM[l.a]);
                const int aj = l.ankle;
                vec3 T = hipsTarget + a.legRatio * (oj[aj] - p.root);
                T.y = l.restAnkleY + a.legRatio * (oj[aj].y - ours[aj].y);
                float below = 0.0f;  // how far the foot's lowest node sits under the ankle
                for (int i : l.foot) below = std::max(below, A.y - posOf(worldM[i]).y);
                T.y = std::max(T.y, below);
                const float la = glm::length(K - H), lb = glm::length(A - K);
                if (la < 1e-6f || lb < 1e-6f) continue;
                const float d = std::clamp(glm::length(T - H), std::fabs(la - lb) * 1.001f + 1e-6f, (la + lb) * 0.99999f);
                const float cosCur = std::clamp(glm::dot(glm::normalize(H - K), glm::normalize(A - K)), -1.0f, 1.0f);
                const float cosWant = std::clamp((la * la + lb * lb - d * d) / (2.0f * la * lb), -1.0f, 1.0f);
                vec3 axis = glm::cross(K - H, A - K);  // bending about it opens the knee angle's complement
                if (glm::length(axis) < 1e-5f * la * lb) axis = usable(left) ? left : vec3(1, 0, 0);  // straight leg: bend forward
                const quat dk = glm::angleAxis(std::acos(cosCur) - std::acos(cosWant), glm::normalize(axis));
                const vec3 A1 = K + dk * (A - K);
                const quat dh = usable(A1 - H) && usable(T - H) ? arc(A1 - H, T - H) : quat(1, 0, 0, 0);
                want[l.h] = glm::normalize(dh * want[l.h]);
                want[l.k] = glm::normalize(dh * dk * want[l.k]);
            }
            fk();
        }
        for (int i : c.order) {
            if (smplOfNode[i] < 0) continue;
            const int pi = c.nodes[i].parent;
            quat local = glm::normalize(glm::inverse(pi >= 0 ? world[pi] : quat(1, 0, 0, 0)) * world[i]);
            if (f > 0 && glm::dot(local, a.local[slot[i]][f - 1]) < 0.0f) local = -local;
            a.local[slot[i]][f] = local;
        }
        const int hp = c.nodes[hips].parent;
        a.hipsLocal[f] = vec3(glm::inverse(hp >= 0 ? worldM[hp] : mat4(1.0f)) * vec4(hipsTarget, 1.0f));
    }
    return a;
}

Result<std::vector<uint8_t>> characterGlbBytes(const Character& c, const CharacterAnimation& a) {
    using R = Result<std::vector<uint8_t>>;
    try {
        if (!c.model) return R::error("character has no glTF model");
        if (a.hipsLocal.empty()) return R::error("animation has no frames");
        tinygltf::Model m = *c.model;
        m.animations.clear();
        if (m.buffers.empty()) m.buffers.emplace_back();
        auto add = [&](const void* data, size_t bytes, size_t count, int type, bool minmax) {
            int acc = appendGltfAccessor(m, data, bytes, count, type, TINYGLTF_COMPONENT_TYPE_FLOAT);
            if (minmax) {  // the time input: glTF requires its range
                const auto* fl = static_cast<const float*>(data);
                m.accessors[acc].minValues = {fl[0]};
                m.accessors[acc].maxValues = {fl[count - 1]};
            }
            return acc;
        };
        const size_t nf = a.hipsLocal.size();
        std::vector<float> times(nf);
        for (size_t f = 0; f < nf; ++f) times[f] = static_cast<float>(f) / a.fps;
        int timeAcc = add(times.data(), nf * 4, nf, TINYGLTF_TYPE_SCALAR, true);
        tinygltf::Animation anim;
        anim.name = "Marionette";
        auto channel = [&](int node, const char* path, int output) {
            tinygltf::AnimationSampler s;
            s.input = timeAcc;
            s.output = output;
            s.interpolation = "LINEAR";
            anim.samplers.push_back(s);
            tinygltf::AnimationChannel ch;
            ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
            ch.target_node = node;
            ch.target_path = path;
            anim.channels.push_back(ch);
        };
        for (size_t k = 0; k < a.nodes.size(); ++k) {
            std::vector<float> q(4 * nf);
            for (size_t f = 0; f < nf; ++f) {
                const quat& r = a.local[k][f];
                q[4 * f] = r.x, q[4 * f + 1] = r.y, q[4 * f + 2] = r.z, q[4 * f + 3] = r.w;  // glTF: x,y,z,w
            }
            channel(a.nodes[k], "rotation", add(q.data(), q.size() * 4, nf, TINYGLTF_TYPE_VEC4, false));
        }
        std::vector<float> t(3 * nf);
        for (size_t f = 0; f < nf; ++f) std::memcpy(&t[3 * f], &a.hipsLocal[f], 12);
        channel(c.hips(), "translation", add(t.data(), t.size() * 4, nf, TINYGLTF_TYPE_VEC3, false));
        m.animations.push_back(std::move(anim));
        m.buffers[0].uri.clear();
        tinygltf::TinyGLTF w;
        std::ostringstream os;
        if (!w.WriteGltfSceneToStream(&m, os, false, true)) return R::error("cannot serialise the character glb");
        std::string s = os.str();
        return std::vector<uint8_t>(s.begin(), s.end());
    } catch (const std::exception& e) {
        return R::error(std::string("character glb export: ") + e.what());
    }
}

std::vector<mat4> characterWorldMatrices(const Character& c, const CharacterAnimation& a, int frame) {
    std::vector<int> slot(c.nodes.size(), -1);
    for (size_t k = 0; k < a.nodes.size(); ++k) slot[a.nodes[k]] = static_cast<int>(k);
    const int nf = static_cast<int>(a.hipsLocal.size());
    const int f = std::clamp(frame, 0, std::max(0, nf - 1));
    std::vector<mat4> w(c.nodes.size());
    for (int i : c.order) {
        const CharacterNode& cn = c.nodes[i];
        quat r = slot[i] >= 0 && f < static_cast<int>(a.local[slot[i]].size()) ? a.local[slot[i]][f] : cn.r;
        vec3 t = i == c.hips() && f < nf ? a.hipsLocal[f] : cn.t;
        const mat4 local = trs(t, r, cn.s);
        w[i] = cn.parent >= 0 ? w[cn.parent] * local : local;
    }
    return w;
}

std::vector<vec3> skinCharacterMesh(const Character& c, const std::vector<mat4>& world) {
    const CharacterMesh& m = c.mesh;
    std::vector<mat4> skin(c.skinJoints.size());
    for (size_t k = 0; k < skin.size(); ++k) skin[k] = world[c.skinJoints[k]] * c.inverseBind[k];
    std::vector<vec3> out(m.positions.size());
    for (size_t v = 0; v < out.size(); ++v) {
        vec4 p(0.0f), x(m.positions[v], 1.0f);
        float sum = 0.0f;
        for (int k = 0; k < 4; ++k) {
            const float wt = m.weights[v][k];
            if (wt <= 0.0f) continue;
            p += wt * (skin[m.joints[v][k]] * x);
            sum += wt;
        }
        out[v] = sum > 0.0f ? vec3(p) / sum : m.positions[v];
    }
    return out;
}

Result<std::vector<uint8_t>> characterFbxBytes(const Character& c, const CharacterAnimation& a) {
    using R = Result<std::vector<uint8_t>>;
    if (c.mesh.positions.empty() || c.mesh.indices.empty())
        return R::error("an .fbx output needs a character with a skinned mesh (.glb or .fbx); write a BVH character's motion as .bvh");
    if (a.hipsLocal.empty()) return R::error("animation has no frames");
    const int n = static_cast<int>(c.nodes.size());
    // Bones: skin joints and their ancestors, parents first.
    std::vector<char> keep(n, 0), joint(n, 0);
    for (int j : c.skinJoints) {
        joint[j] = 1;
        for (int p = j; p >= 0 && !keep[p]; p = c.nodes[p].parent) keep[p] = 1;
    }
    FbxRig rig;
    std::vector<int> boneOf(n, -1);
    std::vector<int> inverseOf(n, -1);
    for (size_t k = 0; k < c.skinJoints.size(); ++k) inverseOf[c.skinJoints[k]] = static_cast<int>(k);
    for (int i : c.order) {
        if (!keep[i]) continue;
        const CharacterNode& cn = c.nodes[i];
        FbxBone b;
        b.name = cn.name.empty() ? "node" + std::to_string(i) : cn.name;
        b.parent = cn.parent >= 0 ? boneOf[cn.parent] : -1;
        b.limb = joint[i] || (b.parent >= 0 && rig.bones[b.parent].limb);  // above the top joint: a Null
        b.cluster = joint[i];
        b.t = cn.t;
        b.r = cn.r;
        b.s = cn.s;
        if (joint[i]) {
            b.bindInverse = c.inverseBind[inverseOf[i]];
            b.bind = glm::inverse(b.bindInverse);
        }
        boneOf[i] = static_cast<int>(rig.bones.size());
        rig.bones.push_back(b);
    }
    rig.meshName = "Mesh";
    rig.positions = c.mesh.positions;
    rig.normals = c.mesh.normals;
    rig.indices = c.mesh.indices;
    rig.vertexBones.resize(rig.positions.size());
    rig.vertexWeights = c.mesh.weights;
    for (size_t v = 0; v < rig.positions.size(); ++v)
        for (int k = 0; k < 4; ++k) rig.vertexBones[v][k] = boneOf[c.skinJoints[c.mesh.joints[v][k]]];
    rig.unitScaleFactor = 100.0;  // metres
    rig.fps = a.fps;
    rig.frames = static_cast<int>(a.hipsLocal.size());
    for (size_t k = 0; k < a.nodes.size(); ++k) {
        if (boneOf[a.nodes[k]] < 0) continue;
        rig.rotBones.push_back(boneOf[a.nodes[k]]);
        rig.rot.push_back(a.local[k]);
    }
    rig.transBone = boneOf[c.hips()];
    if (rig.transBone < 0) return R::error("character: the hips are not in the skin");
    rig.trans = a.hipsLocal;
    return fbxRigBytes(rig);
}

namespace {

Status writeAtomically(const std::vector<uint8_t>* bytesPtr, const std::filesystem::path& out) {
    const std::vector<uint8_t>* bytes = bytesPtr;
    std::filesystem::path tmp = out;
    tmp += ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary);
        f.write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
        if (!f) return Status::error("cannot write '" + out.string() + "'");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, out, ec);
    if (ec) return Status::error("cannot write '" + out.string() + "': " + ec.message());
    return Status();
}

}  // namespace

Status writeCharacterGlb(const Motion& m, const Character& c, const std::filesystem::path& out) {
    if (!c.model) return Status::error("a .glb output needs a .glb character (its mesh and skin); a BVH character is written as .bvh");
    auto a = retargetToCharacter(m, c);
    if (!a) return a.status();
    auto bytes = characterGlbBytes(c, *a);
    if (!bytes) return bytes.status();
    return writeAtomically(&*bytes, out);
}

Status writeCharacterFile(const Motion& m, const Character& c, const std::filesystem::path& out) {
    std::string ext = out.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext == ".glb") return writeCharacterGlb(m, c, out);
    if (ext == ".bvh") {
        auto a = retargetToCharacter(m, c);
        if (!a) return a.status();
        auto text = characterBvhText(c, *a);
        if (!text) return text.status();
        std::vector<uint8_t> bytes(text->begin(), text->end());
        return writeAtomically(&bytes, out);
    }
    if (ext == ".fbx") {
        if (c.mesh.positions.empty()) return Status::error("an .fbx output needs a character with a skinned mesh (.glb or .fbx); write a BVH character's motion as .bvh");
        auto a = retargetToCharacter(m, c);
        if (!a) return a.status();
        auto bytes = characterFbxBytes(c, *a);
        if (!bytes) return bytes.status();
        return writeAtomically(&*bytes, out);
    }
    return Status::error("unknown character output format '" + ext + "' (need .glb, .fbx or .bvh)");
}

}  // namespace mar
