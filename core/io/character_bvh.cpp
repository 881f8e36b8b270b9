// BVH characters (skeleton only) and BVH output on any character's skeleton (character.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "core/io/bvh.h"
#include "core/io/character.h"

namespace mar {
namespace {

vec3 posOf(const mat4& m) { return vec3(m[3]); }

quat rotationOf(const mat4& m) {
    mat3 r(m);
    for (int i = 0; i < 3; ++i) {
        float l = glm::length(r[i]);
        if (l > 1e-12f) r[i] /= l;
    }
    return glm::normalize(glm::quat_cast(r));
}

void fmt(std::string& out, float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", std::fabs(v) < 1e-9f ? 0.0f : v);
    out += b;
}

}  // namespace

Result<Character> readCharacterBvhText(std::string_view text) {
    using R = Result<Character>;
    auto clip = parseBvh(text);
    if (!clip) return R::error("character BVH: " + clip.message());
    const auto& joints = clip->skel.joints;
    if (joints.empty()) return R::error("character BVH has no joints");
    Character c;
    c.format = "bvh";
    c.nodes.resize(joints.size());
    c.endSites.resize(joints.size());
    const auto rest = clip->skel.restPositions();
    float lowest = 1e30f;
    for (size_t i = 0; i < joints.size(); ++i) {
        lowest = std::min(lowest, rest[i].y);
        for (const vec3& e : joints[i].endSites) lowest = std::min(lowest, rest[i].y + e.y);
    }
    for (size_t i = 0; i < joints.size(); ++i) {
        CharacterNode& n = c.nodes[i];
        n.name = joints[i].name;
        n.parent = joints[i].parent;
        n.t = joints[i].offset;
        if (n.parent < 0) n.t.y -= lowest;  // the rest pose stands on y = 0
        c.endSites[i] = joints[i].endSites;
        c.order.push_back(static_cast<int>(i));  // BVH lists parents first
        c.skinJoints.push_back(static_cast<int>(i));
    }
    c.inverseBind.assign(joints.size(), mat4(1.0f));
    if (Status st = mapCharacter(c); !st) return R::error(st.message());
    return c;
}

Result<Character> readCharacter(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext == ".glb") return readCharacterGlb(path);
    if (ext == ".bvh") {
        std::ifstream f(path, std::ios::binary);
        if (!f) return Result<Character>::error("cannot open character '" + path.string() + "'");
        std::stringstream ss;
        ss << f.rdbuf();
        auto c = readCharacterBvhText(ss.str());
        if (!c) return Result<Character>::error(path.filename().string() + ": " + c.message());
        return c;
    }
    if (ext == ".fbx") return readCharacterFbx(path);
    return Result<Character>::error("character '" + path.string() + "': unknown format (need .glb, .fbx or .bvh)");
}

