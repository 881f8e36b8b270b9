// Binary FBX 7.4 export: invalid inputs are refused; an independent decoder in this file walks
// every node record (end offsets, null records, zlib arrays, footer), finds the scene objects,
// and evaluates the LimbNode hierarchy with the animated Euler curves (FBX's eEulerXYZ,
// R = Rz * Ry * Rx) to reproduce mar::jointPositions. assimp's and Blender's readers are run on
// the file when those programs are installed.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <zlib.h>

#include "core/body/mannequin.h"
#include "core/io/fbx_binary.h"
#include "core/io/fbx_writer.h"
#include "core/io/motion_file.h"
#include "core/motion/kinematics.h"
#include "fbx_decoder.h"
#include "support.h"

using namespace mar;
using namespace mar::fbxtest;

namespace {

// Properties70 lookup: P name -> the P record.
const DNode* P(const DNode& obj, const std::string& name) {
    const DNode* p70 = obj.child("Properties70");
    if (!p70) return nullptr;
    for (const DNode& p : p70->children)
        if (!p.props.empty() && p.props[0].s == name) return &p;
    return nullptr;
}
std::string plainName(const std::string& s) { return s.substr(0, s.find('\0')); }

Motion smoothMotion(int frames, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::array<vec3, kNumJoints> axis, freq;
    for (int j = 0; j < kNumJoints; ++j) {
        axis[j] = glm::normalize(vec3(u(rng), u(rng), u(rng)) + vec3(0.0f, 0.01f, 0.0f));
        freq[j] = vec3(u(rng), u(rng), u(rng));
    }
    Motion m;
    for (int f = 0; f < frames; ++f) {
        Pose p = Pose::rest();
        float t = f / 30.0f;
        p.root = vec3(0.3f * t, 0.9f + 0.05f * std::sin(3.0f * t), -0.8f * t);
        for (int j = 0; j < kNumJoints; ++j)
            p.rot[j] = axisAngle(axis[j], 1.4f * std::sin(2.0f * freq[j].x * t + freq[j].y)) * axisAngle(vec3(0, 1, 0), 0.5f * freq[j].z);
        // The pelvis spins two full turns: crosses +-180 (and Y = 90) and must stay continuous.
        p.rot[0] = axisAngle(vec3(0.0f, 1.0f, 0.0f), 4.0f * kPi * f / (frames - 1));
        m.frames.push_back(p);
    }
    return m;
}

BodyMesh tinyBody(const Skeleton& s) {
    BodyMesh b;
    b.name = "tiny";
    b.skeleton = s;
    const auto rest = s.restPositions();
    b.positions = {rest[Head], rest[LeftWrist], rest[RightAnkle]};
    b.indices = {0, 1, 2};
    b.joints = {{Head, 0, 0, 0}, {LeftWrist, LeftElbow, 0, 0}, {RightAnkle, 0, 0, 0}};
    b.weights = {vec4(1, 0, 0, 0), vec4(0.6f, 0.4f, 0, 0), vec4(1, 0, 0, 0)};
    b.computeNormals();
    return b;
}

struct Scene {
    std::map<int64_t, const DNode*> objects;
    std::map<int64_t, int64_t> parentOO;                     // first OO parent of each object
    std::multimap<int64_t, std::pair<int64_t, std::string>> opIn;  // parent -> (child, property)
    std::map<std::string, int64_t> bones;                    // joint name -> model id
};

Scene scan(const Decoded& d) {
    Scene s;
    if (const DNode* objs = d.find("Objects"))
        for (const DNode& o : objs->children) {
            if (o.props.empty()) continue;
            s.objects[o.props[0].i] = &o;
            if (o.name == "Model" && o.props.size() == 3 && o.props[2].s == "LimbNode") s.bones[plainName(o.props[1].s)] = o.props[0].i;
        }
    if (const DNode* c = d.find("Connections"))
        for (const DNode& e : c->children) {
            if (e.props.size() >= 3 && e.props[0].s == "OO" && !s.parentOO.count(e.props[1].i)) s.parentOO[e.props[1].i] = e.props[2].i;
            if (e.props.size() >= 4 && e.props[0].s == "OP") s.opIn.insert({e.props[2].i, {e.props[1].i, e.props[3].s}});
        }
    return s;
}

// The curve node feeding `prop` of object `id`, and its three curves' KeyValueFloat / KeyTime.
struct Curves {
    std::array<std::vector<double>, 3> values, times;
    bool ok = false;
};
Curves curvesOf(const Scene& s, int64_t id, const std::string& prop) {
    Curves c;
    auto range = s.opIn.equal_range(id);
    for (auto it = range.first; it != range.second; ++it) {
        if (it->second.second != prop) continue;
        auto inner = s.opIn.equal_range(it->second.first);
        int found = 0;
        for (auto k = inner.first; k != inner.second; ++k) {
            int axis = k->second.second == "d|X" ? 0 : k->second.second == "d|Y" ? 1 : k->second.second == "d|Z" ? 2 : -1;
            auto obj = s.objects.find(k->second.first);
            if (axis < 0 || obj == s.objects.end()) continue;
            const DNode* kv = obj->second->child("KeyValueFloat");
            const DNode* kt = obj->second->child("KeyTime");
            if (!kv || !kt || kv->props.empty() || kt->props.empty()) continue;
            c.values[axis] = kv->props[0].nums;
            c.times[axis] = kt->props[0].nums;
            ++found;
        }
        c.ok = found == 3;
    }
    return c;
}

vec3 vecProp(const DNode& obj, const std::string& name) {
    const DNode* p = P(obj, name);
    if (!p || p->props.size() < 7) return vec3(NAN);
    return vec3(float(p->props[4].d), float(p->props[5].d), float(p->props[6].d));
}

// FK straight from the decoded file: local = T(Lcl Translation) * Rz * Ry * Rx (degrees), global
// matrices in centimetres. frame < 0: the static Lcl properties (the rest pose), not the curves.
std::array<glm::dmat4, kNumJoints> fkMatricesFromFile(const Scene& s, int frame, bool& ok) {
    std::array<glm::dmat4, kNumJoints> G;
    ok = true;
    for (int j = 0; j < kNumJoints; ++j) {
        auto b = s.bones.find(jointName(j));
        if (b == s.bones.end()) { ok = false; return G; }
        const DNode& model = *s.objects.at(b->second);
        glm::dvec3 t(vecProp(model, "Lcl Translation"));
        glm::dvec3 r(vecProp(model, "Lcl Rotation"));
        if (frame >= 0) {
            Curves tc = curvesOf(s, b->second, "Lcl Translation");
            if (tc.ok) t = glm::dvec3(tc.values[0].at(frame), tc.values[1].at(frame), tc.values[2].at(frame));
            Curves rc = curvesOf(s, b->second, "Lcl Rotation");
            if (!rc.ok) { ok = false; return G; }
            r = glm::dvec3(rc.values[0].at(frame), rc.values[1].at(frame), rc.values[2].at(frame));
        }
        const double rx = glm::radians(r.x), ry = glm::radians(r.y), rz = glm::radians(r.z);
        glm::dmat4 L = glm::translate(glm::dmat4(1.0), t);
        L = glm::rotate(L, rz, glm::dvec3(0, 0, 1));
        L = glm::rotate(L, ry, glm::dvec3(0, 1, 0));
        L = glm::rotate(L, rx, glm::dvec3(1, 0, 0));
        const int64_t parentId = s.parentOO.count(b->second) ? s.parentOO.at(b->second) : -1;
        const int pj = jointParent(j);
        if (pj < 0) {
            if (parentId != 0) ok = false;
            G[j] = L;
        } else {
            if (parentId != s.bones.at(jointName(pj))) ok = false;
            G[j] = G[pj] * L;
        }
    }
    return G;
}
std::array<vec3, kNumJoints> fkFromFile(const Scene& s, int frame, bool& ok) {
    const auto G = fkMatricesFromFile(s, frame, ok);
    std::array<vec3, kNumJoints> out{};
    for (int j = 0; j < kNumJoints && ok; ++j) out[j] = vec3(G[j][3]) / 100.0f;  // centimetres -> metres
    return out;
}

glm::dmat4 matrixOf(const DNode& obj, const char* field, bool& ok) {  // a 16-double column-major record
    const DNode* n = obj.child(field);
    glm::dmat4 M(1.0);
    if (!n || n->props.empty() || n->props[0].nums.size() != 16) { ok = false; return M; }
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) M[c][r] = n->props[0].nums[size_t(4 * c + r)];
    return M;
}
double maxAbsDiff(const glm::dmat4& a, const glm::dmat4& b) {
    double d = 0;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) d = std::max(d, std::fabs(a[c][r] - b[c][r]));
    return d;
}

