#include "core/io/gltf_export.h"

#include <cmath>
#include <algorithm>
#include <fstream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

namespace mar {
namespace {

using json = nlohmann::json;

constexpr int kFloat = 5126, kUByte = 5121, kUInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// Accumulates the binary chunk and the bufferView/accessor JSON that point into it.
struct GlbBuilder {
    std::vector<uint8_t> bin;
    json bufferViews = json::array();
    json accessors = json::array();

    int addView(const void* data, size_t bytes, int target) {
        while (bin.size() % 4) bin.push_back(0);  // every view starts 4-byte aligned
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
        if (target) v["target"] = target;
        const auto* p = static_cast<const uint8_t*>(data);
        bin.insert(bin.end(), p, p + bytes);
        bufferViews.push_back(v);
        return static_cast<int>(bufferViews.size()) - 1;
    }
    int addAccessor(const void* data, size_t bytes, int target, int componentType, size_t count,
                    const char* type, const json& minV = nullptr, const json& maxV = nullptr) {
        int view = addView(data, bytes, target);
        json a = {{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}};
        if (!minV.is_null()) a["min"] = minV;
        if (!maxV.is_null()) a["max"] = maxV;
        accessors.push_back(a);
        return static_cast<int>(accessors.size()) - 1;
    }
};

json vecJson(const vec3& v) { return json::array({double(v.x), double(v.y), double(v.z)}); }

void putU32(std::vector<uint8_t>& out, uint32_t v) {
    uint8_t b[4] = {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)};
    out.insert(out.end(), b, b + 4);
}

}  // namespace

