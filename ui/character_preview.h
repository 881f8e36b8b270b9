// The editor's preview of File › Character…: the composed motion retargeted onto the loaded rig
// (core/io/character), drawn in the viewport instead of the mannequin as the rig's bones plus, when
// it has one, the edges of its CPU-skinned mesh (render/ skins only our 24-joint body on the GPU).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "core/io/character.h"
#include "render/renderer.h"

namespace mar::ui {

class EditorState;

class CharacterPreview {
public:
    // Retargets again only when the character or the composition changed.
    void update(const EditorState& st);
    bool active() const { return character_ != nullptr && !anim_.hipsLocal.empty(); }
    const CharacterAnimation& animation() const { return anim_; }
    // Bone segments (each skin joint to its nearest skin-joint ancestor) and mesh edges at `frame`.
    void appendLines(int frame, std::vector<render::LineVertex>& out) const;

private:
    std::shared_ptr<const Character> character_;
    const void* of_ = nullptr;
    uint64_t revision_ = static_cast<uint64_t>(-1);
    CharacterAnimation anim_;
};

}  // namespace mar::ui