std::vector<uint8_t> readAll(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

// The number after `key` at the start of a line of `assimp info` output, or -1.
long infoCount(const std::string& text, const std::string& key) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) return std::strtol(line.c_str() + key.size(), nullptr, 10);
    return -1;
}

// Node animation keys from `assimp dump` XML: per node, rotation keys (x y z w) and position keys.
struct AssimpAnim {
    std::map<std::string, std::vector<quat>> rot;
    std::map<std::string, std::vector<vec3>> pos;
};
AssimpAnim readAssimpDump(const std::filesystem::path& xml) {
    AssimpAnim a;
    std::ifstream in(xml);
    std::string line, node;
    int expect = 0;  // 1: next line is a position key, 2: a rotation key
    while (std::getline(in, line)) {
        if (auto k = line.find("<NodeAnim node=\""); k != std::string::npos) {
            k += 16;
            node = line.substr(k, line.find('"', k) - k);
        } else if (line.find("<PositionKey ") != std::string::npos) {
            expect = 1;
        } else if (line.find("<RotationKey ") != std::string::npos) {
            expect = 2;
        } else if (expect) {
            std::istringstream v(line);
            float x = 0, y = 0, z = 0, w = 0;
            if (expect == 1 && (v >> x >> y >> z)) a.pos[node].push_back(vec3(x, y, z));
            if (expect == 2 && (v >> x >> y >> z >> w)) a.rot[node].push_back(quat(w, x, y, z));
            expect = 0;
        }
    }
    return a;
}

}  // namespace

