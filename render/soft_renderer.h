// A CPU rasteriser for headless renders of a Scene: the same background, ground (grid, contact
// shadow, fade), lit bodies, ghosts and line overlay as the GL renderer's shaders, without loading
// Mesa. Loading Mesa and LLVM and compiling shaders was ~0.3 s of CPU before the first pixel; a
// 480x270 mannequin frame costs a few milliseconds here.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "core/body/body_mesh.h"
#include "render/image.h"
#include "render/renderer.h"

namespace mar::render {

class SoftRenderer {
public:
    // Keeps a copy of the mesh; returns its handle. Fails on invalid meshes.
    Result<int> addMesh(const BodyMesh& mesh);
    // Draws the scene into a width x height RGBA image (row 0 at the top, as GL read-back gives it).
    Image render(const Scene& scene, int width, int height);
    // The same, drawn straight into dst at (ox, oy) (a contact sheet's tile); nothing when it does not fit.
    void renderInto(const Scene& scene, int width, int height, Image& dst, int ox, int oy);

private:
    struct Mesh {
        BodyMesh mesh;
        std::vector<int> part;  // per vertex: body part of its strongest joint
        // Every edge is met once in each direction and the triangles turn counter-clockwise seen from
        // outside (the mannequin is built so): an opaque body's back faces are then always behind
        // its front faces, and the rasteriser skips them.
        bool closedOutward = false;
    };
    std::vector<std::shared_ptr<const Mesh>> meshes_;  // shared by the copies that draw a sheet's tiles on threads
    std::vector<float, HugePageAllocator<float>> depth_;
    std::vector<float, HugePageAllocator<float>> color_;  // linear-free working colour, RGBA floats in [0, 1]
    struct Skinned {  // one body of the scene, skinned: world positions, normals, clip positions
        std::vector<vec3> pos, nrm;
        std::vector<vec4> clip;
    };
    std::vector<Skinned> skinned_;
    struct Frag {  // the visibility buffer: nearest opaque triangle (first index) and its barycentrics
        int body;
        uint32_t tri;
        float p[3];
    };
    std::vector<Frag, HugePageAllocator<Frag>> frags_;
};

}  // namespace mar::render
