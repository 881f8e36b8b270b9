// [SECTION] index: helpers | scene | viewport + playback | inspector | versions + edit box |
// messages | menu bar | shortcuts | modals and file actions
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "core/models/builtin.h"
#include "core/util/text_format.h"
#include "render/gl_api.h"
#include "render/render_target.h"
#include "ui/editor_app_impl.h"

#if __has_include("core/edit/operators.h")
#define MAR_HAVE_EDIT_ENGINE 1
#else
#define MAR_HAVE_EDIT_ENGINE 0
#endif

namespace mar::ui {
namespace {

// [SECTION] helpers

std::string printable(const std::string& s, size_t maxBytes) {
    std::string out;
    for (size_t i = 0; i < s.size() && out.size() < maxBytes; ++i) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        out.push_back(c < 32 || c == 127 ? ' ' : static_cast<char>(c));
    }
    if (out.size() < s.size()) out += "...";
    return out;
}

const ImVec4 kRed(1.0f, 0.42f, 0.38f, 1.0f), kAmber(1.0f, 0.78f, 0.3f, 1.0f), kGreen(0.5f, 0.9f, 0.5f, 1.0f),
    kDim(0.65f, 0.65f, 0.68f, 1.0f), kBlue(0.55f, 0.75f, 1.0f, 1.0f);

// Words laid out left to right with wrapping, each in its own colour.
void wordFlow(const std::vector<std::pair<std::string, ImVec4>>& words) {
    float avail = ImGui::GetContentRegionAvail().x, used = 0;
    bool first = true;
    for (const auto& [w, col] : words) {
        float ww = ImGui::CalcTextSize(w.c_str()).x + ImGui::GetStyle().ItemSpacing.x;
        if (!first && used + ww < avail) ImGui::SameLine();
        else used = 0;
        ImGui::TextColored(col, "%s", w.c_str());
        used += ww;
        first = false;
    }
}

uint32_t nextSeed(uint32_t s) {
    uint32_t x = s * 2654435761u + 0x9E3779B9u;
    x ^= x >> 15;
    x *= 0x85EBCA77u;
    x ^= x >> 13;
    return x == 0 ? 1 : x;
}

}  // namespace

// [SECTION] scene

namespace {

// The viewport's state updates (camera framing and follow, joint paths), then its pure scene.
render::Scene viewportScene(EditorState& st, EditorApp::Impl& im, float aspect, int frameOverride) {
    if (im.meshHandle >= 0) {
        updateViewportCamera(st, aspect, frameOverride);
        im.paths.update(st);
        im.character.update(st);
    }
    return buildScene(st, SceneInputs{&im.mesh, im.meshHandle, &im.paths.positions(), &im.character}, frameOverride);
}

}  // namespace

render::Image EditorApp::renderViewportImage(int width, int height, int frame) {
    render::RenderTarget rt;
    if (!rt.create(width, height, 0)) return {};
    rt.bind();
    render::Scene s = viewportScene(*state_, *impl_, static_cast<float>(width) / static_cast<float>(height), frame);
    impl_->renderer.render(s, width, height);
    return rt.read();
}

// [SECTION] viewport + playback

void EditorApp::viewportPanel() {
    EditorState& st = *state_;
    ImGuiIO& io = ImGui::GetIO();
    ImVec2 avail = ImGui::GetContentRegionAvail();
    float barH = ImGui::GetFrameHeightWithSpacing() + 4;
    ImVec2 size(std::max(1.0f, avail.x), std::max(1.0f, avail.y - barH));
    // Interactive mode: while the body moves (playing, scrubbing, orbiting) the 3D view renders
    // at half resolution and is scaled up (a quarter of the pixels on software GL); a still view,
    // screenshots and exports (renderViewportImage) are always full resolution.
    const bool moving = st.playing || impl_->viewportDragging || timeline_.drag == TimelineView::Drag::Scrub;
    const float rs = (moving && !st.view.fullQualityPlayback ? 0.5f : 1.0f) * std::clamp(st.view.resolution, 0.1f, 1.0f);
    int pw = std::max(1, static_cast<int>(size.x * io.DisplayFramebufferScale.x * rs));
    int ph = std::max(1, static_cast<int>(size.y * io.DisplayFramebufferScale.y * rs));
    ImVec2 pos = ImGui::GetCursorScreenPos();
    viewportX = pos.x;
    viewportY = pos.y;
    viewportW = size.x;
    viewportH = size.y;
    if (impl_->view.resize(pw, ph, 0, render::RenderTarget::Color::Texture)) {
        impl_->view.bind();
        render::Scene s = viewportScene(st, *impl_, size.x / size.y, -1);
        impl_->renderer.render(s, pw, ph);
        gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
        ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(impl_->view.colorTexture())), size, ImVec2(0, 1), ImVec2(1, 0));
    } else {
        ImGui::Dummy(size);
    }
    // Camera: left drag orbits, right/middle drag pans, wheel zooms.
    bool hovered = ImGui::IsItemHovered();
    if (hovered && (ImGui::IsMouseClicked(0) || ImGui::IsMouseClicked(1) || ImGui::IsMouseClicked(2))) impl_->viewportDragging = true;
    if (!ImGui::IsMouseDown(0) && !ImGui::IsMouseDown(1) && !ImGui::IsMouseDown(2)) impl_->viewportDragging = false;
    if (impl_->viewportDragging) {
        ImVec2 d = io.MouseDelta;
        if (ImGui::IsMouseDown(0)) st.camera.orbit(-d.x * 0.008f, d.y * 0.008f);
        else st.camera.pan(d.x * 0.0015f, d.y * 0.0015f);
    }
    if (hovered && io.MouseWheel != 0) st.camera.zoom(io.MouseWheel > 0 ? 0.9f : 1.1f);

    // Overlay: status in the image's corner.
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const timeline::Composition* comp = st.composition();
    // Debug figures only with the stats overlay (View menu); "generating" always shows.
    char buf[200] = "";
    if (!comp || (st.generating() && !st.doc.clips.empty())) std::snprintf(buf, sizeof buf, comp ? "generating... (showing the previous result)" : "generating...");
    else if (st.view.stats)
        std::snprintf(buf, sizeof buf, "%d frames, composed in %.0f ms (%d generated, %d reused), view %dx%d", comp->motion.numFrames(),
                      st.lastComposeSeconds() * 1000.0, comp->generated, comp->reused, pw, ph);
    if (buf[0]) dl->AddText(ImVec2(pos.x + 8, pos.y + 6), st.generating() ? IM_COL32(255, 210, 90, 255) : IM_COL32(235, 235, 235, 220), buf);
    if (st.doc.clips.empty())  // wrapped to the view, so a small window shows all of it
        dl->AddText(ImGui::GetFont(), ImGui::GetFontSize(), ImVec2(pos.x + 8, pos.y + 24), IM_COL32(235, 235, 235, 230),
                    "Add a clip: press N (or \"+ Clip\", or double-click the lane below), type what the body should do "
                    "(e.g. \"walk forward then sit down\") and press Enter.",
                    nullptr, std::max(100.0f, size.x - 16.0f));
    playbackBar();
}

