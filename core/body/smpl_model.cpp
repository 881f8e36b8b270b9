#include "core/body/smpl_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mar {
namespace {

constexpr int kBodyJoints = 22;      // SMPL's joints without the two hand joints
constexpr size_t kMaxVertices = 1u << 22;
constexpr size_t kMaxJoints = 256;
constexpr size_t kMaxBetas = 1024;

std::string listKeys(const NpzArchive& npz) {
    std::string s;
    for (const auto& [k, a] : npz) s += (s.empty() ? "" : ", ") + k;
    return s.empty() ? "nothing" : s;
}

bool allFinite(const std::vector<float>& v) {
    return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

// Reads one float field; `what` names it in errors.
Result<std::vector<float>> floatsOf(const NpyArray& a, const std::string& what) {
    auto v = a.toFloats();
    if (!v) return Result<std::vector<float>>::error("'" + what + "' " + (a.unreadable.empty() ? "cannot be read: " + v.message() : a.unreadable));
    if (!allFinite(*v)) return Result<std::vector<float>>::error("'" + what + "' holds NaN or infinite values");
    return v;
}

// Blend-shape arrays come as V×3×K or flattened (3V)×K; returns K or 0 when the shape fits neither.
size_t blendColumns(const NpyArray& a, size_t V) {
    if (a.ndim() == 3 && a.shape[0] == V && a.shape[1] == 3) return a.shape[2];
    if (a.ndim() == 2 && a.shape[0] == V * 3) return a.shape[1];
    return 0;
}

double signedVolume(const std::vector<vec3>& p, const std::vector<uint32_t>& idx) {
    vec3 c(0.0f);
    for (const vec3& x : p) c += x;
    c /= static_cast<float>(std::max<size_t>(p.size(), 1));
    double vol = 0.0;
    for (size_t t = 0; t + 2 < idx.size(); t += 3)
        vol += static_cast<double>(glm::dot(p[idx[t]] - c, glm::cross(p[idx[t + 1]] - c, p[idx[t + 2]] - c)));
    return vol / 6.0;
}

// Builds the grounded mesh positions and skeleton from V×3 vertices.
void placeOnGround(const SmplModel& m, const std::vector<float>& verts, BodyMesh& mesh, float& shift) {
    size_t V = verts.size() / 3;
    float minY = std::numeric_limits<float>::max();
    for (size_t v = 0; v < V; ++v) minY = std::min(minY, verts[v * 3 + 1]);
    shift = -minY;
    mesh.positions.resize(V);
    for (size_t v = 0; v < V; ++v) mesh.positions[v] = vec3(verts[v * 3], verts[v * 3 + 1] + shift, verts[v * 3 + 2]);
    std::array<vec3, kNumJoints> joints = m.regressJoints(verts);
    for (vec3& j : joints) j.y += shift;
    mesh.skeleton = Skeleton::fromRestPositions(joints);
    mesh.computeNormals();
}

Result<SmplModel> build(const NpzArchive& npz, const std::string& name) {
    using R = Result<SmplModel>;
    const std::string who = "SMPL model '" + name + "': ";
    auto fail = [&](const std::string& msg) { return R::error(who + msg); };
    auto get = [&](const char* key) -> const NpyArray* {
        auto it = npz.find(key);
        return it == npz.end() ? nullptr : &it->second;
    };
    for (const char* key : {"v_template", "f", "weights", "J_regressor", "kintree_table"}) {
        if (get(key)) continue;
        if (get("poses") && get("trans")) return fail("this is a motion file (it has 'poses' and 'trans'), not a body model");
        return fail(std::string("missing '") + key + "' (the archive holds " + listKeys(npz) + ")");
    }
    SmplModel m;

    // ---- v_template
    const NpyArray& vt = *get("v_template");
    if (vt.ndim() != 2 || vt.shape[1] != 3) return fail("'v_template' has shape " + vt.shapeString() + ", expected (V, 3)");
    const size_t V = vt.shape[0];
    if (V < 4) return fail("'v_template' has " + std::to_string(V) + " vertices, at least 4 are needed");
    if (V > kMaxVertices) return fail("'v_template' has " + std::to_string(V) + " vertices, more than " + std::to_string(kMaxVertices));
    auto verts = floatsOf(vt, "v_template");
    if (!verts) return fail(verts.message());
    m.vTemplate = std::move(*verts);
    m.numVertices = static_cast<int>(V);
    float lo = std::numeric_limits<float>::max(), hi = -lo;
    for (size_t v = 0; v < V; ++v) lo = std::min(lo, m.vTemplate[v * 3 + 1]), hi = std::max(hi, m.vTemplate[v * 3 + 1]);
    if (hi - lo > 5.0f) return fail("'v_template' is " + std::to_string(hi - lo) + " units tall; SMPL models are in metres (is it in centimetres?)");

    // ---- kintree_table: parents in row 0, joint ids in row 1
    const NpyArray& kt = *get("kintree_table");
    if (kt.ndim() != 2 || kt.shape[0] != 2 || kt.shape[1] < static_cast<size_t>(kNumJoints) || kt.shape[1] > kMaxJoints)
        return fail("'kintree_table' has shape " + kt.shapeString() + ", expected (2, J) with 24 <= J <= 256");
    const size_t J = kt.shape[1];
    auto tree = kt.toInts();
    if (!tree) return fail("'kintree_table' cannot be read: " + tree.message());
    std::vector<int> parent(J);
    for (size_t j = 0; j < J; ++j) {
        int64_t p = (*tree)[j], id = (*tree)[J + j];
        if (id != static_cast<int64_t>(j)) return fail("'kintree_table' row 2 must list joints 0..J-1 in order (column " + std::to_string(j) + " holds " + std::to_string(id) + ")");
        if (j == 0) {
            if (p != -1 && p != 4294967295LL) return fail("'kintree_table' root parent is " + std::to_string(p) + ", expected -1 or 4294967295");
            parent[0] = -1;
            continue;
        }
        if (p < 0 || p >= static_cast<int64_t>(j)) return fail("'kintree_table' parent of joint " + std::to_string(j) + " is " + std::to_string(p) + "; parents must precede children");
        parent[j] = static_cast<int>(p);
        bool smplJoint = J == static_cast<size_t>(kNumJoints) || j < static_cast<size_t>(kBodyJoints);
        if (smplJoint && parent[j] != jointParent(static_cast<int>(j)))
            return fail("'kintree_table' gives joint " + std::to_string(j) + " (" + jointName(static_cast<int>(j)) + ") parent " +
                        std::to_string(p) + ", but SMPL's is " + std::to_string(jointParent(static_cast<int>(j))) +
                        "; the joints are not in SMPL order");
    }
    m.sourceJoints = static_cast<int>(J);
    // Where each file joint's weight goes, and which joints define the hand positions.
    std::vector<int> fold(J);
    std::vector<size_t> handRoots[2];
    for (size_t j = 0; j < J; ++j) {
        int a = static_cast<int>(j);
        if (J == static_cast<size_t>(kNumJoints)) {
            fold[j] = a;
            continue;
        }
        while (a >= kBodyJoints) a = parent[static_cast<size_t>(a)];
        fold[j] = a == LeftWrist ? LeftHand : a == RightWrist ? RightHand : a;
        if (j >= static_cast<size_t>(kBodyJoints) && (parent[j] == LeftWrist || parent[j] == RightWrist))
            handRoots[parent[j] == LeftWrist ? 0 : 1].push_back(j);
    }
    if (J != static_cast<size_t>(kNumJoints) && (handRoots[0].empty() || handRoots[1].empty()))
        return fail("'kintree_table' has " + std::to_string(J) + " joints but no hand joints under both wrists; cannot map it onto SMPL's 24");

    // ---- J_regressor, reduced to SMPL's 24 rows
    const NpyArray& jr = *get("J_regressor");
    if (!jr.unreadable.empty())
        return fail("'J_regressor' " + jr.unreadable + " (a scipy sparse matrix? save J_regressor.toarray() instead)");
    if (jr.ndim() != 2 || jr.shape[0] != J || jr.shape[1] != V)
        return fail("'J_regressor' has shape " + jr.shapeString() + ", expected (" + std::to_string(J) + ", " + std::to_string(V) + ")");
    auto jrv = floatsOf(jr, "J_regressor");
    if (!jrv) return fail(jrv.message());
    m.jRegressor.assign(static_cast<size_t>(kNumJoints) * V, 0.0f);
    for (size_t j = 0; j < static_cast<size_t>(kNumJoints); ++j) {
        float* row = m.jRegressor.data() + j * V;
        if (J == static_cast<size_t>(kNumJoints) || j < static_cast<size_t>(kBodyJoints)) {
            std::copy_n(jrv->data() + j * V, V, row);
            continue;
        }
        const auto& roots = handRoots[j == static_cast<size_t>(LeftHand) ? 0 : 1];
        for (size_t r : roots)
            for (size_t v = 0; v < V; ++v) row[v] += (*jrv)[r * V + v] / static_cast<float>(roots.size());
    }
    for (size_t j = 0; j < static_cast<size_t>(kNumJoints); ++j) {
        double s = 0.0;
        for (size_t v = 0; v < V; ++v) s += m.jRegressor[j * V + v];
        if (std::fabs(s) < 1e-6) return fail(std::string("'J_regressor' row for ") + jointName(static_cast<int>(j)) + " is all zero");
    }

    // ---- weights: fold to 24 joints, keep the 4 largest, renormalise
    const NpyArray& wa = *get("weights");
    if (wa.ndim() != 2 || wa.shape[0] != V || wa.shape[1] != J)
        return fail("'weights' has shape " + wa.shapeString() + ", expected (" + std::to_string(V) + ", " + std::to_string(J) + ")");
    auto wv = floatsOf(wa, "weights");
    if (!wv) return fail(wv.message());
    m.mesh.joints.resize(V);
    m.mesh.weights.resize(V);
    for (size_t v = 0; v < V; ++v) {
        std::array<float, kNumJoints> w{};
        double sum = 0.0;
        for (size_t j = 0; j < J; ++j) {
            float x = (*wv)[v * J + j];
            if (x < -1e-3f) return fail("'weights' row " + std::to_string(v) + " has a negative weight " + std::to_string(x));
            x = std::max(x, 0.0f);
            w[static_cast<size_t>(fold[j])] += x;
            sum += x;
        }
        if (std::fabs(sum - 1.0) > 0.05) return fail("'weights' row " + std::to_string(v) + " sums to " + std::to_string(sum) + ", expected 1");
        std::array<int, kNumJoints> order;
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w[static_cast<size_t>(a)] > w[static_cast<size_t>(b)]; });
        float top = 0.0f;
        for (int k = 0; k < 4; ++k) top += w[static_cast<size_t>(order[static_cast<size_t>(k)])];
        for (int k = 0; k < 4; ++k) {
            int j = order[static_cast<size_t>(k)];
            float x = w[static_cast<size_t>(j)] / top;
            m.mesh.joints[v][static_cast<size_t>(k)] = static_cast<uint8_t>(x > 0.0f ? j : 0);
            m.mesh.weights[v][k] = x;
        }
    }

