// File > Character...: the user's own rig for exports (core/io/character.h does the work).
#include <algorithm>
#include <cctype>

#include "core/io/character.h"
#include "core/io/motion_file.h"
#include "ui/character_preview.h"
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
    const bool mesh = !c->mesh.positions.empty();
    std::string info = "Character " + p.filename().string() + " (" + c->kind + " rig, " + std::to_string(c->skinJoints.size()) +
                       " joints" + (mesh ? ", with its mesh" : ", skeleton only") + "): " +
                       (c->format == "glb" ? ".glb/.fbx/.bvh" : mesh ? ".fbx/.bvh" : ".bvh") + " exports use it";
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
    if (character && (e == ".glb" || e == ".bvh" || (e == ".fbx" && !character->mesh.positions.empty())))
        return writeCharacterFile(m, *character, p);
    return writeMotionFile(m, p);
}

void CharacterPreview::update(const EditorState& st) {
    const timeline::Composition* comp = st.composition();
    if (!st.character || !comp || comp->motion.numFrames() == 0) {
        character_.reset();
        anim_ = CharacterAnimation{};
        return;
    }
    if (character_ == st.character && of_ == comp && revision_ == st.compositionRevision()) return;
    auto a = retargetToCharacter(comp->motion, *st.character);
    character_ = a ? st.character : nullptr;
    anim_ = a ? std::move(*a) : CharacterAnimation{};
    of_ = comp;
    revision_ = st.compositionRevision();
}

void CharacterPreview::appendLines(int frame, std::vector<render::LineVertex>& out) const {
    if (!active()) return;
    const Character& c = *character_;
    const auto world = characterWorldMatrices(c, anim_, frame);
    std::vector<char> joint(c.nodes.size(), 0);
    for (int j : c.skinJoints) joint[j] = 1;
    const vec4 bone(0.95f, 0.55f, 0.15f, 1.0f), edge(0.35f, 0.30f, 0.27f, 0.55f);
    if (!c.mesh.indices.empty()) {
        const auto v = skinCharacterMesh(c, world);
        for (size_t t = 0; t + 2 < c.mesh.indices.size(); t += 3)
            for (int k = 0; k < 3; ++k) {
                out.push_back({v[c.mesh.indices[t + k]], edge});
                out.push_back({v[c.mesh.indices[t + (k + 1) % 3]], edge});
            }
    }
    for (int j : c.skinJoints) {
        int p = c.nodes[j].parent;
        while (p >= 0 && !joint[p]) p = c.nodes[p].parent;
        if (p < 0) continue;
        out.push_back({vec3(world[p][3]), bone});
        out.push_back({vec3(world[j][3]), bone});
    }
}

}  // namespace mar::ui
