// FBX characters (issue 14), read with assimp: Blender, Maya and Mixamo write FBX skins in ways our
// own writer never sees, so a mature reader is used instead of growing fbx_binary into one. The
// result is the same Character a glb gives: nodes with rest TRS, skin joints with inverse binds,
// one skinned mesh in the skeleton's space, in metres with Y up.
#include "core/io/character.h"

#ifdef MARIONETTE_HAVE_ASSIMP
#include <dlfcn.h>

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <type_traits>

#include <glm/gtc/matrix_transform.hpp>

namespace mar {

#ifndef MARIONETTE_HAVE_ASSIMP

bool characterFbxSupported() { return false; }

Result<Character> readCharacterFbx(const std::filesystem::path& path) {
    return Result<Character>::error("FBX characters need assimp (this build has none: install libassimp-dev and rebuild); '" +
                                    path.filename().string() + "' can be exported from Blender as .glb instead");
}

#else

namespace {

// assimp is opened when an FBX character is first read, not linked: its ~42k relocations and the
// pages they touch were most of the loader's work in every command (a contact sheet included).
// Only its C entry points are looked up; the scene structs come from its headers.
struct Assimp {
    decltype(&aiCreatePropertyStore) createStore = nullptr;
    decltype(&aiReleasePropertyStore) releaseStore = nullptr;
    decltype(&aiSetImportPropertyInteger) setInteger = nullptr;
    decltype(&aiImportFileExWithProperties) importFile = nullptr;
    decltype(&aiReleaseImport) release = nullptr;
    decltype(&aiGetErrorString) errorString = nullptr;
    std::string error;  // why it could not be opened, or empty
};

const Assimp& assimp() {
    static const Assimp a = [] {
        Assimp r;
        void* lib = dlopen(MARIONETTE_ASSIMP_SONAME, RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            const char* e = dlerror();
            r.error = std::string("cannot open ") + MARIONETTE_ASSIMP_SONAME + (e ? std::string(": ") + e : std::string());
            return r;
        }
        bool ok = true;
        auto sym = [&](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
            ok = ok && fn;
        };
        sym(r.createStore, "aiCreatePropertyStore");
        sym(r.releaseStore, "aiReleasePropertyStore");
        sym(r.setInteger, "aiSetImportPropertyInteger");
        sym(r.importFile, "aiImportFileExWithProperties");
        sym(r.release, "aiReleaseImport");
        sym(r.errorString, "aiGetErrorString");
        if (!ok) r.error = std::string(MARIONETTE_ASSIMP_SONAME) + " lacks assimp's C import functions";
        return r;
    }();
    return a;
}

mat4 toGlm(const aiMatrix4x4& a) {  // assimp is row-major with the translation in a4, b4, c4
    mat4 m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m[c][r] = a[r][c];
    return m;
}

void setTrs(CharacterNode& n, const mat4& m) {
    n.t = vec3(m[3]);
    n.s = vec3(glm::length(vec3(m[0])), glm::length(vec3(m[1])), glm::length(vec3(m[2])));
    mat3 r(m);
    for (int i = 0; i < 3; ++i)
        if (n.s[i] > 1e-12f) r[i] /= n.s[i];
    n.r = glm::normalize(glm::quat_cast(r));
}

template <class T>
T meta(const aiScene* s, const char* key, T fallback) {
    T v{};
    return s->mMetaData && s->mMetaData->Get(key, v) ? v : fallback;
}

// The file's axes and unit onto ours (metres, Y up, front +Z, X left-to-right as FBX's CoordAxis).
Result<mat4> fileToOurs(const aiScene* s) {
    const int up = meta<int32_t>(s, "UpAxis", 1), upSign = meta<int32_t>(s, "UpAxisSign", 1);
    const int front = meta<int32_t>(s, "FrontAxis", 2), frontSign = meta<int32_t>(s, "FrontAxisSign", 1);
    const int coord = meta<int32_t>(s, "CoordAxis", 0), coordSign = meta<int32_t>(s, "CoordAxisSign", 1);
    float unit = meta<float>(s, "UnitScaleFactor", 0.0f);
    if (!(unit > 0.0f)) unit = static_cast<float>(meta<double>(s, "UnitScaleFactor", 1.0));
    if (up < 0 || up > 2 || front < 0 || front > 2 || coord < 0 || coord > 2 || up == front || up == coord || front == coord || !(unit > 0.0f))
        return Result<mat4>::error("character FBX: unusable axis or unit settings");
    mat3 c(0.0f);  // rows: our X, Y, Z in file coordinates
    c[coord][0] = coordSign < 0 ? -1.0f : 1.0f;
    c[up][1] = upSign < 0 ? -1.0f : 1.0f;
    c[front][2] = frontSign < 0 ? -1.0f : 1.0f;
    if (glm::determinant(c) < 0.0f) return Result<mat4>::error("character FBX: left-handed axis settings are not supported");
    return glm::scale(mat4(1.0f), vec3(unit / 100.0f)) * mat4(c);
}

}  // namespace

bool characterFbxSupported() { return assimp().error.empty(); }

Result<Character> readCharacterFbx(const std::filesystem::path& path) {
    using R = Result<Character>;
    const std::string name = path.filename().string();
    const Assimp& ai = assimp();
    if (!ai.error.empty()) return R::error(name + ": FBX characters need assimp (Debian package libassimp5): " + ai.error);
    aiPropertyStore* props = ai.createStore();
    ai.setInteger(props, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, 0);  // no $AssimpFbx$ helper nodes
    ai.setInteger(props, AI_CONFIG_PP_LBW_MAX_WEIGHTS, 4);  // FBX meshes come per face corner: weld them back
    const aiScene* s = ai.importFile(path.string().c_str(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_LimitBoneWeights,
                                     nullptr, props);
    ai.releaseStore(props);
    // The scene is released on every way out, as the C++ Importer did when it went out of scope.
    std::unique_ptr<const aiScene, void (*)(const aiScene*)> own(s, [](const aiScene* p) { if (p) assimp().release(p); });
    if (!s || !s->mRootNode) {
        const char* e = ai.errorString();
        return R::error(name + ": " + (e && e[0] ? e : "cannot read the FBX file"));
    }
    auto conv = fileToOurs(s);
    if (!conv) return R::error(name + ": " + conv.message());

    Character c;
    c.format = "fbx";
    std::map<const aiNode*, int> index;
    std::map<std::string, int> byName;
    std::vector<std::vector<int>> meshNodes(s->mNumMeshes);
    std::vector<const aiNode*> stack{s->mRootNode};
    while (!stack.empty()) {  // depth first, parents before children
        const aiNode* a = stack.back();
        stack.pop_back();
        const int i = static_cast<int>(c.nodes.size());
        index[a] = i;
        CharacterNode n;
        n.name = a->mName.C_Str();
        n.parent = a->mParent && index.count(a->mParent) ? index[a->mParent] : -1;
        mat4 local = toGlm(a->mTransformation);
        if (n.parent < 0) local = *conv * local;  // the file's unit and axes, once at the root
        setTrs(n, local);
        c.nodes.push_back(n);
        c.order.push_back(i);
        byName.emplace(n.name, i);
        for (unsigned k = 0; k < a->mNumMeshes; ++k)
            if (a->mMeshes[k] < s->mNumMeshes) meshNodes[a->mMeshes[k]].push_back(i);
        for (unsigned k = a->mNumChildren; k-- > 0;) stack.push_back(a->mChildren[k]);
    }
    for (int i : c.order) {
        const CharacterNode& n = c.nodes[i];
        const mat4 local = glm::translate(mat4(1.0f), n.t) * glm::mat4_cast(n.r) * glm::scale(mat4(1.0f), n.s);
        c.nodes[i].world = n.parent >= 0 ? c.nodes[n.parent].world * local : local;
    }

    // Skin joints: the bones of every skinned mesh (by name), inverse binds from their offsets.
    // Vertices go to our world space: node world (the conversion included) x the file's vertex,
    // and the inverse bind = offset x inverse(mesh node world in the file) x inverse(conversion).
    std::map<int, int> jointSlot;
    const mat4 convInv = glm::inverse(*conv);
    for (unsigned mi = 0; mi < s->mNumMeshes; ++mi) {
        const aiMesh* am = s->mMeshes[mi];
        if (!am->HasBones() || !(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
        const mat4 meshWorld = meshNodes[mi].empty() ? mat4(1.0f) : c.nodes[meshNodes[mi][0]].world;  // ours
        const mat4 meshWorldFile = convInv * meshWorld;
        const mat3 normalM = glm::transpose(glm::inverse(mat3(meshWorld)));
        std::vector<std::vector<std::pair<float, int>>> influences(am->mNumVertices);
        for (unsigned b = 0; b < am->mNumBones; ++b) {
            const aiBone* bone = am->mBones[b];
            auto it = byName.find(bone->mName.C_Str());
            if (it == byName.end()) return R::error(name + ": skin bone '" + std::string(bone->mName.C_Str()) + "' has no node");
            auto [slot, added] = jointSlot.emplace(it->second, static_cast<int>(c.skinJoints.size()));
            if (added) {
                c.skinJoints.push_back(it->second);
                c.inverseBind.push_back(toGlm(bone->mOffsetMatrix) * glm::inverse(meshWorldFile) * convInv);
            }
            for (unsigned w = 0; w < bone->mNumWeights; ++w) {
                const aiVertexWeight& vw = bone->mWeights[w];
                if (vw.mVertexId < am->mNumVertices && vw.mWeight > 0.0f) influences[vw.mVertexId].emplace_back(vw.mWeight, slot->second);
            }
        }
        ++c.skinnedPrimitives;
        CharacterMesh& out = c.mesh;
        const uint32_t base = static_cast<uint32_t>(out.positions.size());
        const bool normals = am->HasNormals() && (base == 0 || !out.normals.empty());
        if (!normals) out.normals.clear();
        for (unsigned v = 0; v < am->mNumVertices; ++v) {
            const aiVector3D& p = am->mVertices[v];
            out.positions.push_back(vec3(meshWorld * vec4(p.x, p.y, p.z, 1.0f)));
            if (normals) {
                const aiVector3D& n = am->mNormals[v];
                vec3 nn = normalM * vec3(n.x, n.y, n.z);
                out.normals.push_back(glm::length(nn) > 0.0f ? glm::normalize(nn) : nn);
            }
            auto& inf = influences[v];
            std::sort(inf.begin(), inf.end(), [](auto& x, auto& y) { return x.first > y.first; });
            std::array<int, 4> j{};
            std::array<float, 4> w{};
            float sum = 0.0f;
            for (size_t k = 0; k < inf.size() && k < 4; ++k) sum += inf[k].first;
            for (size_t k = 0; k < inf.size() && k < 4; ++k) {
                j[k] = inf[k].second;
                w[k] = inf[k].first / sum;
            }
            out.joints.push_back(j);
            out.weights.push_back(w);
        }
        for (unsigned f = 0; f < am->mNumFaces; ++f) {
            const aiFace& face = am->mFaces[f];
            if (face.mNumIndices != 3) continue;
            for (int k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
        }
    }
    if (c.skinJoints.empty()) return R::error(name + ": the FBX file has no skinned mesh (a rigged, skinned character is needed)");
    if (Status st = mapCharacter(c); !st) return R::error(name + ": " + st.message());
    return c;
}

#endif

}  // namespace mar