void EditorApp::playbackBar() {
    EditorState& st = *state_;
    ImGui::SetCursorPosY(ImGui::GetCursorPosY() + 2);
    if (ImGui::Button("|<")) st.playhead = 0;
    ImGui::SameLine();
    if (ImGui::Button("<")) st.stepFrames(-1);
    ImGui::SameLine();
    if (ImGui::Button(st.playing ? "Pause" : " Play ", ImVec2(60 * impl_->contentScale, 0))) st.playing = !st.playing;
    timeline_.noteWidget("transport.play");
    ImGui::SameLine();
    if (ImGui::Button(">")) st.stepFrames(1);
    ImGui::SameLine();
    if (ImGui::Button(">|")) st.playhead = st.duration();
    ImGui::SameLine();
    ImGui::Checkbox("Loop", &st.loop);
    ImGui::SameLine();
    // The time text is never cut: in a narrow view the speed slider gives way first, then the
    // frame numbers, then the duration.
    const timeline::Composition* comp = st.composition();
    int frames = comp ? comp->motion.numFrames() : 0;
    char full[96], shorter[64], shortest[32];
    std::snprintf(full, sizeof full, "%6.2f / %.2f s   frame %d / %d", st.playhead, st.duration(), st.frame(), std::max(0, frames - 1));
    std::snprintf(shorter, sizeof shorter, "%.2f / %.2f s", st.playhead, st.duration());
    std::snprintf(shortest, sizeof shortest, "%.2f s", st.playhead);
    const float avail = ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x;
    const float sliderMin = 70 * impl_->contentScale, sliderMax = 110 * impl_->contentScale;
    const char* timeText = shortest;
    for (const char* t : {full, shorter})
        if (sliderMin + ImGui::CalcTextSize(t).x <= avail) {
            timeText = t;
            break;
        }
    ImGui::SetNextItemWidth(std::clamp(avail - ImGui::CalcTextSize(timeText).x, sliderMin, sliderMax));
    ImGui::SliderFloat("##speed", &st.speed, 0.1f, 4.0f, "speed %.2fx", ImGuiSliderFlags_Logarithmic);
    ImGui::SameLine();
    ImGui::TextUnformatted(timeText);
    if (st.generating()) {
        ImGui::SameLine();
        const char spin[] = "|/-\\";
        ImGui::TextColored(kAmber, "generating %c", spin[(ImGui::GetFrameCount() / 8) % 4]);
    }
}

// [SECTION] inspector

