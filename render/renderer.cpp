#include "render/renderer.h"

#include <algorithm>
#include <cstddef>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "render/gl_api.h"
#include "render/shader.h"

namespace mar::render {
namespace {

struct Vertex {
    float pos[3];
    float normal[3];
    uint8_t joints[4];
    float weights[4];
    float part;
};

GLint loc(unsigned prog, const char* name) { return gl::GetUniformLocation(prog, name); }

// Bone capsule radii for the contact shadow (rough limb thickness per child joint).
float boneRadius(int child) {
    switch (child) {
        case LeftKnee: case RightKnee: return 0.075f;
        case LeftAnkle: case RightAnkle: return 0.055f;
        case LeftFoot: case RightFoot: return 0.05f;
        case Spine1: case Spine2: case Spine3: return 0.13f;
        case Neck: return 0.06f;
        case Head: return 0.1f;
        case LeftElbow: case RightElbow: return 0.05f;
        case LeftWrist: case RightWrist: return 0.04f;
        case LeftHand: case RightHand: return 0.045f;
        case LeftHip: case RightHip: return 0.1f;
        default: return 0.06f;
    }
}

}  // namespace

ShadowCapsules shadowCapsules(const Scene& s) {
    ShadowCapsules c;
    for (const BodyDraw& b : s.bodies) {
        if (!b.castShadow || b.alpha < 0.99f || c.a.size() + 23 > 48) continue;
        for (int j = 1; j < kNumJoints; ++j) {
            c.a.push_back(b.joints[jointParent(j)]);
            c.b.push_back(b.joints[j]);
            c.r.push_back(boneRadius(j));
        }
    }
    return c;
}

const std::array<vec3, kNumParts>& defaultPartColors() {
    static const std::array<vec3, kNumParts> c = {{
        {0.55f, 0.55f, 0.58f},  // root
        {0.80f, 0.62f, 0.30f},  // spine
        {0.85f, 0.80f, 0.55f},  // head
        {0.80f, 0.25f, 0.22f},  // left arm
        {0.22f, 0.40f, 0.80f},  // right arm
        {0.75f, 0.40f, 0.55f},  // left leg
        {0.25f, 0.62f, 0.55f},  // right leg
    }};
    return c;
}

void appendSkeletonLines(const JointPositions& j, std::vector<LineVertex>& out, const vec4& color) {
    for (int c = 1; c < kNumJoints; ++c) {
        out.push_back({j[jointParent(c)], color});
        out.push_back({j[c], color});
    }
}

Renderer::~Renderer() { release(); }

void Renderer::release() {
    if (!ready_ || !gl::DeleteProgram) return;
    for (auto& m : meshes_) {
        gl::DeleteVertexArrays(1, &m.vao);
        gl::DeleteBuffers(1, &m.vbo);
        gl::DeleteBuffers(1, &m.ebo);
    }
    meshes_.clear();
    for (unsigned p : {bodyProg_, groundProg_, lineProg_, captureProg_})
        if (p) gl::DeleteProgram(p);
    gl::DeleteVertexArrays(1, &groundVao_);
    gl::DeleteBuffers(1, &groundVbo_);
    gl::DeleteVertexArrays(1, &lineVao_);
    gl::DeleteBuffers(1, &lineVbo_);
    ready_ = false;
}

Status Renderer::init() {
    if (!gl::CreateProgram) return Status::error("renderer needs a current OpenGL context");
    release();
    auto body = buildProgram("body.vert", "body.frag");
    if (!body) return body.status();
    bodyProg_ = *body;
    auto ground = buildProgram("ground.vert", "ground.frag");
    if (!ground) return ground.status();
    groundProg_ = *ground;
    auto lines = buildProgram("lines.vert", "lines.frag");
    if (!lines) return lines.status();
    lineProg_ = *lines;
    auto cap = buildProgram("body.vert", "skin_capture.frag", {"vWorldPos"});
    if (!cap) return cap.status();
    captureProg_ = *cap;

    const float quad[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    gl::GenVertexArrays(1, &groundVao_);
    gl::GenBuffers(1, &groundVbo_);
    gl::BindVertexArray(groundVao_);
    gl::BindBuffer(GL_ARRAY_BUFFER, groundVbo_);
    gl::BufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
    gl::EnableVertexAttribArray(0);
    gl::VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);

    gl::GenVertexArrays(1, &lineVao_);
    gl::GenBuffers(1, &lineVbo_);
    gl::BindVertexArray(lineVao_);
    gl::BindBuffer(GL_ARRAY_BUFFER, lineVbo_);
    gl::EnableVertexAttribArray(0);
    gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(offsetof(LineVertex, pos)));
    gl::EnableVertexAttribArray(1);
    gl::VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(offsetof(LineVertex, color)));
    gl::BindVertexArray(0);
    ready_ = true;
    return Status::ok();
}