    // ---- f: triangles
    const NpyArray& fa = *get("f");
    if (fa.ndim() != 2 || fa.shape[1] != 3 || fa.shape[0] == 0) return fail("'f' has shape " + fa.shapeString() + ", expected (F, 3) with F >= 1");
    auto fv = fa.toInts();
    if (!fv) return fail("'f' cannot be read: " + fv.message());
    m.mesh.indices.resize(fv->size());
    for (size_t i = 0; i < fv->size(); ++i) {
        int64_t x = (*fv)[i];
        if (x < 0 || x >= static_cast<int64_t>(V))
            return fail("'f' triangle " + std::to_string(i / 3) + " uses vertex " + std::to_string(x) + ", outside 0.." + std::to_string(V - 1));
        m.mesh.indices[i] = static_cast<uint32_t>(x);
    }

    // ---- optional blend shapes
    if (const NpyArray* sd = get("shapedirs")) {
        size_t B = blendColumns(*sd, V);
        if (B == 0 || B > kMaxBetas) return fail("'shapedirs' has shape " + sd->shapeString() + ", expected (" + std::to_string(V) + ", 3, B)");
        auto s = floatsOf(*sd, "shapedirs");
        if (!s) return fail(s.message());
        m.shapedirs = std::move(*s);
        m.numBetas = static_cast<int>(B);
    }
    if (const NpyArray* pd = get("posedirs")) {
        size_t P = blendColumns(*pd, V), want = (J - 1) * 9;
        if (P != want) return fail("'posedirs' has shape " + pd->shapeString() + ", expected (" + std::to_string(V) + ", 3, " + std::to_string(want) + ")");
        auto p = floatsOf(*pd, "posedirs");
        if (!p) return fail(p.message());
        if (J == static_cast<size_t>(kNumJoints)) {
            m.posedirs = std::move(*p);
        } else {
            const size_t body = (kBodyJoints - 1) * 9;
            m.posedirs.assign(V * 3 * kSmplPoseDirs, 0.0f);
            for (size_t r = 0; r < V * 3; ++r) std::copy_n(p->data() + r * P, body, m.posedirs.data() + r * kSmplPoseDirs);
        }
        m.hasPosedirs = true;
    }
    if (const NpyArray* g = get("gender")) {
        if (auto s = g->asString()) m.gender = *s;
    }