void EditorApp::inspectorPanel() {
    EditorState& st = *state_;
    Impl& im = *impl_;
    const ClipId id = st.primarySelection();
    const timeline::Clip* c = st.doc.clip(id);
    if (!c) {
        ImGui::TextColored(kDim, "No clip selected.");
        ImGui::TextWrapped("Project \"%s\": %zu lanes, %zu clips, %.2f s.", printable(st.doc.name, 60).c_str(), st.doc.lanes.size(),
                           st.doc.clips.size(), st.doc.duration());
        if (const timeline::Lane* l = st.doc.lane(st.currentLane)) {
            ImGui::Separator();
            ImGui::Text("Lane: %s", printable(l->name, 60).c_str());
            float col[4] = {((l->color >> 24) & 255) / 255.0f, ((l->color >> 16) & 255) / 255.0f, ((l->color >> 8) & 255) / 255.0f,
                            (l->color & 255) / 255.0f};
            if (ImGui::ColorEdit4("Colour", col, ImGuiColorEditFlags_NoInputs)) {
                auto to8 = [](float v) { return static_cast<uint32_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
                auto cmd = std::make_unique<timeline::SetLaneColor>(l->id, to8(col[0]) << 24 | to8(col[1]) << 16 | to8(col[2]) << 8 | to8(col[3]));
                cmd->setMergeId(0x1A4E000000ull + static_cast<uint64_t>(l->id));
                st.execute(std::move(cmd));
            }
        }
        ImGui::TextColored(kDim, "Double-click on a lane to create a clip.");
        return;
    }
    const timeline::Lane* lane = st.doc.lane(c->lane);
    ImGui::Text("%s on %s", printable(clipName(st.doc, *c), 60).c_str(), lane ? printable(lane->name, 40).c_str() : "?");
    ImGui::SameLine();
    ImGui::TextColored(kDim, "%s-%s", formatNumber(c->start, "%.2f").c_str(), formatNumber(c->end(), "%.2f s").c_str());
    // A locked lane's clip is shown, not changed.
    const bool locked = lane && lane->locked;
    if (locked) ImGui::TextColored(kAmber, "The lane is locked (L in its header): nothing here can change.");
    ImGui::BeginDisabled(locked);
    struct EndDisabled {
        ~EndDisabled() { ImGui::EndDisabled(); }
    } endDisabled;
    if (im.nameClip != id || (!ImGui::IsAnyItemActive() && im.nameText != c->name)) {
        im.nameClip = id;
        im.nameText = c->name;
    }
    ImGui::SetNextItemWidth(-110);
    inputString("Name", &im.nameText);
    timeline_.noteWidget("inspector.name");
    if (ImGui::IsItemDeactivatedAfterEdit() && im.nameText != c->name) {
        st.execute(timeline::setClipName(id, im.nameText));
        c = st.doc.clip(id);
        if (!c) return;
    }

    // Prompt.
    if (im.promptClip != id || (!ImGui::IsAnyItemActive() && im.promptText != c->prompt)) {
        im.promptClip = id;
        im.promptText = c->prompt;
    }
    ImGui::TextUnformatted("Prompt");
    inputStringMultiline("##prompt", &im.promptText, -1, ImGui::GetTextLineHeight() * 3.2f);
    if (ImGui::IsItemDeactivatedAfterEdit() && im.promptText != c->prompt) {
        commitPrompt(st, id, im.promptText);
        c = st.doc.clip(id);
        if (!c) return;
    }

    // Parse explanation: every word with its role; unused words in red.
    if (!im.analysisValid || im.analyzedPrompt != c->prompt) {
        im.analysis = text::analyzePrompt(c->prompt);
        im.analyzedPrompt = c->prompt;
        im.analysisValid = true;
    }
    if (ImGui::CollapsingHeader("What the parser understood", ImGuiTreeNodeFlags_DefaultOpen)) {
        std::vector<std::pair<std::string, ImVec4>> words;
        for (const auto& w : im.analysis.words) {
            if (words.size() >= 200) break;
            ImVec4 col = kDim;
            switch (w.role) {
                case text::WordRole::Action: col = kGreen; break;
                case text::WordRole::Part: col = kBlue; break;
                case text::WordRole::Parameter: col = ImVec4(0.8f, 0.7f, 1.0f, 1.0f); break;
                case text::WordRole::Unused: col = kRed; break;
                default: break;
            }
            std::string label = printable(w.word, 40);
            if (!w.corrected.empty()) label += "->" + printable(w.corrected, 30);
            words.emplace_back(label, col);
        }
        if (!words.empty()) wordFlow(words);
        const ActionPlan& plan = im.analysis.plan;
        int stepNo = 1;
        for (const auto& step : plan.steps) {
            if (stepNo > 12) break;
            std::string line = std::to_string(stepNo++) + ". ";
            for (size_t i = 0; i < step.size(); ++i) {
                if (i) line += " + ";
                line += step[i].action + " (" + partSetToString(step[i].parts) + ")";
            }
            ImGui::TextWrapped("%s", line.c_str());
        }
        if (plan.fallback) ImGui::TextColored(kAmber, "Not understood: a neutral idle is used.");
        if (!plan.unused.empty()) {
            std::string u;
            for (const auto& w : plan.unused) u += (u.empty() ? "" : ", ") + printable(w, 30);
            ImGui::TextColored(kRed, "Unused words: %s", u.c_str());
        }
        if (!plan.suggestions.empty()) {
            std::string s;
            for (const auto& w : plan.suggestions) s += (s.empty() ? "" : ", ") + w;
            ImGui::TextColored(kDim, "Did you mean: %s", s.c_str());
        }
        for (size_t i = 0; i < plan.notes.size() && i < 6; ++i) ImGui::TextColored(kDim, "note: %s", printable(plan.notes[i], 120).c_str());
        if (const timeline::Composition* comp = st.composition())
            if (const timeline::ClipResult* r = comp->result(id))
                if (!r->error.empty()) ImGui::TextColored(kRed, "Generation failed: %s", r->error.c_str());
    }

    // Parts.
    if (ImGui::CollapsingHeader("Parts", ImGuiTreeNodeFlags_DefaultOpen)) {
        unsigned parts = c->partsOverride ? *c->partsOverride : timeline::clipParts(*c);
        for (int p = 0; p < kNumParts; ++p) {
            bool on = parts & (1u << p);
            if (p % 4) ImGui::SameLine();
            if (ImGui::Checkbox(partName(static_cast<Part>(p)), &on)) {
                unsigned np = on ? parts | (1u << p) : parts & ~(1u << p);
                st.execute(timeline::setPartsOverride(id, np));
            }
        }
        if (c->partsOverride) {
            ImGui::TextColored(kAmber, "Overridden.");
            ImGui::SameLine();
            if (ImGui::SmallButton("Use parts from the text")) st.execute(timeline::setPartsOverride(id, std::nullopt));
        } else {
            ImGui::TextColored(kDim, "From the text.");
        }
    }
    c = st.doc.clip(id);
    if (!c) return;

    // Generation settings.
    if (ImGui::CollapsingHeader("Generation", ImGuiTreeNodeFlags_DefaultOpen)) {
        static_assert(sizeof(int) == 4);
        int seed = static_cast<int>(c->seed);
        ImGui::SetNextItemWidth(120);
        if (ImGui::InputInt("Seed", &seed, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue)) st.execute(timeline::setSeed(id, static_cast<uint32_t>(seed)));
        ImGui::SameLine();
        if (ImGui::Button("New variation")) st.execute(timeline::setSeed(id, nextSeed(c->seed)));
        timeline_.noteWidget("inspector.new_variation");
        // The motion model: the clip's choice ("" = the editor's default) and who made it.
        const model::ModelSet& models = st.models();
        std::string current = c->model.empty() ? "default (" + models.defaultModel()->id() + ")" : c->model;
        ImGui::SetNextItemWidth(160);
        if (ImGui::BeginCombo("Model", current.c_str())) {
            if (ImGui::Selectable("default", c->model.empty())) st.execute(timeline::setClipModel(id, ""));
            for (const auto& name : models.names())
                if (ImGui::Selectable(name.c_str(), c->model == name)) st.execute(timeline::setClipModel(id, name));
            ImGui::EndCombo();
        }
        timeline_.noteWidget("inspector.model");
        if (const timeline::Composition* comp = st.composition())
            if (const timeline::ClipResult* r = comp->result(id)) {
                ImGui::SameLine();
                ImGui::TextColored(kDim, "made by: %s", r->model.empty() ? "(imported)" : r->model.c_str());
            }
        auto slider = [&](const char* label, double value, float lo, float hi, const char* fmt, auto make) {
            float v = static_cast<float>(value);
            ImGui::SetNextItemWidth(-110);
            bool changed = ImGui::DragFloat(label, &v, 0.01f, lo, hi, fmt, ImGuiSliderFlags_AlwaysClamp);
            if (ImGui::IsItemActivated()) ++gestureCounter_;
            if (changed) {
                timeline::CommandPtr cmd = make(static_cast<double>(v));
                cmd->setMergeId(0x51D0000000ull + gestureCounter_);
                st.execute(std::move(cmd));
            }
        };
        slider("Transition in", c->transitionIn, 0.0f, static_cast<float>(std::min(c->duration, timeline::kMaxTransitionIn)), "%.2f s",
               [&](double v) { return timeline::setTransitionIn(id, v); });
        slider("Blend overlap", c->blendOverlap, 0.0f, static_cast<float>(timeline::kMaxBlendOverlap), "%.2f s",
               [&](double v) { return timeline::setBlendOverlap(id, v); });
        slider("Speed", c->speed, static_cast<float>(timeline::kMinSpeed), static_cast<float>(timeline::kMaxSpeed), "%.2fx",
               [&](double v) { return timeline::setSpeed(id, v); });
        c = st.doc.clip(id);
        if (!c) return;
        int rep = c->repeat;
        ImGui::SetNextItemWidth(-110);
        if (ImGui::InputInt("Repeat", &rep) && rep >= 1 && rep <= timeline::kMaxRepeat) st.execute(timeline::setRepeat(id, rep));
        bool mute = c->mute;
        if (ImGui::Checkbox("Mute clip", &mute)) st.execute(timeline::setClipMute(id, mute));
        // Before the start: hold the first pose (default for a lane's first clip starting under
        // motion on another lane) or leave the parts to what is there.
        // Three buttons rather than a combo: the choice is seen without opening anything.
        ImGui::TextUnformatted("Before start");
        timeline_.noteWidget("inspector.extend_before");
        const char* beforeLabels[] = {"auto", "none", "hold first pose"};
        for (int i = 0; i < 3; ++i) {
            ImGui::SameLine();
            const auto e = static_cast<timeline::ExtendBefore>(i);
            if (ImGui::RadioButton(beforeLabels[i], c->extendBefore == e) && c->extendBefore != e) st.execute(timeline::setClipExtendBefore(id, e));
            if (i == 0 && ImGui::IsItemHovered()) ImGui::SetTooltip("hold the first pose when this is its lane's first clip and another lane moves before it");
            timeline_.noteWidget(std::string("inspector.extend_before.") + timeline::extendBeforeName(e));
            c = st.doc.clip(id);
            if (!c) return;
        }
        // After the end: hold the last pose (base-lane default) or hand the parts over.
        const char* extendLabels[] = {"auto (hold on the first lane)", "none", "hold last pose"};
        int ext = static_cast<int>(c->extend);
        ImGui::SetNextItemWidth(-110);
        if (ImGui::Combo("After end", &ext, extendLabels, 3) && ext != static_cast<int>(c->extend))
            st.execute(timeline::setClipExtend(id, static_cast<timeline::Extend>(ext)));
        timeline_.noteWidget("inspector.extend");
    }

    // Conflicts the composer resolved for this clip.
    if (const timeline::Composition* comp = st.composition()) {
        bool header = false;
        for (const auto& k : comp->conflicts) {
            if (k.winner != id && k.loser != id) continue;
            if (!header) {
                ImGui::Separator();
                ImGui::TextColored(kAmber, "Conflicts");
                header = true;
            }
            ClipId other = k.winner == id ? k.loser : k.winner;
            const timeline::Clip* oc = st.doc.clip(other);
            ImGui::TextWrapped("%s %s, %.2f-%.2f s (against \"%s\")", k.winner == id ? "Wins" : "Loses",
                               partSetToString(k.parts).c_str(), k.start, k.end, oc ? printable(oc->prompt, 40).c_str() : "?");
        }
    }
}

// [SECTION] versions + edit box

void EditorApp::versionsPanel() {
    EditorState& st = *state_;
    Impl& im = *impl_;
    const ClipId id = st.primarySelection();
    const timeline::Clip* c = st.doc.clip(id);
    if (!c) {
        ImGui::TextColored(kDim, "Select a clip to edit it with text (\"faster, and higher\").");
        return;
    }
    const bool locked = laneLocked(st, c->lane);
    if (locked) ImGui::TextColored(kAmber, "The lane is locked: unlock it to edit or switch versions.");
    ImGui::BeginDisabled(locked);
    struct EndDisabled {
        ~EndDisabled() { ImGui::EndDisabled(); }
    } endDisabled;
    ImGui::TextUnformatted("Edit the selected clip");
    ImGui::SetNextItemWidth(-80);
    bool enter = inputString("##edittext", &im.editText, ImGuiInputTextFlags_EnterReturnsTrue);
    timeline_.noteWidget("edit.text");
    ImGui::SameLine();
    bool apply = ImGui::Button("Apply");
    timeline_.noteWidget("edit.apply");
    apply = apply || enter;
    ImGui::SetNextItemWidth(-80);
    ImGui::SliderFloat("Strength", &im.editStrength, timeline::kMinEditStrength, timeline::kMaxEditStrength, "%.2f");
    if (apply) {
        bool blank = std::all_of(im.editText.begin(), im.editText.end(), [](char ch) { return ch == ' ' || ch == '\t'; });
        if (blank) st.warn("Edit: type what to change first (e.g. \"faster, and higher\")");
        else if (st.execute(std::make_unique<timeline::AddVersion>(id, im.editText, im.editStrength))) {
            st.info("New version of " + clipName(st.doc, *st.doc.clip(id)) + ": \"" + printable(im.editText, 60) + "\"" +
                    (MAR_HAVE_EDIT_ENGINE ? "" : " (edits are applied when the edit engine lands)"));
            im.editText.clear();
        }
        c = st.doc.clip(id);
        if (!c) return;
    }
    if (!MAR_HAVE_EDIT_ENGINE) ImGui::TextColored(kDim, "Versions are recorded; edits are applied when the edit engine lands.");

    ImGui::Separator();
    ImGui::Text("Versions (%zu)", c->versions.size());
    {
        const timeline::Version* cur = c->current();
        const bool canCompare = cur && cur->parent != kNoId;
        bool on = st.compareClip == id && canCompare;
        ImGui::SameLine();
        if (!canCompare) ImGui::BeginDisabled();
        if (ImGui::Checkbox("Compare with parent", &on)) st.compareClip = on ? id : kNoId;
        timeline_.noteWidget("versions.compare");
        if (!canCompare) ImGui::EndDisabled();
        if (on) {
            ImGui::SameLine();
            ImGui::TextColored(st.compareReady() ? ImVec4(0.95f, 0.35f, 0.35f, 1.0f) : kAmber, st.compareReady() ? "red = parent, blue = this" : "composing parent...");
        }
    }
    // Depth-first over the tree, children in creation order.
    std::vector<std::pair<const timeline::Version*, int>> order;
    std::vector<std::pair<const timeline::Version*, int>> stack;
    for (auto it = c->versions.rbegin(); it != c->versions.rend(); ++it)
        if (it->parent == kNoId) stack.emplace_back(&*it, 0);
    while (!stack.empty() && order.size() < 5000) {
        auto [v, depth] = stack.back();
        stack.pop_back();
        order.emplace_back(v, depth);
        for (auto it = c->versions.rbegin(); it != c->versions.rend(); ++it)
            if (it->parent == v->id && depth < 200) stack.emplace_back(&*it, depth + 1);
    }
    VersionId switchTo = kNoId, remove = kNoId;
    bool compareAfter = false;
    ImGui::BeginChild("##versions", ImVec2(0, 0), false);
    for (size_t i = 0; i < order.size(); ++i) {
        const auto* v = order[i].first;
        std::string label = v->parent == kNoId      ? std::string(v->source ? "original (imported)" : "original (from prompt)")
                            : !v->prompt.empty() ? "new prompt: \"" + printable(v->prompt, 80) + "\""
                            : v->source          ? std::string("baked to keys")
                                                 : "\"" + printable(v->editText, 80) + "\"";
        if (v->parent == kNoId && !v->prompt.empty()) label += ": \"" + printable(v->prompt, 60) + "\"";
        char tail[48];
        std::snprintf(tail, sizeof tail, "  v%d", versionNumber(*c, v->id));
        label += tail;
        if (v->parent != kNoId && v->prompt.empty() && !v->source) {
            char s[24];
            std::snprintf(s, sizeof s, "  x%.2f", v->editStrength);
            label += s;
        }
        ImGui::PushID(static_cast<int>(v->id));
        ImGui::Indent(static_cast<float>(order[i].second) * 14.0f + 1.0f);
        if (ImGui::Selectable(label.c_str(), v->id == c->currentVersion)) switchTo = v->id;
        timeline_.noteWidget("versions." + std::to_string(i));
        if (v->parent != kNoId && ImGui::BeginPopupContextItem("##vmenu")) {
            bool comparing = st.compareClip == id && v->id == c->currentVersion;
            if (ImGui::MenuItem("Compare with parent", nullptr, comparing)) {
                if (comparing) st.compareClip = kNoId;
                else {
                    switchTo = v->id;
                    compareAfter = true;
                }
            }
            if (ImGui::MenuItem("Delete version")) remove = v->id;
            ImGui::EndPopup();
        }
        ImGui::Unindent(static_cast<float>(order[i].second) * 14.0f + 1.0f);
        ImGui::PopID();
    }
    ImGui::EndChild();
    if (switchTo != kNoId && switchTo != c->currentVersion) st.execute(std::make_unique<timeline::SetCurrentVersion>(id, switchTo));
    if (compareAfter) st.compareClip = id;
    if (remove != kNoId) st.execute(std::make_unique<timeline::DeleteVersion>(id, remove));
}

// [SECTION] messages

void EditorApp::messagesPanel() {
    EditorState& st = *state_;
    if (ImGui::SmallButton("Clear log")) st.messages.clear();
    ImGui::SameLine();
    ImGui::TextColored(kDim, "%zu document issues", st.issues().size());
    ImGui::BeginChild("##msgs", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
    size_t shown = 0;
    for (const auto& i : st.issues()) {
        if (++shown > 200) break;
        ImGui::TextColored(i.error ? kRed : kAmber, "%s [%s] %s", i.error ? "error" : "warning", i.rule.c_str(), printable(i.message, 200).c_str());
    }
    if (const timeline::Composition* comp = st.composition()) {
        for (const auto& r : comp->clips) {
            const timeline::Clip* c = st.doc.clip(r.clip);
            std::string who = c ? timeline::describeClip(*c) : "clip " + std::to_string(r.clip);
            who = printable(who, 80);
            if (!r.error.empty()) ImGui::TextColored(kRed, "%s: %s", who.c_str(), r.error.c_str());
            else if (r.fallback) ImGui::TextColored(kAmber, "%s: not understood, neutral idle used", who.c_str());
            if (!r.unused.empty()) {
                std::string u;
                for (const auto& w : r.unused) u += (u.empty() ? "" : ", ") + printable(w, 30);
                ImGui::TextColored(kAmber, "%s: unused words: %s", who.c_str(), printable(u, 200).c_str());
            }
        }
        for (const auto& k : comp->conflicts) {
            const timeline::Clip* w = st.doc.clip(k.winner);
            const timeline::Clip* l = st.doc.clip(k.loser);
            ImGui::TextColored(kAmber, "conflict %.2f-%.2f s: %s takes %s from %s", k.start, k.end, w ? printable(w->prompt, 30).c_str() : "?",
                               partSetToString(k.parts).c_str(), l ? printable(l->prompt, 30).c_str() : "?");
        }
    }
    ImGui::Separator();
    for (const auto& m : st.messages) {
        ImVec4 col = m.level == Message::Level::Error ? kRed : m.level == Message::Level::Warning ? kAmber : kDim;
        ImGui::TextColored(col, "%s", printable(m.text, 400).c_str());
    }
    if (st.messages.size() != impl_->messagesSeen) {
        ImGui::SetScrollHereY(1.0f);
        impl_->messagesSeen = st.messages.size();
    }
    ImGui::EndChild();
}

// [SECTION] menu bar

void EditorApp::menuBar() {
    EditorState& st = *state_;
    Impl& im = *impl_;
    auto askFile = [&](FileAction a, std::string def) {
        im.fileAction = a;
        im.pathText = std::move(def);
        im.openFileDialog = true;
    };
    auto guarded = [&](AfterConfirm a) {
        if (st.dirty()) {
            im.afterConfirm = a;
            im.openConfirm = true;
        } else if (a == AfterConfirm::New) st.newDocument();
        else if (a == AfterConfirm::Open) askFile(FileAction::Open, st.projectPath.string());
        else if (a == AfterConfirm::Quit) quit_ = true;
    };
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
        if (ImGui::MenuItem("New", "Ctrl+N")) guarded(AfterConfirm::New);
        if (ImGui::MenuItem("Open...", "Ctrl+O")) guarded(AfterConfirm::Open);
        if (ImGui::MenuItem("Save", "Ctrl+S")) {
            if (st.projectPath.empty()) askFile(FileAction::SaveAs, "project.json");
            else saveChecked(st.projectPath);
        }
        if (ImGui::MenuItem("Save As...")) askFile(FileAction::SaveAs, st.projectPath.empty() ? "project.json" : st.projectPath.string());
        if (ImGui::BeginMenu("Recent", !st.recent.empty())) {
            for (size_t i = 0; i < st.recent.size(); ++i) {
                std::string label = std::to_string(i + 1) + "  " + printable(st.recent[i].string(), 120);
                if (ImGui::MenuItem(label.c_str())) {
                    if (st.dirty()) st.warn("Save or discard the current changes first (File > Save), then open the recent file");
                    else st.openRecent(i);
                    break;  // the list may have changed
                }
            }
            ImGui::EndMenu();
        }
        ImGui::Separator();
        if (ImGui::BeginMenu("Import")) {
            if (ImGui::MenuItem("Motion (.bvh, .json, .glb, .npz) as a clip...")) askFile(FileAction::ImportMotion, "");
            if (ImGui::MenuItem("STMC timeline: add its lanes...")) askFile(FileAction::ImportStmcAdd, "timeline.txt");
            if (ImGui::MenuItem("STMC timeline: replace the project...")) {
                if (st.dirty()) {
                    im.afterConfirm = AfterConfirm::ImportStmc;
                    im.openConfirm = true;
                } else askFile(FileAction::ImportStmcReplace, "timeline.txt");
            }
            if (ImGui::MenuItem("SMPL body model (.npz)...")) askFile(FileAction::ImportSmpl, "SMPL_NEUTRAL.npz");
            ImGui::EndMenu();
        }
        if (ImGui::MenuItem("Character...")) askFile(FileAction::LoadCharacter, st.characterPath.empty() ? "character.glb" : st.characterPath.string());
        if (st.character && ImGui::MenuItem("Clear character")) st.clearCharacter();
        if (ImGui::BeginMenu("Export")) {
            const bool sel = st.primarySelection() != kNoId;
            if (!sel) im.exportSelectedOnly = false;
            ImGui::MenuItem("Selected clip only", nullptr, &im.exportSelectedOnly, sel);
            ImGui::Separator();
            if (ImGui::MenuItem("Motion JSON...")) askFile(FileAction::ExportMotion, "motion.json");
            if (ImGui::MenuItem("BVH...")) askFile(FileAction::ExportMotion, "motion.bvh");
            if (ImGui::MenuItem("glTF binary (.glb)...")) askFile(FileAction::ExportMotion, "motion.glb");
            if (ImGui::MenuItem("FBX...")) askFile(FileAction::ExportMotion, "motion.fbx");
            if (ImGui::MenuItem("AMASS .npz...")) askFile(FileAction::ExportMotion, "motion.npz");
            if (ImGui::MenuItem("STMC timeline text...")) askFile(FileAction::ExportStmc, "timeline.txt");
            ImGui::Separator();
            if (ImGui::MenuItem("PNG: current frame...")) askFile(FileAction::ExportPng, "frame.png");
            if (ImGui::MenuItem("PNG sequence (folder)...")) askFile(FileAction::ExportPngSequence, "frames");
            if (ImGui::MenuItem("PNG contact sheet...")) askFile(FileAction::ExportContactSheet, "contact_sheet.png");
            ImGui::EndMenu();
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) requestQuit();
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        std::string u = st.history.undoLabel(), r = st.history.redoLabel();
        if (ImGui::MenuItem(("Undo " + printable(u, 40)).c_str(), "Ctrl+Z", false, st.history.canUndo())) st.undo();
        if (ImGui::MenuItem(("Redo " + printable(r, 40)).c_str(), "Ctrl+Shift+Z", false, st.history.canRedo())) st.redo();
        ImGui::Separator();
        bool any = st.primarySelection() != kNoId;
        if (ImGui::MenuItem("Delete", "Del", false, any)) deleteSelection(st);
        if (ImGui::MenuItem("Duplicate", "Ctrl+D", false, any) && !refuseLocked(st, st.primarySelection()))
            st.execute(std::make_unique<timeline::DuplicateClip>(st.primarySelection()));
        if (ImGui::MenuItem("Split at playhead", nullptr, false, any) && !refuseLocked(st, st.primarySelection()))
            st.execute(std::make_unique<timeline::SplitClip>(st.primarySelection(), st.playhead));
        if (ImGui::MenuItem("Bake to keys", nullptr, false, any) && !refuseLocked(st, st.primarySelection())) bakeToKeys(st, st.primarySelection());
        ImGui::Separator();
        if (ImGui::MenuItem("Playback range: in at playhead", "I")) setRangeIn(st);
        if (ImGui::MenuItem("Playback range: out at playhead", "O")) setRangeOut(st);
        if (ImGui::MenuItem("Clear playback range", nullptr, false, st.doc.rangeIn >= 0 || st.doc.rangeOut >= 0)) st.setRange(-1, -1);
        if (ImGui::MenuItem("Marker at playhead", "M")) addMarkerAtPlayhead(st);
        ImGui::Separator();
        if (ImGui::MenuItem("New clip at playhead", "N")) newClipAtPlayhead(st, timeline_);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Preferences")) {
        // The user's motion database (remembered in the editor settings).
        const std::string lib = st.libraryPath().empty() ? std::string("default") : printable(st.libraryPath().filename().string(), 60);
        if (ImGui::MenuItem(("Motion library... (" + lib + ")").c_str()))
            askFile(FileAction::MotionLibrary, st.libraryPath().empty() ? "library.mdb" : st.libraryPath().string());
        timeline_.noteWidget("menu.library");
        if (ImGui::MenuItem("Use the default motion library", nullptr, false, !st.libraryPath().empty())) st.useDefaultLibrary();
        ImGui::EndMenu();
    }
    timeline_.noteWidget("menu.preferences");
    if (ImGui::BeginMenu("View")) {
        ImGui::MenuItem("Part colours (by lane)", nullptr, &st.view.partColors);
        ImGui::MenuItem("Ghosts (onion skin)", nullptr, &st.view.ghosts);
        ImGui::MenuItem("Trajectories", nullptr, &st.view.trajectories);
        ImGui::MenuItem("Foot contacts", nullptr, &st.view.contacts);
        ImGui::MenuItem("Skeleton", nullptr, &st.view.skeleton);
        ImGui::MenuItem("Grid", nullptr, &st.view.grid);
        ImGui::MenuItem("Full resolution while playing", nullptr, &st.view.fullQualityPlayback);
        ImGui::MenuItem("Stats overlay", nullptr, &st.view.stats);
        {
            bool cmp = st.compareClip != kNoId;
            if (ImGui::MenuItem("Source vs edit (selected clip)", nullptr, &cmp)) st.compareClip = cmp ? st.primarySelection() : kNoId;
        }
        ImGui::MenuItem("Camera follows the body", nullptr, &st.view.follow);
        ImGui::Separator();
        if (ImGui::MenuItem("Frame the body", "F")) st.frameRequest = true;
        ImGui::EndMenu();
    }
    std::string title = (st.projectPath.empty() ? std::string("untitled") : st.projectPath.filename().string()) + (st.dirty() ? " *" : "");
    float tw = ImGui::CalcTextSize(title.c_str()).x;
    if (!st.status.text.empty()) {
        const ImVec4 col = st.status.level == Message::Level::Error     ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f)
                           : st.status.level == Message::Level::Warning ? kAmber
                                                                        : ImVec4(0.75f, 0.9f, 0.75f, 1.0f);
        ImGui::Separator();
        const float room = ImGui::GetWindowWidth() - ImGui::GetCursorPosX() - tw - 40;
        // Characters that fit before the title (the default font is fixed-width).
        const size_t chars = static_cast<size_t>(std::max(0.0f, room / std::max(1.0f, ImGui::CalcTextSize("M").x)));
        if (chars > 8) ImGui::TextColored(col, "%s", printable(st.status.text, chars - 3).c_str());
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", printable(st.status.text, 600).c_str());
    }
    ImGui::SameLine(ImGui::GetWindowWidth() - tw - 16);
    ImGui::TextColored(kDim, "%s", printable(title, 80).c_str());
    ImGui::EndMainMenuBar();
}

