// Building scenes from motions: a body posed at a frame, cameras that frame a motion, and
// contact sheets (several frames tiled into one image).
#pragma once
#include <string>
#include <vector>

#include "render/offscreen.h"

namespace mar::render {

struct ViewOptions {
    bool skeleton = false;
    bool grid = true;
    bool shadow = true;
    float yaw = 0.35f;       // camera yaw (radians); 0 = straight at the character's rest front
    float pitch = 0.12f;
};

// A body of mesh `meshHandle` (bound to `mesh`'s skeleton) posed like frame `f` of `m`.
BodyDraw bodyAt(const BodyMesh& mesh, int meshHandle, const Motion& m, int f);
// Camera looking at the character at frame f, keeping a full-body framing.
OrbitCamera cameraFor(const Motion& m, int f, float aspect, const ViewOptions& v);
Scene sceneAt(const BodyMesh& mesh, int meshHandle, const Motion& m, int f, float aspect, const ViewOptions& v);

// Frame selection "a:b:step" (b inclusive; empty parts mean first/last/1; negative counts from the end).
Result<std::vector<int>> parseFrameRange(const std::string& spec, int numFrames);

// Renders each listed frame into a tile of the renderer's size and tiles them (up to `cols` per row).
// With `overlay`, that motion is drawn too as a translucent red body and `m` in blue (the
// MotionFix convention: source red, edit blue); frames past the overlay's end hold its last pose.
Image contactSheet(OffscreenRenderer& r, const BodyMesh& mesh, int meshHandle, const Motion& m,
                   const std::vector<int>& frames, int cols, const ViewOptions& v, const Motion* overlay = nullptr);

}  // namespace mar::render
