#include "render/soft_renderer.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mar::render {
namespace {

float smoothstep(float e0, float e1, float x) {
    if (e1 <= e0) return x < e0 ? 0.0f : 1.0f;
    float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}
vec3 mix(const vec3& a, const vec3& b, float t) { return a + (b - a) * t; }
float fract(float x) { return x - std::floor(x); }


// shaders/ground.frag gridLine, with fwidth given. Inlined: the spacing is a constant at each call.
[[gnu::always_inline]] inline float gridLine(glm::vec2 p, glm::vec2 fw, float spacing, float width) {
    float best = 0.0f;
    const float inv = 1.0f / spacing;  // exact for the power-of-two spacings used (0.25 m, 1 m): same bits as dividing
    for (int k = 0; k < 2; ++k) {
        float g = std::abs(fract(p[k] * inv - 0.5f) - 0.5f) * spacing;
        const float edge = fw[k] * width;
        if (edge > 0.0f && g >= edge) continue;  // off the line: the term below is exactly 0
        best = std::max(best, 1.0f - smoothstep(0.0f, edge, g));
    }
    return best;
}

// shaders/ground.frag boneShadow.
float boneShadow(glm::vec2 p, const vec3& a, const vec3& b, float r) {
    glm::vec2 ab(b.x - a.x, b.z - a.z);
    float t = std::clamp(glm::dot(p - glm::vec2(a.x, a.z), ab) / std::max(glm::dot(ab, ab), 1e-6f), 0.0f, 1.0f);
    vec3 q = a + (b - a) * t;
    float h = std::max(q.y, 0.0f);
    float d = glm::length(p - glm::vec2(q.x, q.z));
    float spread = r + 0.35f * h + 0.02f;
    if (d >= spread) return 0.0f;  // outside the footprint: the falloff below is exactly 0
    float strength = std::exp(-2.2f * h);
    return strength * (1.0f - smoothstep(0.0f, spread, d)) * (0.55f + 0.45f * (1.0f - smoothstep(0.0f, r + 0.1f, d)));
}

// shaders/body.frag: the mannequin material, returns sRGB.
vec3 shadeBody(vec3 n, const vec3& worldPos, const vec3& eye, const vec3& base) {
    n = glm::normalize(n);
    vec3 v = glm::normalize(eye - worldPos);
    if (glm::dot(n, v) < 0.0f) n = -n;
    static const vec3 keyDir = glm::normalize(vec3(0.55f, 0.8f, 0.65f));
    static const vec3 fillDir = glm::normalize(vec3(-0.7f, 0.35f, 0.45f));
    static const vec3 rimDir = glm::normalize(vec3(-0.2f, 0.5f, -0.9f));
    const vec3 keyCol = vec3(1.0f, 0.95f, 0.88f) * 1.6f;
    const vec3 fillCol = vec3(0.65f, 0.75f, 1.0f) * 0.55f;
    const vec3 rimCol = vec3(0.9f);
    float hemi = 0.5f + 0.5f * n.y;
    vec3 ambient = mix(vec3(0.10f, 0.09f, 0.08f), vec3(0.30f, 0.34f, 0.40f), hemi);
    float ao = 0.55f + 0.45f * smoothstep(0.0f, 0.5f, worldPos.y);
    vec3 col = base * ambient * ao;
    col += base * keyCol * std::max(glm::dot(n, keyDir), 0.0f);
    col += base * fillCol * std::max(glm::dot(n, fillDir), 0.0f);
    vec3 h = glm::normalize(keyDir + v);
    col += keyCol * 0.18f * std::pow(std::max(glm::dot(n, h), 0.0f), 48.0f);
    float rim = std::pow(1.0f - std::max(glm::dot(n, v), 0.0f), 3.0f);
    col += rimCol * rim * std::max(glm::dot(n, rimDir) + 0.35f, 0.0f) * 0.45f;
    col *= 0.8f;
    for (int k = 0; k < 3; ++k) col[k] = std::pow(std::clamp(col[k], 0.0f, 1.0f), 1.0f / 2.2f);
    return col;
}

}  // namespace

