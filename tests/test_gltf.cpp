// glTF 2.0 binary export/import (DESIGN §4.7).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/body/mannequin.h"
#include "core/io/gltf_export.h"
#include "core/io/gltf_import.h"
#include "core/io/motion_file.h"
#include "core/motion/demo_motion.h"
#include "core/motion/kinematics.h"
#include "support.h"

using namespace mar;
using json = nlohmann::json;

namespace {

const BodyMesh& mannequin() {
    static const BodyMesh b = buildMannequin();
    return b;
}

Motion shortDemo() { return demoMotion(1.5f); }

uint32_t u32(const std::vector<uint8_t>& b, size_t off) {
    uint32_t v;
    std::memcpy(&v, b.data() + off, 4);
    return v;
}

// Splits a GLB into its JSON and binary chunks.
void splitGlb(const std::vector<uint8_t>& glb, json& doc, std::vector<uint8_t>& bin) {
    REQUIRE(glb.size() >= 28);
    uint32_t jl = u32(glb, 12);
    doc = json::parse(std::string(glb.begin() + 20, glb.begin() + 20 + jl));
    size_t off = 20 + jl;
    uint32_t bl = u32(glb, off);
    bin.assign(glb.begin() + off + 8, glb.begin() + off + 8 + bl);
}

std::vector<uint8_t> makeGlb(const json& doc, const std::vector<uint8_t>& bin) {
    std::string js = doc.dump();
    while (js.size() % 4) js.push_back(' ');
    std::vector<uint8_t> out;
    auto put = [&](uint32_t v) {
        uint8_t b[4];
        std::memcpy(b, &v, 4);
        out.insert(out.end(), b, b + 4);
    };
    put(0x46546C67u);
    put(2);
    put(uint32_t(12 + 8 + js.size() + 8 + bin.size()));
    put(uint32_t(js.size()));
    put(0x4E4F534Au);
    out.insert(out.end(), js.begin(), js.end());
    put(uint32_t(bin.size()));
    put(0x004E4942u);
    out.insert(out.end(), bin.begin(), bin.end());
    return out;
}

std::string shell(const std::string& cmd) {
    std::string out;
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
    if (!p) return out;
    char buf[512];
    while (fgets(buf, sizeof buf, p.get())) out += buf;
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out;
}

}  // namespace

