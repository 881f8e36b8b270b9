// The built-in mannequin: closed manifold surface, human proportions, symmetry, skin weights that
// stay on their side of the body, and clean deformation when shoulders, elbows, hips and knees bend.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <map>
#include <queue>
#include <unordered_map>

#include "core/body/mannequin.h"
#include "core/body/mannequin_cache.h"
#include "support.h"

using namespace mar;

namespace {

const BodyMesh& mannequin() {
    static const BodyMesh m = buildMannequin();
    return m;
}

uint64_t edgeKey(uint32_t a, uint32_t b) { return static_cast<uint64_t>(a) << 32 | b; }

float weightOf(const BodyMesh& m, size_t v, int joint) {
    float w = 0.0f;
    for (int k = 0; k < 4; ++k)
        if (m.joints[v][k] == joint) w += m.weights[v][k];
    return w;
}

vec3 closestOnSegment(const vec3& p, const vec3& a, const vec3& b) {
    vec3 ab = b - a;
    float l2 = glm::dot(ab, ab);
    float t = l2 > 1e-12f ? std::clamp(glm::dot(p - a, ab) / l2, 0.0f, 1.0f) : 0.0f;
    return a + ab * t;
}

// Bone segments of a pose, extended past the leaf joints (skull, mitten, toes) so that every
// part of the body has a bone inside it. `skin` maps rest points to posed points per joint.
std::vector<std::pair<vec3, vec3>> boneSegments(const Skeleton& s, const JointMatrices& skin) {
    auto J = s.restPositions();
    auto posed = [&](int j, const vec3& rest) { return vec3(skin[j] * vec4(rest, 1.0f)); };
    std::vector<std::pair<vec3, vec3>> seg;
    for (int j = 1; j < kNumJoints; ++j) {
        int p = jointParent(j);
        seg.push_back({posed(p, J[p]), posed(p, J[j])});
    }
    seg.push_back({posed(Head, J[Head]), posed(Head, J[Head] + vec3(0, 0.15f, 0))});
    for (int hand : {LeftHand, RightHand}) {
        vec3 dir = glm::normalize(J[hand] - J[jointParent(hand)]);
        seg.push_back({posed(hand, J[hand]), posed(hand, J[hand] + dir * 0.1f)});
    }
    for (int foot : {LeftFoot, RightFoot}) seg.push_back({posed(foot, J[foot]), posed(foot, J[foot] + vec3(0, 0, 0.1f))});
    return seg;
}

float distanceToBones(const vec3& p, const std::vector<std::pair<vec3, vec3>>& seg, vec3* nearest = nullptr) {
    float best = 1e9f;
    for (const auto& [a, b] : seg) {
        vec3 c = closestOnSegment(p, a, b);
        float d = glm::length(p - c);
        if (d < best) {
            best = d;
            if (nearest) *nearest = c;
        }
    }
    return best;
}

struct DeformReport {
    double flippedFraction = 0.0;
    float maxStretch = 0.0f;
    float maxBoneDistance = 0.0f;
};

// Skins the mannequin into `pose`. A triangle counts as flipped when its normal points away from
// its rest normal carried by the triangle's dominant joint; stretch is the largest posed/rest edge
// length ratio; bone distance is the farthest any vertex lies from the posed bone segments.
DeformReport deform(const BodyMesh& m, const Pose& pose) {
    JointMatrices skin = skinningMatrices(m.skeleton, pose);
    std::vector<vec3> P;
    skinCPU(m, skin, P);
    DeformReport r;
    size_t flipped = 0;
    for (size_t t = 0; t < m.numTriangles(); ++t) {
        uint32_t i[3] = {m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]};
        float w[kNumJoints] = {};
        for (uint32_t v : i)
            for (int k = 0; k < 4; ++k) w[m.joints[v][k]] += m.weights[v][k];
        int dom = static_cast<int>(std::max_element(w, w + kNumJoints) - w);
        vec3 n0 = glm::cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]);
        vec3 n1 = glm::cross(P[i[1]] - P[i[0]], P[i[2]] - P[i[0]]);
        vec3 expect = mat3(skin[dom]) * n0;
        float l = glm::length(expect) * glm::length(n1);
        if (l > 0.0f && glm::dot(expect, n1) / l < -0.2f) ++flipped;
        for (int c = 0; c < 3; ++c) {
            float rest = glm::length(m.positions[i[c]] - m.positions[i[(c + 1) % 3]]);
            float now = glm::length(P[i[c]] - P[i[(c + 1) % 3]]);
            r.maxStretch = std::max(r.maxStretch, now / rest);
        }
    }
    r.flippedFraction = static_cast<double>(flipped) / static_cast<double>(m.numTriangles());
    auto seg = boneSegments(m.skeleton, skin);
    for (const vec3& p : P) r.maxBoneDistance = std::max(r.maxBoneDistance, distanceToBones(p, seg));
    return r;
}

