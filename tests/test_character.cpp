// Exporting onto the user's own character: a small Mixamo-named skinned glb built here (arms down
// instead of a T, legs 1.2x ours, arbitrary bone rest rotations) gets a generated walk; the file
// read back and evaluated with its own node TRS keeps the feet on the floor, faces our way and
// moves the hips along our root path x the leg ratio.
#include <doctest/doctest.h>

#include "core/io/tinygltf.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/io/character.h"
#include "core/io/bvh.h"
#include "core/io/bvh_retarget.h"
#include "core/io/gltf_import.h"
#include "core/motion/kinematics.h"
#include "support.h"
#include "synth_checks.h"

using namespace mar;
using mar::test::spec;
using mar::test::synthOrDie;

namespace {

struct Bone {
    std::string name;
    std::string parent;  // "" at the root
    vec3 pos;            // world rest position
};

constexpr float kLeg = 1.2f;

// Leg proportions of a test rig relative to ours: hip width, thigh, shin, ankle-to-toe (and ankle height).
struct LegScale {
    float hipWidth = kLeg, thigh = kLeg, shin = kLeg, foot = kLeg;
};

std::vector<Bone> mixamoBones(LegScale ls = {}) {
    auto o = defaultSkeleton().restPositions();
    // The hips stand so the ankles are at `foot` x our ankle height: the legs reach the floor.
    vec3 hips = kLeg * o[Pelvis];
    hips.y = ls.foot * o[LeftAnkle].y - (ls.hipWidth * (o[LeftHip].y - o[Pelvis].y) + ls.thigh * (o[LeftKnee].y - o[LeftHip].y) +
                                        ls.shin * (o[LeftAnkle].y - o[LeftKnee].y));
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
        auto nm = [&](const std::string& n) { return "mixamorig:" + side + n; };
        const std::string upLeg = nm("UpLeg"), lLeg = nm("Leg"), f = nm("Foot"), toe = nm("ToeBase");
        vec3 ph = hips + ls.hipWidth * (o[hip] - o[Pelvis]);
        vec3 pk = ph + ls.thigh * (o[knee] - o[hip]);
        vec3 pa = pk + ls.shin * (o[ankle] - o[knee]);
        b.push_back({upLeg, "mixamorig:Hips", ph});
        b.push_back({lLeg, upLeg, pk});
        b.push_back({f, lLeg, pa});
        b.push_back({toe, f, pa + ls.foot * (o[foot] - o[ankle])});
        // Arms hang down from the shoulder: the same bone lengths as ours, straight below.
        const std::string shoulder = nm("Shoulder"), arm = nm("Arm"), fore = nm("ForeArm"), hand = nm("Hand"), finger = nm("HandIndex1");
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
std::vector<uint8_t> makeCharacterFrom(const std::vector<Bone>& bones, bool withSkin) {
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
        int p = bones[i].parent.empty() ? -1 : idx.at(bones[i].parent);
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
    prim.mode = TINYGLTF_MODE_TRIANGLES;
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

std::vector<uint8_t> makeCharacter(bool withSkin, LegScale ls = {}) { return makeCharacterFrom(mixamoBones(ls), withSkin); }

// World matrices of every node at animation key `f`, from the file's node TRS and its channels.
std::vector<mat4> evaluateMatrices(const tinygltf::Model& m, int f) {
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
    for (size_t pass = 0; pass < n; ++pass)
        for (size_t i = 0; i < n; ++i) {
            if (done[i] || (parent[i] >= 0 && !done[parent[i]])) continue;
            mat4 l = glm::translate(mat4(1.0f), t[i]) * glm::mat4_cast(glm::normalize(r[i]));
            w[i] = parent[i] >= 0 ? w[parent[i]] * l : l;
            done[i] = true;
        }
    return w;
}

std::vector<vec3> evaluate(const tinygltf::Model& m, int f) {
    std::vector<vec3> out;
    for (const mat4& w : evaluateMatrices(m, f)) out.push_back(vec3(w[3]));
    return out;
}

tinygltf::Model load(const std::vector<uint8_t>& bytes) {
    tinygltf::Model back;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    REQUIRE_MESSAGE(loader.LoadBinaryFromMemory(&back, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size())), err);
    return back;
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

TEST_CASE("foot IK keeps a long-thighed, short-shinned character's feet planted on the floor") {
    // Thighs 1.35x, shins 1.05x, feet 0.9x ours, hips 1.1x wider, arms down, every bone rotated at rest.
    const LegScale ls{1.1f, 1.35f, 1.05f, 0.9f};
    auto bytes = makeCharacter(true, ls);
    auto ch = readCharacterGlbFromMemory(bytes);
    REQUIRE_MESSAGE(ch, ch.message());
    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 4.0f);
    auto anim = retargetToCharacter(walk, *ch);
    REQUIRE_MESSAGE(anim, anim.message());
    CHECK(anim->ikLegs == 2);
    auto noIk = retargetToCharacter(walk, *ch, false);
    REQUIRE(noIk);
    auto out = characterGlbBytes(*ch, *anim);
    auto outNoIk = characterGlbBytes(*ch, *noIk);
    REQUIRE(out);
    REQUIRE(outNoIk);
    tinygltf::Model back = load(*out), backNoIk = load(*outNoIk);

    const auto o = defaultSkeleton().restPositions();
    const float r = anim->legRatio;
    const vec3 hipsRest = mixamoBones(ls)[0].pos;
    CHECK(r == doctest::Approx(hipsRest.y / o[Pelvis].y).epsilon(1e-4));
    const int hips = nodeNamed(back, "mixamorig:Hips");
    const int lUp = nodeNamed(back, "mixamorig:LeftUpLeg"), rUp = nodeNamed(back, "mixamorig:RightUpLeg");
    const int ankles[2] = {nodeNamed(back, "mixamorig:LeftFoot"), nodeNamed(back, "mixamorig:RightFoot")};
    const int toes[2] = {nodeNamed(back, "mixamorig:LeftToeBase"), nodeNamed(back, "mixamorig:RightToeBase")};
    const int ourAnkle[2] = {LeftAnkle, RightAnkle};
    const float restAnkleY = ls.foot * o[LeftAnkle].y;
    auto ours = motionJointPositions(walk);
    float worstAnkle = 0.0f, worstAnkleNoIk = 0.0f, worstRoot = 0.0f, worstFacingDeg = 0.0f, lowest = 1e9f;
    float plantedHeight = 0.0f, ourLowestAnkle = 1e9f;
    for (int f = 0; f < walk.numFrames(); ++f)
        for (int s = 0; s < 2; ++s) ourLowestAnkle = std::min(ourLowestAnkle, ours[f][ourAnkle[s]].y);
    for (int f = 0; f < walk.numFrames(); ++f) {
        auto p = evaluate(back, f), q = evaluate(backNoIk, f);
        worstRoot = std::max(worstRoot, glm::length(p[hips] - (hipsRest + r * (walk.frames[f].root - o[Pelvis]))));
        for (int s = 0; s < 2; ++s) {
            // Ours scaled by the leg ratio about the root; heights above the rest ankle height.
            vec3 want = hipsRest + r * (ours[f][ourAnkle[s]] - o[Pelvis]);
            want.y = restAnkleY + r * (ours[f][ourAnkle[s]].y - o[ourAnkle[s]].y);
            worstAnkle = std::max(worstAnkle, glm::length(p[ankles[s]] - want));
            worstAnkleNoIk = std::max(worstAnkleNoIk, glm::length(q[ankles[s]] - want));
            lowest = std::min({lowest, p[ankles[s]].y, p[toes[s]].y});
            // Where our ankle is at its lowest (planted), the character's is at its own rest height.
            if (ours[f][ourAnkle[s]].y < ourLowestAnkle + 0.005f) plantedHeight = std::max(plantedHeight, std::fabs(p[ankles[s]].y - restAnkleY));
        }
        auto facing = [](vec3 lat) { return std::atan2(-lat.z, lat.x); };
        float d = std::remainder(facing(p[lUp] - p[rUp]) - facing(ours[f][LeftHip] - ours[f][RightHip]), 6.2831853f);
        worstFacingDeg = std::max(worstFacingDeg, std::fabs(d) * 57.29578f);
    }
    MESSAGE("leg ratio " << r << ": ankles off by " << worstAnkle << " m with IK, " << worstAnkleNoIk << " m without; root off by "
            << worstRoot << " m, facing off by " << worstFacingDeg << " deg, lowest foot joint " << lowest
            << " m, planted ankle height off by " << plantedHeight << " m");
    CHECK(worstAnkle < 0.02f);
    CHECK(worstAnkleNoIk > 0.04f);  // the proportions really differ: without IK the feet slide or float
    CHECK(worstRoot < 0.02f);
    CHECK(worstFacingDeg < 3.0f);
    CHECK(lowest > -0.001f);
    CHECK(plantedHeight < 0.01f);

    // Through Blender: its evaluated mesh (one triangle per bone, rigid) matches the file's own skinning.
    if (std::system("command -v blender > /dev/null 2>&1") != 0) {
        MESSAGE("blender not installed: Blender check of the character export skipped");
        return;
    }
    const auto glb = test::outputDir() / "character_ik.glb";
    const auto expected = test::outputDir() / "character_ik_expected.txt";
    {
        std::ofstream g(glb, std::ios::binary);
        g.write(reinterpret_cast<const char*>(out->data()), static_cast<std::streamsize>(out->size()));
        std::ofstream e(expected);
        tinygltf::Model restModel = load(bytes);
        std::vector<mat4> restW(back.nodes.size());
        {
            // Rest world matrices from the character file itself (no animation).
            restModel.animations.clear();
            tinygltf::Animation none;
            restModel.animations.push_back(none);
            restW = evaluateMatrices(restModel, 0);
        }
        const auto& skin = back.skins.at(0);
        for (int f : {0, walk.numFrames() / 2, walk.numFrames() - 1}) {
            auto w = evaluateMatrices(back, f);
            e << "frame " << f << '\n';
            for (size_t i = 0; i < skin.joints.size(); ++i) {
                const int n = skin.joints[i];
                vec3 c = vec3(restW[n][3]);
                for (vec3 d : {vec3(0.02f, 0, 0), vec3(-0.02f, 0, 0), vec3(0, 0.02f, 0.02f)}) {
                    vec3 v = vec3(w[n] * glm::inverse(restW[n]) * vec4(c + d, 1.0f));
                    e << v.x << ' ' << v.y << ' ' << v.z << '\n';
                }
            }
        }
    }
    const auto log = test::outputDir() / "character_ik_blender.txt";
    const std::string cmd = "blender -b --factory-startup --python-exit-code 1 --python '" +
                            (test::sourceDir() / "tests/tools/check_skin.py").string() + "' -- '" + glb.string() + "' '" +
                            expected.string() + "' " + std::to_string(int(walk.fps)) + " > '" + log.string() + "' 2>&1";
    CHECK_MESSAGE(std::system(cmd.c_str()) == 0, "Blender check of the character export failed, see " << log.string());
}

namespace {

// The Mixamo test rig renamed into another naming family, with the family's extra joints: `rename`
// maps a Mixamo name without its prefix ("LeftUpLeg") to the family's; `extra` adds joints.
struct Family {
    std::string kind;
    std::function<std::string(const std::string&)> rename;
    std::function<void(std::vector<Bone>&)> extra;
    std::vector<std::string> heldAtRest;  // extra joints that must not move relative to their parent
};

std::string sidePart(const std::string& n, bool& left, bool& sided) {
    sided = n.rfind("Left", 0) == 0 || n.rfind("Right", 0) == 0;
    left = n.rfind("Left", 0) == 0;
    return sided ? n.substr(left ? 4 : 5) : n;
}

std::vector<Bone> familyBones(const Family& fam) {
    std::vector<Bone> b = mixamoBones();
    auto strip = [](const std::string& n) { return n.empty() ? n : n.substr(std::string("mixamorig:").size()); };
    for (Bone& x : b) {
        x.name = fam.rename(strip(x.name));
        x.parent = x.parent.empty() ? "" : fam.rename(strip(x.parent));
    }
    if (fam.extra) fam.extra(b);
    return b;
}

const Bone& boneNamed(const std::vector<Bone>& b, const std::string& n) {
    for (const Bone& x : b) if (x.name == n) return x;
    FAIL("no bone " << n);
    return b[0];
}

// A joint between `parent` and its children `kids`, at the parent's position (CMU LHipJoint, CC_Base_Pelvis).
void insertBetween(std::vector<Bone>& b, const std::string& parent, const std::vector<std::string>& kids, const std::string& name) {
    b.push_back({name, parent, boneNamed(b, parent).pos});
    for (Bone& x : b) for (const auto& k : kids) if (x.name == k) x.parent = name;
}

// A leaf joint halfway along the bone from `from` to `to`, parented to `from` (twist bones).
void twist(std::vector<Bone>& b, const std::string& from, const std::string& to, const std::string& name) {
    b.push_back({name, from, 0.5f * (boneNamed(b, from).pos + boneNamed(b, to).pos)});
}

// A root joint at the origin above the hips (Unreal "root", CC_Base_BoneRoot).
void rootAbove(std::vector<Bone>& b, const std::string& name) {
    b.insert(b.begin(), Bone{name, "", vec3(0.0f)});
    b[1].parent = name;
}

std::vector<Family> families() {
    std::vector<Family> f;
    f.push_back({"unreal", [](const std::string& n) {
        static const std::map<std::string, std::string> t = {{"Hips", "pelvis"}, {"Spine", "spine_01"}, {"Spine1", "spine_02"},
            {"Spine2", "spine_03"}, {"Neck", "neck_01"}, {"Head", "head"}, {"HeadTop_End", "head_end"}, {"UpLeg", "thigh"}, {"Leg", "calf"},
            {"Foot", "foot"}, {"ToeBase", "ball"}, {"Shoulder", "clavicle"}, {"Arm", "upperarm"}, {"ForeArm", "lowerarm"}, {"Hand", "hand"},
            {"HandIndex1", "index_01"}};
        bool left, sided;
        std::string p = sidePart(n, left, sided);
        return t.at(p) + (sided ? (left ? "_l" : "_r") : "");
    }, [](std::vector<Bone>& b) {
        rootAbove(b, "root");
        for (const char* s : {"l", "r"}) {
            twist(b, std::string("upperarm_") + s, std::string("lowerarm_") + s, std::string("upperarm_twist_01_") + s);
            twist(b, std::string("thigh_") + s, std::string("calf_") + s, std::string("thigh_twist_01_") + s);
        }
    }, {"upperarm_twist_01_l", "thigh_twist_01_r", "index_01_l"}});
    f.push_back({"cc", [](const std::string& n) {
        static const std::map<std::string, std::string> t = {{"Hips", "Hip"}, {"Spine", "Waist"}, {"Spine1", "Spine01"},
            {"Spine2", "Spine02"}, {"Neck", "NeckTwist01"}, {"Head", "Head"}, {"HeadTop_End", "Head_End"}, {"UpLeg", "Thigh"}, {"Leg", "Calf"},
            {"Foot", "Foot"}, {"ToeBase", "ToeBase"}, {"Shoulder", "Clavicle"}, {"Arm", "Upperarm"}, {"ForeArm", "Forearm"}, {"Hand", "Hand"},
            {"HandIndex1", "Index1"}};
        bool left, sided;
        std::string p = sidePart(n, left, sided);
        return "CC_Base_" + std::string(sided ? (left ? "L_" : "R_") : "") + t.at(p);
    }, [](std::vector<Bone>& b) {
        rootAbove(b, "CC_Base_BoneRoot");
        insertBetween(b, "CC_Base_Hip", {"CC_Base_L_Thigh", "CC_Base_R_Thigh"}, "CC_Base_Pelvis");
        twist(b, "CC_Base_L_Upperarm", "CC_Base_L_Forearm", "CC_Base_L_UpperarmTwist01");
    }, {"CC_Base_L_UpperarmTwist01", "CC_Base_R_Index1"}});
    f.push_back({"rigify", [](const std::string& n) {
        static const std::map<std::string, std::string> t = {{"Hips", "spine"}, {"Spine", "spine.001"}, {"Spine1", "spine.002"},
            {"Spine2", "spine.003"}, {"Neck", "spine.004"}, {"Head", "spine.006"}, {"HeadTop_End", "spine.007"}, {"UpLeg", "thigh"},
            {"Leg", "shin"}, {"Foot", "foot"}, {"ToeBase", "toe"}, {"Shoulder", "shoulder"}, {"Arm", "upper_arm"}, {"ForeArm", "forearm"},
            {"Hand", "hand"}, {"HandIndex1", "f_index.01"}};
        bool left, sided;
        std::string p = sidePart(n, left, sided);
        return "DEF-" + t.at(p) + (sided ? (left ? ".L" : ".R") : "");
    }, nullptr, {"DEF-f_index.01.L"}});
    f.push_back({"cmu", [](const std::string& n) {
        static const std::map<std::string, std::string> t = {{"Spine", "LowerBack"}, {"Spine1", "Spine"}, {"Spine2", "Spine1"},
            {"HeadTop_End", "Head_End"}, {"HandIndex1", "HandIndex1"}};
        return t.count(n) ? t.at(n) : n;
    }, [](std::vector<Bone>& b) {
        insertBetween(b, "Hips", {"LeftUpLeg"}, "LHipJoint");
        insertBetween(b, "Hips", {"RightUpLeg"}, "RHipJoint");
    }, {"LeftHandIndex1"}});
    f.push_back({"generic", [](const std::string& n) {
        static const std::map<std::string, std::string> t = {{"Hips", "hip"}, {"Spine", "abdomen"}, {"Spine1", "abdomen2"},
            {"Spine2", "chest"}, {"Neck", "neck"}, {"Head", "head"}, {"HeadTop_End", "head_end"}, {"UpLeg", "Thigh"}, {"Leg", "Shin"},
            {"Foot", "Foot"}, {"ToeBase", "Toe"}, {"Shoulder", "Collar"}, {"Arm", "Shldr"}, {"ForeArm", "ForeArm"}, {"Hand", "Hand"},
            {"HandIndex1", "Index1"}};
        bool left, sided;
        std::string p = sidePart(n, left, sided);
        return (sided ? std::string(left ? "l" : "r") : std::string()) + t.at(p);
    }, nullptr, {"lIndex1"}});
    return f;
}

}  // namespace

TEST_CASE("characters named like Unreal, Character Creator, Rigify, CMU and generic rigs retarget like Mixamo's") {
    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 2.0f);
    auto ours = motionJointPositions(walk);
    for (const Family& fam : families()) {
        CAPTURE(fam.kind);
        const std::vector<Bone> bones = familyBones(fam);
        auto ch = readCharacterGlbFromMemory(makeCharacterFrom(bones, true));
        REQUIRE_MESSAGE(ch, ch.message());
        CHECK(ch->kind == fam.kind);
        // The mapped joints are the family's hips, knee, elbow, ankle and head (same rig underneath).
        auto nameOf = [&](int j) { return ch->smplToNode[j] >= 0 ? ch->model->nodes[ch->smplToNode[j]].name : std::string("-"); };
        auto expectName = [&](const char* mixamo) { return fam.rename(mixamo); };
        CHECK(nameOf(Pelvis) == expectName("Hips"));
        CHECK(nameOf(LeftKnee) == expectName("LeftLeg"));
        CHECK(nameOf(RightElbow) == expectName("RightForeArm"));
        CHECK(nameOf(LeftWrist) == expectName("LeftHand"));
        CHECK(nameOf(RightAnkle) == expectName("RightFoot"));
        CHECK(nameOf(Head) == expectName("Head"));

        auto anim = retargetToCharacter(walk, *ch);
        REQUIRE_MESSAGE(anim, anim.message());
        auto out = characterGlbBytes(*ch, *anim);
        REQUIRE(out);
        tinygltf::Model back = load(*out);
        const int hips = nodeNamed(back, expectName("Hips")), lAnkle = nodeNamed(back, expectName("LeftFoot"));
        std::vector<int> held;
        for (const auto& n : fam.heldAtRest) held.push_back(nodeNamed(back, n));
        float worstRoot = 0.0f, worstAnkle = 0.0f, worstHeld = 0.0f;
        for (int f = 0; f < walk.numFrames(); ++f) {
            auto w = evaluateMatrices(back, f);
            worstRoot = std::max(worstRoot, glm::length(vec3(w[hips][3]) - kLeg * walk.frames[f].root));
            worstAnkle = std::max(worstAnkle, glm::length(vec3(w[lAnkle][3]) - kLeg * ours[f][LeftAnkle]));
            for (int h : held) {
                // Held at rest: its local transform (parent^-1 * world) is the file's rest local.
                const int p = [&] { for (size_t i = 0; i < back.nodes.size(); ++i) for (int c : back.nodes[i].children) if (c == h) return int(i); return -1; }();
                mat4 local = glm::inverse(w[p]) * w[h];
                mat4 restLocal = glm::translate(mat4(1.0f), vec3(back.nodes[h].translation[0], back.nodes[h].translation[1], back.nodes[h].translation[2])) *
                                 glm::mat4_cast(quat(float(back.nodes[h].rotation[3]), float(back.nodes[h].rotation[0]), float(back.nodes[h].rotation[1]), float(back.nodes[h].rotation[2])));
                for (int k = 0; k < 4; ++k) worstHeld = std::max(worstHeld, glm::length(local[k] - restLocal[k]));
            }
        }
        MESSAGE(fam.kind << ": root off by " << worstRoot << " m, left ankle off by " << worstAnkle << " m, extra joints off rest by " << worstHeld);
        CHECK(worstRoot < 0.02f);
        CHECK(worstAnkle < 0.02f);
        CHECK(worstHeld < 1e-4f);
    }
}

TEST_CASE("our glb import reads a Mixamo-named character's animation through the retargeter") {
    auto ch = readCharacterGlbFromMemory(makeCharacter(true, LegScale{1.1f, 1.3f, 1.1f, 1.0f}));
    REQUIRE_MESSAGE(ch, ch.message());
    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 3.0f);
    auto anim = retargetToCharacter(walk, *ch);
    REQUIRE(anim);
    auto out = characterGlbBytes(*ch, *anim);
    REQUIRE(out);
    auto back = readGlbFromMemory(*out);  // used to fail: "glTF skin has no joint named 'pelvis'"
    REQUIRE_MESSAGE(back, back.message());
    CHECK(back->numFrames() == walk.numFrames());
    tinygltf::Model file = load(*out);
    const int hips = nodeNamed(file, "mixamorig:Hips");
    auto theirs = motionJointPositions(*back), ours = motionJointPositions(walk);
    float worstRoot = 0.0f, worstKneeDeg = 0.0f, worstFacingDeg = 0.0f, hipsDy0 = 0.0f;
    for (int f = 0; f < walk.numFrames(); ++f) {
        const vec3 h = evaluate(file, f)[hips];
        if (f == 0) hipsDy0 = back->frames[0].root.y - h.y;  // grounding may move it up or down once
        vec3 d = back->frames[f].root - h;
        d.y -= hipsDy0;
        worstRoot = std::max(worstRoot, glm::length(d));
        auto knee = [](const JointPositions& p, int a, int b, int c) {
            return std::acos(std::clamp(glm::dot(glm::normalize(p[a] - p[b]), glm::normalize(p[c] - p[b])), -1.0f, 1.0f)) * 57.29578f;
        };
        worstKneeDeg = std::max(worstKneeDeg, std::fabs(knee(theirs[f], LeftHip, LeftKnee, LeftAnkle) - knee(ours[f], LeftHip, LeftKnee, LeftAnkle)));
        auto facing = [](vec3 lat) { return std::atan2(-lat.z, lat.x); };
        float a = std::remainder(facing(theirs[f][LeftHip] - theirs[f][RightHip]) - facing(ours[f][LeftHip] - ours[f][RightHip]), 6.2831853f);
        worstFacingDeg = std::max(worstFacingDeg, std::fabs(a) * 57.29578f);
    }
    MESSAGE("imported: root off the file's hips by " << worstRoot << " m (grounding moved it " << hipsDy0 << " m), knee angle off ours by "
            << worstKneeDeg << " deg (IK on other proportions), facing off by " << worstFacingDeg << " deg");
    CHECK(worstRoot < 0.02f);
    CHECK(std::fabs(hipsDy0) < 0.05f);
    CHECK(worstFacingDeg < 3.0f);
    CHECK(worstKneeDeg < 10.0f);
}