    // Inside-out meshes (clockwise winding) would shade black; make them counter-clockwise.
    std::vector<vec3> filePos(V);
    for (size_t v = 0; v < V; ++v) filePos[v] = vec3(m.vTemplate[v * 3], m.vTemplate[v * 3 + 1], m.vTemplate[v * 3 + 2]);
    if (signedVolume(filePos, m.mesh.indices) < 0.0)
        for (size_t t = 0; t + 2 < m.mesh.indices.size(); t += 3) std::swap(m.mesh.indices[t + 1], m.mesh.indices[t + 2]);

    m.mesh.name = name;
    placeOnGround(m, m.vTemplate, m.mesh, m.groundShift);
    if (Status st = m.mesh.validate(); !st) return fail(st.message());
    return m;
}

}  // namespace

std::array<vec3, kNumJoints> SmplModel::regressJoints(const std::vector<float>& verts) const {
    std::array<vec3, kNumJoints> out{};
    size_t V = static_cast<size_t>(numVertices);
    if (verts.size() < V * 3 || jRegressor.size() < V * kNumJoints) return out;
    for (size_t j = 0; j < static_cast<size_t>(kNumJoints); ++j) {
        const float* row = jRegressor.data() + j * V;
        double x = 0, y = 0, z = 0;
        for (size_t v = 0; v < V; ++v) {
            if (row[v] == 0.0f) continue;
            x += static_cast<double>(row[v]) * verts[v * 3];
            y += static_cast<double>(row[v]) * verts[v * 3 + 1];
            z += static_cast<double>(row[v]) * verts[v * 3 + 2];
        }
        out[j] = vec3(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
    return out;
}

BodyMesh SmplModel::shaped(const std::vector<float>& betas, float* groundShiftOut) const {
    std::vector<float> verts = vTemplate;
    size_t B = static_cast<size_t>(numBetas);
    size_t nb = std::min(B, betas.size());
    if (nb > 0 && shapedirs.size() == verts.size() * B) {
        for (size_t r = 0; r < verts.size(); ++r) {
            const float* d = shapedirs.data() + r * B;
            double acc = 0.0;
            for (size_t b = 0; b < nb; ++b)
                if (std::isfinite(betas[b])) acc += static_cast<double>(d[b]) * betas[b];
            verts[r] += static_cast<float>(acc);
        }
    }
    BodyMesh out;
    out.name = mesh.name;
    out.indices = mesh.indices;
    out.joints = mesh.joints;
    out.weights = mesh.weights;
    float shift = 0.0f;
    placeOnGround(*this, verts, out, shift);
    if (groundShiftOut) *groundShiftOut = shift;
    return out;
}

Result<SmplModel> smplModelFromArchive(const NpzArchive& npz, const std::string& name) {
    try {
        return build(npz, name);
    } catch (const std::exception& ex) {
        return Result<SmplModel>::error("SMPL model '" + name + "': " + ex.what());
    }
}

Result<SmplModel> loadSmplModel(const std::filesystem::path& path) {
    auto npz = readNpz(path);
    if (!npz) return Result<SmplModel>::error("SMPL model: " + npz.message());
    return smplModelFromArchive(*npz, path.filename().string());
}

}  // namespace mar
