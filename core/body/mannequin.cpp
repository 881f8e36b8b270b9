#include "core/body/mannequin.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace mar {
namespace {

// Polynomial smooth minimum: C1, never below min(a,b) - k/4, exact where |a-b| >= k.
inline float smin(float a, float b, float k) {
    float diff = std::fabs(a - b);
    if (diff >= k) return std::min(a, b);  // also covers k <= 0
    float h = (k - diff) / k;
    return std::min(a, b) - h * h * k * 0.25f;
}
float smax(float a, float b, float k) { return -smin(-a, -b, k); }
float smoothstep(float e0, float e1, float x) {
    float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// Primitive groups. Each group is a smooth union of its own primitives; groups blend only into
// the torso (the loft), so mirrored parts never blend with each other and the result is symmetric.
enum Group : int { Torso = 0, TorsoL, TorsoR, HeadGroup, ArmL, ArmR, LegL, LegR, kNumGroups };

struct Prim {
    bool cone = false;
    int joint = 0;      // joint whose transform carries it (skin weights)
    int group = Torso;
    float k = 0.0f;     // blend radius into the group's union so far
    // Ellipsoid: centre, radii along the columns of `axes`.
    vec3 centre{0.0f}, radii{1.0f};
    mat3 axesT{1.0f};   // transpose of the axes: world -> local
    // Round cone: spheres (a, ra) and (b, rb) with their common tangent hull.
    vec3 a{0.0f}, b{0.0f};
    float ra = 0.0f, rb = 0.0f;
    // Derived round-cone terms.
    vec3 axis{1, 0, 0};
    float len = 0.0f, sn = 0.0f, cs = 1.0f;
    vec3 lo{0.0f}, hi{0.0f};  // bounds, expanded by the clamp margin

    float eval(const vec3& p) const {
        if (!cone) {
            // Scaled-distance bound of an ellipsoid: exact on the surface, smooth, ~1-Lipschitz.
            vec3 q = axesT * (p - centre);
            float k0 = glm::length(q / radii);
            float k1 = glm::length(q / (radii * radii));
            if (k1 < 1e-9f) return -std::min(radii.x, std::min(radii.y, radii.z));
            return k0 * (k0 - 1.0f) / k1;
        }
        vec3 d = p - a;
        float x = glm::dot(d, axis);
        float y = std::sqrt(std::max(glm::dot(d, d) - x * x, 0.0f));
        // Along the tangent line of the hull: before sphere a's tangent point, after b's, or between.
        float u = x * cs - y * sn;
        if (u < 0.0f) return std::sqrt(x * x + y * y) - ra;
        if (u > len * cs) return std::sqrt((x - len) * (x - len) + y * y) - rb;
        return x * sn + y * cs - ra;
    }
};

// Torso: a lofted generalised cylinder with elliptical sections whose half-width, half-depth and
// centre vary smoothly with height (cubic Hermite), closed by half-ellipsoid caps.
struct Loft {
    struct Level { float y, a, b, zc; };
    std::vector<Level> lv;
    std::vector<Level> tan;      // d/dy of a, b, zc at each level (y unused)
    float xc = 0.0f, capLo = 0.05f, capHi = 0.05f;
    vec3 lo{0.0f}, hi{0.0f};

    void finish(float margin) {
        size_t n = lv.size();
        tan.assign(n, Level{0, 0, 0, 0});
        for (size_t i = 1; i + 1 < n; ++i) {
            float dy = lv[i + 1].y - lv[i - 1].y;
            tan[i] = Level{0, (lv[i + 1].a - lv[i - 1].a) / dy, (lv[i + 1].b - lv[i - 1].b) / dy, (lv[i + 1].zc - lv[i - 1].zc) / dy};
        }
        float amax = 0.0f, zlo = 1e9f, zhi = -1e9f;
        for (const Level& l : lv) {
            amax = std::max(amax, l.a);
            zlo = std::min(zlo, l.zc - l.b);
            zhi = std::max(zhi, l.zc + l.b);
        }
        lo = vec3(xc - amax, lv.front().y - capLo, zlo) - vec3(margin * 1.5f);
        hi = vec3(xc + amax, lv.back().y + capHi, zhi) + vec3(margin * 1.5f);
    }
    Level at(float y) const {
        size_t i = 0;
        while (i + 2 < lv.size() && y > lv[i + 1].y) ++i;
        const Level &p0 = lv[i], &p1 = lv[i + 1];
        float hgt = p1.y - p0.y;
        float t = std::clamp((y - p0.y) / hgt, 0.0f, 1.0f);
        float t2 = t * t, t3 = t2 * t;
        float h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
        auto herm = [&](float v0, float m0, float v1, float m1) { return h00 * v0 + h10 * hgt * m0 + h01 * v1 + h11 * hgt * m1; };
        return Level{y, herm(p0.a, tan[i].a, p1.a, tan[i + 1].a), herm(p0.b, tan[i].b, p1.b, tan[i + 1].b),
                     herm(p0.zc, tan[i].zc, p1.zc, tan[i + 1].zc)};
    }
    float eval(const vec3& p) const {
        float y = std::clamp(p.y, lv.front().y, lv.back().y);
        Level l = at(y);
        float qy = 0.0f, ry = 1.0f;
        if (p.y < lv.front().y) { qy = p.y - lv.front().y; ry = capLo; }
        if (p.y > lv.back().y) { qy = p.y - lv.back().y; ry = capHi; }
        vec3 q(p.x - xc, qy, p.z - l.zc), r(l.a, ry, l.b);
        float k0 = glm::length(q / r);
        float k1 = glm::length(q / (r * r));
        if (k1 < 1e-9f) return -std::min(l.a, l.b);
        return k0 * (k0 - 1.0f) / k1;
    }
};

struct BodyField {
    Loft torso;
    std::vector<Prim> prims;
    vec3 groupLo[kNumGroups], groupHi[kNumGroups];
    float margin = 0.08f;   // primitive values are clamped to this far from their surface
    float floorY = 0.0f;
    float soleK = 0.01f;
    float torsoK = 0.05f, headK = 0.03f, legKIn = 0.008f, legKOut = 0.04f, armKLow = 0.01f, armKHigh = 0.035f;
    float shoulderY = 1.4f, hipX = 0.085f, pelvisX = 0.0f;
    vec3 boxLo{0.0f}, boxHi{0.0f};

    static bool inside(const vec3& p, const vec3& lo, const vec3& hi) {
        return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
    }
    float loftValue(const vec3& p) const {
        if (!inside(p, torso.lo, torso.hi)) return margin;
        return std::min(torso.eval(p), margin);
    }
    float primValue(const Prim& pr, const vec3& p) const {
        if (!inside(p, pr.lo, pr.hi)) return margin;
        return std::min(pr.eval(p), margin);
    }
    float eval(const vec3& p) const {
        float g[kNumGroups];
        bool started[kNumGroups] = {};
        bool active[kNumGroups];
        for (int i = 0; i < kNumGroups; ++i) {
            g[i] = margin;
            active[i] = inside(p, groupLo[i], groupHi[i]);
        }
        if (active[Torso]) {
            g[Torso] = loftValue(p);
            started[Torso] = true;
        }
        for (const Prim& pr : prims) {
            if (!active[pr.group]) continue;
            float v = primValue(pr, p);
            float& acc = g[pr.group];
            acc = started[pr.group] ? smin(acc, v, pr.k) : v;
            started[pr.group] = true;
        }
        // Limbs blend into the torso, never into each other; the blend is tight between the
        // legs and under the arms so that limbs do not web together.
        float t = std::min(smin(g[Torso], g[TorsoL], torsoK), smin(g[Torso], g[TorsoR], torsoK));
        float d = smin(t, g[HeadGroup], headK);
        float ax = std::fabs(p.x - pelvisX);
        float kLeg = legKIn + (legKOut - legKIn) * smoothstep(0.3f * hipX, 1.1f * hipX, ax);
        float kArm = armKLow + (armKHigh - armKLow) * smoothstep(shoulderY - 0.05f, shoulderY + 0.03f, p.y);
        d = std::min(d, smin(t, g[LegL], kLeg));
        d = std::min(d, smin(t, g[LegR], kLeg));
        d = std::min(d, smin(t, g[ArmL], kArm));
        d = std::min(d, smin(t, g[ArmR], kArm));
        return smax(d, floorY - p.y, soleK);  // flat soles
    }
    // Forward differences from the known value d = eval(p).
    vec3 gradient(const vec3& p, float d, float e) const {
        return vec3(eval(p + vec3(e, 0, 0)) - d, eval(p + vec3(0, e, 0)) - d, eval(p + vec3(0, 0, e)) - d) / e;
    }
};

void finishPrim(Prim& pr, float margin) {
    vec3 ext;
    vec3 c;
    if (pr.cone) {
        vec3 d = pr.b - pr.a;
        pr.len = glm::length(d);
        if (pr.len < 1e-6f || std::fabs(pr.ra - pr.rb) >= pr.len) {
            // Degenerate: one sphere contains the other.
            if (pr.rb > pr.ra) { pr.a = pr.b; pr.ra = pr.rb; }
            pr.b = pr.a; pr.rb = pr.ra; pr.len = 0.0f; pr.axis = vec3(1, 0, 0); pr.sn = 0.0f; pr.cs = 1.0f;
        } else {
            pr.axis = d / pr.len;
            pr.sn = (pr.ra - pr.rb) / pr.len;
            pr.cs = std::sqrt(1.0f - pr.sn * pr.sn);
        }
        vec3 lo = glm::min(pr.a - vec3(pr.ra), pr.b - vec3(pr.rb));
        vec3 hi = glm::max(pr.a + vec3(pr.ra), pr.b + vec3(pr.rb));
        pr.lo = lo - vec3(margin * 1.25f);
        pr.hi = hi + vec3(margin * 1.25f);
        return;
    }
    c = pr.centre;
    mat3 axes = glm::transpose(pr.axesT);
    for (int i = 0; i < 3; ++i)
        ext[i] = std::fabs(axes[0][i]) * pr.radii.x + std::fabs(axes[1][i]) * pr.radii.y + std::fabs(axes[2][i]) * pr.radii.z;
    // The ellipsoid bound underestimates far from elongated shapes; pad generously.
    pr.lo = c - ext - vec3(margin * 1.5f);
    pr.hi = c + ext + vec3(margin * 1.5f);
}

bool usableSkeleton(const Skeleton& s) {
    for (const vec3& o : s.offsets)
        if (!isFinite(o)) return false;
    auto J = s.restPositions();
    for (const vec3& p : J)
        if (!isFinite(p) || glm::length(p - J[0]) > 10.0f) return false;
    float h = J[Head].y - 0.5f * (J[LeftAnkle].y + J[RightAnkle].y);
    return h > 0.3f && h < 5.0f;
}

BodyField makeField(const Skeleton& skel) {
    auto J = skel.restPositions();
    // Proportions scale with the ankle-to-head height of the default 1.75 m skeleton.
    float s = (J[Head].y - 0.5f * (J[LeftAnkle].y + J[RightAnkle].y)) / (1.555f - 0.085f);
    BodyField f;
    f.margin = 0.08f * s;
    f.soleK = 0.012f * s;
    f.torsoK = 0.05f * s;
    f.headK = 0.03f * s;
    f.legKIn = 0.015f * s;
    f.legKOut = 0.05f * s;
    f.armKLow = 0.008f * s;
    f.armKHigh = 0.035f * s;
    f.shoulderY = 0.5f * (J[LeftShoulder].y + J[RightShoulder].y);
    f.hipX = 0.5f * std::fabs(J[LeftHip].x - J[RightHip].x);
    f.pelvisX = J[Pelvis].x;
    f.floorY = std::min(J[LeftFoot].y, J[RightFoot].y) - 0.025f * s;

    auto V = [s](float x, float y, float z) { return vec3(x, y, z) * s; };
    auto ell = [&](int group, int joint, float k, vec3 c, vec3 r, mat3 axes = mat3(1.0f)) {
        Prim p;
        p.group = group; p.joint = joint; p.k = k * s; p.centre = c; p.radii = r; p.axesT = glm::transpose(axes);
        f.prims.push_back(p);
    };
    auto cone = [&](int group, int joint, float k, vec3 a, float ra, vec3 b, float rb) {
        Prim p;
        p.cone = true; p.group = group; p.joint = joint; p.k = k * s;
        p.a = a; p.ra = ra * s; p.b = b; p.rb = rb * s;
        f.prims.push_back(p);
    };

    // Torso: pelvis, abdomen, ribcage, chest, buttocks, trapezius slopes.
    {
        // Heights relative to the pelvis joint: crotch, hips, iliac crest, waist, lower ribs,
        // chest, shoulder line. Half-width a (x), half-depth b (z), section centre zc.
        const float lv[][4] = {{-0.05f, 0.165f, 0.105f, -0.015f},
                               {0.02f, 0.160f, 0.100f, -0.005f},  {0.10f, 0.130f, 0.090f, 0.0f},
                               {0.17f, 0.132f, 0.092f, 0.005f},   {0.27f, 0.152f, 0.108f, 0.016f},
                               {0.36f, 0.168f, 0.114f, 0.008f},     {0.44f, 0.155f, 0.090f, -0.01f}};
        for (const auto& l : lv) f.torso.lv.push_back({J[Pelvis].y + l[0] * s, l[1] * s, l[2] * s, J[Pelvis].z + l[3] * s});
        f.torso.xc = J[Pelvis].x;
        f.torso.capLo = 0.075f * s;
        f.torso.capHi = 0.05f * s;
        f.torso.finish(f.margin);
    }
    for (int side = 0; side < 2; ++side) {
        float sg = side == 0 ? 1.0f : -1.0f;
        int hip = side == 0 ? LeftHip : RightHip;
        int collar = side == 0 ? LeftCollar : RightCollar;
        int shoulder = side == 0 ? LeftShoulder : RightShoulder;
        vec3 hj = J[hip];
        int G = side == 0 ? TorsoL : TorsoR;
        ell(G, Pelvis, 0.0f, vec3(hj.x - sg * 0.02f * s, hj.y + 0.03f * s, hj.z - 0.05f * s), V(0.085f, 0.09f, 0.075f));
        cone(G, collar, 0.04f, vec3(J[Neck].x + sg * 0.02f * s, J[Neck].y - 0.035f * s, J[Neck].z - 0.01f * s), 0.05f,
             J[shoulder] + V(-sg * 0.02f, 0.0f, 0.0f), 0.05f);
    }
    // Neck and head: an ovoid cranium with a narrower face and jaw.
    cone(HeadGroup, Neck, 0.0f, J[Neck] + V(0, -0.04f, -0.005f), 0.06f, J[Head] + V(0, 0.0f, -0.01f), 0.054f);
    ell(HeadGroup, Head, 0.03f, J[Head] + V(0, 0.095f, -0.01f), V(0.078f, 0.10f, 0.098f));
    ell(HeadGroup, Head, 0.04f, J[Head] + V(0, 0.04f, 0.035f), V(0.06f, 0.07f, 0.065f));

    for (int side = 0; side < 2; ++side) {
        float sg = side == 0 ? 1.0f : -1.0f;
        int G = side == 0 ? ArmL : ArmR;
        int sh = side == 0 ? LeftShoulder : RightShoulder, el = side == 0 ? LeftElbow : RightElbow;
        int wr = side == 0 ? LeftWrist : RightWrist, hd = side == 0 ? LeftHand : RightHand;
        ell(G, sh, 0.0f, J[sh] + V(sg * 0.005f, 0.0f, 0.0f), V(0.06f, 0.058f, 0.058f));
        cone(G, sh, 0.03f, J[sh], 0.052f, J[el], 0.040f);
        cone(G, el, 0.025f, J[el], 0.040f, J[wr], 0.027f);
        // Mitten hand: palm and finger block flattened along world Y, thumb towards +Z.
        vec3 u = J[hd] - J[wr];
        u = glm::length(u) > 1e-6f ? glm::normalize(u) : vec3(sg, 0, 0);
        vec3 v = vec3(0, 1, 0) - u * u.y;
        v = glm::length(v) > 1e-6f ? glm::normalize(v) : vec3(0, 0, 1);
        vec3 w = glm::cross(u, v);
        mat3 axes(u, v, w);
        vec3 fwd = w.z >= 0.0f ? w : -w;
        ell(G, wr, 0.025f, J[wr] + u * (0.055f * s), V(0.058f, 0.027f, 0.046f), axes);
        ell(G, hd, 0.025f, J[wr] + u * (0.12f * s), V(0.058f, 0.021f, 0.043f), axes);
        cone(G, wr, 0.02f, J[wr] + (u * 0.03f + fwd * 0.03f - v * 0.008f) * s, 0.017f,
             J[wr] + (u * 0.075f + fwd * 0.05f - v * 0.01f) * s, 0.014f);
    }
    for (int side = 0; side < 2; ++side) {
        float sg = side == 0 ? 1.0f : -1.0f;
        int G = side == 0 ? LegL : LegR;
        int hp = side == 0 ? LeftHip : RightHip, kn = side == 0 ? LeftKnee : RightKnee;
        int an = side == 0 ? LeftAnkle : RightAnkle, ft = side == 0 ? LeftFoot : RightFoot;
        cone(G, hp, 0.0f, J[hp] + V(sg * 0.008f, 0.02f, 0.0f), 0.082f, J[kn] + V(0, 0.02f, 0), 0.054f);
        cone(G, kn, 0.03f, J[kn], 0.055f, J[an] + V(0, 0.01f, 0), 0.034f);
        ell(G, kn, 0.03f, J[kn] + (J[an] - J[kn]) * 0.28f + V(sg * 0.003f, 0, -0.018f), V(0.05f, 0.11f, 0.05f));
        vec3 heel(J[an].x, f.floorY + 0.042f * s, J[an].z - 0.035f * s);
        vec3 ball(J[ft].x + sg * 0.005f * s, f.floorY + 0.03f * s, J[ft].z + 0.02f * s);
        cone(G, an, 0.03f, heel, 0.042f, ball, 0.034f);
        ell(G, ft, 0.03f, J[ft] + V(sg * 0.003f, 0.0f, 0.045f), V(0.045f, 0.027f, 0.055f));
    }

    for (int g = 0; g < kNumGroups; ++g) {
        f.groupLo[g] = vec3(1e9f);
        f.groupHi[g] = vec3(-1e9f);
    }
    f.groupLo[Torso] = f.torso.lo;
    f.groupHi[Torso] = f.torso.hi;
    f.boxLo = f.torso.lo + vec3(f.margin);
    f.boxHi = f.torso.hi - vec3(f.margin);
    for (Prim& p : f.prims) {
        finishPrim(p, f.margin);
        f.groupLo[p.group] = glm::min(f.groupLo[p.group], p.lo);
        f.groupHi[p.group] = glm::max(f.groupHi[p.group], p.hi);
        // The surface lies within the unpadded bounds.
        f.boxLo = glm::min(f.boxLo, p.lo + vec3(f.margin));
        f.boxHi = glm::max(f.boxHi, p.hi - vec3(f.margin));
    }
    f.boxLo.y = std::max(f.boxLo.y, f.floorY - 0.01f * s);
    return f;
}

struct Grid {
    int nx = 0, ny = 0, nz = 0;
    vec3 origin{0.0f};
    float h = 0.0f;
    size_t idx(int i, int j, int k) const { return (static_cast<size_t>(k) * ny + j) * nx + i; }
    vec3 at(int i, int j, int k) const { return origin + vec3(i, j, k) * h; }
};

// Surface nets: one vertex per sign-changing cell, one quad per sign-changing grid edge.
// Quads are counter-clockwise seen from outside.
using Quad = std::array<uint32_t, 4>;

// Corner sign masks of a cube whose inside corners, or outside corners, fall apart into several
// edge-connected pieces: surface nets would pinch two sheets into one vertex there.
std::array<bool, 256> ambiguousMasks() {
    static const int cubeEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    std::array<bool, 256> bad{};
    for (int mask = 0; mask < 256; ++mask) {
        int comp[8];
        for (int c = 0; c < 8; ++c) comp[c] = c;
        auto root = [&](int c) {
            while (comp[c] != c) c = comp[c];
            return c;
        };
        for (const auto& e : cubeEdges)
            if (((mask >> e[0]) & 1) == ((mask >> e[1]) & 1)) comp[root(e[0])] = root(e[1]);
        int pieces[2] = {0, 0};
        for (int c = 0; c < 8; ++c)
            if (root(c) == c) pieces[(mask >> c) & 1]++;
        bad[mask] = pieces[0] > 1 || pieces[1] > 1;
    }
    return bad;
}

void polygonise(const BodyField& f, float h, std::vector<vec3>& pos, std::vector<Quad>& quads) {
    Grid g;
    g.h = h;
    vec3 size = f.boxHi - f.boxLo;
    g.nx = static_cast<int>(std::ceil(size.x / h)) + 5;
    g.ny = static_cast<int>(std::ceil(size.y / h)) + 5;
    g.nz = static_cast<int>(std::ceil(size.z / h)) + 5;
    vec3 centre = 0.5f * (f.boxLo + f.boxHi);
    // Centred grid: a symmetric skeleton gives a symmetric sampling.
    g.origin = centre - 0.5f * h * vec3(g.nx - 1, g.ny - 1, g.nz - 1);
    std::vector<float> val(static_cast<size_t>(g.nx) * g.ny * g.nz);
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                bool border = i == 0 || j == 0 || k == 0 || i == g.nx - 1 || j == g.ny - 1 || k == g.nz - 1;
                val[g.idx(i, j, k)] = border ? f.margin : f.eval(g.at(i, j, k));
            }
    static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    // Where two sheets come within a cell of each other (a near-touching thumb, say), flip the
    // sign of the sample closest to the surface until every cell separates one connected inside
    // from one connected outside: that keeps the mesh manifold.
    const std::array<bool, 256> bad = ambiguousMasks();
    for (int pass = 0; pass < 8; ++pass) {
        bool changed = false;
        for (int k = 1; k + 2 < g.nz; ++k)
            for (int j = 1; j + 2 < g.ny; ++j)
                for (int i = 1; i + 2 < g.nx; ++i) {
                    int mask = 0;
                    size_t best = 0;
                    float bestAbs = 1e30f;
                    for (int c = 0; c < 8; ++c) {
                        size_t id = g.idx(i + corner[c][0], j + corner[c][1], k + corner[c][2]);
                        if (val[id] < 0.0f) mask |= 1 << c;
                        if (std::fabs(val[id]) < bestAbs) {
                            bestAbs = std::fabs(val[id]);
                            best = id;
                        }
                    }
                    if (!bad[static_cast<size_t>(mask)]) continue;
                    val[best] = val[best] < 0.0f ? 1e-6f * h : -1e-6f * h;
                    changed = true;
                }
        if (!changed) break;
    }
    auto in = [&](size_t id) { return val[id] < 0.0f; };
    std::vector<int32_t> cellVert(static_cast<size_t>(g.nx) * g.ny * g.nz, -1);
    static const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (int k = 0; k + 1 < g.nz; ++k)
        for (int j = 0; j + 1 < g.ny; ++j)
            for (int i = 0; i + 1 < g.nx; ++i) {
                float cv[8];
                int mask = 0;
                for (int c = 0; c < 8; ++c) {
                    cv[c] = val[g.idx(i + corner[c][0], j + corner[c][1], k + corner[c][2])];
                    if (cv[c] < 0.0f) mask |= 1 << c;
                }
                if (mask == 0 || mask == 255) continue;
                vec3 sum(0.0f);
                int n = 0;
                for (const auto& e : edges) {
                    bool ia = cv[e[0]] < 0.0f, ib = cv[e[1]] < 0.0f;
                    if (ia == ib) continue;
                    float t = cv[e[0]] / (cv[e[0]] - cv[e[1]]);
                    vec3 pa(corner[e[0]][0], corner[e[0]][1], corner[e[0]][2]);
                    vec3 pb(corner[e[1]][0], corner[e[1]][1], corner[e[1]][2]);
                    sum += pa + (pb - pa) * t;
                    ++n;
                }
                cellVert[g.idx(i, j, k)] = static_cast<int32_t>(pos.size());
                pos.push_back(g.at(i, j, k) + sum / static_cast<float>(n) * h);
            }
    auto quad = [&](size_t c0, size_t c1, size_t c2, size_t c3, bool flip) {
        Quad q = {static_cast<uint32_t>(cellVert[c0]), static_cast<uint32_t>(cellVert[c1]),
                  static_cast<uint32_t>(cellVert[c2]), static_cast<uint32_t>(cellVert[c3])};
        if (flip) std::swap(q[1], q[3]);
        quads.push_back(q);
    };
    for (int k = 1; k + 1 < g.nz; ++k)
        for (int j = 1; j + 1 < g.ny; ++j)
            for (int i = 1; i + 1 < g.nx; ++i) {
                size_t id = g.idx(i, j, k);
                bool a = in(id);
                // Edge along +x: cells around it in the (y, z) plane, counter-clockwise about +x.
                if (a != in(g.idx(i + 1, j, k)))
                    quad(g.idx(i, j - 1, k - 1), g.idx(i, j, k - 1), g.idx(i, j, k), g.idx(i, j - 1, k), !a);
                if (a != in(g.idx(i, j + 1, k)))
                    quad(g.idx(i - 1, j, k - 1), g.idx(i - 1, j, k), g.idx(i, j, k), g.idx(i, j, k - 1), !a);
                if (a != in(g.idx(i, j, k + 1)))
                    quad(g.idx(i - 1, j - 1, k), g.idx(i, j - 1, k), g.idx(i, j, k), g.idx(i - 1, j, k), !a);
            }
}

struct Adjacency {
    std::vector<uint32_t> start, nbr;
    const uint32_t* begin(size_t v) const { return nbr.data() + start[v]; }
    const uint32_t* end(size_t v) const { return nbr.data() + start[v + 1]; }
};

// Vertex neighbours along quad sides (not diagonals), so that mirrored quads give mirrored stencils.
Adjacency buildAdjacency(size_t n, const std::vector<Quad>& quads) {
    std::vector<uint64_t> e;
    e.reserve(quads.size() * 8);
    for (const Quad& q : quads)
        for (int c = 0; c < 4; ++c) {
            uint64_t a = q[c], b = q[(c + 1) % 4];
            e.push_back(a << 32 | b);
            e.push_back(b << 32 | a);
        }
    std::sort(e.begin(), e.end());
    e.erase(std::unique(e.begin(), e.end()), e.end());
    Adjacency adj;
    adj.start.assign(n + 1, 0);
    for (uint64_t x : e) adj.start[(x >> 32) + 1]++;
    for (size_t v = 0; v < n; ++v) adj.start[v + 1] += adj.start[v];
    adj.nbr.resize(e.size());
    for (size_t i = 0; i < e.size(); ++i) adj.nbr[i] = static_cast<uint32_t>(e[i] & 0xffffffffu);
    return adj;
}

// Newton steps onto the zero level set along the field gradient.
vec3 project(const BodyField& f, vec3 p, float e, int steps) {
    for (int it = 0; it < steps; ++it) {
        float d = f.eval(p);
        vec3 gr = f.gradient(p, d, e);
        float g2 = glm::dot(gr, gr);
        if (g2 < 1e-8f) break;
        p -= gr * (d / g2);
    }
    return p;
}

bool isRightLimb(int j) {
    switch (j) {
        case RightHip: case RightKnee: case RightAnkle: case RightFoot: case RightCollar:
        case RightShoulder: case RightElbow: case RightWrist: case RightHand: return true;
        default: return false;
    }
}
bool isLeftLimb(int j) {
    switch (j) {
        case LeftHip: case LeftKnee: case LeftAnkle: case LeftFoot: case LeftCollar:
        case LeftShoulder: case LeftElbow: case LeftWrist: case LeftHand: return true;
        default: return false;
    }
}

void bindWeights(const BodyField& f, const Adjacency& adj, float s, BodyMesh& m) {
    size_t n = m.positions.size();
    auto J = m.skeleton.restPositions();
    // The torso loft is shared by the spine chain: each spine joint owns the height band of its
    // bone, and the loft's distance grows with the height outside that band.
    const int spine[4] = {Pelvis, Spine1, Spine2, Spine3};
    const float bandLo[4] = {-1e9f, J[Spine1].y, J[Spine2].y, J[Spine3].y};
    const float bandHi[4] = {J[Spine1].y, J[Spine2].y, J[Spine3].y, 1e9f};
    const float spineSlope = 0.4f;
    std::vector<std::array<float, kNumJoints>> w(n);
    const float R = 0.03f * s;
    for (size_t v = 0; v < n; ++v) {
        std::array<float, kNumJoints> d;
        d.fill(1e9f);
        const vec3& p = m.positions[v];
        for (const Prim& pr : f.prims) d[pr.joint] = std::min(d[pr.joint], f.primValue(pr, p));
        float dl = f.loftValue(p);
        for (int i = 0; i < 4; ++i) {
            float out = std::max(0.0f, std::max(bandLo[i] - p.y, p.y - bandHi[i]));
            d[spine[i]] = std::min(d[spine[i]], dl + spineSlope * out);
        }
        float dmin = *std::min_element(d.begin(), d.end());
        for (int j = 0; j < kNumJoints; ++j) {
            float t = std::max(0.0f, 1.0f - (d[j] - dmin) / R);
            w[v][j] = t * t;
        }
    }
    // Keep limbs to their own side of the body.
    auto mask = [&](size_t v, std::array<float, kNumJoints>& wv) {
        float x = m.positions[v].x - f.pelvisX;
        for (int j = 0; j < kNumJoints; ++j)
            if ((x > 0.0f && isRightLimb(j)) || (x < 0.0f && isLeftLimb(j))) wv[j] = 0.0f;
    };
    for (size_t v = 0; v < n; ++v) mask(v, w[v]);
    std::vector<std::array<float, kNumJoints>> tmp(n);
    for (int it = 0; it < 12; ++it) {
        for (size_t v = 0; v < n; ++v) {
            std::array<float, kNumJoints> acc{};
            int cnt = 0;
            for (const uint32_t* q = adj.begin(v); q != adj.end(v); ++q, ++cnt)
                for (int j = 0; j < kNumJoints; ++j) acc[j] += w[*q][j];
            for (int j = 0; j < kNumJoints; ++j) tmp[v][j] = cnt ? 0.5f * w[v][j] + 0.5f * acc[j] / cnt : w[v][j];
            mask(v, tmp[v]);
        }
        std::swap(w, tmp);
    }
    m.joints.resize(n);
    m.weights.resize(n);
    for (size_t v = 0; v < n; ++v) {
        int order[kNumJoints];
        for (int j = 0; j < kNumJoints; ++j) order[j] = j;
        std::partial_sort(order, order + 4, order + kNumJoints,
                          [&](int a, int b) { return w[v][a] > w[v][b] || (w[v][a] == w[v][b] && a < b); });
        float sum = 0.0f;
        for (int k = 0; k < 4; ++k) sum += w[v][order[k]];
        for (int k = 0; k < 4; ++k) {
            m.joints[v][k] = static_cast<uint8_t>(order[k]);
            m.weights[v][k] = sum > 0.0f ? w[v][order[k]] / sum : (k == 0 ? 1.0f : 0.0f);
        }
    }
}

}  // namespace