// [SECTION] shortcuts

void EditorApp::shortcuts() {
    EditorState& st = *state_;
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    auto pressed = [](int k, bool repeat = false) { return ImGui::IsKeyPressed(k, repeat); };
    if (pressed(GLFW_KEY_SPACE)) st.playing = !st.playing;
    if (io.KeyCtrl) {
        // No repeat: a ctrl+z held across slow frames undoes once.
        if (pressed(GLFW_KEY_Z)) io.KeyShift ? st.redo() : st.undo();
        if (pressed(GLFW_KEY_Y)) st.redo();
        if (pressed(GLFW_KEY_D) && st.primarySelection() != kNoId && !refuseLocked(st, st.primarySelection())) {
            auto cmd = std::make_unique<timeline::DuplicateClip>(st.primarySelection());
            auto* raw = cmd.get();
            if (st.execute(std::move(cmd))) st.select(raw->createdId(), false);
        }
        if (pressed(GLFW_KEY_S)) {
            if (st.projectPath.empty()) {
                impl_->fileAction = FileAction::SaveAs;
                impl_->pathText = "project.json";
                impl_->openFileDialog = true;
            } else saveChecked(st.projectPath);
        }
        if (pressed(GLFW_KEY_O)) {
            if (st.dirty()) {
                impl_->afterConfirm = AfterConfirm::Open;
                impl_->openConfirm = true;
            } else {
                impl_->fileAction = FileAction::Open;
                impl_->pathText = st.projectPath.string();
                impl_->openFileDialog = true;
            }
        }
        if (pressed(GLFW_KEY_N)) {
            if (st.dirty()) {
                impl_->afterConfirm = AfterConfirm::New;
                impl_->openConfirm = true;
            } else st.newDocument();
        }
        if (pressed(GLFW_KEY_Q)) requestQuit();
        return;
    }
    if ((pressed(GLFW_KEY_DELETE) || pressed(GLFW_KEY_BACKSPACE)) && !st.selection.empty()) deleteSelection(st);
    if (pressed(GLFW_KEY_I)) setRangeIn(st);
    if (pressed(GLFW_KEY_O)) setRangeOut(st);
    if (pressed(GLFW_KEY_M)) addMarkerAtPlayhead(st);
    if (pressed(GLFW_KEY_HOME)) st.playhead = 0;
    if (pressed(GLFW_KEY_END)) st.playhead = st.duration();
    if (pressed(GLFW_KEY_LEFT, true)) st.stepFrames(-1);
    if (pressed(GLFW_KEY_RIGHT, true)) st.stepFrames(1);
    if (pressed(GLFW_KEY_F)) st.frameRequest = true;
    if (pressed(GLFW_KEY_N)) newClipAtPlayhead(st, timeline_);
}

