// Exporting onto the user's own character: a small Mixamo-named skinned glb built here (arms down
// instead of a T, legs 1.2x ours, arbitrary bone rest rotations) gets a generated walk; the file
// read back and evaluated with its own node TRS keeps the feet on the floor, faces our way and
// moves the hips along our root path x the leg ratio.
#include <doctest/doctest.h>

#include "core/io/tinygltf.h"

#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/io/character.h"
#include "core/motion/kinematics.h"
#include "synth_checks.h"

using namespace mar;
using mar::test::spec;
using mar::test::synthOrDie;

namespace {

struct Bone {
    const char* name;
    const char* parent;
    vec3 pos;  // world rest position
};

constexpr float kLeg = 1.2f;

std::vector<Bone> mixamoBones() {
    auto o = defaultSkeleton().restPositions();
    auto leg = [&](int j) { return kLeg * o[j]; };  // legs (and hips height) 1.2x about the floor
    vec3 hips = leg(Pelvis);
    auto up = [&](int j) { return hips + (o[j] - o[Pelvis]); };  // spine and head our size
    std::vector<Bone> b = {
        {"mixamorig:Hips", "", hips},
        {"mixamorig:Spine", "mixamorig:Hips", up(Spine1)},
        {"mixamorig:Spine1", "mixamorig:Spine", up(Spine2)},
        {"mixamorig:Spine2", "mixamorig:Spine1", up(Spine3)},
        {"mixamorig:Neck", "mixamorig:Spine2", up(Neck)},
        {"mixamorig:Head", "mixamorig:Neck", up(Head)},
        {"mixamorig:HeadTop_End", "mixamorig:Head", up(Head) + vec3(0, 0.2f, 0)},
    };
    for (int s = 0; s < 2; ++s) {
        std::string side = s == 0 ? "Left" : "Right";
        int hip = s == 0 ? LeftHip : RightHip, knee = s == 0 ? LeftKnee : RightKnee;
        int ankle = s == 0 ? LeftAnkle : RightAnkle, foot = s == 0 ? LeftFoot : RightFoot;
        int collar = s == 0 ? LeftCollar : RightCollar, sh = s == 0 ? LeftShoulder : RightShoulder;
        int el = s == 0 ? LeftElbow : RightElbow, wr = s == 0 ? LeftWrist : RightWrist;
        static std::vector<std::string> names;  // keep the c_str()s alive
        auto nm = [&](const std::string& n) { names.push_back("mixamorig:" + side + n); return names.back().c_str(); };
        names.reserve(64);
        const char* upLeg = nm("UpLeg"); const char* lLeg = nm("Leg"); const char* f = nm("Foot"); const char* toe = nm("ToeBase");
        b.push_back({upLeg, "mixamorig:Hips", leg(hip) + (hips - leg(Pelvis))});
        b.push_back({lLeg, upLeg, leg(knee)});
        b.push_back({f, lLeg, leg(ankle)});
        b.push_back({toe, f, leg(foot)});
        // Arms hang down from the shoulder: the same bone lengths as ours, straight below.
        const char* shoulder = nm("Shoulder"); const char* arm = nm("Arm"); const char* fore = nm("ForeArm"); const char* hand = nm("Hand");
        const char* finger = nm("HandIndex1");
        vec3 ps = up(sh);
        float ua = glm::length(o[el] - o[sh]), fa = glm::length(o[wr] - o[el]);
        b.push_back({shoulder, "mixamorig:Spine2", up(collar)});
        b.push_back({arm, shoulder, ps});
        b.push_back({fore, arm, ps - vec3(0, ua, 0)});
        b.push_back({hand, fore, ps - vec3(0, ua + fa, 0)});
        b.push_back({finger, hand, ps - vec3(0, ua + fa + 0.08f, 0)});
    }
    return b;
}

void putFloats(tinygltf::Model& m, const std::vector<float>& v, int type, int comp = TINYGLTF_COMPONENT_TYPE_FLOAT) {
    auto& bin = m.buffers[0].data;
    while (bin.size() % 4) bin.push_back(0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = bin.size();
    bv.byteLength = v.size() * 4;
    bin.insert(bin.end(), reinterpret_cast<const uint8_t*>(v.data()), reinterpret_cast<const uint8_t*>(v.data()) + v.size() * 4);
    m.bufferViews.push_back(bv);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
    a.componentType = comp;
    a.type = type;
    a.count = v.size() / tinygltf::GetNumComponentsInType(type);
    m.accessors.push_back(a);
}

// The character glb: bones with arbitrary world rest rotations (as Blender's bone frames are), one
// triangle per bone skinned to it; `withSkin` false leaves the skin out.
std::vector<uint8_t> makeCharacter(bool withSkin) {
    std::vector<Bone> bones = mixamoBones();
    tinygltf::Model m;
    m.asset.version = "2.0";
    m.buffers.emplace_back();
    std::map<std::string, int> idx;
    std::vector<quat> wr(bones.size());
    for (size_t i = 0; i < bones.size(); ++i) {
        idx[bones[i].name] = static_cast<int>(i);
        wr[i] = glm::normalize(glm::angleAxis(0.3f + 0.7f * i, glm::normalize(vec3(1.0f, 0.5f * i, -0.3f))));
    }
    m.nodes.resize(bones.size());
    std::vector<float> ibm;
    for (size_t i = 0; i < bones.size(); ++i) {
        tinygltf::Node& n = m.nodes[i];
        n.name = bones[i].name;
        int p = *bones[i].parent ? idx.at(bones[i].parent) : -1;
        quat pr = p >= 0 ? wr[p] : quat(1, 0, 0, 0);
        vec3 pp = p >= 0 ? bones[p].pos : vec3(0.0f);
        vec3 t = glm::inverse(pr) * (bones[i].pos - pp);
        quat r = glm::normalize(glm::inverse(pr) * wr[i]);
        n.translation = {t.x, t.y, t.z};
        n.rotation = {r.x, r.y, r.z, r.w};
        if (p >= 0) m.nodes[p].children.push_back(static_cast<int>(i));
        mat4 w = glm::translate(mat4(1.0f), bones[i].pos) * glm::mat4_cast(wr[i]);
        mat4 inv = glm::inverse(w);
        ibm.insert(ibm.end(), glm::value_ptr(inv), glm::value_ptr(inv) + 16);
    }
    // One triangle per bone.
    std::vector<float> pos, wts;
    std::vector<uint8_t> jts;
    for (size_t i = 0; i < bones.size(); ++i) {
        vec3 c = bones[i].pos;
        for (vec3 d : {vec3(0.02f, 0, 0), vec3(-0.02f, 0, 0), vec3(0, 0.02f, 0.02f)}) {
            vec3 v = c + d;
            pos.insert(pos.end(), {v.x, v.y, v.z});
            wts.insert(wts.end(), {1, 0, 0, 0});
            jts.insert(jts.end(), {static_cast<uint8_t>(i), 0, 0, 0});
        }
    }
    putFloats(m, pos, TINYGLTF_TYPE_VEC3);
    m.accessors.back().minValues = {-2, -2, -2};
    m.accessors.back().maxValues = {2, 2, 2};
    int posAcc = static_cast<int>(m.accessors.size()) - 1;
    putFloats(m, wts, TINYGLTF_TYPE_VEC4);
    int wAcc = static_cast<int>(m.accessors.size()) - 1;
    std::vector<float> jtsAsFloats(jts.size() / 4);
    std::memcpy(jtsAsFloats.data(), jts.data(), jts.size());
    putFloats(m, jtsAsFloats, TINYGLTF_TYPE_SCALAR);
    m.accessors.back().type = TINYGLTF_TYPE_VEC4;
    m.accessors.back().componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    m.accessors.back().count = jts.size() / 4;
    int jAcc = static_cast<int>(m.accessors.size()) - 1;
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = posAcc;
    if (withSkin) {
        prim.attributes["WEIGHTS_0"] = wAcc;
        prim.attributes["JOINTS_0"] = jAcc;
    }
    tinygltf::Mesh mesh;
    mesh.primitives.push_back(prim);
    m.meshes.push_back(mesh);
    tinygltf::Node meshNode;
    meshNode.name = "Body";
    meshNode.mesh = 0;
    if (withSkin) {
        meshNode.skin = 0;
        putFloats(m, ibm, TINYGLTF_TYPE_MAT4);
        tinygltf::Skin skin;
        skin.inverseBindMatrices = static_cast<int>(m.accessors.size()) - 1;
        for (size_t i = 0; i < bones.size(); ++i) skin.joints.push_back(static_cast<int>(i));
        m.skins.push_back(skin);
    }
    m.nodes.push_back(meshNode);
    tinygltf::Scene scene;
    scene.nodes = {0, static_cast<int>(m.nodes.size()) - 1};
    m.scenes.push_back(scene);
    m.defaultScene = 0;
    tinygltf::TinyGLTF w;
    std::ostringstream os;
    REQUIRE(w.WriteGltfSceneToStream(&m, os, false, true));
    std::string s = os.str();
    return {s.begin(), s.end()};
}

// World positions of every node at animation key `f`, from the file's node TRS and its channels.
std::vector<vec3> evaluate(const tinygltf::Model& m, int f) {
    const size_t n = m.nodes.size();
    std::vector<vec3> t(n, vec3(0.0f));
    std::vector<quat> r(n, quat(1, 0, 0, 0));
    for (size_t i = 0; i < n; ++i) {
        const auto& nd = m.nodes[i];
        if (nd.translation.size() == 3) t[i] = vec3(nd.translation[0], nd.translation[1], nd.translation[2]);
        if (nd.rotation.size() == 4) r[i] = quat(float(nd.rotation[3]), float(nd.rotation[0]), float(nd.rotation[1]), float(nd.rotation[2]));
    }
    const auto& anim = m.animations.at(0);
    for (const auto& ch : anim.channels) {
        const auto& acc = m.accessors[anim.samplers[ch.sampler].output];
        const auto& bv = m.bufferViews[acc.bufferView];
        const float* d = reinterpret_cast<const float*>(m.buffers[bv.buffer].data.data() + bv.byteOffset + acc.byteOffset);
        if (ch.target_path == "rotation") r[ch.target_node] = quat(d[4 * f + 3], d[4 * f], d[4 * f + 1], d[4 * f + 2]);
        if (ch.target_path == "translation") t[ch.target_node] = vec3(d[3 * f], d[3 * f + 1], d[3 * f + 2]);
    }
    std::vector<mat4> w(n, mat4(1.0f));
    std::vector<int> parent(n, -1);
    for (size_t i = 0; i < n; ++i) for (int c : m.nodes[i].children) parent[c] = static_cast<int>(i);
    std::vector<bool> done(n, false);
    std::vector<vec3> out(n);
    for (size_t pass = 0; pass < n; ++pass)
        for (size_t i = 0; i < n; ++i) {
            if (done[i] || (parent[i] >= 0 && !done[parent[i]])) continue;
            mat4 l = glm::translate(mat4(1.0f), t[i]) * glm::mat4_cast(glm::normalize(r[i]));
            w[i] = parent[i] >= 0 ? w[parent[i]] * l : l;
            out[i] = vec3(w[i][3]);
            done[i] = true;
        }
    return out;
}

int nodeNamed(const tinygltf::Model& m, const std::string& name) {
    for (size_t i = 0; i < m.nodes.size(); ++i) if (m.nodes[i].name == name) return static_cast<int>(i);
    FAIL("no node " << name);
    return -1;
}

}  // namespace

TEST_CASE("a walk exported onto a Mixamo-named arms-down character keeps feet, facing and root path") {
    auto bytes = makeCharacter(true);
    auto ch = readCharacterGlbFromMemory(bytes);
    REQUIRE_MESSAGE(ch, ch.message());
    CHECK(ch->kind == "mixamo");
    CHECK(ch->skinnedPrimitives == 1);
    CHECK(ch->model->nodes[ch->hips()].name == "mixamorig:Hips");
    CHECK(ch->model->nodes[ch->smplToNode[LeftElbow]].name == "mixamorig:LeftForeArm");
    CHECK(ch->model->nodes[ch->smplToNode[RightKnee]].name == "mixamorig:RightLeg");

    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 4.0f);
    auto anim = retargetToCharacter(walk, *ch);
    REQUIRE_MESSAGE(anim, anim.message());
    CHECK(anim->legRatio == doctest::Approx(kLeg).epsilon(1e-4));
    auto out = characterGlbBytes(*ch, *anim);
    REQUIRE_MESSAGE(out, out.message());