TEST_CASE("FBX export refuses invalid motions, bodies and paths") {
    const BodyMesh body = tinyBody(defaultSkeleton());
    Motion empty;
    auto r = fbxBytes(empty, body);
    CHECK(r.code() == Code::InvalidArgument);
    CHECK(r.message().find("FBX") != std::string::npos);

    Motion bad = smoothMotion(3, 1);
    bad.frames[1].rot[5] = quat(NAN, 0, 0, 0);
    CHECK_FALSE(fbxBytes(bad, body));

    Motion noFps = smoothMotion(3, 1);
    noFps.fps = 0.0f;
    CHECK_FALSE(fbxBytes(noFps, body));

    BodyMesh broken = body;
    broken.indices[1] = 99;
    auto rb = fbxBytes(smoothMotion(3, 1), broken);
    CHECK_FALSE(rb);
    CHECK(rb.message().find("body") != std::string::npos);

    Status s = writeFbx(smoothMotion(3, 1), body, test::outputDir() / "no_such_dir" / "x.fbx");
    CHECK(s.code() == Code::Io);
    CHECK(s.message().find("no_such_dir") != std::string::npos);  // names the file
}

// Fuzz regression (fuzz/corpus/fbx/crash-huge-zlib-array): a compressed array whose element count
// its zlib data cannot hold is refused before the decoder allocates for it.
TEST_CASE("FBX test decoder refuses a zlib array claiming more elements than its data allows") {
    std::vector<fbx::Node> top(1, fbx::Node("Curve"));
    top[0].prop(fbx::f32Array(std::vector<float>(1000, 0.0f)));
    auto bytes = fbx::encode(top);
    REQUIRE(bytes);
    std::vector<uint8_t> b = bytes.value();
    REQUIRE(decode(b).err.empty());
    const uint8_t head[] = {'f', 0xe8, 0x03, 0, 0, 1, 0, 0, 0};  // 'f', count 1000, encoding 1
    auto at = std::search(b.begin(), b.end(), std::begin(head), std::end(head));
    REQUIRE(at != b.end());
    const uint32_t huge = 0x7fffffff;
    std::memcpy(&*(at + 1), &huge, 4);
    CHECK(decode(b).err.find("zlib array larger than its data allows") != std::string::npos);
}