TEST_CASE("glTF import rejects invalid and hostile files") {
    std::vector<uint8_t> empty;
    CHECK_FALSE(readGlbFromMemory(empty));
    std::string junk = "hello, this is not a gltf file";
    auto r = readGlbFromMemory(std::span(reinterpret_cast<const uint8_t*>(junk.data()), junk.size()));
    CHECK(r.code() == Code::Parse);
    CHECK(readGlb(test::outputDir() / "no_such_file.glb").code() == Code::Io);

    auto good = glbBytes(shortDemo(), mannequin());
    REQUIRE(good);
    // Wrong magic.
    std::vector<uint8_t> bad = *good;
    bad[0] = 'X';
    CHECK_FALSE(readGlbFromMemory(bad));
    // Truncated at several points.
    for (size_t cut : {size_t(10), size_t(30), good->size() / 2, good->size() - 1}) {
        std::vector<uint8_t> t(good->begin(), good->begin() + cut);
        auto rt = readGlbFromMemory(t);
        CHECK_FALSE(rt);
        CHECK_MESSAGE(rt.code() == Code::Corrupt, rt.message());
    }
    // Wrong version.
    bad = *good;
    bad[4] = 3;
    CHECK(readGlbFromMemory(bad).code() == Code::Unsupported);

    json doc;
    std::vector<uint8_t> bin;
    splitGlb(*good, doc, bin);
    // An accessor claiming a huge count.
    {
        json d = doc;
        int timeAcc = d["animations"][0]["samplers"][0]["input"];
        d["accessors"][timeAcc]["count"] = 1000000000;
        auto rh = readGlbFromMemory(makeGlb(d, bin));
        REQUIRE_FALSE(rh);
        MESSAGE("huge count: " << rh.message());
    }
    // A byte offset past the end of the buffer.
    {
        json d = doc;
        int timeAcc = d["animations"][0]["samplers"][0]["input"];
        int view = d["accessors"][timeAcc]["bufferView"];
        d["bufferViews"][view]["byteOffset"] = 0x7fffffff;
        auto rb = readGlbFromMemory(makeGlb(d, bin));
        REQUIRE_FALSE(rb);
        MESSAGE("bad offset: " << rb.message());
    }
    // NaN in a rotation track.
    {
        json d = doc;
        int rotAcc = d["animations"][0]["samplers"][3]["output"];
        int view = d["accessors"][rotAcc]["bufferView"];
        size_t off = d["bufferViews"][view]["byteOffset"];
        std::vector<uint8_t> b2 = bin;
        float nan = std::numeric_limits<float>::quiet_NaN();
        std::memcpy(b2.data() + off + 4, &nan, 4);
        auto rn = readGlbFromMemory(makeGlb(d, b2));
        CHECK(rn.code() == Code::Corrupt);
    }
    // No skin, a missing SMPL joint, a broken hierarchy.
    {
        json d = doc;
        d.erase("skins");
        d["nodes"][24].erase("skin");
        auto rs = readGlbFromMemory(makeGlb(d, bin));
        CHECK(rs.code() == Code::Unsupported);
    }
    {
        // A joint without its SMPL name: read through the BVH retargeter (foreign rigs) instead.
        json d = doc;
        d["nodes"][7]["name"] = "ankle_of_someone";
        auto rs = readGlbFromMemory(makeGlb(d, bin));
        CHECK_MESSAGE(rs, rs.message());
        // No humanoid names at all: refused, naming the missing SMPL joint and what the retargeter missed.
        for (int i = 0; i < 24; ++i) d["nodes"][i]["name"] = "bone" + std::to_string(i);
        rs = readGlbFromMemory(makeGlb(d, bin));
        REQUIRE_FALSE(rs);
        MESSAGE("no names: " << rs.message());
        CHECK(rs.message().find("'pelvis' missing") != std::string::npos);
        CHECK(rs.message().find("not humanoid") != std::string::npos);
    }
    {
        json d = doc;
        d["nodes"][4]["children"].push_back(1);  // left_hip below left_knee too: not a tree
        CHECK_FALSE(readGlbFromMemory(makeGlb(d, bin)));
    }
    // Random corruption of the JSON and binary chunks never crashes; it loads or fails cleanly.
    {
        uint32_t seed = 12345;
        auto rnd = [&]() { return seed = seed * 1664525u + 1013904223u; };
        int failed = 0;
        for (int it = 0; it < 300; ++it) {
            std::vector<uint8_t> f = *good;
            int flips = 1 + int(rnd() % 8);
            for (int k = 0; k < flips; ++k) {
                // Mostly inside the JSON chunk (where counts and offsets live), sometimes anywhere.
                size_t span = (rnd() % 4) ? std::min<size_t>(f.size(), 20 + u32(*good, 12)) : f.size();
                f[rnd() % span] = uint8_t(rnd());
            }
            auto rf = readGlbFromMemory(f);
            if (!rf) {
                ++failed;
                CHECK(!rf.message().empty());
                CHECK(rf.message().find('\n') == std::string::npos);
            } else {
                CHECK(rf->validate());
            }
        }
        MESSAGE("corrupted files rejected: " << failed << " of 300");
    }
    // Structured corruption: one numeric field (index, count, offset, stride, time) set to an
    // extreme or small value. Must load or fail cleanly, never crash or over-read.
    {
        std::vector<json::json_pointer> numbers;
        std::function<void(const json&, const json::json_pointer&)> walk = [&](const json& j, const json::json_pointer& at) {
            if (j.is_number()) numbers.push_back(at);
            else if (j.is_array()) for (size_t i = 0; i < j.size(); ++i) walk(j[i], at / i);
            else if (j.is_object()) for (auto it = j.begin(); it != j.end(); ++it) walk(*it, at / it.key());
        };
        walk(doc, json::json_pointer());
        REQUIRE(numbers.size() > 100);
        const double extremes[] = {-1.0, 0.0, 1.0, 3.0, 24.0, 255.0, 2147483647.0, 4294967301.0, 1e300, -1e9};
        uint32_t seed = 777;
        auto rnd = [&]() { return seed = seed * 1664525u + 1013904223u; };
        int failed = 0;
        for (int it = 0; it < 400; ++it) {
            json d = doc;
            d[numbers[rnd() % numbers.size()]] = extremes[rnd() % 10];
            auto rf = readGlbFromMemory(makeGlb(d, bin));
            if (!rf) ++failed;
            else CHECK(rf->validate());
        }
        MESSAGE("structured corruptions rejected: " << failed << " of 400");
    }
    // Export of invalid input.
    Motion none;
    CHECK_FALSE(glbBytes(none, mannequin()));
    BodyMesh emptyBody;
    CHECK_FALSE(glbBytes(shortDemo(), emptyBody));
}