Pose rotated(int joint, const vec3& axis, float degrees) {
    Pose p = Pose::rest(defaultSkeleton());
    p.rot[joint] = axisAngle(axis, deg2rad(degrees));
    return p;
}

}  // namespace

TEST_CASE("mannequin: unusable skeletons fall back to the default body") {
    Skeleton nan = defaultSkeleton();
    nan.offsets[LeftElbow].x = NAN;
    Skeleton flat;  // every offset zero: no height to build on
    Skeleton huge = defaultSkeleton();
    huge.offsets[Spine1].y = 1e6f;
    for (const Skeleton* s : {&nan, &flat, &huge}) {
        BodyMesh m = buildMannequin(*s);
        CHECK(m.validate().isOk());
        CHECK(m.skeleton == defaultSkeleton());
        CHECK(m.numVertices() == mannequin().numVertices());
    }
}

// Build time is a figure of `marionette bench` ("mannequin build").
TEST_CASE("mannequin: size and attributes") {
    BodyMesh m = buildMannequin();
    CHECK(m.name == "mannequin");
    CHECK(m.validate().isOk());
    CHECK(m.skeleton == defaultSkeleton());
    CHECK(m.numVertices() >= 5000);
    CHECK(m.numVertices() <= 15000);
    // Deterministic: a second build is identical.
    const BodyMesh& again = mannequin();
    REQUIRE(again.numVertices() == m.numVertices());
    CHECK(again.indices == m.indices);
    CHECK(std::equal(m.positions.begin(), m.positions.end(), again.positions.begin()));
    CHECK(again.joints == m.joints);
    for (size_t v = 0; v < m.numVertices(); ++v) {
        float wsum = 0.0f;
        for (int k = 0; k < 4; ++k) {
            CHECK(m.weights[v][k] >= 0.0f);
            wsum += m.weights[v][k];
        }
        REQUIRE(std::fabs(wsum - 1.0f) < 1e-4f);
        REQUIRE(std::fabs(glm::length(m.normals[v]) - 1.0f) < 1e-3f);
    }
}

TEST_CASE("mannequin: one closed, consistently oriented genus-0 surface without degenerate triangles") {
    const BodyMesh& m = mannequin();
    std::unordered_map<uint64_t, int> directed;
    directed.reserve(m.indices.size());
    size_t degenerate = 0;
    for (size_t t = 0; t < m.numTriangles(); ++t) {
        uint32_t i[3] = {m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]};
        if (i[0] == i[1] || i[1] == i[2] || i[0] == i[2]) ++degenerate;
        float area = 0.5f * glm::length(glm::cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]));
        if (!(area > 1e-9f)) ++degenerate;
        for (int c = 0; c < 3; ++c) directed[edgeKey(i[c], i[(c + 1) % 3])]++;
    }
    CHECK(degenerate == 0);
    size_t once = 0, unmatched = 0;
    for (const auto& [key, count] : directed) {
        if (count == 1) ++once;
        if (!directed.count((key << 32) | (key >> 32))) ++unmatched;
    }
    // Each directed edge once and its reverse present: every undirected edge has exactly two
    // triangles, traversed in opposite directions.
    CHECK(once == directed.size());
    CHECK(unmatched == 0);
    size_t E = directed.size() / 2;
    long euler = static_cast<long>(m.numVertices()) - static_cast<long>(E) + static_cast<long>(m.numTriangles());
    CHECK(euler == 2);
    // Every vertex's triangle fan is a single disc (no pinched vertices), and the mesh is connected.
    std::vector<std::vector<uint32_t>> nbr(m.numVertices());
    for (size_t t = 0; t < m.numTriangles(); ++t)
        for (int c = 0; c < 3; ++c) nbr[m.indices[3 * t + c]].push_back(m.indices[3 * t + (c + 1) % 3]);
    size_t pinched = 0;
    // Walk each fan: next(a) = b for every triangle (v, a, b); one cycle must cover them all.
    std::vector<std::map<uint32_t, uint32_t>> fan(m.numVertices());
    for (size_t t = 0; t < m.numTriangles(); ++t)
        for (int c = 0; c < 3; ++c) fan[m.indices[3 * t + c]][m.indices[3 * t + (c + 1) % 3]] = m.indices[3 * t + (c + 2) % 3];
    for (size_t v = 0; v < m.numVertices(); ++v) {
        if (fan[v].empty()) {
            ++pinched;
            continue;
        }
        uint32_t start = fan[v].begin()->first, cur = start;
        size_t steps = 0;
        do {
            auto it = fan[v].find(cur);
            if (it == fan[v].end()) break;
            cur = it->second;
            ++steps;
        } while (cur != start && steps <= fan[v].size());
        if (cur != start || steps != fan[v].size()) ++pinched;
    }
    CHECK(pinched == 0);
    std::vector<char> seen(m.numVertices(), 0);
    std::queue<uint32_t> q;
    q.push(0);
    seen[0] = 1;
    size_t reached = 1;
    while (!q.empty()) {
        uint32_t v = q.front();
        q.pop();
        for (uint32_t w : nbr[v])
            if (!seen[w]) {
                seen[w] = 1;
                ++reached;
                q.push(w);
            }
    }
    CHECK(reached == m.numVertices());
}