namespace {

// BVH text of a rig: OFFSETs = world rest deltas x `unit`, the root at `rootAt` (file units), no frames used.
std::string bvhOf(const std::vector<Bone>& b, float unit, vec3 rootAt) {
    std::string s = "HIERARCHY\n";
    std::function<void(size_t, int)> emit = [&](size_t i, int depth) {
        std::string ind(2 * depth, ' ');
        vec3 off = b[i].parent.empty() ? rootAt : unit * (b[i].pos - boneNamed(b, b[i].parent).pos);
        s += ind + (b[i].parent.empty() ? "ROOT " : "JOINT ") + b[i].name + "\n" + ind + "{\n" + ind + "  OFFSET " + std::to_string(off.x) + " " +
             std::to_string(off.y) + " " + std::to_string(off.z) + "\n" + ind +
             (b[i].parent.empty() ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n" : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
        bool kids = false;
        for (size_t k = 0; k < b.size(); ++k)
            if (b[k].parent == b[i].name) emit(k, depth + 1), kids = true;
        if (!kids) s += ind + "  End Site\n" + ind + "  {\n" + ind + "    OFFSET 0 " + std::to_string(b[i].name.find("Foot") != std::string::npos ? -3.0f : 3.0f) + " 0\n" + ind + "  }\n";
        s += ind + "}\n";
    };
    emit(0, 0);
    int channels = 6 + 3 * (int(b.size()) - 1);
    s += "MOTION\nFrames: 1\nFrame Time: 0.0333333\n";
    for (int c = 0; c < channels; ++c) s += c < 3 ? (c == 1 ? std::to_string(rootAt.y) : std::to_string(c == 0 ? rootAt.x : rootAt.z)) + " " : "0 ";
    return s + "\n";
}

// World positions of every joint of a parsed clip at frame f.
std::vector<vec3> bvhWorld(const BvhClip& clip, int f) {
    std::vector<mat4> w(clip.skel.joints.size());
    std::vector<vec3> p(w.size());
    for (size_t j = 0; j < w.size(); ++j) {
        mat4 l = glm::translate(mat4(1.0f), bvhJointTranslation(clip, f, int(j))) * glm::mat4_cast(bvhJointRotation(clip, f, int(j)));
        w[j] = clip.skel.joints[j].parent >= 0 ? w[clip.skel.joints[j].parent] * l : l;
        p[j] = vec3(w[j][3]);
    }
    return p;
}

}  // namespace

TEST_CASE("a BVH skeleton in centimetres as the character: the motion comes out as BVH on that skeleton") {
    // The CMU-named rig (LHipJoint/RHipJoint) with long thighs, in cm, ROOT at the origin (feet under it).
    Family cmu = families()[3];
    REQUIRE(cmu.kind == "cmu");
    std::vector<Bone> bones = mixamoBones(LegScale{1.0f, 1.3f, 1.1f, 1.0f});
    {
        Family f = cmu;
        auto strip = [](const std::string& n) { return n.empty() ? n : n.substr(std::string("mixamorig:").size()); };
        for (Bone& x : bones) {
            x.name = f.rename(strip(x.name));
            x.parent = x.parent.empty() ? "" : f.rename(strip(x.parent));
        }
        f.extra(bones);
    }
    auto ch = readCharacterBvhText(bvhOf(bones, 100.0f, vec3(0.0f)));
    REQUIRE_MESSAGE(ch, ch.message());
    CHECK(ch->kind == "cmu");
    CHECK(ch->format == "bvh");
    CHECK_FALSE(ch->model);
    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 3.0f);
    auto anim = retargetToCharacter(walk, *ch);
    REQUIRE_MESSAGE(anim, anim.message());
    const float r = anim->legRatio;  // includes the unit: ~100 x the leg ratio
    auto text = characterBvhText(*ch, *anim);
    REQUIRE_MESSAGE(text, text.message());
    auto clip = parseBvh(*text);
    REQUIRE_MESSAGE(clip, clip.message());
    REQUIRE(clip->numFrames() == walk.numFrames());
    CHECK(clip->skel.joints.size() == bones.size());
    const int hips = clip->skel.find("Hips"), lFoot = clip->skel.find("LeftFoot"), rToe = clip->skel.find("RightToeBase");
    REQUIRE(hips >= 0);
    const auto o = defaultSkeleton().restPositions();
    const auto rest = clip->skel.restPositions();
    const vec3 hipsRest = rest[hips];
    const float restAnkleY = rest[lFoot].y;
    auto ours = motionJointPositions(walk);
    float worstRoot = 0.0f, worstAnkle = 0.0f, lowest = 1e9f;
    for (int f = 0; f < walk.numFrames(); ++f) {
        auto p = bvhWorld(*clip, f);
        worstRoot = std::max(worstRoot, glm::length(p[hips] - (hipsRest + r * (walk.frames[f].root - o[Pelvis]))));
        vec3 want = hipsRest + r * (ours[f][LeftAnkle] - o[Pelvis]);
        want.y = restAnkleY + r * (ours[f][LeftAnkle].y - o[LeftAnkle].y);
        worstAnkle = std::max(worstAnkle, glm::length(p[lFoot] - want));
        lowest = std::min({lowest, p[lFoot].y, p[rToe].y});
    }
    MESSAGE("BVH character (cm, ratio " << r << "): root off by " << worstRoot << " cm, ankle off by " << worstAnkle << " cm, lowest foot joint "
            << lowest << " cm");
    CHECK(restAnkleY > 0.0f);  // the rest pose was lifted onto the floor
    CHECK(worstRoot < 2.0f);
    CHECK(worstAnkle < 2.0f);
    CHECK(lowest > -0.1f);
    // Our own importer reads it back as a CMU clip.
    auto back = retargetBvh(*clip);
    CHECK_MESSAGE(back, back.message());
}

