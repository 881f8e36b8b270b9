// The interactive window: the body playing a motion, with play/pause, frame stepping and an
// orbit camera. (The full ImGui authoring editor grows from here.)
#pragma once
#include <string>

#include "core/body/body_mesh.h"
#include "core/motion/motion.h"

namespace mar::ui {

struct ViewerOptions {
    int width = 1280, height = 720;
    bool skeleton = false;
    float maxSeconds = 0.0f;   // > 0: close automatically after this long (smoke tests)
    std::string screenshot;    // when set, saves the last frame there before closing
};

// Opens a GLFW window; returns non-zero with a message on stderr when no window can open.
int runViewer(const BodyMesh& body, const Motion& motion, const ViewerOptions& opt);

}  // namespace mar::ui