TEST_CASE("mannequin: human height, soles on the floor, mirror symmetric") {
    const BodyMesh& m = mannequin();
    vec3 lo(1e9f), hi(-1e9f);
    for (const vec3& p : m.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    CHECK(hi.y >= 1.70f);
    CHECK(hi.y <= 1.80f);
    CHECK(std::fabs(lo.y) < 0.01f);
    // T-pose span: fingertips past the hand joints, toes ahead of the foot joints, heels behind ankles.
    auto J = defaultSkeleton().restPositions();
    CHECK(hi.x > J[LeftHand].x + 0.03f);
    CHECK(lo.x < J[RightHand].x - 0.03f);
    CHECK(hi.z > J[LeftFoot].z + 0.06f);
    CHECK(lo.z < J[LeftAnkle].z - 0.03f);
    // Mirror each vertex across x = 0; a vertex must lie within 3 mm of the image.
    const float cell = 0.01f;
    auto key = [&](const vec3& p) {
        auto c = [&](float x) { return static_cast<int64_t>(std::floor(x / cell)) + 1000; };
        return (c(p.x) * 4096 + c(p.y)) * 4096 + c(p.z);
    };
    std::unordered_map<int64_t, std::vector<uint32_t>> grid;
    for (uint32_t v = 0; v < m.numVertices(); ++v) grid[key(m.positions[v])].push_back(v);
    size_t unmatched = 0;
    for (const vec3& p : m.positions) {
        vec3 q(-p.x, p.y, p.z);
        float best = 1e9f;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    auto it = grid.find(key(q + vec3(dx, dy, dz) * cell));
                    if (it == grid.end()) continue;
                    for (uint32_t w : it->second) best = std::min(best, glm::length(m.positions[w] - q));
                }
        if (best > 0.003f) ++unmatched;
    }
    CHECK(unmatched == 0);
}

TEST_CASE("mannequin: normals point outwards") {
    const BodyMesh& m = mannequin();
    JointMatrices identity;
    identity.fill(mat4(1.0f));
    auto seg = boneSegments(m.skeleton, identity);
    double sum = 0.0;
    size_t outward = 0;
    for (size_t v = 0; v < m.numVertices(); ++v) {
        vec3 c;
        distanceToBones(m.positions[v], seg, &c);
        float d = glm::dot(m.normals[v], glm::normalize(m.positions[v] - c));
        sum += d;
        if (d > 0.0f) ++outward;
    }
    CHECK(sum / static_cast<double>(m.numVertices()) > 0.5);
    CHECK(static_cast<double>(outward) / static_cast<double>(m.numVertices()) > 0.97);
}

