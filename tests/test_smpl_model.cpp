// SMPL model loading from synthetic SMPL-format .npz files written by the test itself: a small
// cube at every joint, with J_regressor = mean of each cube's corners, so the expected joints,
// weights and shapes are known independently of the loader.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/body/smpl_model.h"
#include "support.h"

using namespace mar;

namespace {

struct Synth {
    bool f64 = false;          // float64 arrays (as pkl-converted files store them)
    bool compress = false;     // np.savez_compressed
    bool shapedirs = false;
    bool posedirs = false;
    int64_t root = -1;         // kintree root parent: -1 or 4294967295 (as int64 / uint32)
    bool rootAsUInt32 = false;
    bool smplh = false;        // 52 joints: 22 body + 2 × 15 finger joints
    bool insideOut = false;    // clockwise triangles
};

struct Built {
    NpzArchive npz;
    size_t V = 0, J = 0;
    std::vector<int> parent;           // file joint parents
    std::vector<vec3> centres;         // cube centre per file joint (file coordinates)
    std::vector<float> verts;          // V×3
    std::vector<float> weights;        // V×J as written
    std::vector<float> shapedirs;      // V×3×2
    std::vector<float> posedirs;       // V×3×P
};

constexpr float kHalf = 0.03f;

Built buildSynth(const Synth& o) {
    Built b;
    // SMPL-like placement: pelvis near y = 0, feet about 0.95 m below.
    auto rest = defaultSkeleton().restPositions();
    for (int j = 0; j < (o.smplh ? 22 : 24); ++j) {
        b.parent.push_back(jointParent(j));
        b.centres.push_back(rest[static_cast<size_t>(j)] - vec3(0, 0.95f, 0));
    }
    if (o.smplh)
        for (int side = 0; side < 2; ++side) {
            int wrist = side == 0 ? LeftWrist : RightWrist;
            float sx = side == 0 ? 1.0f : -1.0f;
            for (int f = 0; f < 5; ++f)
                for (int k = 0; k < 3; ++k) {
                    b.parent.push_back(k == 0 ? wrist : static_cast<int>(b.parent.size()) - 1);
                    b.centres.push_back(b.centres[static_cast<size_t>(wrist)] + vec3(sx * (0.07f + 0.03f * k), 0.0f, 0.02f * (f - 2)));
                }
        }
    b.J = b.parent.size();
    b.V = b.J * 8;
    const size_t V = b.V, J = b.J;
    std::vector<int32_t> faces;
    for (size_t j = 0; j < J; ++j) {
        size_t base = j * 8;
        for (int c = 0; c < 8; ++c) {
            vec3 p = b.centres[j] + kHalf * vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
            b.verts.insert(b.verts.end(), {p.x, p.y, p.z});
        }
        for (int axis = 0; axis < 3; ++axis)
            for (int s = 0; s < 2; ++s) {
                int u = (axis + 1) % 3, v = (axis + 2) % 3;
                int bit = s << axis;
                int q[4] = {bit, bit | (1 << u), bit | (1 << u) | (1 << v), bit | (1 << v)};
                vec3 n(0.0f);
                n[axis] = s ? 1.0f : -1.0f;
                auto P = [&](int c) { return vec3(b.verts[(base + static_cast<size_t>(c)) * 3], b.verts[(base + static_cast<size_t>(c)) * 3 + 1], b.verts[(base + static_cast<size_t>(c)) * 3 + 2]); };
                if (glm::dot(glm::cross(P(q[1]) - P(q[0]), P(q[2]) - P(q[0])), n) < 0) std::swap(q[1], q[3]);
                for (int t : {0, 1, 2, 0, 2, 3}) faces.push_back(static_cast<int32_t>(base) + q[t]);
            }
    }
    if (o.insideOut)
        for (size_t t = 0; t < faces.size(); t += 3) std::swap(faces[t + 1], faces[t + 2]);
    // Weights: own joint, parent, and three more (so the top-4 cut matters); rows slightly off 1.
    b.weights.assign(V * J, 0.0f);
    for (size_t v = 0; v < V; ++v) {
        size_t j = v / 8;
        float* row = &b.weights[v * J];
        int p = b.parent[j];
        row[j] += 0.6f;
        row[p < 0 ? j : static_cast<size_t>(p)] += 0.25f;
        row[(j + 5) % J] += 0.06f;
        row[(j + 9) % J] += 0.05f;
        row[(j + 13) % J] += 0.04f;
        float scale = 1.0f + 0.002f * static_cast<float>(v % 8);
        for (size_t k = 0; k < J; ++k) row[k] *= scale;
    }
    std::vector<float> jreg(J * V, 0.0f);
    for (size_t j = 0; j < J; ++j)
        for (size_t c = 0; c < 8; ++c) jreg[j * V + j * 8 + c] = 1.0f / 8.0f;

    auto put = [&](const std::string& key, std::vector<size_t> shape, const std::vector<float>& v) {
        if (o.f64) b.npz[key] = NpyArray::fromDoubles(std::move(shape), std::vector<double>(v.begin(), v.end()));
        else b.npz[key] = NpyArray::fromFloats(std::move(shape), v);
    };
    put("v_template", {V, 3}, b.verts);
    put("weights", {V, J}, b.weights);
    put("J_regressor", {J, V}, jreg);
    if (o.f64) {
        std::vector<int64_t> f64faces(faces.begin(), faces.end());
        b.npz["f"] = NpyArray::fromInt64({faces.size() / 3, 3}, f64faces);
    } else {
        b.npz["f"] = NpyArray::fromUInt32({faces.size() / 3, 3}, std::vector<uint32_t>(faces.begin(), faces.end()));
    }
    std::vector<int64_t> kt(2 * J);
    for (size_t j = 0; j < J; ++j) kt[j] = j == 0 ? o.root : b.parent[j], kt[J + j] = static_cast<int64_t>(j);
    if (o.rootAsUInt32) b.npz["kintree_table"] = NpyArray::fromUInt32({2, J}, std::vector<uint32_t>(kt.begin(), kt.end()));
    else b.npz["kintree_table"] = NpyArray::fromInt64({2, J}, kt);
    if (o.shapedirs) {
        b.shapedirs.resize(V * 3 * 2);
        for (size_t v = 0; v < V; ++v)
            for (size_t c = 0; c < 3; ++c) {
                b.shapedirs[(v * 3 + c) * 2 + 0] = c == 0 ? 0.1f * b.verts[v * 3] : 0.0f;     // wider
                b.shapedirs[(v * 3 + c) * 2 + 1] = 0.01f * static_cast<float>((v + c) % 5) - 0.02f;
            }
        put("shapedirs", {V, 3, 2}, b.shapedirs);
    }
    if (o.posedirs) {
        size_t P = (J - 1) * 9;
        b.posedirs.resize(V * 3 * P);
        for (size_t i = 0; i < b.posedirs.size(); ++i) b.posedirs[i] = 0.001f * static_cast<float>(i % 97) - 0.04f;
        put("posedirs", {V, 3, P}, b.posedirs);
    }
    b.npz["gender"] = NpyArray::fromString("neutral");
    return b;
}

Result<SmplModel> loadSynth(const Synth& o, const std::string& file) {
    Built b = buildSynth(o);
    auto path = test::outputDir() / file;
    if (Status st = writeNpz(path, b.npz, o.compress); !st) return st;
    return loadSmplModel(path);
}

// Loads an in-memory variant of the standard synthetic archive after `mutate` edits it.
template <class F>
std::string errorAfter(F mutate) {
    Built b = buildSynth({});
    mutate(b);
    auto r = smplModelFromArchive(b.npz, "bad.npz");
    return r.isOk() ? std::string("(loaded)") : r.message();
}

bool has(const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("SMPL loader rejects bad files and fields, naming the field") {
    CHECK(has(loadSmplModel(test::outputDir() / "no_such_model.npz").message(), "no_such_model"));
    NpzArchive amass;
    amass["poses"] = NpyArray::fromFloats({1, 156}, std::vector<float>(156, 0.0f));
    amass["trans"] = NpyArray::fromFloats({1, 3}, {0, 0, 0});
    CHECK(has(smplModelFromArchive(amass, "m.npz").message(), "motion file"));

    CHECK(has(errorAfter([](Built& b) { b.npz.erase("weights"); }), "missing 'weights'"));
    CHECK(has(errorAfter([](Built& b) { b.npz["v_template"] = NpyArray::fromFloats({b.V * 3 / 2, 2}, b.verts); }), "'v_template' has shape"));
    CHECK(has(errorAfter([](Built& b) { b.npz["v_template"] = NpyArray::fromFloats({3, 3}, std::vector<float>(9, 0.0f)); }), "at least 4"));
    CHECK(has(errorAfter([](Built& b) { b.verts[7] = NAN; b.npz["v_template"] = NpyArray::fromFloats({b.V, 3}, b.verts); }), "'v_template' holds NaN"));
    CHECK(has(errorAfter([](Built& b) {
              for (float& x : b.verts) x *= 100.0f;
              b.npz["v_template"] = NpyArray::fromFloats({b.V, 3}, b.verts);
          }),
          "centimetres"));
    CHECK(has(errorAfter([](Built& b) {
              auto f = b.npz["f"].toInts().value();
              f[10] = static_cast<int64_t>(b.V);
              b.npz["f"] = NpyArray::fromInt64({f.size() / 3, 3}, f);
          }),
          "'f' triangle 3 uses vertex"));
    CHECK(has(errorAfter([](Built& b) {
              auto f = b.npz["f"].toInts().value();
              f[0] = -1;
              b.npz["f"] = NpyArray::fromInt64({f.size() / 3, 3}, f);
          }),
          "'f'"));
    CHECK(has(errorAfter([](Built& b) { b.npz["f"] = NpyArray::fromFloats({1, 3}, {0.0f, 1.5f, 2.0f}); }), "'f' cannot be read"));
    CHECK(has(errorAfter([](Built& b) { b.npz["f"] = NpyArray::fromInt32({2, 2}, {0, 1, 2, 3}); }), "'f' has shape"));
    CHECK(has(errorAfter([](Built& b) {
              for (size_t j = 0; j < b.J; ++j) b.weights[5 * b.J + j] *= 0.5f;
              b.npz["weights"] = NpyArray::fromFloats({b.V, b.J}, b.weights);
          }),
          "'weights' row 5 sums to"));
    CHECK(has(errorAfter([](Built& b) {
              b.weights[3] = INFINITY;
              b.npz["weights"] = NpyArray::fromFloats({b.V, b.J}, b.weights);
          }),
          "'weights' holds NaN"));
    CHECK(has(errorAfter([](Built& b) {
              b.weights[3] = -0.5f;
              b.npz["weights"] = NpyArray::fromFloats({b.V, b.J}, b.weights);
          }),
          "negative"));
    CHECK(has(errorAfter([](Built& b) { b.npz["weights"] = NpyArray::fromFloats({b.V, 12}, std::vector<float>(b.V * 12, 1.0f / 12)); }), "'weights' has shape"));
    CHECK(has(errorAfter([](Built& b) { b.npz["J_regressor"] = NpyArray::fromFloats({b.V, b.J}, std::vector<float>(b.V * b.J, 0.1f)); }), "'J_regressor' has shape"));
    CHECK(has(errorAfter([](Built& b) { b.npz["J_regressor"] = NpyArray::fromFloats({b.J, b.V}, std::vector<float>(b.V * b.J, 0.0f)); }), "all zero"));
    {
        // A pickled scipy sparse matrix, as naive pkl -> npz conversions leave it.
        std::string h = "{'descr': '|O', 'fortran_order': False, 'shape': (), }";
        while ((10 + h.size() + 1) % 64) h += ' ';
        h += '\n';
        std::vector<uint8_t> bytes = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, static_cast<uint8_t>(h.size()), 0};
        bytes.insert(bytes.end(), h.begin(), h.end());
        bytes.insert(bytes.end(), {0x80, 0x02, '.'});
        auto obj = parseNpy(bytes);
        REQUIRE(obj.isOk());
        std::string msg = errorAfter([&](Built& b) { b.npz["J_regressor"] = *obj; });
        CHECK(has(msg, "'J_regressor'"));
        CHECK(has(msg, "pickled"));
        CHECK(has(msg, "toarray"));
        // An unreadable optional member that the loader does not need is harmless.
        CHECK(errorAfter([&](Built& b) { b.npz["bs_style"] = *obj; }) == "(loaded)");
    }
    auto kintree = [](Built& b, std::vector<int64_t> kt, std::vector<size_t> shape) { b.npz["kintree_table"] = NpyArray::fromInt64(std::move(shape), kt); };
    auto smplTree = [](size_t J) {
        std::vector<int64_t> kt(2 * J);
        for (size_t j = 0; j < J; ++j) kt[j] = jointParent(static_cast<int>(j)), kt[J + j] = static_cast<int64_t>(j);
        return kt;
    };
    CHECK(has(errorAfter([&](Built& b) { auto kt = smplTree(24); kt[4] = 2; kintree(b, kt, {2, 24}); }), "not in SMPL order"));
    CHECK(has(errorAfter([&](Built& b) { auto kt = smplTree(24); kt[0] = 5; kintree(b, kt, {2, 24}); }), "root parent"));
    CHECK(has(errorAfter([&](Built& b) { auto kt = smplTree(24); kt[24 + 3] = 7; kintree(b, kt, {2, 24}); }), "row 2"));
    CHECK(has(errorAfter([&](Built& b) { auto kt = smplTree(24); kt[6] = 9; kintree(b, kt, {2, 24}); }), "precede"));
    CHECK(has(errorAfter([&](Built& b) { auto kt = smplTree(23); kintree(b, kt, {2, 23}); }), "'kintree_table' has shape"));
    CHECK(has(errorAfter([&](Built& b) { b.npz["shapedirs"] = NpyArray::fromFloats({b.V, 2, 5}, std::vector<float>(b.V * 10, 0.0f)); }), "'shapedirs'"));
    CHECK(has(errorAfter([&](Built& b) { b.npz["posedirs"] = NpyArray::fromFloats({b.V, 3, 200}, std::vector<float>(b.V * 600, 0.0f)); }), "'posedirs'"));
    {
        // More than 24 joints, none under the wrists: cannot be folded onto SMPL.
        std::string msg = errorAfter([&](Built& b) {
            size_t J = 26;
            std::vector<int64_t> kt(2 * J);
            for (size_t j = 0; j < J; ++j) kt[j] = j < 22 ? jointParent(static_cast<int>(j)) : 15, kt[J + j] = static_cast<int64_t>(j);
            kintree(b, kt, {2, J});
        });
        CHECK(has(msg, "no hand joints"));
    }
}

TEST_CASE("SMPL loader: mesh, grounded skeleton, top-4 normalised weights") {
    for (int variant = 0; variant < 4; ++variant) {
        Synth o;
        o.f64 = variant & 1;
        o.compress = variant & 2;
        o.root = variant < 2 ? -1 : 4294967295LL;
        o.rootAsUInt32 = variant == 3;
        CAPTURE(variant);
        Built b = buildSynth(o);
        auto m = loadSynth(o, "smpl_synth_" + std::to_string(variant) + ".npz");
        REQUIRE_MESSAGE(m.isOk(), m.message());
        CHECK(m->sourceJoints == 24);
        CHECK(m->mesh.numVertices() == 24 * 8);
        CHECK(m->mesh.numTriangles() == 24 * 12);
        CHECK(m->mesh.validate().isOk());
        CHECK(m->gender == "neutral");
        CHECK(m->mesh.name.find("smpl_synth_") == 0);
        CHECK_FALSE(m->hasPosedirs);
        CHECK(m->numBetas == 0);

        // Grounded: lowest vertex on y = 0, everything shifted by the same amount.
        float minY = 1e9f;
        for (const vec3& p : m->mesh.positions) minY = std::min(minY, p.y);
        CHECK(minY == doctest::Approx(0.0f).epsilon(1e-6));
        float expectShift = -(*std::min_element(b.centres.begin(), b.centres.end(), [](vec3 a, vec3 c) { return a.y < c.y; })).y + kHalf;
        CHECK(m->groundShift == doctest::Approx(expectShift).epsilon(1e-5));
        CHECK(m->mesh.positions[17].y == doctest::Approx(b.verts[17 * 3 + 1] + expectShift).epsilon(1e-5));

        // Joints = J_regressor · v_template (the cube centres), shifted; SMPL's parent layout.
        auto joints = m->mesh.skeleton.restPositions();
        for (int j = 0; j < kNumJoints; ++j) {
            CAPTURE(j);
            vec3 want = b.centres[static_cast<size_t>(j)] + vec3(0, expectShift, 0);
            CHECK(glm::length(joints[static_cast<size_t>(j)] - want) < 1e-5f);
        }
        CHECK(joints[Head].y > joints[Pelvis].y);
        CHECK(joints[LeftShoulder].x > 0.0f);  // left = +X, no mirroring

        // Weights: the 4 largest of each row, renormalised, in decreasing order.
        for (size_t v = 0; v < b.V; v += 13) {
            CAPTURE(v);
            std::vector<float> row(b.weights.begin() + static_cast<long>(v * 24), b.weights.begin() + static_cast<long>(v * 24 + 24));
            std::vector<int> order(24);
            std::iota(order.begin(), order.end(), 0);
            std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return row[static_cast<size_t>(a)] > row[static_cast<size_t>(c)]; });
            float top = 0;
            for (int k = 0; k < 4; ++k) top += row[static_cast<size_t>(order[static_cast<size_t>(k)])];
            const vec4& w = m->mesh.weights[v];
            CHECK(w.x + w.y + w.z + w.w == doctest::Approx(1.0f).epsilon(1e-5));
            CHECK(m->mesh.joints[v][0] == order[0]);
            CHECK(m->mesh.joints[v][1] == order[1]);
            CHECK(w.x == doctest::Approx(row[static_cast<size_t>(order[0])] / top).epsilon(1e-4));
            CHECK(w.w == doctest::Approx(row[static_cast<size_t>(order[3])] / top).epsilon(1e-4));
        }
        // Normals point out of each cube (the file's winding is counter-clockwise).
        for (size_t v = 0; v < b.V; v += 7) {
            vec3 c = b.centres[v / 8] + vec3(0, expectShift, 0);
            CHECK(glm::dot(m->mesh.normals[v], m->mesh.positions[v] - c) > 0.0f);
        }
    }
}

