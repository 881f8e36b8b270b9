#include "core/io/tinygltf.h"

#include "bench/bench_character.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/character.h"
#include "core/io/gltf_accessor.h"
#include "core/motion/demo_motion.h"

namespace mar::app {
namespace {

double medianMs(int runs, const std::function<void()>& fn) {
    std::vector<double> t;
    for (int i = 0; i < runs; ++i) {
        auto a = std::chrono::steady_clock::now();
        fn();
        t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

template <class T>
int addAccessor(tinygltf::Model& m, const std::vector<T>& v, int type, int comp, size_t count) {
    return appendGltfAccessor(m, v.data(), v.size() * sizeof(T), count, type, comp);
}

// A 65-bone Mixamo-style character: our rest joints x 1.1 with the arms in an A pose, plus
// HeadTop_End, toe ends and four joints on each of five fingers per hand; 150 vertices per bone,
// each weighted between its bone and the parent.
std::vector<uint8_t> makeBenchCharacter(int* boneCount, int* vertexCount) {
    struct B { std::string name; int parent; vec3 pos; };
    const auto o = defaultSkeleton().restPositions();
    auto at = [&](int j) { return 1.1f * o[j]; };
    std::vector<B> b;
    auto add = [&](const std::string& n, int parent, vec3 p) { b.push_back({"mixamorig:" + n, parent, p}); return int(b.size()) - 1; };
    int hips = add("Hips", -1, at(Pelvis));
    int s0 = add("Spine", hips, at(Spine1)), s1 = add("Spine1", s0, at(Spine2)), s2 = add("Spine2", s1, at(Spine3));
    int neck = add("Neck", s2, at(Neck)), head = add("Head", neck, at(Head));
    add("HeadTop_End", head, at(Head) + vec3(0, 0.2f, 0));
    for (int s = 0; s < 2; ++s) {
        const std::string side = s ? "Right" : "Left";
        const float sx = s ? -1.0f : 1.0f;
        int up = add(side + "UpLeg", hips, at(s ? RightHip : LeftHip));
        int leg = add(side + "Leg", up, at(s ? RightKnee : LeftKnee));
        int foot = add(side + "Foot", leg, at(s ? RightAnkle : LeftAnkle));
        int toe = add(side + "ToeBase", foot, at(s ? RightFoot : LeftFoot));
        add(side + "Toe_End", toe, at(s ? RightFoot : LeftFoot) + vec3(0, 0, 0.06f));
        int sh = add(side + "Shoulder", s2, at(s ? RightCollar : LeftCollar));
        vec3 ps = at(s ? RightShoulder : LeftShoulder);
        const vec3 down = glm::normalize(vec3(sx, -1.0f, 0.0f));  // A pose, 45 degrees
        int arm = add(side + "Arm", sh, ps);
        int fore = add(side + "ForeArm", arm, ps + 0.28f * down);
        int hand = add(side + "Hand", fore, ps + 0.54f * down);
        const char* fingers[5] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};
        for (int f = 0; f < 5; ++f) {
            int p = hand;
            vec3 base = ps + 0.58f * down + vec3(0, 0, 0.02f * (f - 2));
            for (int k = 1; k <= 4; ++k) p = add(side + "Hand" + fingers[f] + std::to_string(k), p, base + 0.025f * k * down);
        }
    }
    tinygltf::Model m;
    m.asset.version = "2.0";
    m.buffers.emplace_back();
    m.nodes.resize(b.size());
    std::vector<float> ibm;
    for (size_t i = 0; i < b.size(); ++i) {
        vec3 t = b[i].pos - (b[i].parent >= 0 ? b[b[i].parent].pos : vec3(0.0f));
        m.nodes[i].name = b[i].name;
        m.nodes[i].translation = {t.x, t.y, t.z};
        if (b[i].parent >= 0) m.nodes[b[i].parent].children.push_back(int(i));
        float inv[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -b[i].pos.x, -b[i].pos.y, -b[i].pos.z, 1};
        ibm.insert(ibm.end(), inv, inv + 16);
    }
    std::vector<float> pos, wts;
    std::vector<uint16_t> jts;
    for (size_t i = 0; i < b.size(); ++i) {
        vec3 a = b[i].pos, c = b[i].parent >= 0 ? b[b[i].parent].pos : a + vec3(0, 0.1f, 0);
        for (int k = 0; k < 150; ++k) {
            float u = (k % 15) / 14.0f, ang = 0.419f * (k / 15);
            vec3 v = glm::mix(c, a, u) + 0.03f * vec3(std::cos(ang), 0.0f, std::sin(ang));
            pos.insert(pos.end(), {v.x, v.y, v.z});
            wts.insert(wts.end(), {u, 1.0f - u, 0, 0});
            jts.insert(jts.end(), {uint16_t(i), uint16_t(std::max(b[i].parent, 0)), 0, 0});
        }
    }
    const size_t nv = pos.size() / 3;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = addAccessor(m, pos, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, nv);
    m.accessors.back().minValues = {-2, -2, -2};
    m.accessors.back().maxValues = {2, 2, 2};
    prim.attributes["WEIGHTS_0"] = addAccessor(m, wts, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT, nv);
    prim.attributes["JOINTS_0"] = addAccessor(m, jts, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, nv);
    tinygltf::Mesh mesh;
    mesh.primitives.push_back(prim);
    m.meshes.push_back(mesh);
    tinygltf::Skin skin;
    skin.inverseBindMatrices = addAccessor(m, ibm, TINYGLTF_TYPE_MAT4, TINYGLTF_COMPONENT_TYPE_FLOAT, b.size());
    for (size_t i = 0; i < b.size(); ++i) skin.joints.push_back(int(i));
    m.skins.push_back(skin);
    tinygltf::Node body;
    body.name = "Body";
    body.mesh = 0;
    body.skin = 0;
    m.nodes.push_back(body);
    tinygltf::Scene scene;
    scene.nodes = {0, int(m.nodes.size()) - 1};
    m.scenes.push_back(scene);
    m.defaultScene = 0;
    tinygltf::TinyGLTF w;
    std::ostringstream os;
    w.WriteGltfSceneToStream(&m, os, false, true);
    *boneCount = int(b.size());
    *vertexCount = int(nv);
    std::string s = os.str();
    return {s.begin(), s.end()};
}

}  // namespace

int runCharacterBench(int reps) {
    int bones = 0, verts = 0;
    const std::vector<uint8_t> glb = makeBenchCharacter(&bones, &verts);
    const Motion clip = demoMotion(60.0f);
    std::printf("marionette bench --character (median of %d runs): %d-frame %.0f s clip onto a %d-bone character, %d vertices\n", reps,
                clip.numFrames(), clip.duration(), bones, verts);
    Result<Character> ch = Result<Character>::error("not read");
    double readMs = medianMs(reps, [&] { ch = readCharacterGlbFromMemory(glb); });
    if (!ch) {
        std::printf("  character could not be read: %s\n", ch.message().c_str());
        return 1;
    }
    Result<CharacterAnimation> anim = Result<CharacterAnimation>::error("not run");
    double retargetMs = medianMs(reps, [&] { anim = retargetToCharacter(clip, *ch); });
    double noIkMs = medianMs(reps, [&] { (void)retargetToCharacter(clip, *ch, false); });
    if (!anim) {
        std::printf("  retarget failed: %s\n", anim.message().c_str());
        return 1;
    }
    size_t bytes = 0;
    double glbMs = medianMs(reps, [&] {
        auto out = characterGlbBytes(*ch, *anim);
        bytes = out ? out->size() : 0;
    });
    size_t bvhBytes = 0;
    double bvhMs = medianMs(reps, [&] {
        auto out = characterBvhText(*ch, *anim);
        bvhBytes = out ? out->size() : 0;
    });
    size_t fbxBytes = 0;
    double fbxMs = medianMs(reps, [&] {
        auto out = characterFbxBytes(*ch, *anim);
        fbxBytes = out ? out->size() : 0;
    });
    // The FBX read back (assimp), when this build has it.
    double fbxReadMs = -1.0;
    if (characterFbxSupported() && fbxBytes > 0) {
        const auto tmp = std::filesystem::temp_directory_path() / "marionette_bench_character.fbx";
        if (auto out = characterFbxBytes(*ch, *anim)) {
            std::ofstream(tmp, std::ios::binary).write(reinterpret_cast<const char*>(out->data()), static_cast<std::streamsize>(out->size()));
            fbxReadMs = medianMs(reps, [&] { (void)readCharacterFbx(tmp); });
        }
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
    }
    std::printf("  read character glb              %8.2f ms  (%.0f KiB, kind %s, %zu animated joints)\n", readMs, glb.size() / 1024.0,
                ch->kind.c_str(), anim->nodes.size());
    std::printf("  retarget 60 s, foot IK          %8.2f ms  (without IK %.2f ms)\n", retargetMs, noIkMs);
    std::printf("  glb export (mesh + skin + anim) %8.2f ms  (%.0f KiB)\n", glbMs, bytes / 1024.0);
    std::printf("  bvh export (its skeleton)       %8.2f ms  (%.0f KiB)\n", bvhMs, bvhBytes / 1024.0);
    std::printf("  fbx export (mesh + skin + anim) %8.2f ms  (%.0f KiB)\n", fbxMs, fbxBytes / 1024.0);
    if (fbxReadMs >= 0.0) std::printf("  read that fbx back (assimp)     %8.2f ms\n", fbxReadMs);
    std::printf("  retarget + glb export           %8.2f ms\n", retargetMs + glbMs);
    return 0;
}

}  // namespace mar::app