TEST_CASE("mannequin: skin weights keep to their own limb") {
    const BodyMesh& m = mannequin();
    auto J = m.skeleton.restPositions();
    const int leftLeg[] = {LeftHip, LeftKnee, LeftAnkle, LeftFoot};
    const int rightLeg[] = {RightHip, RightKnee, RightAnkle, RightFoot};
    size_t crossed = 0, headLoose = 0, footLoose = 0, handLoose = 0;
    for (size_t v = 0; v < m.numVertices(); ++v) {
        const vec3& p = m.positions[v];
        if (p.y < J[Pelvis].y) {
            for (int k = 0; k < 4; ++k) {
                if (m.weights[v][k] <= 0.0f) continue;
                int j = m.joints[v][k];
                if (p.x > 0.05f && std::find(std::begin(rightLeg), std::end(rightLeg), j) != std::end(rightLeg)) ++crossed;
                if (p.x < -0.05f && std::find(std::begin(leftLeg), std::end(leftLeg), j) != std::end(leftLeg)) ++crossed;
            }
        }
        // The skull follows the head (and neck); the sole the foot; the mitten the wrist and hand.
        if (p.y > J[Head].y + 0.06f && weightOf(m, v, Head) + weightOf(m, v, Neck) < 0.99f) ++headLoose;
        if (p.y < 0.03f && p.x > 0 && weightOf(m, v, LeftAnkle) + weightOf(m, v, LeftFoot) < 0.95f) ++footLoose;
        if (p.x > J[LeftWrist].x + 0.06f && weightOf(m, v, LeftWrist) + weightOf(m, v, LeftHand) < 0.9f) ++handLoose;
    }
    CHECK(crossed == 0);
    CHECK(headLoose == 0);
    CHECK(footLoose == 0);
    CHECK(handLoose == 0);
    // Torso vertices at the armpit's height but well inside the chest do not follow the arm.
    size_t armpit = 0;
    for (size_t v = 0; v < m.numVertices(); ++v) {
        const vec3& p = m.positions[v];
        if (p.x > 0.0f && p.x < J[LeftShoulder].x - 0.05f && p.y < J[LeftShoulder].y - 0.08f &&
            weightOf(m, v, LeftShoulder) > 0.2f)
            ++armpit;
    }
    CHECK(armpit == 0);
}

TEST_CASE("mannequin: bending shoulders, elbows, hips and knees by 90 degrees stays clean") {
    const BodyMesh& m = mannequin();
    const Skeleton& s = m.skeleton;
    auto J = s.restPositions();
    struct Case {
        const char* name;
        Pose pose;
    };
    std::vector<Case> cases = {
        {"left shoulder down", rotated(LeftShoulder, vec3(0, 0, 1), -90.0f)},
        {"left shoulder forward", rotated(LeftShoulder, vec3(0, 1, 0), -90.0f)},
        {"left elbow", rotated(LeftElbow, vec3(0, 1, 0), -90.0f)},
        {"left hip flexion", rotated(LeftHip, vec3(1, 0, 0), -90.0f)},
        {"left knee", rotated(LeftKnee, vec3(1, 0, 0), 90.0f)},
        {"right shoulder down", rotated(RightShoulder, vec3(0, 0, 1), 90.0f)},
        {"right knee", rotated(RightKnee, vec3(1, 0, 0), 90.0f)},
    };
    // The poses do what their names say (checked by FK, not by sign conventions).
    auto P = [&](int c, int j) { return jointPositions(s, cases[c].pose)[j]; };
    CHECK(P(0, LeftElbow).y < J[LeftShoulder].y - 0.2f);
    CHECK(P(1, LeftElbow).z > J[LeftShoulder].z + 0.2f);
    CHECK(P(2, LeftWrist).z > J[LeftElbow].z + 0.2f);
    CHECK(P(3, LeftKnee).z > J[LeftHip].z + 0.3f);
    CHECK(P(4, LeftAnkle).z < J[LeftKnee].z - 0.3f);
    CHECK(P(5, RightElbow).y < J[RightShoulder].y - 0.2f);
    CHECK(P(6, RightAnkle).z < J[RightKnee].z - 0.3f);

    JointMatrices identity;
    identity.fill(mat4(1.0f));
    auto restSeg = boneSegments(s, identity);
    float restBound = 0.0f;
    for (const vec3& p : m.positions) restBound = std::max(restBound, distanceToBones(p, restSeg));
    for (const Case& c : cases) {
        DeformReport r = deform(m, c.pose);
        INFO(std::string(c.name) << ": flipped " << r.flippedFraction << ", stretch " << r.maxStretch << ", bone distance "
                    << r.maxBoneDistance << " (rest " << restBound << ")");
        CHECK(r.flippedFraction < 0.005);
        CHECK(r.maxStretch < 3.0f);
        CHECK(r.maxBoneDistance < restBound + 0.03f);
    }
    // The rest pose itself is the identity deformation.
    DeformReport rest = deform(m, Pose::rest(s));
    CHECK(rest.flippedFraction == 0.0);
    CHECK(rest.maxStretch == doctest::Approx(1.0f).epsilon(1e-4));
}

