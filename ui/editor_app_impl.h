// EditorApp's private parts, shared by editor_app.cpp (hosts, frame loop) and editor_panels.cpp
// (the panels). Not a public header.
#pragma once
#include <string>
#include <vector>

#include "core/body/body_mesh.h"
#include "core/text/prompt_parser.h"
#include "render/render_target.h"
#include "render/renderer.h"
#include "ui/editor_app.h"
#include "ui/file_browser.h"
#include "ui/imgui_renderer.h"
#include "ui/viewport_scene.h"

namespace mar::ui {

enum class FileAction {
    None, Open, SaveAs, ImportMotion, ImportSmpl, LoadCharacter, MotionLibrary, ImportStmcAdd, ImportStmcReplace,
    ExportMotion, ExportStmc, ExportPng, ExportPngSequence, ExportContactSheet
};
enum class AfterConfirm { None, New, Open, Quit, ImportStmc };

struct EditorApp::Impl {
    ImGuiGlRenderer gui;
    render::Renderer renderer;
    BodyMesh mesh;
    int meshHandle = -1;
    render::RenderTarget view;  // the 3D view (colour texture), shown as an ImGui image
    float contentScale = 1.0f;

    FileAction fileAction = FileAction::None;
    bool openFileDialog = false;
    std::string pathText;              // the default path for the browser, then its choice
    FileBrowser browser;
    bool exportSelectedOnly = false;   // exports: the selected clip's span instead of the timeline
    int exportW = 1280, exportH = 720; // PNG exports
    float pendingScale = 0;            // content scale change to apply before the next frame
    float timelineH = 0, rightW = 0;   // splitter positions (pixels); 0 = sized from the window

    AfterConfirm afterConfirm = AfterConfirm::None;
    bool openConfirm = false;
    bool openSaveWarning = false;        // "the project has problems, save anyway?"
    std::filesystem::path saveWarningPath;
    bool recoveryChecked = false;
    bool openRecovery = false;

    std::string editText;
    float editStrength = 1.0f;

    ClipId promptClip = kNoId;
    std::string promptText;
    ClipId nameClip = kNoId;
    std::string nameText;
    std::string analyzedPrompt;
    bool analysisValid = false;
    text::PromptAnalysis analysis;

    JointPathCache paths;  // joint positions of the shown composition (trajectories, contacts)
    CharacterPreview character;  // File › Character…'s rig, retargeted, drawn instead of the body

    size_t messagesSeen = 0;
    bool viewportDragging = false;
};

}  // namespace mar::ui