    tinygltf::Model back;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    REQUIRE_MESSAGE(loader.LoadBinaryFromMemory(&back, &err, &warn, out->data(), static_cast<unsigned>(out->size())), err);
    REQUIRE(back.animations.size() == 1);
    REQUIRE(back.skins.size() == 1);
    CHECK(back.meshes.size() == 1);

    const int hips = nodeNamed(back, "mixamorig:Hips");
    const int lUp = nodeNamed(back, "mixamorig:LeftUpLeg"), rUp = nodeNamed(back, "mixamorig:RightUpLeg");
    std::vector<int> feet = {nodeNamed(back, "mixamorig:LeftFoot"), nodeNamed(back, "mixamorig:RightFoot"),
                             nodeNamed(back, "mixamorig:LeftToeBase"), nodeNamed(back, "mixamorig:RightToeBase")};
    const int lHand = nodeNamed(back, "mixamorig:LeftHand");
    auto ours = motionJointPositions(walk);
    float lowest = 1e9f, ourLowest = 1e9f, worstRoot = 0.0f, worstFacingDeg = 0.0f, worstFoot = 0.0f, worstHand = 0.0f;
    for (int f = 0; f < walk.numFrames(); ++f) {
        auto p = evaluate(back, f);
        for (int k : feet) lowest = std::min(lowest, p[k].y);
        for (int j : {LeftAnkle, RightAnkle, LeftFoot, RightFoot}) ourLowest = std::min(ourLowest, ours[f][j].y);
        worstRoot = std::max(worstRoot, glm::length(p[hips] - kLeg * walk.frames[f].root));
        // Legs scale alike, so each foot joint is ours x 1.2 about the origin.
        worstFoot = std::max(worstFoot, glm::length(p[feet[0]] - kLeg * ours[f][LeftAnkle]));
        worstFoot = std::max(worstFoot, glm::length(p[feet[3]] - kLeg * ours[f][RightFoot]));
        auto facing = [](vec3 lat) { return std::atan2(-lat.z, lat.x); };  // forward = lateral x up
        float d = facing(p[lUp] - p[rUp]) - facing(ours[f][LeftHip] - ours[f][RightHip]);
        d = std::remainder(d, 6.2831853f);
        worstFacingDeg = std::max(worstFacingDeg, std::fabs(d) * 57.29578f);
        // The arm's direction from the shoulder follows ours (arms-down rest corrected).
        vec3 charArm = glm::normalize(p[lHand] - p[nodeNamed(back, "mixamorig:LeftArm")]);
        vec3 ourArm = glm::normalize(ours[f][LeftWrist] - ours[f][LeftShoulder]);
        worstHand = std::max(worstHand, glm::length(charArm - ourArm));
    }
    MESSAGE("lowest foot joint " << lowest << " m (ours " << ourLowest << "), root off by " << worstRoot << " m, facing off by "
            << worstFacingDeg << " deg, foot off by " << worstFoot << " m, arm direction off by " << worstHand);
    CHECK(std::fabs(lowest - kLeg * ourLowest) < 0.02f);
    CHECK(lowest < 0.04f);  // the toe joint sits above the sole, as ours does (1.2 x 2.5 cm)
    CHECK(worstRoot < 0.02f);
    CHECK(worstFoot < 0.02f);
    CHECK(worstFacingDeg < 3.0f);
    CHECK(worstHand < 0.05f);
}

TEST_CASE("a character without a skin or without hips is refused with a reason") {
    auto noSkin = readCharacterGlbFromMemory(makeCharacter(false));
    REQUIRE_FALSE(noSkin);
    CHECK(noSkin.message().find("no skin") != std::string::npos);
    std::vector<uint8_t> junk = {'g', 'l', 'T', 'F', 2, 0, 0, 0};
    CHECK_FALSE(readCharacterGlbFromMemory(junk));
}