// [SECTION] modals and file actions

namespace {

// What the browser lists for each file action, and whether it saves (asks before overwriting).
std::vector<std::string> browserExtensions(FileAction a) {
    switch (a) {
        case FileAction::Open: return {".json", ".txt"};
        case FileAction::SaveAs: return {".json"};
        case FileAction::ImportMotion: return {".bvh", ".json", ".glb", ".npz"};
        case FileAction::ImportSmpl: return {".npz"};
        case FileAction::LoadCharacter: return {".glb", ".fbx", ".bvh"};
        case FileAction::MotionLibrary: return {".mdb"};
        case FileAction::ImportStmcAdd:
        case FileAction::ImportStmcReplace:
        case FileAction::ExportStmc: return {".txt"};
        case FileAction::ExportMotion: return {".json", ".bvh", ".glb", ".fbx", ".npz"};
        case FileAction::ExportPng:
        case FileAction::ExportContactSheet: return {".png"};
        case FileAction::ExportPngSequence:
        case FileAction::None: break;
    }
    return {};
}

FileBrowser::Mode browserMode(FileAction a) {
    switch (a) {
        case FileAction::SaveAs:
        case FileAction::ExportMotion:
        case FileAction::ExportStmc:
        case FileAction::ExportPng:
        case FileAction::ExportContactSheet: return FileBrowser::Mode::Save;
        case FileAction::ExportPngSequence: return FileBrowser::Mode::Folder;
        default: return FileBrowser::Mode::Open;
    }
}

}  // namespace