TEST_CASE("a glb character's motion written as BVH has the glb's joint positions") {
    auto ch = readCharacterGlbFromMemory(makeCharacter(true, LegScale{1.1f, 1.35f, 1.05f, 0.9f}));
    REQUIRE(ch);
    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 2.0f);
    auto anim = retargetToCharacter(walk, *ch);
    REQUIRE(anim);
    auto glb = characterGlbBytes(*ch, *anim);
    auto text = characterBvhText(*ch, *anim);
    REQUIRE(glb);
    REQUIRE(text);
    auto clip = parseBvh(*text);
    REQUIRE_MESSAGE(clip, clip.message());
    tinygltf::Model file = load(*glb);
    float worst = 0.0f;
    for (int f = 0; f < walk.numFrames(); f += 5) {
        auto g = evaluate(file, f);
        auto b = bvhWorld(*clip, f);
        for (size_t j = 0; j < clip->skel.joints.size(); ++j) worst = std::max(worst, glm::length(b[j] - g[nodeNamed(file, clip->skel.joints[j].name)]));
    }
    MESSAGE("BVH vs glb joints: " << worst << " m");
    CHECK(worst < 1e-4f);
}

// FBX characters (issue 14): our character FBX writer and the assimp reader agree with the glb; the
// Blender checks make the FBX with Blender itself and read Blender's evaluated mesh of ours.
namespace {

std::map<std::string, vec3> restJoints(const Character& c) {
    std::map<std::string, vec3> out;
    for (int j : c.skinJoints) out[c.nodes[j].name] = vec3(c.nodes[j].world[3]);
    return out;
}

float worstJointGap(const Character& a, const Character& b) {
    auto ja = restJoints(a), jb = restJoints(b);
    REQUIRE(ja.size() == jb.size());
    float worst = 0.0f;
    for (const auto& [name, p] : ja) {
        REQUIRE_MESSAGE(jb.count(name), "no joint " << name);
        worst = std::max(worst, glm::length(p - jb[name]));
    }
    return worst;
}

// Farthest any vertex of `a` is from the nearest of `b` (importers may split vertices).
float worstVertexGap(const std::vector<vec3>& a, const std::vector<vec3>& b) {
    float worst = 0.0f;
    for (const vec3& p : a) {
        float best = 1e30f;
        for (const vec3& q : b) best = std::min(best, glm::length(p - q));
        worst = std::max(worst, best);
    }
    return worst;
}

void writeBytes(const std::filesystem::path& p, const std::vector<uint8_t>& b) {
    std::ofstream f(p, std::ios::binary);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

bool haveBlender() { return std::system("command -v blender > /dev/null 2>&1") == 0; }

std::string blenderCmd(const std::string& script, const std::string& args, const std::filesystem::path& log) {
    return "blender -b --factory-startup --python-exit-code 1 --python '" + (test::sourceDir() / "tests/tools" / script).string() +
           "' -- " + args + " > '" + log.string() + "' 2>&1";
}

}  // namespace

TEST_CASE("a glb character written as FBX with its mesh and skin reads back through assimp unchanged") {
    auto ch = readCharacterGlbFromMemory(makeCharacter(true));
    REQUIRE_MESSAGE(ch, ch.message());
    REQUIRE(ch->mesh.positions.size() == 3 * ch->skinJoints.size());  // one triangle per bone
    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 2.0f);
    auto anim = retargetToCharacter(walk, *ch);
    REQUIRE_MESSAGE(anim, anim.message());
    auto fbx = characterFbxBytes(*ch, *anim);
    REQUIRE_MESSAGE(fbx, fbx.message());
    const auto path = test::outputDir() / "character_walk.fbx";
    writeBytes(path, *fbx);
    if (!characterFbxSupported()) {
        CHECK_FALSE(readCharacterFbx(path));
        MESSAGE("built without assimp: FBX character read-back skipped");
        return;
    }
    auto back = readCharacterFbx(path);
    REQUIRE_MESSAGE(back, back.message());
    CHECK(back->format == "fbx");
    CHECK(back->kind == ch->kind);
    for (int j = 0; j < kNumJoints; ++j) {
        REQUIRE((back->smplToNode[j] >= 0) == (ch->smplToNode[j] >= 0));
        if (ch->smplToNode[j] >= 0) CHECK(back->nodes[back->smplToNode[j]].name == ch->nodes[ch->smplToNode[j]].name);
    }
    const float joints = worstJointGap(*ch, *back);
    // The rest mesh skinned with the file's inverse binds is ours, and so is a retargeted frame.
    const auto restOurs = skinCharacterMesh(*ch, characterWorldMatrices(*ch, CharacterAnimation{}, 0));
    const auto restBack = skinCharacterMesh(*back, characterWorldMatrices(*back, CharacterAnimation{}, 0));
    REQUIRE(restBack.size() == restOurs.size());
    const float rest = std::max(worstVertexGap(restOurs, restBack), worstVertexGap(restBack, restOurs));
    auto animBack = retargetToCharacter(walk, *back);
    REQUIRE_MESSAGE(animBack, animBack.message());
    const int mid = walk.numFrames() / 2;
    const auto a = skinCharacterMesh(*ch, characterWorldMatrices(*ch, *anim, mid));
    const auto b = skinCharacterMesh(*back, characterWorldMatrices(*back, *animBack, mid));
    const float posed = std::max(worstVertexGap(a, b), worstVertexGap(b, a));
    MESSAGE("FBX character read back: joints within " << joints << " m, rest mesh within " << rest << " m, retargeted frame " << mid
                                                       << " within " << posed << " m");
    CHECK(joints < 1e-4f);
    CHECK(rest < 1e-4f);
    CHECK(posed < 1e-3f);