TEST_CASE("mannequin: follows the skeleton's size") {
    Skeleton small = defaultSkeleton();
    for (vec3& o : small.offsets) o *= 0.8f;
    BodyMesh m = buildMannequin(small);
    CHECK(m.validate().isOk());
    CHECK(m.skeleton == small);
    CHECK(m.numVertices() >= 5000);
    CHECK(m.numVertices() <= 15000);
    float lo = 1e9f, hi = -1e9f;
    for (const vec3& p : m.positions) {
        lo = std::min(lo, p.y);
        hi = std::max(hi, p.y);
    }
    CHECK(hi - lo == doctest::Approx(0.8f * 1.75f).epsilon(0.03));
    CHECK(std::fabs(lo) < 0.01f);
}

namespace {

Skeleton scaledSkeleton(float k) {
    Skeleton s = defaultSkeleton();
    for (vec3& o : s.offsets) o *= k;
    return s;
}

bool sameMesh(const BodyMesh& a, const BodyMesh& b) {
    return a.name == b.name && a.skeleton == b.skeleton && a.positions == b.positions && a.normals == b.normals &&
           a.indices == b.indices && a.joints == b.joints && a.weights == b.weights;
}

// Sets an environment variable for one scope.
struct EnvScope {
    std::string name;
    std::optional<std::string> old;
    EnvScope(const char* n, const std::string& v) : name(n) {
        if (const char* e = std::getenv(n)) old = e;
        setenv(n, v.c_str(), 1);
    }
    ~EnvScope() { old ? (void)setenv(name.c_str(), old->c_str(), 1) : (void)unsetenv(name.c_str()); }
};

}  // namespace

TEST_CASE("mannequin cache: the binary form round-trips and refuses damaged bytes") {
    const BodyMesh& m = mannequin();
    std::string bytes = encodeBodyMesh(m);
    std::optional<BodyMesh> back = decodeBodyMesh(bytes);
    REQUIRE(back);
    CHECK(sameMesh(*back, m));
    for (size_t cut : {size_t(0), size_t(7), size_t(20), bytes.size() / 2, bytes.size() - 1})
        CHECK_FALSE(decodeBodyMesh(bytes.substr(0, cut)));
    for (size_t at : {size_t(3), size_t(9), bytes.size() / 3, bytes.size() - 3}) {
        std::string bad = bytes;
        bad[at] ^= 0x5a;
        CHECK_FALSE(decodeBodyMesh(bad));
    }
    CHECK_FALSE(decodeBodyMesh(bytes + "x"));
}

TEST_CASE("mannequin cache: a cached body is the meshed body, and a corrupt cache file is rebuilt") {
    namespace fs = std::filesystem;
    fs::path dir = test::outputDir() / "mannequin_cache";
    fs::remove_all(dir);
    EnvScope env("MARIONETTE_CACHE_DIR", dir.string());
    const Skeleton tall = scaledSkeleton(1.07f), short_ = scaledSkeleton(0.93f);
    const fs::path file = dir / mannequinCacheName(tall);

    BodyMesh first = buildMannequin(tall);  // meshes and writes the cache
    REQUIRE(fs::exists(file));
    CHECK(sameMesh(first, meshMannequin(tall)));
    buildMannequin(short_);  // another skeleton: the in-memory copy no longer answers for `tall`
    BodyMesh cached = buildMannequin(tall);
    CHECK(sameMesh(cached, first));

    // Damage the file: the next build for that skeleton meshes again and repairs the file.
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out << "MARBODY1 not a body";
    }
    buildMannequin(short_);
    BodyMesh rebuilt = buildMannequin(tall);
    CHECK(sameMesh(rebuilt, first));
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(decodeBodyMesh(bytes).has_value());
    for (const auto& e : fs::directory_iterator(dir))  // no temp files left behind
        CHECK(e.path().extension() == ".bin");
}

TEST_CASE("mannequin cache: off with MARIONETTE_CACHE_DIR=none, harmless when the folder cannot be made") {
    namespace fs = std::filesystem;
    {
        EnvScope env("MARIONETTE_CACHE_DIR", "none");
        CHECK_FALSE(mannequinCacheDir());
        CHECK(buildMannequin(scaledSkeleton(1.03f)).validate().isOk());
    }
    fs::path blocker = test::outputDir() / "mannequin_cache_blocker";
    fs::remove_all(blocker);
    { std::ofstream(blocker) << "a file where the cache folder would be"; }
    EnvScope env("MARIONETTE_CACHE_DIR", (blocker / "sub").string());
    BodyMesh m = buildMannequin(scaledSkeleton(0.97f));
    CHECK(m.validate().isOk());
    CHECK(fs::is_regular_file(blocker));
}
