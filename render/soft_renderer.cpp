#include "render/soft_renderer.h"

#include <algorithm>
#include <cmath>

namespace mar::render {
namespace {

float smoothstep(float e0, float e1, float x) {
    if (e1 <= e0) return x < e0 ? 0.0f : 1.0f;
    float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}
vec3 mix(const vec3& a, const vec3& b, float t) { return a + (b - a) * t; }
float fract(float x) { return x - std::floor(x); }


// shaders/ground.frag gridLine, with fwidth given.
float gridLine(glm::vec2 p, glm::vec2 fw, float spacing, float width) {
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
    const mat4 inv = glm::inverse(vp);
    const vec3 eye = s.camera.eye();
    auto px = [&](int x, int y) { return &color_[(static_cast<size_t>(y) * W + x) * 4]; };  // y from the bottom

    // Background gradient (drawn without depth), as ground.frag with uBackground.
    for (int y = 0; y < H; ++y) {
        vec3 c = mix(s.skyBottom, s.skyTop, smoothstep(0.0f, 1.0f, (y + 0.5f) / H));
        for (int x = 0; x < W; ++x) {
            float* p = px(x, y);
            p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 1.0f;
        }
    }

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
    // Hit of the ray through window point (wx, wy) with y = 0; false when it misses between the
    // planes. The unprojected near/far points are affine in the window position.
    const vec4 n0 = inv * vec4(-1.0f, -1.0f, -1.0f, 1.0f), f0 = inv * vec4(-1.0f, -1.0f, 1.0f, 1.0f);
    const vec4 ndx = inv[0] * (2.0f / W), ndy = inv[1] * (2.0f / H);
    auto hit = [&](float wx, float wy, vec3& out) {
        const vec4 d = ndx * wx + ndy * wy;
        const vec4 p0 = n0 + d, p1 = f0 + d;
        const vec3 q0 = vec3(p0) / p0.w, q1 = vec3(p1) / p1.w;
        const float den = q0.y - q1.y;
        if (std::abs(den) < 1e-12f) return false;
        const float t = q0.y / den;
        out = q0 + (q1 - q0) * t;
        return t >= 0.0f && t <= 1.0f && std::abs(out.x) <= 60.0f && std::abs(out.z) <= 60.0f;
    };
    const glm::vec2 center(s.camera.target.x, s.camera.target.z);
    auto shadeGround = [&](int x, int y, const vec3& w, glm::vec2 fw) {
        glm::vec2 p(w.x, w.z);
        vec3 col = s.floor;
        const float fade = smoothstep(4.0f, 14.0f, glm::length(p - center));
        if (fade >= 1.0f) col = s.skyBottom;  // fully faded into the horizon: grid and shadow unseen
        else if (s.grid) {
            float minor = gridLine(p, fw, 0.25f, 1.0f);
            float major = gridLine(p, fw, 1.0f, 1.5f);
            col = mix(col, col * 0.86f, minor * 0.6f);
            col = mix(col, col * 0.72f, major * 0.8f);
            float ax = 1.0f - smoothstep(0.0f, fw.y * 1.5f, std::abs(p.y));
            float az = 1.0f - smoothstep(0.0f, fw.x * 1.5f, std::abs(p.x));
            col = mix(col, vec3(0.62f, 0.33f, 0.30f), ax * (p.x >= 0.0f ? 0.7f : 0.0f));
            col = mix(col, vec3(0.30f, 0.40f, 0.62f), az * (p.y >= 0.0f ? 0.7f : 0.0f));
        }
        if (fade < 1.0f && shadowR > 0.0f && glm::length(p - shadowC) < shadowR) {
            float occ = 0.0f;
            for (size_t i = 0; i < a.size(); ++i)
                if (p.x > boxes[i].x && p.y > boxes[i].y && p.x < boxes[i].z && p.y < boxes[i].w) occ = std::max(occ, boneShadow(p, a[i], b[i], r[i]));
            col *= 1.0f - 0.7f * std::clamp(occ, 0.0f, 1.0f);
        }
        col = mix(col, s.skyBottom, fade);
        vec4 clip = vp * vec4(w, 1.0f);
        float* o = px(x, y);
        o[0] = col.r, o[1] = col.g, o[2] = col.b, o[3] = 1.0f;
        depth_[static_cast<size_t>(y) * W + x] = 0.5f * clip.z / clip.w + 0.5f;
    };
    // Shaded in 2x2 quads: fwidth comes from the differences inside a quad, as a GPU derives it.
    for (int qy = 0; qy < H; qy += 2)
        for (int qx = 0; qx < W; qx += 2) {
            vec3 w[4];
            bool ok[4];
            for (int k = 0; k < 4; ++k) ok[k] = hit(qx + (k & 1) + 0.5f, qy + (k >> 1) + 0.5f, w[k]);
            if (!ok[0] && !ok[1] && !ok[2] && !ok[3]) continue;
            glm::vec2 fw(1e3f);
            if (ok[0] && ok[1] && ok[2])
                fw = glm::abs(glm::vec2(w[1].x - w[0].x, w[1].z - w[0].z)) + glm::abs(glm::vec2(w[2].x - w[0].x, w[2].z - w[0].z));
            for (int k = 0; k < 4; ++k) {
                int x = qx + (k & 1), y = qy + (k >> 1);
                if (ok[k] && x < W && y < H) shadeGround(x, y, w[k], fw);
            }
        }

    // Bodies: skinned on the CPU, rasterised with perspective-correct attributes; opaque first,
    // then ghosts blended without writing depth.
    auto drawBody = [&](const BodyDraw& d) {
        if (d.mesh < 0 || d.mesh >= static_cast<int>(meshes_.size())) return;
        const Mesh& m = *meshes_[d.mesh];
        const size_t nv = m.mesh.positions.size();
        pos_.resize(nv);
        nrm_.resize(nv);
        std::vector<vec4> clip(nv);
        for (size_t v = 0; v < nv; ++v) {
            const auto& jw = m.mesh.joints[v];
            const vec4& wt = m.mesh.weights[v];
            mat4 k = d.skin[jw[0]] * wt.x + d.skin[jw[1]] * wt.y + d.skin[jw[2]] * wt.z + d.skin[jw[3]] * wt.w;
            pos_[v] = vec3(k * vec4(m.mesh.positions[v], 1.0f));
            nrm_[v] = mat3(k) * m.mesh.normals[v];
            clip[v] = vp * vec4(pos_[v], 1.0f);
        }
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
                    vec3 wp = pos_[i[0]] * p0 + pos_[i[1]] * p1 + pos_[i[2]] * p2;
                    vec3 n = nrm_[i[0]] * p0 + nrm_[i[1]] * p1 + nrm_[i[2]] * p2;
                    vec3 c = shadeBody(n, wp, eye, base);
                    float* o = px(x, y);
                    if (blend) {
                        const float al = d.alpha;
                        for (int k = 0; k < 3; ++k) o[k] = c[k] * al + o[k] * (1.0f - al);
                        o[3] = al * al + o[3] * (1.0f - al);
                    } else {
                        o[0] = c.r, o[1] = c.g, o[2] = c.b, o[3] = d.alpha;
                        dz = z;
                    }
                }
            }
        }
    };
    for (const BodyDraw& d : s.bodies)
        if (d.alpha >= 0.99f) drawBody(d);
    for (const BodyDraw& d : s.bodies)
        if (d.alpha < 0.99f) drawBody(d);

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
        for (int i = 0; i < W * 4; ++i) row[i] = static_cast<uint8_t>(std::clamp(src[i], 0.0f, 1.0f) * 255.0f + 0.5f);
    }
}

}  // namespace mar::render