TEST_CASE("SMPL loader fixes inside-out winding") {
    Synth o;
    o.insideOut = true;
    auto m = loadSynth(o, "smpl_inside_out.npz");
    REQUIRE_MESSAGE(m.isOk(), m.message());
    Built b = buildSynth(o);
    for (size_t v = 0; v < b.V; v += 5) {
        vec3 c = b.centres[v / 8] + vec3(0, m->groundShift, 0);
        CHECK(glm::dot(m->mesh.normals[v], m->mesh.positions[v] - c) > 0.0f);
    }
}

TEST_CASE("SmplModel::shaped applies shapedirs and re-regresses joints") {
    Synth o;
    o.shapedirs = true;
    o.posedirs = true;
    o.compress = true;
    Built b = buildSynth(o);
    auto m = loadSynth(o, "smpl_shaped.npz");
    REQUIRE_MESSAGE(m.isOk(), m.message());
    REQUIRE(m->numBetas == 2);
    REQUIRE(m->hasPosedirs);
    CHECK(m->posedirs == b.posedirs);

    // betas = 0 reproduces the rest mesh.
    BodyMesh zero = m->shaped({});
    for (size_t v = 0; v < b.V; ++v) CHECK(glm::length(zero.positions[v] - m->mesh.positions[v]) < 1e-6f);

    const std::vector<float> betas = {1.5f, -2.0f, 7.0f /* beyond numBetas: ignored */};
    float shift = 0;
    BodyMesh s = m->shaped(betas, &shift);
    REQUIRE(s.validate().isOk());
    std::vector<vec3> expect(b.V);
    float minY = 1e9f;
    for (size_t v = 0; v < b.V; ++v) {
        for (size_t c = 0; c < 3; ++c)
            expect[v][static_cast<int>(c)] = b.verts[v * 3 + c] + b.shapedirs[(v * 3 + c) * 2] * betas[0] + b.shapedirs[(v * 3 + c) * 2 + 1] * betas[1];
        minY = std::min(minY, expect[v].y);
    }
    CHECK(shift == doctest::Approx(-minY).epsilon(1e-5));
    for (size_t v = 0; v < b.V; ++v) CHECK(glm::length(s.positions[v] - (expect[v] + vec3(0, shift, 0))) < 1e-5f);
    // The shape really moved the body: wider at the hands.
    CHECK(s.skeleton.restPositions()[LeftHand].x > m->mesh.skeleton.restPositions()[LeftHand].x + 0.01f);
    auto joints = s.skeleton.restPositions();
    for (size_t j = 0; j < 24; ++j) {
        vec3 mean(0.0f);
        for (size_t c = 0; c < 8; ++c) mean += expect[j * 8 + c];
        CHECK(glm::length(joints[j] - (mean / 8.0f + vec3(0, shift, 0))) < 1e-5f);
    }
    // Same triangles and skin weights as the rest mesh.
    CHECK(s.indices == m->mesh.indices);
    CHECK(s.weights == m->mesh.weights);
    // Non-finite betas count as zero.
    BodyMesh nan = m->shaped({NAN, NAN});
    CHECK(glm::length(nan.positions[3] - m->mesh.positions[3]) < 1e-6f);
}