Result<int> Renderer::addMesh(const BodyMesh& mesh) {
    if (!ready_) return Result<int>::error("renderer is not initialised");
    if (Status s = mesh.validate(); !s) return s;
    std::vector<Vertex> verts(mesh.numVertices());
    for (size_t i = 0; i < verts.size(); ++i) {
        Vertex& v = verts[i];
        for (int k = 0; k < 3; ++k) {
            v.pos[k] = mesh.positions[i][k];
            v.normal[k] = mesh.normals[i][k];
        }
        int best = 0;
        for (int k = 0; k < 4; ++k) {
            v.joints[k] = mesh.joints[i][k];
            v.weights[k] = mesh.weights[i][k];
            if (mesh.weights[i][k] > mesh.weights[i][best]) best = k;
        }
        v.part = static_cast<float>(static_cast<int>(partOfJoint(mesh.joints[i][best])));
    }
    GpuMesh g;
    g.indexCount = static_cast<int>(mesh.indices.size());
    g.vertexCount = static_cast<int>(verts.size());
    gl::GenVertexArrays(1, &g.vao);
    gl::GenBuffers(1, &g.vbo);
    gl::GenBuffers(1, &g.ebo);
    gl::BindVertexArray(g.vao);
    gl::BindBuffer(GL_ARRAY_BUFFER, g.vbo);
    gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(Vertex)), verts.data(), GL_STATIC_DRAW);
    gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
    gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * 4), mesh.indices.data(), GL_STATIC_DRAW);
    auto off = [](size_t o) { return reinterpret_cast<void*>(o); };
    gl::EnableVertexAttribArray(0);
    gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), off(offsetof(Vertex, pos)));
    gl::EnableVertexAttribArray(1);
    gl::VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), off(offsetof(Vertex, normal)));
    gl::EnableVertexAttribArray(2);
    gl::VertexAttribIPointer(2, 4, GL_UNSIGNED_BYTE, sizeof(Vertex), off(offsetof(Vertex, joints)));
    gl::EnableVertexAttribArray(3);
    gl::VertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), off(offsetof(Vertex, weights)));
    gl::EnableVertexAttribArray(4);
    gl::VertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, sizeof(Vertex), off(offsetof(Vertex, part)));
    gl::BindVertexArray(0);
    meshes_.push_back(g);
    return static_cast<int>(meshes_.size() - 1);
}

void Renderer::drawBody(const BodyDraw& b, const mat4& viewProj, const vec3& eye) {
    if (b.mesh < 0 || b.mesh >= static_cast<int>(meshes_.size())) return;
    const GpuMesh& m = meshes_[b.mesh];
    gl::UseProgram(bodyProg_);
    gl::UniformMatrix4fv(loc(bodyProg_, "uJoints"), kNumJoints, GL_FALSE, glm::value_ptr(b.skin[0]));
    gl::UniformMatrix4fv(loc(bodyProg_, "uViewProj"), 1, GL_FALSE, glm::value_ptr(viewProj));
    gl::Uniform3fv(loc(bodyProg_, "uEye"), 1, glm::value_ptr(eye));
    gl::Uniform3fv(loc(bodyProg_, "uBaseColor"), 1, glm::value_ptr(b.color));
    gl::Uniform1f(loc(bodyProg_, "uAlpha"), b.alpha);
    gl::Uniform1i(loc(bodyProg_, "uUsePartColors"), b.partColors ? 1 : 0);
    gl::Uniform3fv(loc(bodyProg_, "uPartColors"), kNumParts, glm::value_ptr(b.partColor[0]));
    gl::BindVertexArray(m.vao);
    gl::DrawElements(GL_TRIANGLES, m.indexCount, GL_UNSIGNED_INT, nullptr);
}