BodyMesh meshMannequin(const Skeleton& skelIn) {
    const Skeleton& skel = usableSkeleton(skelIn) ? skelIn : defaultSkeleton();
    auto J = skel.restPositions();
    float s = (J[Head].y - 0.5f * (J[LeftAnkle].y + J[RightAnkle].y)) / (1.555f - 0.085f);
    BodyField f = makeField(skel);

    BodyMesh m;
    m.name = "mannequin";
    m.skeleton = skel;
    const float h = 0.0155f * s;
    std::vector<Quad> quads;
    polygonise(f, h, m.positions, quads);
    Adjacency adj = buildAdjacency(m.positions.size(), quads);

    // Relax the grid pattern tangentially, pulling every vertex back onto the isosurface.
    const float e = 0.1f * h;
    std::vector<vec3> tmp(m.positions.size());
    const int relax = 4;
    for (int it = 0; it < relax; ++it) {
        for (size_t v = 0; v < m.positions.size(); ++v) {
            vec3 c(0.0f);
            int cnt = 0;
            for (const uint32_t* q = adj.begin(v); q != adj.end(v); ++q, ++cnt) c += m.positions[*q];
            tmp[v] = cnt ? m.positions[v] + 0.5f * (c / static_cast<float>(cnt) - m.positions[v]) : m.positions[v];
            tmp[v] = project(f, tmp[v], e, it == relax - 1 ? 2 : 1);
        }
        std::swap(m.positions, tmp);
    }
    // Split each quad along its shorter diagonal.
    m.indices.reserve(quads.size() * 6);
    for (const Quad& q : quads) {
        const auto& P = m.positions;
        if (glm::length(P[q[0]] - P[q[2]]) <= glm::length(P[q[1]] - P[q[3]]))
            m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        else
            m.indices.insert(m.indices.end(), {q[0], q[1], q[3], q[1], q[2], q[3]});
    }
    m.computeNormals();
    bindWeights(f, adj, s, m);
    return m;
}

}  // namespace mar