bool EditorApp::saveChecked(const std::filesystem::path& p) {
    EditorState& st = *state_;
    st.update(0);  // issues of the current revision
    if (!timeline::hasErrors(st.issues())) return st.save(p);
    impl_->saveWarningPath = p;
    impl_->openSaveWarning = true;
    st.notify(Message::Level::Warning, "The project has problems: confirm to save it anyway");
    return false;
}

// The status bar line (right of the menus) is drawn by menuBar; the toast floats over the
// top of the 3D view for EditorState::kToastSeconds, fading out in its last half second.
void EditorApp::toastAndStatus() {
    EditorState& st = *state_;
    // Not over a dialog (the file browser shows its own errors; the status line keeps the text).
    if (st.toastSeconds <= 0 || st.status.text.empty() || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) return;
    const float s = impl_->contentScale;
    const float alpha = static_cast<float>(std::min(1.0, st.toastSeconds / 0.5));
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    std::string text = printable(st.status.text, 300);
    const float wrap = std::max(200.0f * s, viewportW - 40.0f * s);
    ImVec2 ts = ImGui::CalcTextSize(text.c_str(), nullptr, false, wrap);
    const float pad = 10.0f * s;
    const float x = viewportX + std::max(8.0f * s, (viewportW - ts.x) * 0.5f - pad);
    const float y = viewportY + 34.0f * s;
    ImU32 bg = st.status.level == Message::Level::Error     ? IM_COL32(150, 40, 40, 235)
               : st.status.level == Message::Level::Warning ? IM_COL32(150, 110, 30, 235)
                                                            : IM_COL32(40, 90, 60, 235);
    auto fade = [&](ImU32 c) { return (c & 0x00FFFFFFu) | (static_cast<ImU32>(((c >> 24) & 0xFF) * alpha) << 24); };
    dl->AddRectFilled(ImVec2(x, y), ImVec2(x + ts.x + 2 * pad, y + ts.y + 2 * pad), fade(bg), 6.0f * s);
    dl->AddText(nullptr, 0, ImVec2(x + pad, y + pad), fade(IM_COL32(255, 255, 255, 255)), text.c_str(), nullptr, wrap);
    timeline_.widgets["toast"] = {x, y, ts.x + 2 * pad, ts.y + 2 * pad};
}