    // Junk and skinless files are refused with a reason.
    const auto junk = test::outputDir() / "character_junk.fbx";
    writeBytes(junk, std::vector<uint8_t>(100, 7));
    CHECK_FALSE(readCharacterFbx(junk));
}

TEST_CASE("Blender's own FBX of a character reads like the glb, and Blender binds our character FBX right") {
    if (!haveBlender() || !characterFbxSupported()) {
        MESSAGE("blender or assimp not available: Blender FBX character checks skipped");
        return;
    }
    const auto bytes = makeCharacter(true);
    auto ch = readCharacterGlbFromMemory(bytes);
    REQUIRE_MESSAGE(ch, ch.message());
    const auto glb = test::outputDir() / "character_rest.glb", fbx = test::outputDir() / "character_blender.fbx";
    writeBytes(glb, bytes);
    const auto log1 = test::outputDir() / "character_blender_fbx.txt";
    REQUIRE_MESSAGE(std::system(blenderCmd("glb_to_fbx.py", "'" + glb.string() + "' '" + fbx.string() + "'", log1).c_str()) == 0,
                    "Blender could not convert the character, see " << log1.string());
    auto fromBlender = readCharacterFbx(fbx);
    REQUIRE_MESSAGE(fromBlender, fromBlender.message());
    CHECK(fromBlender->kind == ch->kind);
    const float joints = worstJointGap(*ch, *fromBlender);
    // Blender's bones have their own rest frames; retargeting is rest-relative, so the retargeted
    // joints land where the glb's do.
    Motion walk = synthOrDie(spec("walk"), 1, std::nullopt, 2.0f);
    auto a = retargetToCharacter(walk, *ch);
    auto b = retargetToCharacter(walk, *fromBlender);
    REQUIRE(a);
    REQUIRE(b);
    float posed = 0.0f;
    for (int f : {0, walk.numFrames() / 2, walk.numFrames() - 1}) {
        auto wa = characterWorldMatrices(*ch, *a, f), wb = characterWorldMatrices(*fromBlender, *b, f);
        for (int j = 0; j < kNumJoints; ++j)
            if (ch->smplToNode[j] >= 0)
                posed = std::max(posed, glm::length(vec3(wa[ch->smplToNode[j]][3]) - vec3(wb[fromBlender->smplToNode[j]][3])));
    }
    const auto restA = skinCharacterMesh(*ch, characterWorldMatrices(*ch, CharacterAnimation{}, 0));
    const auto restB = skinCharacterMesh(*fromBlender, characterWorldMatrices(*fromBlender, CharacterAnimation{}, 0));
    const float mesh = std::max(worstVertexGap(restA, restB), worstVertexGap(restB, restA));
    MESSAGE("Blender's FBX of the character: joints within " << joints << " m, rest mesh within " << mesh
                                                             << " m, retargeted joints within " << posed << " m");
    CHECK(joints < 0.001f);
    CHECK(mesh < 0.001f);
    CHECK(posed < 0.001f);

    // Our FBX of the walk on the character, through Blender's importer: its evaluated mesh vs ours.
    auto out = characterFbxBytes(*ch, *a);
    REQUIRE_MESSAGE(out, out.message());
    const auto ours = test::outputDir() / "character_walk_blender.fbx", expected = test::outputDir() / "character_walk_expected.txt";
    writeBytes(ours, *out);
    {
        std::ofstream e(expected);
        for (int f : {0, walk.numFrames() / 2, walk.numFrames() - 1}) {
            e << "frame " << f << '\n';
            for (const vec3& v : skinCharacterMesh(*ch, characterWorldMatrices(*ch, *a, f))) e << v.x << ' ' << v.y << ' ' << v.z << '\n';
        }
    }
    const auto log2 = test::outputDir() / "character_walk_blender.txt";
    const std::string args = "'" + ours.string() + "' '" + expected.string() + "' " + std::to_string(int(walk.fps));
    CHECK_MESSAGE(std::system(blenderCmd("check_skin.py", args, log2).c_str()) == 0, "Blender check of the character FBX failed, see " << log2.string());
}
