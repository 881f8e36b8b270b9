// The 3D viewport's scene as a pure function of the editor state: buildScene reads a const
// EditorState (composition, selection's source-vs-edit overlay, view toggles, camera, lane
// colours) and returns what the renderer draws; no GL, no ImGui, nothing changed, so the same
// state always gives the same scene. The two steps that do change state run before it in the
// app's draw code: updateViewportCamera (framing request, follow) and JointPathCache::update.
#pragma once
#include <cstdint>
#include <vector>

#include "core/body/body_mesh.h"
#include "render/renderer.h"
#include "ui/character_preview.h"
#include "ui/editor_state.h"

namespace mar::ui {

// The composition frame the viewport shows: `frameOverride` when >= 0 (clamped to the last
// frame), else the playhead's. -1 when nothing is composed.
int viewportFrame(const EditorState& st, int frameOverride = -1);

// Frames the camera on the body when st.frameRequest is set (then clears it); with view.follow
// keeps its target over the pelvis on the ground. Nothing happens while nothing is composed.
void updateViewportCamera(EditorState& st, float aspect, int frameOverride = -1);

// Joint positions of every composed frame (trajectory and contact overlays), recomputed only
// when the composition changes and only while one of those overlays is on.
class JointPathCache {
public:
    void update(const EditorState& st);
    const std::vector<JointPositions>& positions() const { return positions_; }

private:
    const void* of_ = nullptr;
    uint64_t revision_ = static_cast<uint64_t>(-1);
    std::vector<JointPositions> positions_;
};

struct SceneInputs {
    const BodyMesh* mesh = nullptr;  // the drawn body (mannequin or SMPL); no bodies when null
    int meshHandle = -1;             // its render::Renderer handle; no bodies when < 0
    // Joint positions per composed frame; overlays that need them are left out unless the count
    // matches the composition.
    const std::vector<JointPositions>* positions = nullptr;
    // File › Character…'s preview: when active, drawn instead of the composed body.
    const CharacterPreview* character = nullptr;
};

// Bodies: the composed pose at viewportFrame(st, frameOverride), lane part colours, or blue with
// the parent version in translucent red (source vs edit) while the compared clip is on screen;
// ghosts 10 and 20 frames either side. Lines: root ribbon with second ticks, hand paths, foot
// contacts. Camera, grid and skeleton flags from the state.
render::Scene buildScene(const EditorState& st, const SceneInputs& in, int frameOverride = -1);

}  // namespace mar::ui