void EditorApp::runFileAction() {
    EditorState& st = *state_;
    Impl& im = *impl_;
    std::filesystem::path p = im.pathText;
    bool ok = false;
    const ClipId clip = im.exportSelectedOnly ? st.primarySelection() : kNoId;
    switch (im.fileAction) {
        case FileAction::Open: ok = st.open(p); break;
        case FileAction::SaveAs: ok = saveChecked(p); break;
        case FileAction::ImportMotion: ok = st.importMotion(p); break;
        case FileAction::ImportSmpl: ok = importSmpl(p); break;
        case FileAction::LoadCharacter: ok = st.loadCharacter(p); break;
        case FileAction::MotionLibrary: ok = st.setLibrary(p); break;
        case FileAction::ImportStmcAdd: ok = st.importStmcAdd(p); break;
        case FileAction::ImportStmcReplace: ok = st.open(p); break;
        case FileAction::ExportMotion: ok = st.exportMotion(p, clip); break;
        case FileAction::ExportStmc: ok = st.exportStmcText(p); break;
        case FileAction::ExportPng: ok = exportPngFrame(p, im.exportW, im.exportH); break;
        case FileAction::ExportPngSequence: ok = exportPngSequence(p, im.exportW, im.exportH, clip); break;
        case FileAction::ExportContactSheet: ok = exportContactSheet(p, im.exportW / 4, im.exportH / 4, 8, clip); break;
        case FileAction::None: break;
    }
    FileAction done = im.fileAction;
    im.fileAction = FileAction::None;
    // Continue a New/Open/Quit that waited for this save.
    if (ok && done == FileAction::SaveAs && im.afterConfirm != AfterConfirm::None) {
        AfterConfirm a = im.afterConfirm;
        im.afterConfirm = AfterConfirm::None;
        if (a == AfterConfirm::New) st.newDocument();
        else if (a == AfterConfirm::Quit) quit_ = true;
        else if (a == AfterConfirm::Open) {
            im.fileAction = FileAction::Open;
            im.pathText = st.projectPath.string();
            im.openFileDialog = true;
        } else if (a == AfterConfirm::ImportStmc) {
            im.fileAction = FileAction::ImportStmcReplace;
            im.pathText = "timeline.txt";
            im.openFileDialog = true;
        }
    }
}