TEST_CASE("glTF export follows DESIGN 4.7") {
    Motion m = shortDemo();
    const BodyMesh& body = mannequin();
    auto glb = glbBytes(m, body);
    REQUIRE(glb);
    CHECK(u32(*glb, 0) == 0x46546C67u);
    CHECK(u32(*glb, 8) == glb->size());
    json d;
    std::vector<uint8_t> bin;
    splitGlb(*glb, d, bin);
    CHECK(d["asset"]["generator"] == "Marionette");
    CHECK(d["asset"]["version"] == "2.0");
    const auto rest = body.skeleton.restPositions();
    const json& skin = d["skins"][0];
    REQUIRE(skin["joints"].size() == kNumJoints);
    for (int j = 0; j < kNumJoints; ++j) {
        int n = skin["joints"][j];
        CHECK(d["nodes"][n]["name"] == jointName(j));
        for (int c = 0; c < 3; ++c) CHECK(float(d["nodes"][n]["translation"][c]) == doctest::Approx(body.skeleton.offsets[j][c]));
    }
    // Inverse bind matrices undo the rest globals exactly.
    {
        int a = skin["inverseBindMatrices"];
        int v = d["accessors"][a]["bufferView"];
        size_t off = d["bufferViews"][v]["byteOffset"];
        for (int j = 0; j < kNumJoints; ++j) {
            float M[16];
            std::memcpy(M, bin.data() + off + j * 64, 64);
            CHECK(M[12] + rest[j].x == 0.0f);
            CHECK(M[13] + rest[j].y == 0.0f);
            CHECK(M[14] + rest[j].z == 0.0f);
            CHECK(M[0] == 1.0f);
            CHECK(M[1] == 0.0f);
        }
    }
    // Skinned mesh node at the scene root with identity transform.
    int meshNode = -1;
    for (size_t i = 0; i < d["nodes"].size(); ++i)
        if (d["nodes"][i].contains("mesh")) meshNode = int(i);
    REQUIRE(meshNode >= 0);
    const json& mn = d["nodes"][meshNode];
    CHECK(mn.contains("skin"));
    CHECK_FALSE(mn.contains("translation"));
    CHECK_FALSE(mn.contains("rotation"));
    CHECK_FALSE(mn.contains("matrix"));
    bool atRoot = false;
    for (int n : d["scenes"][0]["nodes"]) atRoot |= n == meshNode;
    CHECK(atRoot);
    // POSITION min/max and animation layout.
    const json& prim = d["meshes"][0]["primitives"][0];
    const json& posAcc = d["accessors"][int(prim["attributes"]["POSITION"])];
    CHECK(posAcc["count"] == body.numVertices());
    CHECK(posAcc.contains("min"));
    CHECK(posAcc.contains("max"));
    const json& anim = d["animations"][0];
    CHECK(anim["channels"].size() == kNumJoints + 1);
    const json& timeAcc = d["accessors"][int(anim["samplers"][0]["input"])];
    CHECK(timeAcc["count"] == m.numFrames());
    CHECK(float(timeAcc["max"][0]) == doctest::Approx(m.duration()));
    for (const auto& v : d["bufferViews"]) CHECK(int(v["byteOffset"]) % 4 == 0);
}

