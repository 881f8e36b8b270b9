// File > Character...: the user's own rig for exports (core/io/character.h does the work).
#include <algorithm>
#include <cctype>

#include "core/io/character.h"
#include "core/io/motion_file.h"
#include "ui/editor_state.h"

namespace mar::ui {
namespace {

std::string lowerExt(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

}  // namespace

bool EditorState::loadCharacter(const std::filesystem::path& p) {
    auto c = readCharacter(p);
    if (!c) {
        error("Cannot use the character: " + c.message());
        return false;
    }
    std::string info = "Character " + p.filename().string() + " (" + c->kind + " rig, " + std::to_string(c->skinJoints.size()) +
                       " joints" + (c->format == "glb" ? ", with its mesh" : ", skeleton only") + "): .glb/.bvh exports use it";
    for (const auto& w : c->warnings) warn("Character: " + w);
    character = std::make_shared<const Character>(std::move(*c));
    characterPath = p;
    notify(Message::Level::Info, info);
    return true;
}

void EditorState::clearCharacter() {
    character.reset();
    characterPath.clear();
    notify(Message::Level::Info, "Character cleared: exports use the mannequin and our skeleton");
}

Status EditorState::writeExportFile(const Motion& m, const std::filesystem::path& p) const {
    const std::string e = lowerExt(p);
    if (character && (e == ".glb" || e == ".bvh")) return writeCharacterFile(m, *character, p);
    return writeMotionFile(m, p);
}

}  // namespace mar::ui