Result<std::string> characterBvhText(const Character& c, const CharacterAnimation& a) {
    using R = Result<std::string>;
    const size_t nf = a.hipsLocal.size();
    if (nf == 0) return R::error("animation has no frames");
    const int n = static_cast<int>(c.nodes.size());
    std::vector<char> isJoint(n, 0);
    for (int j : c.skinJoints) isJoint[j] = 1;
    std::vector<int> jparent(n, -1), kids(n, 0);
    for (int i : c.order) {
        if (!isJoint[i]) continue;
        int p = c.nodes[i].parent;
        while (p >= 0 && !isJoint[p]) p = c.nodes[p].parent;
        jparent[i] = p;
        if (p >= 0) ++kids[p];
    }
    // Position channels from each top joint down to the hips (the retargeted travel lives there).
    std::vector<char> moves(n, 0);
    for (int q = c.hips(); q >= 0; q = jparent[q]) moves[q] = 1;
    for (int i = 0; i < n; ++i) if (isJoint[i] && jparent[i] < 0) moves[i] = 1;
    std::vector<int> slot(n, -1);
    for (size_t k = 0; k < a.nodes.size(); ++k) slot[a.nodes[k]] = static_cast<int>(k);
    std::vector<quat> restRot(n);
    for (int i = 0; i < n; ++i) restRot[i] = rotationOf(c.nodes[i].world);

    std::string out = "HIERARCHY\n";
    std::vector<int> written;  // joints in file order
    std::vector<std::vector<int>> children(n);
    for (int i : c.order) if (isJoint[i] && jparent[i] >= 0) children[jparent[i]].push_back(i);
    auto vecStr = [&](const vec3& v) {
        fmt(out, v.x); out += ' '; fmt(out, v.y); out += ' '; fmt(out, v.z);
    };
    std::function<void(int, int)> emit = [&](int i, int depth) {
        const std::string ind(depth * 2, ' ');
        out += ind + (jparent[i] < 0 ? "ROOT " : "JOINT ") + c.nodes[i].name + "\n" + ind + "{\n" + ind + "  OFFSET ";
        vecStr(posOf(c.nodes[i].world) - (jparent[i] >= 0 ? posOf(c.nodes[jparent[i]].world) : vec3(0.0f)));
        out += "\n" + ind + (moves[i] ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                                       : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
        written.push_back(i);
        for (int ch : children[i]) emit(ch, depth + 1);
        std::vector<vec3> ends = i < static_cast<int>(c.endSites.size()) ? c.endSites[i] : std::vector<vec3>{};
        if (ends.empty() && children[i].empty()) {
            vec3 bone = jparent[i] >= 0 ? posOf(c.nodes[i].world) - posOf(c.nodes[jparent[i]].world) : vec3(0.0f);
            ends.push_back(glm::length(bone) > 0.0f ? 0.25f * bone : vec3(0.0f, 0.05f * posOf(c.nodes[c.hips()].world).y, 0.0f));
        }
        for (const vec3& e : ends) {
            out += ind + "  End Site\n" + ind + "  {\n" + ind + "    OFFSET ";
            vecStr(e);
            out += "\n" + ind + "  }\n";
        }
        out += ind + "}\n";
    };
    for (int i : c.order) if (isJoint[i] && jparent[i] < 0) emit(i, 0);
    out += "MOTION\nFrames: " + std::to_string(nf) + "\nFrame Time: ";
    fmt(out, 1.0f / a.fps);
    out += "\n";

    const std::array<int, 3> zxy{2, 0, 1};
    std::vector<mat4> W(n);
    std::vector<quat> Q(n);
    for (size_t f = 0; f < nf; ++f) {
        for (int i : c.order) {
            const CharacterNode& cn = c.nodes[i];
            const quat r = slot[i] >= 0 ? a.local[slot[i]][f] : cn.r;
            const vec3 t = i == c.hips() ? a.hipsLocal[f] : cn.t;
            const mat4 local = glm::translate(mat4(1.0f), t) * glm::mat4_cast(r) * glm::scale(mat4(1.0f), cn.s);
            W[i] = cn.parent >= 0 ? W[cn.parent] * local : local;
        }
        bool first = true;
        for (int i : written) {
            Q[i] = glm::normalize(rotationOf(W[i]) * glm::inverse(restRot[i]));
            const quat qp = jparent[i] >= 0 ? Q[jparent[i]] : quat(1, 0, 0, 0);
            auto put = [&](float v) { if (!first) out += ' '; first = false; fmt(out, v); };
            if (moves[i]) {
                vec3 t = jparent[i] >= 0 ? glm::inverse(qp) * (posOf(W[i]) - posOf(W[jparent[i]])) : posOf(W[i]);
                put(t.x), put(t.y), put(t.z);
            }
            vec3 e = quatToEulerDegrees(glm::normalize(glm::inverse(qp) * Q[i]), zxy);
            put(e.x), put(e.y), put(e.z);  // Z, X, Y as listed
        }
        out += '\n';
    }
    return out;
}

}  // namespace mar