Result<int> SoftRenderer::addMesh(const BodyMesh& mesh) {
    if (Status s = mesh.validate(); !s) return s;
    Mesh m{mesh, std::vector<int>(mesh.numVertices())};
    for (size_t i = 0; i < m.part.size(); ++i) {
        int best = 0;
        for (int k = 0; k < 4; ++k)
            if (mesh.weights[i][k] > mesh.weights[i][best]) best = k;
        m.part[i] = static_cast<int>(partOfJoint(mesh.joints[i][best]));
    }
    // Closed and consistently wound: each directed edge a->b has its reverse b->a, so a hash summed
    // over directed edges equals the sum over reversed ones (two hashes against a chance match).
    // Outward: the enclosed signed volume is positive.
    uint64_t fwd[2] = {0, 0}, rev[2] = {0, 0};
    auto mixh = [](uint64_t a, uint64_t b, uint64_t k) {
        uint64_t x = (a * 0x9E3779B97F4A7C15ull) ^ (b + k) * 0xC2B2AE3D27D4EB4Full;
        x ^= x >> 31, x *= 0xBF58476D1CE4E5B9ull, x ^= x >> 29;
        return x;
    };
    double volume = 0.0;
    const auto& idx = mesh.indices;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        for (int k = 0; k < 3; ++k) {
            const uint64_t a = idx[t + k], b = idx[t + (k + 1) % 3];
            for (int h = 0; h < 2; ++h) fwd[h] += mixh(a, b, h), rev[h] += mixh(b, a, h);
        }
        const vec3 &p0 = mesh.positions[idx[t]], &p1 = mesh.positions[idx[t + 1]], &p2 = mesh.positions[idx[t + 2]];
        volume += static_cast<double>(glm::dot(p0, glm::cross(p1, p2)));
    }
    m.closedOutward = idx.size() >= 12 && fwd[0] == rev[0] && fwd[1] == rev[1] && volume > 0.0;
    meshes_.push_back(std::make_shared<const Mesh>(std::move(m)));
    return static_cast<int>(meshes_.size() - 1);
}

Image SoftRenderer::render(const Scene& s, int W, int H) {
    if (W <= 0 || H <= 0) return {};
    Image img(W, H);
    renderInto(s, W, H, img, 0, 0);
    return img;
}