void Renderer::drawGround(const Scene& s, const mat4& viewProj) {
    gl::UseProgram(groundProg_);
    gl::UniformMatrix4fv(loc(groundProg_, "uViewProj"), 1, GL_FALSE, glm::value_ptr(viewProj));
    gl::Uniform3fv(loc(groundProg_, "uSkyTop"), 1, glm::value_ptr(s.skyTop));
    gl::Uniform3fv(loc(groundProg_, "uSkyBottom"), 1, glm::value_ptr(s.skyBottom));
    gl::Uniform3fv(loc(groundProg_, "uFloorColor"), 1, glm::value_ptr(s.floor));
    vec3 center = s.camera.target;
    gl::Uniform3fv(loc(groundProg_, "uGridCenter"), 1, glm::value_ptr(center));
    gl::Uniform1i(loc(groundProg_, "uGrid"), s.grid ? 1 : 0);
    // Shadow casters: bones of the first two opaque bodies (the uniform arrays hold 48).
    const ShadowCapsules caps = shadowCapsules(s);
    const std::vector<vec3>&a = caps.a, &bb = caps.b;
    const std::vector<float>& r = caps.r;
    gl::Uniform1i(loc(groundProg_, "uShadow"), s.shadow && !a.empty() ? 1 : 0);
    if (!a.empty()) {
        // Footprint bound: shadows spread ~0.35 m per metre of height plus the bone radius.
        glm::vec2 lo(1e9f), hi(-1e9f);
        float reach = 0.0f;
        for (size_t i = 0; i < a.size(); ++i)
            for (const vec3& q : {a[i], bb[i]}) {
                lo = glm::min(lo, glm::vec2(q.x, q.z));
                hi = glm::max(hi, glm::vec2(q.x, q.z));
                reach = std::max(reach, r[i] + 0.35f * std::max(q.y, 0.0f) + 0.1f);
            }
        glm::vec2 c = 0.5f * (lo + hi);
        float rad = 0.5f * glm::length(hi - lo) + reach;
        gl::Uniform4fv(loc(groundProg_, "uShadowBounds"), 1, glm::value_ptr(vec4(c.x, c.y, rad, 0.0f)));
    }
    gl::Uniform1i(loc(groundProg_, "uNumBones"), static_cast<int>(a.size()));
    if (!a.empty()) {
        gl::Uniform3fv(loc(groundProg_, "uBoneA"), static_cast<GLsizei>(a.size()), glm::value_ptr(a[0]));
        gl::Uniform3fv(loc(groundProg_, "uBoneB"), static_cast<GLsizei>(bb.size()), glm::value_ptr(bb[0]));
        gl::Uniform1fv(loc(groundProg_, "uBoneR"), static_cast<GLsizei>(r.size()), r.data());
    }
    gl::BindVertexArray(groundVao_);
    gl::Uniform1f(loc(groundProg_, "uExtent"), 60.0f);
    gl::Uniform1i(loc(groundProg_, "uBackground"), 1);
    gl::DepthMask(GL_FALSE);
    gl::DrawArrays(GL_TRIANGLES, 0, 6);
    gl::DepthMask(GL_TRUE);
    gl::Uniform1i(loc(groundProg_, "uBackground"), 0);
    gl::DrawArrays(GL_TRIANGLES, 0, 6);
}