void EditorApp::modals() {
    EditorState& st = *state_;
    Impl& im = *impl_;
    if (!im.recoveryChecked) {
        im.recoveryChecked = true;
        im.openRecovery = st.recoveryAvailable();
    }
    if (im.openRecovery) {
        ImGui::OpenPopup("Recover unsaved work?");
        im.openRecovery = false;
    }
    if (ImGui::BeginPopupModal("Recover unsaved work?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        // The newest autosave: which project and when; the others stay for the next start.
        const auto all = st.recoveries();
        if (all.empty()) ImGui::CloseCurrentPopup();
        else {
            const auto& r = all.front();
            ImGui::TextWrapped("Unsaved work from an earlier session: %s", printable(r.describe(), 300).c_str());
            ImGui::TextColored(kDim, "%s", printable(r.autosave.string(), 200).c_str());
            if (all.size() > 1) ImGui::TextColored(kDim, "(%zu older autosaves are kept for later)", all.size() - 1);
            if (ImGui::Button("Recover")) {
                st.recover(r);
                ImGui::CloseCurrentPopup();
            }
            timeline_.noteWidget("recovery.recover");
            ImGui::SameLine();
            if (ImGui::Button("Discard")) {
                st.discardRecovery(r);
                ImGui::CloseCurrentPopup();
            }
            timeline_.noteWidget("recovery.discard");
        }
        ImGui::EndPopup();
    }

    if (im.openSaveWarning) {
        ImGui::OpenPopup("Project has problems");
        im.openSaveWarning = false;
    }
    if (ImGui::BeginPopupModal("Project has problems", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        size_t errors = 0;
        for (const auto& i : st.issues()) errors += i.error;
        ImGui::Text("The project has %zu problem%s; it may not open or generate as expected:", errors, errors == 1 ? "" : "s");
        size_t shown = 0;
        for (const auto& i : st.issues())
            if (i.error && shown++ < 5) ImGui::BulletText("%s", printable(i.message, 100).c_str());
        ImGui::Text("Save to %s anyway?", printable(fullPath(im.saveWarningPath), 80).c_str());
        if (ImGui::Button("Save anyway")) {
            ImGui::CloseCurrentPopup();
            if (st.save(im.saveWarningPath)) {
                AfterConfirm a = im.afterConfirm;
                im.afterConfirm = AfterConfirm::None;
                if (a == AfterConfirm::New) st.newDocument();
                else if (a == AfterConfirm::Quit) quit_ = true;
            }
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) {
            ImGui::CloseCurrentPopup();
            im.afterConfirm = AfterConfirm::None;
            st.notify(Message::Level::Warning, "Not saved: fix the problems listed in Messages, or save anyway");
        }
        ImGui::EndPopup();
    }

    if (im.openConfirm) {
        ImGui::OpenPopup("Unsaved changes");
        im.openConfirm = false;
    }
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::Text("The project has unsaved changes. Save them first?");
        auto proceed = [&] {
            AfterConfirm a = im.afterConfirm;
            im.afterConfirm = AfterConfirm::None;
            if (a == AfterConfirm::New) st.newDocument();
            else if (a == AfterConfirm::Quit) {
                st.discardRecovery();
                quit_ = true;
            } else if (a == AfterConfirm::Open || a == AfterConfirm::ImportStmc) {
                im.fileAction = a == AfterConfirm::Open ? FileAction::Open : FileAction::ImportStmcReplace;
                im.pathText = a == AfterConfirm::Open ? st.projectPath.string() : std::string("timeline.txt");
                im.openFileDialog = true;
            }
        };
        if (ImGui::Button("Save")) {
            ImGui::CloseCurrentPopup();
            if (st.projectPath.empty()) {
                im.fileAction = FileAction::SaveAs;
                im.pathText = "project.json";
                im.openFileDialog = true;  // continues after the save
            } else if (st.save(st.projectPath)) proceed();
            else im.afterConfirm = AfterConfirm::None;
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard changes")) {
            ImGui::CloseCurrentPopup();
            st.history.clear();
            proceed();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) {
            im.afterConfirm = AfterConfirm::None;
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }

    if (im.openFileDialog) {
        ImGui::OpenPopup("File");
        im.openFileDialog = false;
        im.browser.open(im.pathText, browserExtensions(im.fileAction), browserMode(im.fileAction));
        if (!im.browser.error.empty()) st.notify(Message::Level::Error, im.browser.error);
    }
    {
        const ImVec2 ds = ImGui::GetIO().DisplaySize;
        ImGui::SetNextWindowSize(ImVec2(std::min(ds.x - 16.0f, 640.0f * im.contentScale), std::min(ds.y - 16.0f, 480.0f * im.contentScale)));
        ImGui::SetNextWindowPos(ImVec2(ds.x * 0.5f, ds.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    }
    // Opaque: the listing must not show the body through it.
    ImVec4 opaque = ImGui::GetStyleColorVec4(ImGuiCol_WindowBg);
    opaque.w = 1.0f;
    ImGui::PushStyleColor(ImGuiCol_PopupBg, opaque);
    const bool fileOpen = ImGui::BeginPopupModal("File", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
    ImGui::PopStyleColor();
    if (fileOpen) {
        const char* what = "";
        switch (im.fileAction) {
            case FileAction::Open: what = "Open project (.json) or STMC timeline (.txt)"; break;
            case FileAction::SaveAs: what = "Save project as"; break;
            case FileAction::ImportMotion: what = "Import motion (.bvh, .json, .glb, .npz) onto the current lane"; break;
            case FileAction::ImportSmpl: what = "Import an SMPL body model (.npz): replaces the drawn body"; break;
            case FileAction::LoadCharacter: what = "Character (.glb or .fbx skinned, .bvh skeleton): exports are retargeted onto it"; break;
            case FileAction::MotionLibrary: what = "Motion library (.mdb, from 'marionette library build'): the mocap model uses it"; break;
            case FileAction::ImportStmcAdd: what = "Import STMC timeline text: its lanes are added (one undo step)"; break;
            case FileAction::ImportStmcReplace: what = "Import STMC timeline text (replaces the project)"; break;
            case FileAction::ExportMotion: what = "Export motion (.json .bvh .glb .fbx .npz, by extension)"; break;
            case FileAction::ExportStmc: what = "Export the timeline as STMC text"; break;
            case FileAction::ExportPng: what = "Export the current frame as PNG"; break;
            case FileAction::ExportPngSequence: what = "Export every frame as PNGs into a folder"; break;
            case FileAction::ExportContactSheet: what = "Export a contact sheet (8 frames) as PNG"; break;
            case FileAction::None: break;
        }
        const bool isExport = im.fileAction == FileAction::ExportMotion || im.fileAction == FileAction::ExportPngSequence ||
                              im.fileAction == FileAction::ExportContactSheet;
        const bool isPng = im.fileAction == FileAction::ExportPng || im.fileAction == FileAction::ExportPngSequence ||
                           im.fileAction == FileAction::ExportContactSheet;
        ImGui::TextUnformatted(what);
        // Room below the listing: name, error, buttons and the export options.
        const float line = ImGui::GetFrameHeightWithSpacing();
        const float below = line * (4.2f + (isExport ? 1.0f : 0.0f) + (isPng ? 1.0f : 0.0f));
        const std::string errorBefore = im.browser.error;
        FileBrowser::Result r = im.browser.draw(im.contentScale, ImGui::GetContentRegionAvail().y - below, timeline_.widgets);
        if (!im.browser.error.empty() && im.browser.error != errorBefore) st.notify(Message::Level::Error, im.browser.error);
        const bool enter = r == FileBrowser::Result::Chosen;
        if (enter) im.pathText = im.browser.target().string();
        if (r == FileBrowser::Result::Chosen && im.browser.mode == FileBrowser::Mode::Folder && im.browser.name.empty())
            im.pathText = im.browser.dir.string();
        if (isExport) {
            const bool sel = st.primarySelection() != kNoId;
            int which = im.exportSelectedOnly && sel ? 1 : 0;
            ImGui::RadioButton("Whole timeline", &which, 0);
            ImGui::SameLine();
            if (!sel) ImGui::BeginDisabled();
            ImGui::RadioButton("Selected clip only", &which, 1);
            if (!sel) ImGui::EndDisabled();
            im.exportSelectedOnly = which == 1;
        }
        if (isPng) {
            int wh[2] = {im.exportW, im.exportH};
            ImGui::SetNextItemWidth(200 * im.contentScale);
            if (ImGui::InputInt2("Size (pixels)", wh)) {
                im.exportW = std::clamp(wh[0], 16, 8192);
                im.exportH = std::clamp(wh[1], 16, 8192);
            }
        }
        if (enter) {
            ImGui::CloseCurrentPopup();
            runFileAction();
        } else if (r == FileBrowser::Result::Cancelled) {
            im.fileAction = FileAction::None;
            im.afterConfirm = AfterConfirm::None;
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

}  // namespace mar::ui
