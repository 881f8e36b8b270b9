// The SMPL body model, loaded from a user's .npz (DESIGN §4.7: v_template, f, weights,
// J_regressor, kintree_table, optional shapedirs and posedirs).
//
// Coordinates: SMPL files are already Y up, metres, facing +Z, left = +X, so no axis change is
// made. SMPL's template has the pelvis near y = 0 and the feet below it; Marionette's world has
// the ground at y = 0, so the loaded mesh and its skeleton are translated by `groundShift` along
// +Y so that the lowest vertex rests on y = 0. (Poses drive the pelvis by its world position, so
// the shift never changes where an animated body ends up; it only places the rest mesh.)
//
// Models with more than 24 joints (SMPL+H: 52, SMPL-X: 55) are folded onto SMPL's 24: the first
// 22 joints must be SMPL's body joints; every extra joint's skin weight goes to its nearest body
// ancestor, except that everything under the left/right wrist goes to left_hand/right_hand
// (22/23), whose position is the mean of the regressed positions of the wrist's direct extra
// children (the finger roots). Pose blend shapes keep the 21 body joints' columns; the two hand
// joints' columns are zero. Face and hand articulation are thereby dropped.
#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/body/body_mesh.h"
#include "core/format/npz.h"

namespace mar {

constexpr int kSmplPoseDirs = (kNumJoints - 1) * 9;  // 207 pose blend-shape coefficients

struct SmplModel {
    // Rest mesh at betas = 0, grounded (see above): SMPL's triangles (winding flipped when the
    // file's mesh is inside out), area-weighted normals, the 4 largest weights per vertex
    // renormalised, skeleton = J_regressor · v_template (shifted), name = file name.
    BodyMesh mesh;
    int numVertices = 0;
    std::vector<float> vTemplate;   // V×3, file coordinates (not grounded), metres
    // Shape blend shapes, V×3×numBetas, index (v*3 + c)*numBetas + b; empty when absent.
    std::vector<float> shapedirs;
    int numBetas = 0;
    // Pose blend shapes, V×3×207, index (v*3 + c)*207 + (j-1)*9 + (r*3 + k) for joint j in 1..23,
    // multiplying (R_j - I)[r][k] as in SMPL.
    std::vector<float> posedirs;
    bool hasPosedirs = false;
    std::vector<float> jRegressor;  // dense 24×V, row-major (rows sum to ~1)
    int sourceJoints = kNumJoints;  // joints in the file: 24 SMPL, 52 SMPL+H, 55 SMPL-X
    float groundShift = 0.0f;       // metres added to y of file coordinates in `mesh`
    std::string gender;             // from an optional 'gender' member, else empty

    // Joint positions J_regressor · verts for V×3 vertices in the same frame as `verts`.
    std::array<vec3, kNumJoints> regressJoints(const std::vector<float>& verts) const;
    // Rest mesh for body shape `betas` (v_template + shapedirs · betas, joints re-regressed),
    // grounded by its own lowest vertex; that shift is written to *groundShiftOut when given.
    // Betas beyond numBetas are ignored, missing ones are 0, non-finite ones count as 0.
    BodyMesh shaped(const std::vector<float>& betas, float* groundShiftOut = nullptr) const;
};

// Loads and validates an SMPL model .npz. Errors name the file and the offending field.
Result<SmplModel> loadSmplModel(const std::filesystem::path& path);
// The same from an archive already in memory; `name` labels messages and the mesh.
Result<SmplModel> smplModelFromArchive(const NpzArchive& npz, const std::string& name);

}  // namespace mar
