// The GL 3.3 core renderer: GPU-skinned bodies, ground grid with contact shadow, background,
// and line overlays (skeleton, trajectories). Draws into whatever framebuffer is bound.
#pragma once
#include <array>
#include <vector>

#include "core/body/body_mesh.h"
#include "render/camera.h"

namespace mar::render {

struct BodyDraw {
    int mesh = 0;                          // handle from Renderer::addMesh
    JointMatrices skin;                    // skinningMatrices() of the pose
    vec3 color{0.62f, 0.50f, 0.38f};       // linear RGB (warm wood-like mannequin)
    float alpha = 1.0f;                    // < 1 draws blended after opaque bodies (ghosts)
    bool partColors = false;
    std::array<vec3, kNumParts> partColor{};
    bool castShadow = true;
    JointPositions joints{};               // for the contact shadow and the skeleton overlay
};

struct LineVertex {
    vec3 pos;
    vec4 color;
};

struct Scene {
    OrbitCamera camera;
    std::vector<BodyDraw> bodies;
    std::vector<LineVertex> lines;         // pairs of vertices (GL_LINES), drawn over everything
    bool grid = true;
    bool shadow = true;
    bool skeleton = false;                 // adds each body's bones to the line overlay
    vec3 skyTop{0.30f, 0.33f, 0.38f}, skyBottom{0.62f, 0.64f, 0.66f};  // sRGB
    vec3 floor{0.72f, 0.72f, 0.70f};                                   // sRGB
};

// The contact shadow's casters: one capsule per bone (parent -> child) of the opaque bodies that
// cast a shadow, at most 48 (the GL ground shader's uniform arrays). The CPU rasteriser draws the
// same shadow from the same capsules.
struct ShadowCapsules {
    std::vector<vec3> a, b;
    std::vector<float> r;
};
ShadowCapsules shadowCapsules(const Scene& s);

class Renderer {
public:
    Renderer() = default;
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Compiles the embedded shaders; needs a current GL 3.3 core context.
    Status init();
    // Uploads a mesh; returns its handle. Fails on invalid meshes.
    Result<int> addMesh(const BodyMesh& mesh);
    // Draws the scene into the bound framebuffer of size width x height.
    void render(const Scene& scene, int width, int height);
    // Skins `mesh` with `skin` on the GPU and reads the positions back (transform feedback);
    // used to check GPU skinning against skinCPU.
    Result<std::vector<vec3>> captureSkinnedPositions(int mesh, const JointMatrices& skin);

private:
    struct GpuMesh {
        unsigned vao = 0, vbo = 0, ebo = 0;
        int indexCount = 0, vertexCount = 0;
    };
    void drawBody(const BodyDraw& b, const mat4& viewProj, const vec3& eye);
    void drawGround(const Scene& s, const mat4& viewProj);
    void drawLines(const std::vector<LineVertex>& lines, const mat4& viewProj);
    void release();

    bool ready_ = false;
    unsigned bodyProg_ = 0, groundProg_ = 0, lineProg_ = 0, captureProg_ = 0;
    unsigned groundVao_ = 0, groundVbo_ = 0, lineVao_ = 0, lineVbo_ = 0;
    std::vector<GpuMesh> meshes_;
};

// Bone segments (parent -> child) as coloured lines for the skeleton overlay.
void appendSkeletonLines(const JointPositions& joints, std::vector<LineVertex>& out, const vec4& color);
// Default part colours (root, spine, head, left arm, right arm, left leg, right leg), linear RGB.
const std::array<vec3, kNumParts>& defaultPartColors();

}  // namespace mar::render
