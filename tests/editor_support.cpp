#include "editor_support.h"

#include <doctest/doctest.h>

namespace mar::test {

TestEditor::TestEditor(int width, int height, double fps, ui::EditorOptions opt) : ui::EditorHarness(width, height, std::move(opt)) {
    REQUIRE_MESSAGE(status(), status().message());
    setFrameRate(fps);
}

void TestEditor::load(timeline::Document d, timeline::ClipId select) {
    state().replaceDocument(std::move(d), {});
    if (select != timeline::kNoId) state().select(select, false);
    frame(2);
}

}  // namespace mar::test
