// The set-up the editor's headless UI tests share: a started EditorHarness at a simulated frame
// rate (3 fps by default: a slow software-GL machine, so every gesture spans frames), with the
// test stopped (REQUIRE) when no headless GL context starts.
#pragma once
#include "core/timeline/document.h"
#include "ui/editor_harness.h"

namespace mar::test {

class TestEditor : public ui::EditorHarness {
public:
    explicit TestEditor(int width = 1280, int height = 720, double fps = 3.0, ui::EditorOptions opt = defaultOptions());
    // Replaces the document (no project path), selects `select` (kNoId: nothing) and runs two
    // frames so the panels and widgets are laid out for it.
    void load(timeline::Document d, timeline::ClipId select = timeline::kNoId);
};

}  // namespace mar::test