TEST_CASE("FBX Euler angles use eEulerXYZ (R = Rz Ry Rx) and stay continuous") {
    std::mt19937 rng(7);
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (int k = 0; k < 500; ++k) {
        quat q = normalizeSafe(quat(n(rng), n(rng), n(rng), n(rng)));
        vec3 e = fbxEulerXYZ(q);
        // Independent composition with glm matrices, X applied first.
        glm::mat4 M = glm::rotate(glm::mat4(1), glm::radians(e.z), vec3(0, 0, 1)) *
                      glm::rotate(glm::mat4(1), glm::radians(e.y), vec3(0, 1, 0)) *
                      glm::rotate(glm::mat4(1), glm::radians(e.x), vec3(1, 0, 0));
        glm::mat4 Q = glm::mat4_cast(q);
        float worst = 0;
        for (int c = 0; c < 3; ++c)
            for (int r2 = 0; r2 < 3; ++r2) worst = std::max(worst, std::fabs(M[c][r2] - Q[c][r2]));
        CHECK(worst < 1e-4f);
        CHECK(1.0f - std::fabs(glm::dot(fromFbxEulerXYZ(e), q)) < 1e-5f);
    }
    // Pure X, then Z-after-X: the order is observable.
    vec3 ex = fbxEulerXYZ(axisAngle(vec3(1, 0, 0), deg2rad(30.0f)));
    CHECK(ex.x == doctest::Approx(30.0f).epsilon(1e-4));
    CHECK(std::fabs(ex.y) < 1e-3f);
    quat zx = axisAngle(vec3(0, 0, 1), deg2rad(40.0f)) * axisAngle(vec3(1, 0, 0), deg2rad(20.0f));
    vec3 e2 = fbxEulerXYZ(zx);
    CHECK(e2.x == doctest::Approx(20.0f).epsilon(1e-4));
    CHECK(std::fabs(e2.y) < 1e-3f);
    CHECK(e2.z == doctest::Approx(40.0f).epsilon(1e-4));
    // Gimbal lock (Y = 90) still reproduces the rotation.
    quat g = axisAngle(vec3(0, 0, 1), 0.3f) * axisAngle(vec3(0, 1, 0), kPi / 2) * axisAngle(vec3(1, 0, 0), 0.7f);
    CHECK(1.0f - std::fabs(glm::dot(fromFbxEulerXYZ(fbxEulerXYZ(g, vec3(10, 80, 20))), g)) < 1e-5f);
    // Unwrapping: a yaw spinning through three turns never jumps.
    vec3 prev(0.0f);
    float maxStep = 0;
    for (int f = 0; f <= 360; ++f) {
        vec3 e = fbxEulerXYZ(axisAngle(vec3(0, 1, 0), deg2rad(3.0f * f)), prev);
        if (f) maxStep = std::max(maxStep, glm::length(e - prev));
        prev = e;
    }
    CHECK(maxStep < 3.5f);
    CHECK(std::fabs(prev.x) + std::fabs(prev.z) + std::fabs(prev.y - 1080.0f) < 1.0f);
}