void Renderer::drawLines(const std::vector<LineVertex>& lines, const mat4& viewProj) {
    if (lines.empty()) return;
    gl::UseProgram(lineProg_);
    gl::UniformMatrix4fv(loc(lineProg_, "uViewProj"), 1, GL_FALSE, glm::value_ptr(viewProj));
    gl::BindVertexArray(lineVao_);
    gl::BindBuffer(GL_ARRAY_BUFFER, lineVbo_);
    gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(LineVertex)), lines.data(), GL_STREAM_DRAW);
    gl::DrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines.size()));
}

void Renderer::render(const Scene& s, int width, int height) {
    if (!ready_ || width <= 0 || height <= 0) return;
    float aspect = static_cast<float>(width) / static_cast<float>(height);
    mat4 vp = s.camera.viewProjection(aspect);
    vec3 eye = s.camera.eye();
    gl::Viewport(0, 0, width, height);
    gl::ClearColor(s.skyBottom.r, s.skyBottom.g, s.skyBottom.b, 1.0f);
    gl::ClearDepth(1.0);
    gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    gl::Enable(GL_DEPTH_TEST);
    gl::DepthFunc(GL_LEQUAL);
    gl::Disable(GL_BLEND);
    gl::Disable(GL_CULL_FACE);
    gl::Disable(GL_SCISSOR_TEST);
    drawGround(s, vp);
    for (const BodyDraw& b : s.bodies)
        if (b.alpha >= 0.99f) drawBody(b, vp, eye);
    gl::Enable(GL_BLEND);
    gl::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl::DepthMask(GL_FALSE);
    for (const BodyDraw& b : s.bodies)
        if (b.alpha < 0.99f) drawBody(b, vp, eye);
    gl::DepthMask(GL_TRUE);
    std::vector<LineVertex> lines = s.lines;
    if (s.skeleton)
        for (const BodyDraw& b : s.bodies) appendSkeletonLines(b.joints, lines, vec4(0.1f, 0.95f, 0.6f, 1.0f));
    gl::Disable(GL_DEPTH_TEST);
    drawLines(lines, vp);
    gl::Enable(GL_DEPTH_TEST);
    gl::Disable(GL_BLEND);
    gl::BindVertexArray(0);
}

Result<std::vector<vec3>> Renderer::captureSkinnedPositions(int mesh, const JointMatrices& skin) {
    using R = Result<std::vector<vec3>>;
    if (!ready_) return R::error("renderer is not initialised");
    if (mesh < 0 || mesh >= static_cast<int>(meshes_.size())) return R::error("no such mesh");
    const GpuMesh& m = meshes_[mesh];
    unsigned tfb = 0;
    gl::GenBuffers(1, &tfb);
    gl::BindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, tfb);
    gl::BufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(m.vertexCount) * 12, nullptr, GL_STATIC_READ);
    gl::UseProgram(captureProg_);
    mat4 id(1.0f);
    gl::UniformMatrix4fv(loc(captureProg_, "uJoints"), kNumJoints, GL_FALSE, glm::value_ptr(skin[0]));
    gl::UniformMatrix4fv(loc(captureProg_, "uViewProj"), 1, GL_FALSE, glm::value_ptr(id));
    gl::Enable(GL_RASTERIZER_DISCARD);
    gl::BindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, tfb);
    gl::BindVertexArray(m.vao);
    gl::BeginTransformFeedback(GL_POINTS);
    gl::DrawArrays(GL_POINTS, 0, m.vertexCount);
    gl::EndTransformFeedback();
    gl::Disable(GL_RASTERIZER_DISCARD);
    std::vector<vec3> out(m.vertexCount);
    gl::GetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, static_cast<GLsizeiptr>(m.vertexCount) * 12, out.data());
    gl::BindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    gl::DeleteBuffers(1, &tfb);
    gl::BindVertexArray(0);
    if (gl::GetError() != GL_NO_ERROR) return R::error("transform feedback capture failed");
    return out;
}

}  // namespace mar::render