Result<std::vector<uint8_t>> glbBytes(const Motion& m, const BodyMesh& body) {
    using R = Result<std::vector<uint8_t>>;
    try {
        if (Status s = m.validate(); !s) return R::error(s.code(), "cannot export glTF: " + s.message());
        if (Status s = body.validate(); !s) return R::error(s.code(), "cannot export glTF: body mesh: " + s.message());
        if (body.numVertices() == 0 || body.indices.empty()) return R::error(Code::InvalidArgument, "cannot export glTF: body mesh is empty");
        const size_t nv = body.numVertices();
        const Skeleton& skel = body.skeleton;
        const auto restPos = skel.restPositions();

        GlbBuilder b;
        // ---- mesh ----
        vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        std::vector<float> pos(nv * 3), nrm(nv * 3), wts(nv * 4);
        std::vector<uint8_t> jts(nv * 4);
        for (size_t i = 0; i < nv; ++i) {
            const vec3& p = body.positions[i];
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
            pos[i * 3] = p.x;
            pos[i * 3 + 1] = p.y;
            pos[i * 3 + 2] = p.z;
            vec3 n = i < body.normals.size() ? body.normals[i] : vec3(0, 1, 0);
            float len = glm::length(n);
            n = (std::isfinite(len) && len > 1e-12f) ? n / len : vec3(0, 1, 0);
            nrm[i * 3] = n.x;
            nrm[i * 3 + 1] = n.y;
            nrm[i * 3 + 2] = n.z;
            // Top-4 weights renormalised; unused slots point at joint 0 with weight 0 so no
            // joint index repeats with a non-zero weight.
            const vec4& w = body.weights[i];
            float sum = 0.0f;
            for (int k = 0; k < 4; ++k) sum += std::max(w[k], 0.0f);
            for (int k = 0; k < 4; ++k) {
                float wk = sum > 0.0f ? std::max(w[k], 0.0f) / sum : (k == 0 ? 1.0f : 0.0f);
                uint8_t jk = body.joints[i][k];
                if (jk >= kNumJoints) return R::error(Code::InvalidArgument, "cannot export glTF: joint index out of range in body mesh");
                for (int q = 0; q < k; ++q)
                    if (jts[i * 4 + q] == jk && wts[i * 4 + q] > 0.0f && wk > 0.0f) {
                        wts[i * 4 + q] += wk;  // merge a repeated joint
                        wk = 0.0f;
                    }
                wts[i * 4 + k] = wk;
                jts[i * 4 + k] = wk > 0.0f ? jk : 0;
            }
        }
        int aPos = b.addAccessor(pos.data(), pos.size() * 4, kArrayBuffer, kFloat, nv, "VEC3", vecJson(lo), vecJson(hi));
        int aNrm = b.addAccessor(nrm.data(), nrm.size() * 4, kArrayBuffer, kFloat, nv, "VEC3");
        int aJts = b.addAccessor(jts.data(), jts.size(), kArrayBuffer, kUByte, nv, "VEC4");
        int aWts = b.addAccessor(wts.data(), wts.size() * 4, kArrayBuffer, kFloat, nv, "VEC4");
        std::vector<uint32_t> idx(body.indices.begin(), body.indices.end());
        int aIdx = b.addAccessor(idx.data(), idx.size() * 4, kElementArrayBuffer, kUInt, idx.size(), "SCALAR");

        // Inverse bind matrices: rest globals are translations, so their inverses are exact.
        std::vector<float> ibm(kNumJoints * 16, 0.0f);
        for (int j = 0; j < kNumJoints; ++j) {
            float* M = &ibm[j * 16];  // column-major
            M[0] = M[5] = M[10] = M[15] = 1.0f;
            M[12] = -restPos[j].x;
            M[13] = -restPos[j].y;
            M[14] = -restPos[j].z;
        }
        int aIbm = b.addAccessor(ibm.data(), ibm.size() * 4, 0, kFloat, kNumJoints, "MAT4");

        // ---- animation ----
        const int nf = m.numFrames();
        std::vector<float> times(nf);
        for (int f = 0; f < nf; ++f) times[f] = static_cast<float>(f / double(m.fps));
        int aTime = b.addAccessor(times.data(), times.size() * 4, 0, kFloat, nf, "SCALAR",
                                  json::array({double(times.front())}), json::array({double(times.back())}));
        json samplers = json::array(), channels = json::array();
        for (int j = 0; j < kNumJoints; ++j) {
            std::vector<float> q(nf * 4);
            quat prev(1, 0, 0, 0);
            for (int f = 0; f < nf; ++f) {
                quat r = normalizeSafe(m.frames[f].rot[j]);
                if (f > 0) r = alignSign(r, prev);
                prev = r;
                q[f * 4] = r.x;
                q[f * 4 + 1] = r.y;
                q[f * 4 + 2] = r.z;
                q[f * 4 + 3] = r.w;
            }
            int aRot = b.addAccessor(q.data(), q.size() * 4, 0, kFloat, nf, "VEC4");
            samplers.push_back({{"input", aTime}, {"output", aRot}, {"interpolation", "LINEAR"}});
            channels.push_back({{"sampler", int(samplers.size()) - 1}, {"target", {{"node", j}, {"path", "rotation"}}}});
        }
        {
            const vec3 shift = skel.offsets[0] - m.skeleton.offsets[0];
            std::vector<float> t(nf * 3);
            for (int f = 0; f < nf; ++f) {
                vec3 r = m.frames[f].root + shift;
                t[f * 3] = r.x;
                t[f * 3 + 1] = r.y;
                t[f * 3 + 2] = r.z;
            }
            int aTr = b.addAccessor(t.data(), t.size() * 4, 0, kFloat, nf, "VEC3");
            samplers.push_back({{"input", aTime}, {"output", aTr}, {"interpolation", "LINEAR"}});
            channels.push_back({{"sampler", int(samplers.size()) - 1}, {"target", {{"node", 0}, {"path", "translation"}}}});
        }

        // ---- nodes ----
        json nodes = json::array();
        for (int j = 0; j < kNumJoints; ++j) {
            json n = {{"name", jointName(j)}, {"translation", vecJson(skel.offsets[j])}};
            json children = json::array();
            for (int c = j + 1; c < kNumJoints; ++c)
                if (kJointParents[c] == j) children.push_back(c);
            if (!children.empty()) n["children"] = children;
            nodes.push_back(n);
        }
        const int meshNode = kNumJoints;
        nodes.push_back({{"name", body.name.empty() ? std::string("body") : body.name}, {"mesh", 0}, {"skin", 0}});

        json joints = json::array();
        for (int j = 0; j < kNumJoints; ++j) joints.push_back(j);

        json doc = {
            {"asset", {{"version", "2.0"}, {"generator", "Marionette"}}},
            {"scene", 0},
            {"scenes", json::array({{{"nodes", json::array({meshNode, 0})}}})},
            {"nodes", nodes},
            {"skins", json::array({{{"name", "smpl"}, {"joints", joints}, {"skeleton", 0}, {"inverseBindMatrices", aIbm}}})},
            {"meshes", json::array({{{"name", "body"},
                                     {"primitives", json::array({{{"attributes", {{"POSITION", aPos}, {"NORMAL", aNrm},
                                                                                    {"JOINTS_0", aJts}, {"WEIGHTS_0", aWts}}},
                                                                  {"indices", aIdx},
                                                                  {"material", 0},
                                                                  {"mode", 4}}})}}})},
            {"materials", json::array({{{"name", "mannequin"},
                                        {"pbrMetallicRoughness", {{"baseColorFactor", json::array({0.62, 0.50, 0.38, 1.0})},
                                                                  {"metallicFactor", 0.0},
                                                                  {"roughnessFactor", 0.8}}}}})},
            {"animations", json::array({{{"name", "motion"}, {"samplers", samplers}, {"channels", channels}}})},
        };
        while (b.bin.size() % 4) b.bin.push_back(0);
        doc["buffers"] = json::array({{{"byteLength", b.bin.size()}}});
        doc["bufferViews"] = b.bufferViews;
        doc["accessors"] = b.accessors;

        std::string js = doc.dump();
        while (js.size() % 4) js.push_back(' ');  // GLB pads the JSON chunk with spaces
        const uint64_t total = 12 + 8 + js.size() + 8 + b.bin.size();
        if (total > 0xFFFFFFF0ull) return R::error(Code::OutOfRange, "cannot export glTF: file would exceed 4 GiB");
        std::vector<uint8_t> out;
        out.reserve(total);
        putU32(out, 0x46546C67u);  // "glTF"
        putU32(out, 2);
        putU32(out, static_cast<uint32_t>(total));
        putU32(out, static_cast<uint32_t>(js.size()));
        putU32(out, 0x4E4F534Au);  // "JSON"
        out.insert(out.end(), js.begin(), js.end());
        putU32(out, static_cast<uint32_t>(b.bin.size()));
        putU32(out, 0x004E4942u);  // "BIN\0"
        out.insert(out.end(), b.bin.begin(), b.bin.end());
        return out;
    } catch (const std::exception& e) {
        return R::error(Code::Internal, std::string("cannot export glTF: ") + e.what());
    }
}

Status writeGlb(const Motion& m, const BodyMesh& body, const std::filesystem::path& out) {
    auto bytes = glbBytes(m, body);
    if (!bytes) return bytes.status();
    std::filesystem::path tmp = out;
    tmp += ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) return Status::error(Code::Io, "cannot write '" + out.string() + "': cannot open for writing");
        f.write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
        f.close();
        if (!f) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            return Status::error(Code::Io, "cannot write '" + out.string() + "': write failed");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, out, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        return Status::error(Code::Io, "cannot write '" + out.string() + "': " + ec.message());
    }
    return Status::ok();
}

}  // namespace mar