// Blender places the mesh's bind pose at TransformLink x Transform (bone-space storage) and skins with
// the bones' current matrices times inverse(TransformLink); assimp uses inverse(TransformLink) x the
// mesh's matrix. Both must give back our rest mesh at the rest pose and our skinning at any frame.
TEST_CASE("FBX skin clusters bind the mesh where the skeleton is") {
    Motion m = smoothMotion(12, 5);
    Skeleton big = m.skeleton;
    for (vec3& o : big.offsets) o *= 1.07f;  // a body on its own skeleton: bind = the body's rest pose
    const BodyMesh body = buildMannequin(big);
    auto bytes = fbxBytes(m, body);
    REQUIRE(bytes);
    Decoded d = decode(*bytes);
    REQUIRE_MESSAGE(d.err.empty(), d.err);
    Scene s = scan(d);
    std::map<int64_t, int> jointOfBone;
    for (int j = 0; j < kNumJoints; ++j) jointOfBone[s.bones.at(jointName(j))] = j;
    // Cluster -> bone (OO bone, cluster) and the cluster's matrices, indices and weights.
    struct Cl { int joint = -1; glm::dmat4 T{1.0}, TL{1.0}; std::vector<double> idx, w; };
    std::map<int64_t, Cl> clusters;
    bool ok = true;
    for (auto& [id, o] : s.objects)
        if (o->name == "Deformer" && o->props[2].s == "Cluster") {
            Cl c;
            c.T = matrixOf(*o, "Transform", ok);
            c.TL = matrixOf(*o, "TransformLink", ok);
            bool assocOk = true;
            CHECK(maxAbsDiff(matrixOf(*o, "TransformAssociateModel", assocOk), glm::dmat4(1.0)) < 1e-12);
            CHECK(assocOk);
            if (const DNode* n = o->child("Indexes")) c.idx = n->props[0].nums;
            if (const DNode* n = o->child("Weights")) c.w = n->props[0].nums;
            clusters[id] = c;
        }
    REQUIRE(ok);
    REQUIRE(clusters.size() == size_t(kNumJoints));
    for (const DNode& e : d.find("Connections")->children)
        if (e.props[0].s == "OO" && clusters.count(e.props[2].i) && jointOfBone.count(e.props[1].i))
            clusters[e.props[2].i].joint = jointOfBone[e.props[1].i];
    bool restOk = false;
    const auto Grest = fkMatricesFromFile(s, -1, restOk);
    REQUIRE(restOk);
    // BindPose matrices per node id.
    std::map<int64_t, glm::dmat4> bindPose;
    for (auto& [id, o] : s.objects)
        if (o->name == "Pose")
            for (const DNode* pn : o->all("PoseNode")) bindPose[int64_t(pn->child("Node")->props[0].i)] = matrixOf(*pn, "Matrix", ok);
    double meshBindErr = 0, linkErr = 0, poseErr = 0;
    for (auto& [id, c] : clusters) {
        REQUIRE(c.joint >= 0);
        meshBindErr = std::max(meshBindErr, maxAbsDiff(c.TL * c.T, glm::dmat4(1.0)));  // the mesh model is at the identity
        linkErr = std::max(linkErr, maxAbsDiff(c.TL, Grest[c.joint]));
        const int64_t boneId = s.bones.at(jointName(c.joint));
        REQUIRE(bindPose.count(boneId));
        poseErr = std::max(poseErr, maxAbsDiff(bindPose[boneId], c.TL));
    }
    CHECK(meshBindErr < 1e-6);
    CHECK(linkErr < 1e-3);  // centimetres
    CHECK(poseErr < 1e-9);
    // LBS with the file's matrices: v' = sum w G_j inverse(TL_j) (TL_j T_j) v.
    auto skinFromFile = [&](const std::array<glm::dmat4, kNumJoints>& G) {
        std::vector<glm::dvec3> out(body.numVertices(), glm::dvec3(0.0));
        for (auto& [id, c] : clusters) {
            const glm::dmat4 M = G[c.joint] * glm::inverse(c.TL) * (c.TL * c.T);
            for (size_t k = 0; k < c.idx.size(); ++k) {
                const size_t v = size_t(c.idx[k]);
                out[v] += c.w[k] * glm::dvec3(M * glm::dvec4(glm::dvec3(body.positions[v]) * 100.0, 1.0));
            }
        }
        return out;
    };
    auto restSkin = skinFromFile(Grest);
    double restErr = 0;
    for (size_t v = 0; v < body.numVertices(); ++v)
        restErr = std::max(restErr, glm::length(restSkin[v] / 100.0 - glm::dvec3(body.positions[v])));
    CHECK(restErr < 1e-4);
    // An animated frame: the file's skinning equals ours on the body's skeleton (root shifted as exported).
    for (int f : {3, 11}) {
        bool fok = false;
        auto posed = skinFromFile(fkMatricesFromFile(s, f, fok));
        REQUIRE(fok);
        Pose p = m.frames[f];
        p.root += big.offsets[0] - m.skeleton.offsets[0];
        std::vector<vec3> want;
        skinCPU(body, skinningMatrices(big, p), want);
        double err = 0;
        for (size_t v = 0; v < body.numVertices(); ++v) err = std::max(err, glm::length(posed[v] / 100.0 - glm::dvec3(want[v])));
        CHECK(err < 1e-4);
    }
}