void SoftRenderer::renderInto(const Scene& s, int W, int H, Image& dst, int ox, int oy) {
    if (W <= 0 || H <= 0 || ox < 0 || oy < 0 || ox + W > dst.width || oy + H > dst.height) return;
    const size_t npx = static_cast<size_t>(W) * H;
    depth_.assign(npx, 1.0f);
    color_.resize(npx * 4);
    const float aspect = static_cast<float>(W) / static_cast<float>(H);
    const mat4 vp = s.camera.viewProjection(aspect);
    const vec3 eye = s.camera.eye();
    auto px = [&](int x, int y) { return &color_[(static_cast<size_t>(y) * W + x) * 4]; };  // y from the bottom


    // Ground: the 120 m quad at y = 0 is found per pixel by intersecting its view ray with the
    // plane, which is exactly the perspective-correct interpolation GL does.
    const ShadowCapsules caps = shadowCapsules(s);
    const std::vector<vec3>&a = caps.a, &b = caps.b;
    const std::vector<float>& r = caps.r;
    glm::vec2 shadowC(0.0f);
    float shadowR = -1.0f;
    if (s.shadow && !a.empty()) {
        glm::vec2 lo(1e9f), hi(-1e9f);
        float reach = 0.0f;
        for (size_t i = 0; i < a.size(); ++i)
            for (const vec3& q : {a[i], b[i]}) {
                lo = glm::min(lo, glm::vec2(q.x, q.z));
                hi = glm::max(hi, glm::vec2(q.x, q.z));
                reach = std::max(reach, r[i] + 0.35f * std::max(q.y, 0.0f) + 0.1f);
            }
        shadowC = 0.5f * (lo + hi);
        shadowR = 0.5f * glm::length(hi - lo) + reach;
    }
    // Each capsule's footprint box on the ground: boneShadow is exactly 0 outside it (its spread is
    // largest at the higher end), so the per-pixel loop skips most capsules with four compares.
    std::vector<glm::vec4> boxes(a.size());
    for (size_t i = 0; i < a.size(); ++i) {
        const float spread = r[i] + 0.35f * std::max({a[i].y, b[i].y, 0.0f}) + 0.02f;
        boxes[i] = glm::vec4(std::min(a[i].x, b[i].x) - spread, std::min(a[i].z, b[i].z) - spread, std::max(a[i].x, b[i].x) + spread,
                             std::max(a[i].z, b[i].z) + spread);
    }
    // The ground plane y = 0 seen through the camera is a homography: (u, v, 1) ~ G (nx, ny, 1) from
    // normalised device coordinates to ground coordinates (x, z), with the last component 1/w_clip.
    // So u*S, v*S, S and the NDC depth are affine in the window position and are stepped along each
    // row: one division per pixel instead of unprojecting a ray (GL interpolates the same way).
    const glm::mat3 hom(vec3(vp[0][0], vp[0][1], vp[0][3]), vec3(vp[2][0], vp[2][1], vp[2][3]), vec3(vp[3][0], vp[3][1], vp[3][3]));
    const glm::mat3 g = glm::inverse(hom);
    // Per window x and y: the affine coefficients of (U, V, S) and of the NDC depth Z = m20 U + m22 V + m23 S.
    const vec3 gx = g[0] * (2.0f / W), gy = g[1] * (2.0f / H), g0 = g[2] - g[0] - g[1];
    const vec3 zrow(vp[0][2], vp[2][2], vp[3][2]);
    struct GroundPt {
        float u, v, depth;
        bool ok;
    };
    auto hit = [&](const vec3& a, float wx) {
        const vec3 q = a + gx * wx;  // (U, V, S) at this pixel
        GroundPt r{0.0f, 0.0f, 1.0f, false};
        if (q.z <= 1e-12f) return r;  // behind the eye or on the horizon
        const float iS = 1.0f / q.z;
        r.u = q.x * iS, r.v = q.y * iS;
        const float zn = glm::dot(zrow, q);  // NDC depth
        r.depth = 0.5f * zn + 0.5f;
        r.ok = zn >= -1.0f && zn <= 1.0f && std::abs(r.u) <= 60.0f && std::abs(r.v) <= 60.0f;
        return r;
    };
    // Background gradient (drawn without depth), as ground.frag with uBackground. A row whose end
    // pixels both hit the ground is all ground (along a row each test in hit() holds on one
    // interval), so its gradient is skipped; a pixel of such a row that the ground still misses
    // gets its gradient in the ground loop.
    auto sky = [&](int x, int y) {
        const vec3 c = mix(s.skyBottom, s.skyTop, smoothstep(0.0f, 1.0f, (y + 0.5f) / H));
        float* p = px(x, y);
        p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 1.0f;
    };
    std::vector<uint8_t> skyLater(static_cast<size_t>(H), 0);
    for (int y = 0; y < H; ++y) {
        const vec3 row = g0 + gy * (y + 0.5f) + gx * 0.5f;
        if (hit(row, 0.0f).ok && hit(row, static_cast<float>(W - 1)).ok) {
            skyLater[y] = 1;
            continue;
        }
        vec3 c = mix(s.skyBottom, s.skyTop, smoothstep(0.0f, 1.0f, (y + 0.5f) / H));
        for (int x = 0; x < W; ++x) {
            float* p = px(x, y);
            p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 1.0f;
        }
    }
    const glm::vec2 center(s.camera.target.x, s.camera.target.z);
    std::vector<int> near;  // the capsules whose footprint box meets the current run of quads
    near.reserve(a.size());
    auto shadeGround = [&](int x, int y, const GroundPt& w, glm::vec2 fw) {
        glm::vec2 p(w.u, w.v);
        vec3 col = s.floor;
        // The fade is exactly 0 nearer than 4 m and exactly 1 beyond 14 m: the square root and the
        // smoothstep only in between (sqrt is correctly rounded, so the comparisons agree).
        const glm::vec2 dc = p - center;
        const float d2 = glm::dot(dc, dc);
        const float fade = d2 < 16.0f ? 0.0f : d2 >= 196.0f ? 1.0f : smoothstep(4.0f, 14.0f, std::sqrt(d2));
        if (fade >= 1.0f) col = s.skyBottom;  // fully faded into the horizon: grid and shadow unseen
        else if (s.grid) {
            float minor = gridLine(p, fw, 0.25f, 1.0f);
            float major = gridLine(p, fw, 1.0f, 1.5f);
            // A zero weight leaves the colour exactly as it is (a + (b - a) * 0 = a), so most pixels,
            // away from every line and axis, skip the blends and smoothsteps.
            if (minor > 0.0f) col = mix(col, col * 0.86f, minor * 0.6f);
            if (major > 0.0f) col = mix(col, col * 0.72f, major * 0.8f);
            const float axW = fw.y * 1.5f, azW = fw.x * 1.5f;
            if (p.x >= 0.0f && !(axW > 0.0f && std::abs(p.y) >= axW)) {
                float ax = 1.0f - smoothstep(0.0f, axW, std::abs(p.y));
                col = mix(col, vec3(0.62f, 0.33f, 0.30f), ax * 0.7f);
            }
            if (p.y >= 0.0f && !(azW > 0.0f && std::abs(p.x) >= azW)) {
                float az = 1.0f - smoothstep(0.0f, azW, std::abs(p.x));
                col = mix(col, vec3(0.30f, 0.40f, 0.62f), az * 0.7f);
            }
        }
        if (fade < 1.0f && shadowR > 0.0f && !near.empty() && glm::length(p - shadowC) < shadowR) {
            float occ = 0.0f;
            for (int i : near)
                if (p.x > boxes[i].x && p.y > boxes[i].y && p.x < boxes[i].z && p.y < boxes[i].w) occ = std::max(occ, boneShadow(p, a[i], b[i], r[i]));
            col *= 1.0f - 0.7f * std::clamp(occ, 0.0f, 1.0f);
        }
        if (fade > 0.0f) col = mix(col, s.skyBottom, fade);
        float* o = px(x, y);
        o[0] = col.r, o[1] = col.g, o[2] = col.b, o[3] = 1.0f;
        depth_[static_cast<size_t>(y) * W + x] = w.depth;
    };
    // Shaded in 2x2 quads: fwidth comes from the differences inside a quad, as a GPU derives it.
    // Quads go in runs of kRun pixels; a run's capsule list is those whose box meets the bounding
    // box of the run's ground points (a projective map keeps the run's corners as its extremes).
    constexpr int kRun = 32;
    for (int qy = 0; qy < H; qy += 2) {
        const vec3 row0 = g0 + gy * (qy + 0.5f) + gx * 0.5f, row1 = g0 + gy * (qy + 1.5f) + gx * 0.5f;
        for (int rx = 0; rx < W; rx += kRun) {
            const int rEnd = std::min(W, rx + kRun);
            near.clear();
            if (shadowR > 0.0f) {
                glm::vec2 lo(1e30f), hi(-1e30f);
                bool bounded = true;
                for (const vec3* rw : {&row0, &row1})
                    for (float wx : {static_cast<float>(rx), static_cast<float>(rEnd - 1)}) {
                        const vec3 q = *rw + gx * wx;
                        if (q.z <= 1e-12f) bounded = false;
                        else lo = glm::min(lo, glm::vec2(q.x, q.y) / q.z), hi = glm::max(hi, glm::vec2(q.x, q.y) / q.z);
                    }
                const float pad = 1e-3f;  // rounding between the corner and the per-pixel divisions
                for (size_t i = 0; i < a.size(); ++i)
                    if (!bounded || (boxes[i].x < hi.x + pad && boxes[i].z > lo.x - pad && boxes[i].y < hi.y + pad && boxes[i].w > lo.y - pad))
                        near.push_back(static_cast<int>(i));
            }
            for (int qx = rx; qx < rEnd; qx += 2) {
                GroundPt w[4];
                for (int k = 0; k < 4; ++k) w[k] = hit(k >> 1 ? row1 : row0, static_cast<float>(qx + (k & 1)));
                if (!w[0].ok && !w[1].ok && !w[2].ok && !w[3].ok) {
                    for (int k = 0; k < 4; ++k) {
                        const int x = qx + (k & 1), y = qy + (k >> 1);
                        if (x < W && y < H && skyLater[y]) sky(x, y);
                    }
                    continue;
                }
                glm::vec2 fw(1e3f);
                if (w[0].ok && w[1].ok && w[2].ok)
                    fw = glm::abs(glm::vec2(w[1].u - w[0].u, w[1].v - w[0].v)) + glm::abs(glm::vec2(w[2].u - w[0].u, w[2].v - w[0].v));
                for (int k = 0; k < 4; ++k) {
                    int x = qx + (k & 1), y = qy + (k >> 1);
                    if (x >= W || y >= H) continue;
                    if (w[k].ok) shadeGround(x, y, w[k], fw);
                    else if (skyLater[y]) sky(x, y);
                }
            }
        }
    }

    // Bodies: skinned on the CPU, rasterised with perspective-correct attributes. Opaque bodies go
    // through a visibility buffer: rasterising stores each pixel's nearest triangle and its
    // barycentrics, and only the survivors are shaded afterwards, once per pixel (the mesh is
    // two-sided, so about half the fragments that passed the depth test were shaded and then
    // covered). The last fragment to pass wins, as before, so the image is the same. Ghosts follow,
    // blended in draw order without writing depth.
    skinned_.resize(s.bodies.size());
    int bx0 = W, by0 = H, bx1 = -1, by1 = -1;  // pixels the opaque bodies may cover
    for (size_t bi = 0; bi < s.bodies.size(); ++bi) {
        const BodyDraw& d = s.bodies[bi];
        if (d.mesh < 0 || d.mesh >= static_cast<int>(meshes_.size())) continue;
        const Mesh& m = *meshes_[d.mesh];
        Skinned& sk = skinned_[bi];
        const size_t nv = m.mesh.positions.size();
        sk.pos.resize(nv);
        sk.nrm.resize(nv);
        sk.clip.resize(nv);
        for (size_t v = 0; v < nv; ++v) {
            const auto& jw = m.mesh.joints[v];
            const vec4& wt = m.mesh.weights[v];
            mat4 k = d.skin[jw[0]] * wt.x + d.skin[jw[1]] * wt.y + d.skin[jw[2]] * wt.z + d.skin[jw[3]] * wt.w;
            sk.pos[v] = vec3(k * vec4(m.mesh.positions[v], 1.0f));
            sk.nrm[v] = mat3(k) * m.mesh.normals[v];
            sk.clip[v] = vp * vec4(sk.pos[v], 1.0f);
        }
        if (d.alpha < 0.99f) continue;
        for (const vec4& c : sk.clip) {
            if (c.w <= 1e-6f) continue;  // such triangles are not drawn
            const float sx = (c.x / c.w * 0.5f + 0.5f) * W, sy = (c.y / c.w * 0.5f + 0.5f) * H;
            bx0 = std::min(bx0, static_cast<int>(std::floor(sx)) - 1), bx1 = std::max(bx1, static_cast<int>(std::ceil(sx)) + 1);
            by0 = std::min(by0, static_cast<int>(std::floor(sy)) - 1), by1 = std::max(by1, static_cast<int>(std::ceil(sy)) + 1);
        }
    }
    bx0 = std::max(bx0, 0), by0 = std::max(by0, 0), bx1 = std::min(bx1, W - 1), by1 = std::min(by1, H - 1);
    if (bx0 <= bx1 && by0 <= by1) {
        frags_.resize(npx);
        for (int y = by0; y <= by1; ++y)
            for (int x = bx0; x <= bx1; ++x) frags_[static_cast<size_t>(y) * W + x].body = -1;
    }
    auto drawBody = [&](size_t bi) {
        const BodyDraw& d = s.bodies[bi];
        if (d.mesh < 0 || d.mesh >= static_cast<int>(meshes_.size())) return;
        const Mesh& m = *meshes_[d.mesh];
        const Skinned& sk = skinned_[bi];
        const std::vector<vec4>& clip = sk.clip;
        const bool blend = d.alpha < 0.99f;
        const auto& idx = m.mesh.indices;
        for (size_t t = 0; t + 2 < idx.size(); t += 3) {
            const uint32_t i[3] = {idx[t], idx[t + 1], idx[t + 2]};
            float sx[3], sy[3], sz[3], iw[3];
            bool inside = true;
            for (int k = 0; k < 3; ++k) {
                const vec4& c = clip[i[k]];
                if (c.w <= 1e-6f || c.z < -c.w) inside = false;  // crosses the near plane: the framed camera never needs it
                iw[k] = 1.0f / c.w;
                sx[k] = (c.x * iw[k] * 0.5f + 0.5f) * W;
                sy[k] = (c.y * iw[k] * 0.5f + 0.5f) * H;
                sz[k] = c.z * iw[k] * 0.5f + 0.5f;
            }
            if (!inside) continue;
            float area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
            if (std::abs(area) < 1e-12f) continue;
            if (!blend && m.closedOutward && area < 0.0f) continue;  // a back face of a closed body: covered by its front
            int x0 = std::max(0, static_cast<int>(std::floor(std::min({sx[0], sx[1], sx[2]}))));
            int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({sx[0], sx[1], sx[2]}))));
            int y0 = std::max(0, static_cast<int>(std::floor(std::min({sy[0], sy[1], sy[2]}))));
            int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({sy[0], sy[1], sy[2]}))));
            if (x0 > x1 || y0 > y1) continue;
            const float sign = area > 0 ? 1.0f : -1.0f, invArea = 1.0f / std::abs(area);
            // Edge k is opposite vertex k; the top-left rule keeps shared edges drawn once (ghosts).
            bool topLeft[3];
            for (int k = 0; k < 3; ++k) {
                int a0 = (k + 1) % 3, a1 = (k + 2) % 3;
                float ex = (sx[a1] - sx[a0]) * sign, ey = (sy[a1] - sy[a0]) * sign;
                topLeft[k] = (ey == 0.0f && ex < 0.0f) || ey > 0.0f;
            }
            const vec3 base = d.partColors ? d.partColor[std::clamp(m.part[i[2]], 0, kNumParts - 1)] : d.color;
            // The edge functions' per-triangle and per-row factors, hoisted: the same float operations
            // in the same order as evaluating each edge from scratch, so the same bits.
            float ex[3], ey[3], ox0[3], rowTerm[3];
            for (int k = 0; k < 3; ++k) {
                const int a0 = (k + 1) % 3, a1 = (k + 2) % 3;
                ex[k] = sx[a1] - sx[a0], ey[k] = sy[a1] - sy[a0], ox0[k] = sx[a0];
            }
            for (int y = y0; y <= y1; ++y) {
                const float cy = y + 0.5f;
                for (int k = 0; k < 3; ++k) rowTerm[k] = ex[k] * (cy - sy[(k + 1) % 3]);
                for (int x = x0; x <= x1; ++x) {
                    const float cx = x + 0.5f;
                    float e[3];
                    bool in = true;
                    for (int k = 0; k < 3 && in; ++k) {
                        e[k] = sign * (rowTerm[k] - ey[k] * (cx - ox0[k]));
                        in = e[k] > 0.0f || (e[k] == 0.0f && topLeft[k]);
                    }
                    if (!in) continue;
                    const float l0 = e[0] * invArea, l1 = e[1] * invArea, l2 = e[2] * invArea;
                    const float z = l0 * sz[0] + l1 * sz[1] + l2 * sz[2];
                    float& dz = depth_[static_cast<size_t>(y) * W + x];
                    if (z < 0.0f || z > 1.0f || z > dz) continue;
                    float p0 = l0 * iw[0], p1 = l1 * iw[1], p2 = l2 * iw[2];
                    const float norm = 1.0f / (p0 + p1 + p2);
                    p0 *= norm, p1 *= norm, p2 *= norm;
                    if (!blend) {  // remembered, shaded once the nearest triangle is known
                        dz = z;
                        frags_[static_cast<size_t>(y) * W + x] = Frag{static_cast<int>(bi), static_cast<uint32_t>(t), {p0, p1, p2}};
                        continue;
                    }
                    vec3 wp = sk.pos[i[0]] * p0 + sk.pos[i[1]] * p1 + sk.pos[i[2]] * p2;
                    vec3 n = sk.nrm[i[0]] * p0 + sk.nrm[i[1]] * p1 + sk.nrm[i[2]] * p2;
                    vec3 c = shadeBody(n, wp, eye, base);
                    float* o = px(x, y);
                    const float al = d.alpha;
                    for (int k = 0; k < 3; ++k) o[k] = c[k] * al + o[k] * (1.0f - al);
                    o[3] = al * al + o[3] * (1.0f - al);
                }
            }
        }
    };
    for (size_t bi = 0; bi < s.bodies.size(); ++bi)
        if (s.bodies[bi].alpha >= 0.99f) drawBody(bi);
    // Shade the visible opaque fragments.
    for (int y = by0; y <= by1; ++y)
        for (int x = bx0; x <= bx1; ++x) {
            const Frag& f = frags_[static_cast<size_t>(y) * W + x];
            if (f.body < 0) continue;
            const BodyDraw& d = s.bodies[f.body];
            const Mesh& m = *meshes_[d.mesh];
            const Skinned& sk = skinned_[f.body];
            const uint32_t i[3] = {m.mesh.indices[f.tri], m.mesh.indices[f.tri + 1], m.mesh.indices[f.tri + 2]};
            const vec3 base = d.partColors ? d.partColor[std::clamp(m.part[i[2]], 0, kNumParts - 1)] : d.color;
            vec3 wp = sk.pos[i[0]] * f.p[0] + sk.pos[i[1]] * f.p[1] + sk.pos[i[2]] * f.p[2];
            vec3 n = sk.nrm[i[0]] * f.p[0] + sk.nrm[i[1]] * f.p[1] + sk.nrm[i[2]] * f.p[2];
            vec3 c = shadeBody(n, wp, eye, base);
            float* o = px(x, y);
            o[0] = c.r, o[1] = c.g, o[2] = c.b, o[3] = d.alpha;
        }
    for (size_t bi = 0; bi < s.bodies.size(); ++bi)
        if (s.bodies[bi].alpha < 0.99f) drawBody(bi);

    // Lines over everything, one pixel wide, blended.
    std::vector<LineVertex> lines = s.lines;
    if (s.skeleton)
        for (const BodyDraw& d : s.bodies) appendSkeletonLines(d.joints, lines, vec4(0.1f, 0.95f, 0.6f, 1.0f));
    for (size_t l = 0; l + 1 < lines.size(); l += 2) {
        vec4 c0 = vp * vec4(lines[l].pos, 1.0f), c1 = vp * vec4(lines[l + 1].pos, 1.0f);
        if (c0.w <= 1e-6f || c1.w <= 1e-6f) continue;
        float x0 = (c0.x / c0.w * 0.5f + 0.5f) * W, y0 = (c0.y / c0.w * 0.5f + 0.5f) * H;
        float x1 = (c1.x / c1.w * 0.5f + 0.5f) * W, y1 = (c1.y / c1.w * 0.5f + 0.5f) * H;
        int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
        for (int k = 0; k < steps; ++k) {
            float t = (k + 0.5f) / steps;
            int x = static_cast<int>(std::floor(x0 + (x1 - x0) * t)), y = static_cast<int>(std::floor(y0 + (y1 - y0) * t));
            if (x < 0 || y < 0 || x >= W || y >= H) continue;
            vec4 c = lines[l].color + (lines[l + 1].color - lines[l].color) * t;
            float* o = px(x, y);
            for (int q = 0; q < 3; ++q) o[q] = c[q] * c.a + o[q] * (1.0f - c.a);
            o[3] = c.a * c.a + o[3] * (1.0f - c.a);
        }
    }

    for (int y = 0; y < H; ++y) {
        uint8_t* row = dst.pixel(ox, oy + H - 1 - y);
        const float* src = px(0, y);
        // min/max rather than std::clamp, so the loop vectorises (same values for every non-NaN input).
        int i = 0;
#if defined(__SSE2__)
        // 16 channels at a time (GCC leaves this loop scalar): the same clamp, multiply, add and
        // truncation as the scalar line below, so the same bytes; it was ~4 % of a sheet's CPU.
        const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f), k255 = _mm_set1_ps(255.0f), half = _mm_set1_ps(0.5f);
        for (; i + 16 <= W * 4; i += 16) {
            __m128i v[4];
            for (int j = 0; j < 4; ++j) {
                const __m128 c = _mm_min_ps(_mm_max_ps(_mm_loadu_ps(src + i + 4 * j), zero), one);
                v[j] = _mm_cvttps_epi32(_mm_add_ps(_mm_mul_ps(c, k255), half));
            }
            _mm_storeu_si128(reinterpret_cast<__m128i*>(row + i), _mm_packus_epi16(_mm_packs_epi32(v[0], v[1]), _mm_packs_epi32(v[2], v[3])));
        }
#endif
        for (; i < W * 4; ++i) row[i] = static_cast<uint8_t>(std::clamp(src[i], 0.0f, 1.0f) * 255.0f + 0.5f);
    }
}

}  // namespace mar::render