TEST_CASE("SMPL+H style models (52 joints) fold hands onto SMPL's 24") {
    Synth o;
    o.smplh = true;
    o.posedirs = true;
    o.f64 = true;
    Built b = buildSynth(o);
    REQUIRE(b.J == 52);
    auto m = loadSynth(o, "smplh_synth.npz");
    REQUIRE_MESSAGE(m.isOk(), m.message());
    CHECK(m->sourceJoints == 52);
    CHECK(m->mesh.numVertices() == 52 * 8);
    CHECK(m->jRegressor.size() == 24 * b.V);

    // Hand joints sit at the mean of the five finger roots.
    auto joints = m->mesh.skeleton.restPositions();
    for (int side = 0; side < 2; ++side) {
        vec3 mean(0.0f);
        for (int f = 0; f < 5; ++f) mean += b.centres[static_cast<size_t>(22 + side * 15 + f * 3)];
        mean /= 5.0f;
        CHECK(glm::length(joints[static_cast<size_t>(side == 0 ? LeftHand : RightHand)] - (mean + vec3(0, m->groundShift, 0))) < 1e-5f);
    }
    // Every finger vertex is driven by the hand joint (and possibly the wrist); the weight that
    // went to finger joints lands on left_hand / right_hand.
    for (size_t v = 22 * 8; v < b.V; ++v) {
        CAPTURE(v);
        bool left = v < (22 + 15) * 8;
        int hand = left ? LeftHand : RightHand;
        float onHand = 0.0f;
        for (int k = 0; k < 4; ++k)
            if (m->mesh.joints[v][static_cast<size_t>(k)] == hand) onHand += m->mesh.weights[v][k];
        CHECK(onHand > 0.6f);
    }
    // Body joints' pose blend shapes are kept, the hand joints' columns are zero.
    REQUIRE(m->hasPosedirs);
    REQUIRE(m->posedirs.size() == b.V * 3 * 207);
    const size_t P = 51 * 9;
    for (size_t r = 0; r < b.V * 3; r += 31) {
        for (size_t c = 0; c < 189; ++c) CHECK(m->posedirs[r * 207 + c] == b.posedirs[r * P + c]);
        for (size_t c = 189; c < 207; ++c) CHECK(m->posedirs[r * 207 + c] == 0.0f);
    }
}