TEST_CASE("FBX file decodes cleanly and its curves reproduce the joint positions") {
    const int frames = 47;
    Motion m = smoothMotion(frames, 3);
    SUBCASE("mannequin on the motion's skeleton, written by writeMotionFile") {
        const auto path = test::outputDir() / "fbx_mannequin.fbx";
        REQUIRE(writeMotionFile(m, path));
        const std::vector<uint8_t> bytes = readAll(path);
        Decoded d = decode(bytes);
        REQUIRE_MESSAGE(d.err.empty(), d.err);
        CHECK(d.version == 7400);
        CHECK(d.compressed > 0);
        for (const char* n : {"FBXHeaderExtension", "GlobalSettings", "Documents", "References", "Definitions", "Objects", "Connections", "Takes"})
            CHECK_MESSAGE(d.find(n), n);
        const DNode* hdr = d.find("FBXHeaderExtension");
        REQUIRE(hdr);
        REQUIRE(hdr->child("FBXVersion"));
        CHECK(hdr->child("FBXVersion")->props[0].i == 7400);
        REQUIRE(hdr->child("Creator"));
        CHECK(hdr->child("Creator")->props[0].s == "Marionette");
        const DNode* gs = d.find("GlobalSettings");
        REQUIRE(gs);
        REQUIRE(P(*gs, "UpAxis"));
        CHECK(P(*gs, "UpAxis")->props[4].i == 1);
        CHECK(P(*gs, "FrontAxis")->props[4].i == 2);
        CHECK(P(*gs, "UnitScaleFactor")->props[4].d == 1.0);
        CHECK(P(*gs, "TimeMode")->props[4].i == 6);
        CHECK(P(*gs, "TimeSpanStop")->props[4].i == int64_t(frames - 1) * 1539538600LL);

        Scene s = scan(d);
        REQUIRE(s.bones.size() == kNumJoints);
        for (int j = 0; j < kNumJoints; ++j) CHECK_MESSAGE(s.bones.count(jointName(j)), jointName(j));
        // Mesh: vertex count, closed triangles, skin clusters covering every weight.
        const BodyMesh body = buildMannequin(m.skeleton);
        const DNode* geom = nullptr;
        int clusters = 0;
        double weightSum = 0;
        for (auto& [id, o] : s.objects) {
            if (o->name == "Geometry") geom = o;
            if (o->name == "Deformer" && o->props[2].s == "Cluster") {
                ++clusters;
                if (const DNode* w = o->child("Weights")) for (double x : w->props[0].nums) weightSum += x;
            }
        }
        REQUIRE(geom);
        const auto& verts = geom->child("Vertices")->props[0].nums;
        const auto& poly = geom->child("PolygonVertexIndex")->props[0].nums;
        CHECK(verts.size() == body.numVertices() * 3);
        CHECK(verts[1] == doctest::Approx(body.positions[0].y * 100.0).epsilon(1e-5));
        REQUIRE(poly.size() == body.indices.size());
        for (size_t i = 0; i < poly.size(); ++i) CHECK((i % 3 == 2) == (poly[i] < 0));
        CHECK(clusters == kNumJoints);
        CHECK(weightSum == doctest::Approx(double(body.numVertices())).epsilon(1e-4));

        // Every curve has one key per frame, at frame / fps in FBX ticks.
        int curves = 0;
        for (auto& [id, o] : s.objects)
            if (o->name == "AnimationCurve") {
                ++curves;
                const auto& kt = o->child("KeyTime")->props[0].nums;
                REQUIRE(kt.size() == size_t(frames));
                CHECK(o->child("KeyValueFloat")->props[0].nums.size() == size_t(frames));
                CHECK(int64_t(kt[frames - 1]) == int64_t(frames - 1) * 1539538600LL);
            }
        CHECK(curves == 3 * (kNumJoints + 1));
        // Pelvis rotation curves stay continuous through two full turns.
        Curves pr = curvesOf(s, s.bones["pelvis"], "Lcl Rotation");
        REQUIRE(pr.ok);
        double maxStep = 0;
        for (int f = 1; f < frames; ++f)
            for (int a = 0; a < 3; ++a) maxStep = std::max(maxStep, std::fabs(pr.values[a][f] - pr.values[a][f - 1]));
        // A pure yaw spin keeps X and Z at 0 and accumulates Y to two full turns (no +-360 jumps).
        CHECK(maxStep < 720.0 / (frames - 1) + 0.01);
        CHECK(pr.values[1][frames - 1] == doctest::Approx(720.0).epsilon(1e-4));
        CHECK(std::fabs(pr.values[0][frames - 1]) + std::fabs(pr.values[2][frames - 1]) < 0.01);

        float worst = 0;
        for (int f = 0; f < frames; ++f) {
            bool ok = false;
            auto got = fkFromFile(s, f, ok);
            REQUIRE(ok);
            auto want = jointPositions(m.skeleton, m.frames[f]);
            for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, glm::length(got[j] - want[j]));
        }
        CHECK(worst < 1e-4f);

        // assimp's reader, when installed.
        if (std::system("command -v assimp > /dev/null 2>&1") == 0) {
            const auto log = test::outputDir() / "fbx_assimp_info.txt";
            const std::string cmd = "assimp info '" + path.string() + "' > '" + log.string() + "' 2>&1";
            const int rc = std::system(cmd.c_str());
            std::ifstream lf(log);
            std::string text((std::istreambuf_iterator<char>(lf)), {});
            CHECK_MESSAGE(rc == 0, text);
            CHECK_MESSAGE(infoCount(text, "Bones:") == kNumJoints, text);
            CHECK_MESSAGE(infoCount(text, "Animations:") == 1, text);
            CHECK_MESSAGE(infoCount(text, "Animation Channels:") == kNumJoints, text);
            CHECK_MESSAGE(infoCount(text, "Vertices:") == long(body.numVertices()), text);
            CHECK_MESSAGE(text.find("'Take 001'") != std::string::npos, text);
            for (int j = 0; j < kNumJoints; ++j) CHECK_MESSAGE(text.find(jointName(j)) != std::string::npos, jointName(j));
            // assimp's own evaluation of the curves: every joint's rotation keys and the pelvis path.
            const auto xml = test::outputDir() / "fbx_assimp_dump.xml";
            const std::string dump = "assimp dump '" + path.string() + "' '" + xml.string() + "' > /dev/null 2>&1";
            REQUIRE(std::system(dump.c_str()) == 0);
            AssimpAnim anim = readAssimpDump(xml);
            REQUIRE(anim.rot.size() == size_t(kNumJoints));
            float rotErr = 0, posErr = 0;
            for (int j = 0; j < kNumJoints; ++j) {
                const auto& keys = anim.rot[jointName(j)];
                REQUIRE(keys.size() == size_t(frames));
                for (int f = 0; f < frames; ++f) rotErr = std::max(rotErr, 1.0f - std::fabs(glm::dot(keys[f], m.frames[f].rot[j])));
            }
            const auto& pk = anim.pos["pelvis"];
            REQUIRE(pk.size() == size_t(frames));
            for (int f = 0; f < frames; ++f) posErr = std::max(posErr, glm::length(pk[f] / 100.0f - m.frames[f].root));
            CHECK(rotErr < 1e-5f);
            CHECK(posErr < 1e-4f);
        } else {
            MESSAGE("assimp not installed: reader check skipped");
        }
        if (std::system("command -v blender > /dev/null 2>&1") == 0) {
            const auto pelvisFile = test::outputDir() / "fbx_pelvis_expected.txt";
            {
                std::ofstream pf(pelvisFile);
                for (const Pose& p : m.frames) pf << p.root.x << ' ' << p.root.y << ' ' << p.root.z << '\n';
            }
            const std::string cmd = "blender -b --factory-startup --python-exit-code 1 --python '" +
                                    (test::sourceDir() / "tests/tools/check_fbx.py").string() + "' -- '" + path.string() + "' " +
                                    std::to_string(frames) + " '" + pelvisFile.string() + "' > '" +
                                    (test::outputDir() / "fbx_blender.txt").string() + "' 2>&1";
            CHECK_MESSAGE(std::system(cmd.c_str()) == 0, "Blender import check failed, see fbx_blender.txt");
            // The skinned mesh as Blender evaluates it, for this .fbx and the same motion as .glb.
            const auto skinFile = test::outputDir() / "fbx_skin_expected.txt";
            {
                std::ofstream sf(skinFile);
                std::vector<vec3> pos;
                for (int f : {0, frames / 2, frames - 1}) {
                    skinCPU(body, skinningMatrices(m.skeleton, m.frames[f]), pos);
                    sf << "frame " << f << '\n';
                    for (const vec3& v : pos) sf << v.x << ' ' << v.y << ' ' << v.z << '\n';
                }
            }
            const auto glb = test::outputDir() / "fbx_mannequin.glb";
            REQUIRE(writeMotionFile(m, glb));
            for (const auto& file : {path, glb}) {
                const auto log = test::outputDir() / (file.filename().string() + "_blender_skin.txt");
                const std::string skin = "blender -b --factory-startup --python-exit-code 1 --python '" +
                                         (test::sourceDir() / "tests/tools/check_skin.py").string() + "' -- '" + file.string() + "' '" +
                                         skinFile.string() + "' " + std::to_string(int(m.fps)) + " > '" + log.string() + "' 2>&1";
                const std::string why = "Blender skinned-mesh check failed, see " + log.string();
                CHECK_MESSAGE(std::system(skin.c_str()) == 0, why);
            }
        } else {
            MESSAGE("blender not installed: import check skipped");
        }
    }
    SUBCASE("a body on its own, larger skeleton: the root path is shifted as the viewer does") {
        Skeleton big = defaultSkeleton();
        for (vec3& o : big.offsets) o *= 1.1f;
        const BodyMesh body = tinyBody(big);
        auto bytes = fbxBytes(m, body);
        REQUIRE(bytes);
        Decoded d = decode(*bytes);
        REQUIRE_MESSAGE(d.err.empty(), d.err);
        Scene s = scan(d);
        float worst = 0;
        for (int f = 0; f < frames; f += 5) {
            bool ok = false;
            auto got = fkFromFile(s, f, ok);
            REQUIRE(ok);
            Pose p = m.frames[f];
            p.root += big.offsets[0] - m.skeleton.offsets[0];
            auto want = jointPositions(big, p);
            for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, glm::length(got[j] - want[j]));
        }
        CHECK(worst < 1e-4f);
    }
    SUBCASE("a single-frame motion is a valid file with one key per curve") {
        Motion one = m;
        one.frames.resize(1);
        auto bytes = fbxBytes(one, tinyBody(one.skeleton));
        REQUIRE(bytes);
        Decoded d = decode(*bytes);
        REQUIRE_MESSAGE(d.err.empty(), d.err);
        Scene s = scan(d);
        Curves c = curvesOf(s, s.bones["left_knee"], "Lcl Rotation");
        REQUIRE(c.ok);
        CHECK(c.values[0].size() == 1);
        bool ok = false;
        auto got = fkFromFile(s, 0, ok);
        REQUIRE(ok);
        CHECK(glm::length(got[LeftHand] - jointPositions(one.skeleton, one.frames[0])[LeftHand]) < 1e-4f);
    }
    SUBCASE("24 fps uses its own time mode and tick spacing") {
        Motion m24 = m;
        m24.fps = 24.0f;
        auto bytes = fbxBytes(m24, tinyBody(m24.skeleton));
        REQUIRE(bytes);
        Decoded d = decode(*bytes);
        REQUIRE_MESSAGE(d.err.empty(), d.err);
        CHECK(P(*d.find("GlobalSettings"), "TimeMode")->props[4].i == 11);
        CHECK(P(*d.find("GlobalSettings"), "TimeSpanStop")->props[4].i == int64_t(frames - 1) * (46186158000LL / 24));
    }
}