TEST_CASE("glTF round trip keeps world joint positions") {
    Motion m = shortDemo();
    auto path = test::outputDir() / "gltf_roundtrip.glb";
    REQUIRE(writeGlb(m, mannequin(), path));
    auto back = readGlb(path);
    REQUIRE_MESSAGE(back, back.message());
    CHECK(back->fps == 30.0f);
    REQUIRE(back->numFrames() == m.numFrames());
    // The mannequin is bound to the motion's skeleton here: positions must match directly.
    double worst = 0.0;
    for (int f = 0; f < m.numFrames(); ++f) {
        auto a = jointPositions(m.skeleton, m.frames[f]);
        auto b = jointPositions(back->skeleton, back->frames[f]);
        for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, double(glm::length(a[j] - b[j])));
    }
    CHECK(worst < 1e-4);

    // A body with other proportions: the file animates the body's skeleton, root shifted.
    Skeleton tall = m.skeleton;
    for (auto& o : tall.offsets) o *= 1.1f;
    BodyMesh tallBody = buildMannequin(tall);
    auto glb = glbBytes(m, tallBody);
    REQUIRE(glb);
    auto back2 = readGlbFromMemory(*glb);
    REQUIRE_MESSAGE(back2, back2.message());
    worst = 0.0;
    for (int f = 0; f < m.numFrames(); ++f) {
        Pose p = m.frames[f];
        p.root += tallBody.skeleton.offsets[0] - m.skeleton.offsets[0];
        auto a = jointPositions(tallBody.skeleton, p);
        auto b = jointPositions(back2->skeleton, back2->frames[f]);
        for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, double(glm::length(a[j] - b[j])));
    }
    CHECK(worst < 1e-4);

    // Through the extension registry.
    auto p2 = test::outputDir() / "gltf_registry.glb";
    REQUIRE(writeMotionFile(m, p2));
    auto back3 = readMotionFile(p2);
    REQUIRE_MESSAGE(back3, back3.message());
    CHECK(back3->numFrames() == m.numFrames());
}

TEST_CASE("glTF import applies transforms above the pelvis and loose joint names") {
    // As Blender writes it: the skeleton under an armature node that is rotated and moved, and
    // bone names in SMPL-addon style ("L_Hip").
    Motion m = shortDemo();
    auto glb = glbBytes(m, mannequin());
    REQUIRE(glb);
    json d;
    std::vector<uint8_t> bin;
    splitGlb(*glb, d, bin);
    const quat armRot = axisAngle(vec3(0, 1, 0), 0.7f);
    const vec3 armPos(1.0f, 0.0f, -2.0f);
    int arm = int(d["nodes"].size());
    d["nodes"].push_back({{"name", "Armature"}, {"children", json::array({0})},
                          {"rotation", json::array({armRot.x, armRot.y, armRot.z, armRot.w})},
                          {"translation", json::array({armPos.x, armPos.y, armPos.z})}});
    for (auto& n : d["scenes"][0]["nodes"])
        if (n == 0) n = arm;
    d["nodes"][1]["name"] = "L_Hip";
    d["nodes"][2]["name"] = "armature:R_Hip";
    auto back = readGlbFromMemory(makeGlb(d, bin));
    REQUIRE_MESSAGE(back, back.message());
    REQUIRE(back->numFrames() == m.numFrames());
    double worst = 0.0;
    for (int f = 0; f < m.numFrames(); ++f) {
        auto a = jointPositions(m.skeleton, m.frames[f]);
        auto b = jointPositions(back->skeleton, back->frames[f]);
        for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, double(glm::length(armPos + armRot * a[j] - b[j])));
    }
    CHECK(worst < 1e-4);
    // A scaled armature is refused with a clear reason.
    d["nodes"][arm]["scale"] = json::array({0.01, 0.01, 0.01});
    auto scaled = readGlbFromMemory(makeGlb(d, bin));
    CHECK(scaled.code() == Code::Unsupported);
    CHECK(scaled.message().find("scale") != std::string::npos);
}

TEST_CASE("glTF export passes the Khronos validator") {
    std::string root = shell("npm root -g 2>/dev/null");
    std::string nodeVer = shell("node --version 2>/dev/null");
    if (nodeVer.empty() || root.empty() || !std::filesystem::exists(std::filesystem::path(root) / "gltf-validator")) {
        MESSAGE("SKIPPED: node or the gltf-validator npm module is not installed (npm install -g gltf-validator)");
        return;
    }
    auto path = test::outputDir() / "gltf_validate.glb";
    REQUIRE(writeGlb(shortDemo(), mannequin(), path));
    auto script = test::sourceDir() / "tests" / "tools" / "validate_gltf.mjs";
    auto log = test::outputDir() / "gltf_validate.txt";
    std::string cmd = "node '" + script.string() + "' '" + root + "' '" + path.string() + "' > '" + log.string() + "' 2>&1";
    int rc = std::system(cmd.c_str());
    std::ifstream in(log);
    std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    MESSAGE(report);
    CHECK(rc == 0);
    CHECK(report.find("errors=0 warnings=0") != std::string::npos);
}
