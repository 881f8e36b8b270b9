#include "core/body/body_mesh.h"

#include <cmath>

namespace mar {

Status BodyMesh::validate() const {
    size_t n = positions.size();
    if (n == 0) return Status::error("mesh has no vertices");
    if (indices.empty() || indices.size() % 3 != 0) return Status::error("mesh triangle index count must be a positive multiple of 3");
    if (normals.size() != n || joints.size() != n || weights.size() != n)
        return Status::error("mesh attribute counts differ (positions, normals, joints, weights)");
    for (uint32_t i : indices)
        if (i >= n) return Status::error("mesh triangle index " + std::to_string(i) + " out of range");
    for (size_t v = 0; v < n; ++v) {
        if (!isFinite(positions[v])) return Status::error("mesh vertex " + std::to_string(v) + " is not finite");
        float s = weights[v].x + weights[v].y + weights[v].z + weights[v].w;
        if (!std::isfinite(s) || std::fabs(s - 1.0f) > 1e-3f)
            return Status::error("mesh vertex " + std::to_string(v) + " skin weights do not sum to 1");
        for (int k = 0; k < 4; ++k)
            if (joints[v][k] >= kNumJoints) return Status::error("mesh vertex " + std::to_string(v) + " names a joint out of range");
    }
    return Status::ok();
}

void BodyMesh::computeNormals() {
    normals.assign(positions.size(), vec3(0.0f));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
        vec3 nrm = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
        normals[a] += nrm;
        normals[b] += nrm;
        normals[c] += nrm;
    }
    for (vec3& nrm : normals) {
        float l = glm::length(nrm);
        nrm = l > 1e-12f ? nrm / l : vec3(0, 1, 0);
    }
}

void skinCPU(const BodyMesh& mesh, const JointMatrices& skin, std::vector<vec3>& outPos, std::vector<vec3>* outNormals) {
    size_t n = mesh.positions.size();
    outPos.resize(n);
    if (outNormals) outNormals->resize(n);
    for (size_t v = 0; v < n; ++v) {
        const auto& jw = mesh.joints[v];
        const vec4& w = mesh.weights[v];
        mat4 m = skin[jw[0]] * w.x + skin[jw[1]] * w.y + skin[jw[2]] * w.z + skin[jw[3]] * w.w;
        outPos[v] = vec3(m * vec4(mesh.positions[v], 1.0f));
        if (outNormals) {
            vec3 nn = mat3(m) * mesh.normals[v];
            float l = glm::length(nn);
            (*outNormals)[v] = l > 1e-12f ? nn / l : vec3(0, 1, 0);
        }
    }
}

}  // namespace mar
