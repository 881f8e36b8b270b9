// A skinned body mesh on the SMPL skeleton: rest vertices, triangles, up to 4 joint weights
// per vertex, and the rest joint positions the weights were bound to.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/motion/kinematics.h"

namespace mar {

struct BodyMesh {
    std::string name;                             // "mannequin" or the source file
    std::vector<vec3> positions;                  // rest pose, metres
    std::vector<vec3> normals;                    // rest pose, unit
    std::vector<uint32_t> indices;                // triangles, counter-clockwise seen from outside
    std::vector<std::array<uint8_t, 4>> joints;   // joint indices per vertex
    std::vector<vec4> weights;                    // matching weights, sum to 1
    Skeleton skeleton;                            // rest joint layout the mesh is bound to

    size_t numVertices() const { return positions.size(); }
    size_t numTriangles() const { return indices.size() / 3; }
    // Sizes agree, indices in range, weights finite and normalised.
    Status validate() const;
    // Recomputes area-weighted vertex normals from the triangles.
    void computeNormals();
};

// CPU linear-blend skinning with the matrices of skinningMatrices(); writes positions and
// (optionally) normals. Output vectors are resized to the vertex count.
void skinCPU(const BodyMesh& mesh, const JointMatrices& skin, std::vector<vec3>& outPos,
             std::vector<vec3>* outNormals = nullptr);

}  // namespace mar
