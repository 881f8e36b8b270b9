#include "ui/editor_timeline.h"

#include "core/util/text_format.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mar::ui {
namespace {

using timeline::Clip;
using timeline::Lane;

int resizeCallback(ImGuiInputTextCallbackData* d) {
    if (d->EventFlag == ImGuiInputTextFlags_CallbackResize) {
        auto* s = static_cast<std::string*>(d->UserData);
        s->resize(static_cast<size_t>(d->BufTextLen));
        d->Buf = s->data();
    }
    return 0;
}

ImU32 rgbaToImU32(uint32_t rgba, float alphaScale = 1.0f) {
    int r = (rgba >> 24) & 255, g = (rgba >> 16) & 255, b = (rgba >> 8) & 255, a = rgba & 255;
    return IM_COL32(r, g, b, static_cast<int>(a * alphaScale));
}

ImU32 darken(uint32_t rgba, float k) {
    int r = (rgba >> 24) & 255, g = (rgba >> 16) & 255, b = (rgba >> 8) & 255;
    return IM_COL32(static_cast<int>(r * k), static_cast<int>(g * k), static_cast<int>(b * k), 255);
}

// Text for drawing: printable ASCII and valid-looking UTF-8 kept, control characters shown as
// spaces, cut to `maxBytes` so a 10,000-character prompt costs nothing per frame.
std::string displayText(const std::string& s, size_t maxBytes = 160) {
    std::string out;
    out.reserve(std::min(s.size(), maxBytes + 3));
    for (size_t i = 0; i < s.size() && out.size() < maxBytes; ++i) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        out.push_back(c < 32 || c == 127 ? ' ' : static_cast<char>(c));
    }
    if (out.size() < s.size()) out += "...";
    return out;
}

unsigned partsFor(TimelineView& v, const EditorState& st, const Clip& c) {
    if (c.partsOverride) return *c.partsOverride;
    if (const timeline::Composition* comp = st.composition())
        if (const timeline::ClipResult* r = comp->result(c.id)) return r->parts;
    auto it = v.partsCache.find(c.prompt);
    if (it != v.partsCache.end()) return it->second;
    if (v.partsCache.size() > 4096) v.partsCache.clear();
    unsigned p = timeline::clipParts(c);
    v.partsCache.emplace(c.prompt, p);
    return p;
}

enum class ClipState { Generating, Ready, Fallback, Error, Conflict };

ClipState clipState(const EditorState& st, const Clip& c) {
    const timeline::Composition* comp = st.composition();
    const timeline::ClipResult* r = comp ? comp->result(c.id) : nullptr;
    if (!r) return st.generating() ? ClipState::Generating : (c.mute ? ClipState::Ready : ClipState::Error);
    if (!r->ok || !r->error.empty()) return ClipState::Error;
    for (const auto& k : comp->conflicts)
        if (k.loser == c.id) return ClipState::Conflict;
    if (r->fallback || !r->unused.empty()) return ClipState::Fallback;
    return ClipState::Ready;
}

const double kStepChoices[] = {1.0 / 30, 0.1, 0.2, 0.5, 1, 2, 5, 10, 15, 30, 60, 120, 300};

double snapTime(const EditorState& st, const TimelineView& v, double t, double dur, LaneId lane,
                const std::map<ClipId, double>& moving) {
    if (!v.snap) return t;
    const double tol = 8.0 / v.pixelsPerSecond;
    double best = t, bestD = tol;
    auto consider = [&](double cand) {
        if (std::fabs(cand - t) < bestD) {
            bestD = std::fabs(cand - t);
            best = cand;
        }
    };
    consider(0.0);
    consider(st.playhead);
    consider(st.playhead - dur);
    for (const Clip& o : st.doc.clips) {
        if (moving.count(o.id) || o.lane != lane) continue;
        consider(o.end());
        consider(o.start - dur);
    }
    if (bestD < tol) return best;
    return std::round(t * st.doc.fps) / st.doc.fps;  // frames
}

}  // namespace

bool inputString(const char* label, std::string* s, int flags) {
    return ImGui::InputText(label, s->data(), s->capacity() + 1, flags | ImGuiInputTextFlags_CallbackResize, resizeCallback, s);
}

bool inputStringMultiline(const char* label, std::string* s, float w, float h, int flags) {
    return ImGui::InputTextMultiline(label, s->data(), s->capacity() + 1, ImVec2(w, h),
                                     flags | ImGuiInputTextFlags_CallbackResize, resizeCallback, s);
}

void TimelineView::noteWidget(const std::string& name) {
    ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    widgets[name] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

namespace {

// Holds characters ImGui queued this frame that no text field took (they would be dropped at
// the end of the frame) so they can be given to the field once it is active.
void keepTypedCharacters(std::vector<unsigned>& held) {
    ImGuiIO& io = ImGui::GetIO();
    for (ImWchar w : io.InputQueueCharacters) held.push_back(w);
    io.InputQueueCharacters.resize(0);
}

// Puts held characters back in front of this frame's queue.
void requeueCharacters(std::vector<unsigned>& held) {
    if (held.empty()) return;
    ImGuiIO& io = ImGui::GetIO();
    ImVector<ImWchar> q;
    for (unsigned c : held) q.push_back(static_cast<ImWchar>(c));
    for (ImWchar c : io.InputQueueCharacters) q.push_back(c);
    io.InputQueueCharacters.swap(q);
    held.clear();
}

}  // namespace

bool laneLocked(const EditorState& st, LaneId lane) {
    const Lane* l = st.doc.lane(lane);
    return l && l->locked;
}

bool refuseLocked(EditorState& st, ClipId clip) {
    const Clip* c = st.doc.clip(clip);
    if (!c || !laneLocked(st, c->lane)) return false;
    st.notify(Message::Level::Warning, "\"" + st.doc.lane(c->lane)->name + "\" is locked: unlock it (L) to change " + clipName(st.doc, *c));
    return true;
}

void deleteSelection(EditorState& st) {
    st.history.beginGroup("Delete clips");
    for (ClipId c : std::vector<ClipId>(st.selection))
        if (!refuseLocked(st, c)) st.execute(std::make_unique<timeline::RemoveClip>(c));
    st.history.endGroup();
}

ClipId newClip(EditorState& st, TimelineView& v, LaneId lane, double t) {
    if (!st.doc.lane(lane)) return kNoId;
    if (laneLocked(st, lane)) {
        st.notify(Message::Level::Warning, "\"" + st.doc.lane(lane)->name + "\" is locked: unlock it (L) to add clips");
        return kNoId;
    }
    t = std::max(0.0, t);
    // Inside a clip: the new one starts where that one ends (never hidden under it).
    for (const Clip* o : st.doc.clipsOnLane(lane))
        if (t >= o->start - 1e-9 && t < o->end() - 1e-9) t = o->end();
    double dur = 3.0;
    for (const Clip* o : st.doc.clipsOnLane(lane))
        if (o->start > t + 1e-9) dur = std::min(dur, o->start - t);
    dur = std::max(dur, 0.5);
    auto cmd = std::make_unique<timeline::AddClip>(lane, t, dur, "");
    auto* raw = cmd.get();
    if (!st.execute(std::move(cmd))) return kNoId;
    st.currentLane = lane;
    st.select(raw->createdId(), false);
    v.editingClip = raw->createdId();
    v.editText.clear();
    v.editFocus = true;
    v.editAge = 0;
    v.editCreated = true;
    return raw->createdId();
}

ClipId newClipAtPlayhead(EditorState& st, TimelineView& v) {
    LaneId lane = st.ensureLane();
    return lane == kNoId ? kNoId : newClip(st, v, lane, st.playhead);
}

void setRangeIn(EditorState& st) {
    const double out = st.doc.rangeOut >= 0 && st.doc.rangeOut <= st.playhead ? -1.0 : st.doc.rangeOut;
    st.setRange(st.playhead, out);
}

void setRangeOut(EditorState& st) {
    const double in = st.doc.rangeIn < 0 || st.doc.rangeIn >= st.playhead ? (st.playhead > 0 ? 0.0 : -1.0) : st.doc.rangeIn;
    st.setRange(in, st.playhead);
}

void addMarkerAtPlayhead(EditorState& st) {
    std::vector<timeline::Marker> ms = st.doc.markers;
    for (const auto& m : ms)
        if (std::fabs(m.time - st.playhead) < 0.5 / st.doc.fps) return;  // one marker per frame
    ms.push_back({st.playhead, "M" + std::to_string(st.doc.markers.size() + 1)});
    st.execute(std::make_unique<timeline::SetMarkers>(std::move(ms), "Add marker"));
}

bool bakeToKeys(EditorState& st, ClipId id) {
    const Clip* c = st.doc.clip(id);
    if (!c) return false;
    timeline::Composer composer;
    auto baked = timeline::bakeClip(st.doc, id, composer);
    if (!baked) {
        st.error(baked.message());
        return false;
    }
    // The baked motion is already timed and repeated, and drives the parts the clip drove.
    st.history.beginGroup("Bake to keys");
    bool ok = st.execute(std::make_unique<timeline::AddBakedVersion>(id, std::move(baked->motion)));
    if (ok && st.doc.clip(id)->speed != 1.0) ok = st.execute(timeline::setSpeed(id, 1.0));
    if (ok && st.doc.clip(id)->repeat != 1) ok = st.execute(timeline::setRepeat(id, 1));
    if (ok && !st.doc.clip(id)->partsOverride) ok = st.execute(timeline::setPartsOverride(id, baked->parts));
    st.history.endGroup();
    if (ok) st.notify(Message::Level::Info, "Baked " + clipName(st.doc, *st.doc.clip(id)) + " to keys: its motion is now an imported source (v" +
                                                std::to_string(st.doc.clip(id)->versions.size()) + ")");
    return ok;
}

void commitPrompt(EditorState& st, ClipId id, const std::string& prompt) {
    const Clip* c = st.doc.clip(id);
    if (!c || prompt == c->prompt || refuseLocked(st, id)) return;
    const bool first = c->prompt.find_first_not_of(" \t") == std::string::npos && c->versions.size() == 1 &&
                       !c->versions.front().source;
    st.history.beginGroup(first ? "Set prompt" : "Change prompt");
    if (st.execute(std::make_unique<timeline::ChangePrompt>(id, prompt)) && first) {
        c = st.doc.clip(id);
        double dur = timeline::naturalDuration(prompt, c->model);
        for (const Clip* o : st.doc.clipsOnLane(c->lane))
            if (o->id != id && o->start > c->start + 1e-9) dur = std::min(dur, o->start - c->start);
        if (dur >= timeline::kMinClipDuration && std::fabs(dur - c->duration) > 1e-6)
            st.execute(std::make_unique<timeline::ResizeClip>(id, timeline::Edge::End, c->start + dur));
    }
    st.history.endGroup();
}

void drawTimeline(EditorState& st, TimelineView& v) {
    ImGuiIO& io = ImGui::GetIO();
    timeline::Document& doc = st.doc;

    // ---- toolbar ----
    // Wraps to more lines in a narrow window (the layout makes room: TimelineView::toolbarLines).
    static const char* const kHint = "double-click a lane: new clip | drag: move | edges: resize (alt: time-scale) | knobs: blend | ctrl+wheel: zoom";
    int lines = 1;
    bool hintFits = true;
    const float rightEdge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    auto flow = [&](const char* label, bool checkbox, bool hint = false) {
        const ImGuiStyle& sty = ImGui::GetStyle();
        float w = ImGui::CalcTextSize(label).x + (hint ? 0.0f : 2.0f * sty.FramePadding.x);
        if (checkbox) w += ImGui::GetFrameHeight() + sty.ItemInnerSpacing.x;
        if (ImGui::GetItemRectMax().x + sty.ItemSpacing.x + w <= rightEdge) ImGui::SameLine();
        else if (hint) hintFits = false;  // the hint is left out rather than given a line of its own
        else ++lines;
    };
    if (ImGui::SmallButton("+ Lane")) {
        auto cmd = std::make_unique<timeline::AddLane>("Lane " + std::to_string(doc.lanes.size() + 1));
        auto* raw = cmd.get();
        if (st.execute(std::move(cmd))) st.currentLane = raw->createdId();
    }
    v.noteWidget("timeline.add_lane");
    flow("+ Clip", false);
    if (ImGui::SmallButton("+ Clip")) newClipAtPlayhead(st, v);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("New clip at the playhead on the selected lane (N)");
    v.noteWidget("timeline.add_clip");
    flow("Split at playhead", false);
    const ClipId sel = st.primarySelection();
    ImGui::BeginDisabled(sel == kNoId);
    if (ImGui::SmallButton("Split at playhead") && sel != kNoId && !refuseLocked(st, sel))
        st.execute(std::make_unique<timeline::SplitClip>(sel, st.playhead));
    flow("Duplicate", false);
    if (ImGui::SmallButton("Duplicate") && sel != kNoId && !refuseLocked(st, sel)) {
        auto cmd = std::make_unique<timeline::DuplicateClip>(sel);
        auto* raw = cmd.get();
        if (st.execute(std::move(cmd))) st.select(raw->createdId(), false);
    }
    flow("Delete", false);
    if (ImGui::SmallButton("Delete") && sel != kNoId) deleteSelection(st);
    ImGui::EndDisabled();
    flow("Snap", true);
    ImGui::Checkbox("Snap", &v.snap);
    flow("Frames", true);
    ImGui::Checkbox("Frames", &v.rulerFrames);
    v.noteWidget("timeline.frames");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Ruler in frame numbers instead of seconds");
    flow("In", false);
    if (ImGui::SmallButton("In")) setRangeIn(st);
    v.noteWidget("timeline.in");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Playback range starts at the playhead (I)");
    flow("Out", false);
    if (ImGui::SmallButton("Out")) setRangeOut(st);
    v.noteWidget("timeline.out");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Playback range ends at the playhead (O)");
    if (st.doc.rangeIn >= 0 || st.doc.rangeOut >= 0) {
        flow("Clear range", false);
        if (ImGui::SmallButton("Clear range")) st.setRange(-1, -1);
        v.noteWidget("timeline.clear_range");
    }
    flow("+ Marker", false);
    if (ImGui::SmallButton("+ Marker")) addMarkerAtPlayhead(st);
    v.noteWidget("timeline.add_marker");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Marker at the playhead (M); click a marker to jump, double-click to rename, right-click to remove");
    flow(kHint, false, true);
    if (hintFits) ImGui::TextDisabled("%s", kHint);  // only when it fits on the last line

    v.toolbarLines = lines;
    // ---- geometry ----
    ImDrawList* dl = ImGui::GetWindowDrawList();
    ImVec2 origin = ImGui::GetCursorScreenPos();
    ImVec2 avail = ImGui::GetContentRegionAvail();
    if (avail.x < v.headerWidth + 40 || avail.y < v.rulerHeight + 10) return;
    v.tracksX = origin.x + v.headerWidth;
    v.tracksY = origin.y + v.rulerHeight;
    v.tracksW = avail.x - v.headerWidth;
    v.tracksH = avail.y - v.rulerHeight;
    const int numLanes = static_cast<int>(doc.lanes.size());
    const int visibleLanes = std::max(1, static_cast<int>(v.tracksH / v.laneHeight));
    v.firstLane = std::clamp(v.firstLane, 0, std::max(0, numLanes - visibleLanes));
    const float x1 = v.tracksX + v.tracksW, y1 = v.tracksY + v.tracksH;

    // The background shows only at the ruler's corner, between the lane rows and below them;
    // painting it under the rows too would double the timeline's fill on software GL.
    const ImU32 background = IM_COL32(30, 32, 36, 255);
    dl->AddRectFilled(ImVec2(origin.x, origin.y), ImVec2(v.tracksX, v.tracksY), background);
    float rowsEnd = v.tracksY;
    for (int i = v.firstLane; i < numLanes && i < v.firstLane + visibleLanes + 1; ++i) {
        const float ly1 = v.tracksY + static_cast<float>(i - v.firstLane + 1) * v.laneHeight;
        if (ly1 - v.laneHeight >= y1) break;
        dl->AddRectFilled(ImVec2(origin.x, ly1 - 1), ImVec2(x1, std::min(ly1, y1)), background);
        rowsEnd = ly1;
    }
    if (rowsEnd < y1) dl->AddRectFilled(ImVec2(origin.x, rowsEnd), ImVec2(x1, y1), background);

    // ---- ruler ----
    double step = kStepChoices[std::size(kStepChoices) - 1];
    for (double s : kStepChoices)
        if (s * v.pixelsPerSecond >= 70.0) {
            step = s;
            break;
        }
    dl->PushClipRect(ImVec2(v.tracksX, origin.y), ImVec2(x1, y1), true);
    dl->AddRectFilled(ImVec2(v.tracksX, origin.y), ImVec2(x1, v.tracksY), IM_COL32(44, 47, 53, 255));
    double tEnd = v.timeAt(x1);
    for (double t = std::floor(std::max(0.0, v.scrollSeconds) / step) * step; t <= tEnd; t += step) {
        float x = v.xAt(t);
        dl->AddLine(ImVec2(x, v.tracksY - 8), ImVec2(x, v.tracksY), IM_COL32(160, 160, 160, 255));
        dl->AddLine(ImVec2(x, v.tracksY), ImVec2(x, y1), IM_COL32(255, 255, 255, 14));
        char buf[32];
        if (v.rulerFrames) std::snprintf(buf, sizeof buf, "%ld", std::lround(t * doc.fps));
        else if (step < 1.0) std::snprintf(buf, sizeof buf, "%.1fs", t);
        else std::snprintf(buf, sizeof buf, "%.0fs", t);
        dl->AddText(ImVec2(x + 3, origin.y + 2), IM_COL32(200, 200, 200, 255), buf);
    }
    // The playback range (shaded outside it) and the markers (flags on the ruler).
    for (size_t i = 0; i < doc.markers.size(); ++i) {
        const float x = v.xAt(doc.markers[i].time);
        if (x < v.tracksX - 40 || x > x1) continue;
        dl->AddTriangleFilled(ImVec2(x, v.tracksY - 2), ImVec2(x - 5, v.tracksY - 11), ImVec2(x + 5, v.tracksY - 11), IM_COL32(250, 210, 70, 255));
        dl->AddLine(ImVec2(x, v.tracksY), ImVec2(x, y1), IM_COL32(250, 210, 70, 60));
        dl->AddText(ImVec2(x + 6, v.tracksY - 14), IM_COL32(250, 210, 70, 255), displayText(doc.markers[i].name, 24).c_str());
        v.widgets["marker." + std::to_string(i)] = {x - 5, v.tracksY - 12, 10, 12};
    }
    dl->PopClipRect();
    if (v.renamingMarker >= static_cast<int>(doc.markers.size())) v.renamingMarker = -1;
    if (v.renamingMarker >= 0) {
        const size_t mi = static_cast<size_t>(v.renamingMarker);
        const float w = 140.0f * ImGui::GetFontSize() / 13.0f;
        ImGui::SetCursorScreenPos(ImVec2(std::clamp(v.xAt(doc.markers[mi].time) + 6, v.tracksX, std::max(v.tracksX, x1 - w)), origin.y));
        ImGui::SetNextItemWidth(w);
        if (v.markerFocus) {
            ImGui::SetKeyboardFocusHere();
            v.markerFocus = false;
        }
        bool done = inputString("##markername", &v.markerText, ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
        if (done || ImGui::IsItemDeactivated()) {
            if (!ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)) && v.markerText != doc.markers[mi].name) {
                std::vector<timeline::Marker> ms = doc.markers;
                ms[mi].name = v.markerText;
                st.execute(std::make_unique<timeline::SetMarkers>(std::move(ms), "Rename marker"));
            }
            v.renamingMarker = -1;
        }
    }

    // ---- lanes: headers and rows ----
    struct ClipRect {
        ClipId id;
        float x0, y0, x1, y1;
        float hin = 0, hout = 0;  // blend handle knobs (x)
    };
    std::vector<ClipRect> rects;
    auto laneIndexAt = [&](float y) -> int {
        if (y < v.tracksY) return -1;
        int i = v.firstLane + static_cast<int>((y - v.tracksY) / v.laneHeight);
        return i < numLanes ? i : -1;
    };
    bool anySolo = std::any_of(doc.lanes.begin(), doc.lanes.end(), [](const Lane& l) { return l.solo; });
    LaneId removeLane = kNoId;
    for (int i = v.firstLane; i < numLanes && i < v.firstLane + visibleLanes + 1; ++i) {
        const Lane lane = doc.lanes[static_cast<size_t>(i)];  // copy: commands below may reallocate
        float ly0 = v.tracksY + (i - v.firstLane) * v.laneHeight, ly1 = ly0 + v.laneHeight;
        if (ly0 >= y1) break;
        bool current = lane.id == st.currentLane;
        bool silent = lane.mute || (anySolo && !lane.solo);
        dl->AddRectFilled(ImVec2(origin.x, ly0), ImVec2(v.tracksX, ly1 - 1), current ? IM_COL32(58, 64, 76, 255) : IM_COL32(44, 47, 53, 255));
        dl->AddRectFilled(ImVec2(origin.x, ly0), ImVec2(origin.x + 5, ly1 - 1), rgbaToImU32(lane.color));
        dl->AddRectFilled(ImVec2(v.tracksX, ly0), ImVec2(x1, ly1 - 1), silent ? IM_COL32(26, 26, 28, 255) : IM_COL32(36, 39, 44, 255));
        ImGui::PushID(static_cast<int>(lane.id));
        ImGui::SetCursorScreenPos(ImVec2(origin.x + 10, ly0 + 4));
        if (v.renamingLane == lane.id) {
            ImGui::SetNextItemWidth(v.headerWidth - 16);
            if (v.renameFocus) {
                ImGui::SetKeyboardFocusHere();
                v.renameFocus = false;
            }
            bool done = inputString("##rename", &v.renameText, ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
            if (done || ImGui::IsItemDeactivated()) {
                if (!ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)) && v.renameText != lane.name)
                    st.execute(std::make_unique<timeline::RenameLane>(lane.id, v.renameText));
                v.renamingLane = kNoId;
            }
        } else {
            std::string name = displayText(lane.name, 40);
            if (ImGui::Selectable(name.c_str(), current, ImGuiSelectableFlags_AllowDoubleClick, ImVec2(v.headerWidth - 16, 0))) {
                st.currentLane = lane.id;
                if (ImGui::IsMouseDoubleClicked(0)) {
                    v.renamingLane = lane.id;
                    v.renameText = lane.name;
                    v.renameFocus = true;
                }
            }
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("Double-click to rename");
        }
        ImGui::SetCursorScreenPos(ImVec2(origin.x + 10, ly0 + 22));
        auto flagButton = [&](const char* label, bool on, timeline::LaneFlag f) {
            if (on) ImGui::PushStyleColor(ImGuiCol_Button, IM_COL32(200, 140, 40, 255));
            if (ImGui::SmallButton(label)) st.execute(std::make_unique<timeline::SetLaneFlag>(lane.id, f, !on));
            if (on) ImGui::PopStyleColor();
        };
        flagButton("M", lane.mute, timeline::LaneFlag::Mute);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Mute lane");
        ImGui::SameLine();
        flagButton("S", lane.solo, timeline::LaneFlag::Solo);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Solo lane");
        ImGui::SameLine();
        flagButton("L", lane.locked, timeline::LaneFlag::Lock);
        v.noteWidget("lane." + std::to_string(i) + ".lock");
        if (ImGui::IsItemHovered()) ImGui::SetTooltip(lane.locked ? "Unlock lane" : "Lock lane: no changes to its clips");
        ImGui::SameLine();
        if (ImGui::SmallButton("x")) removeLane = lane.id;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Remove lane and its clips");
        ImGui::PopID();
    }
    if (removeLane != kNoId) {
        if (laneLocked(st, removeLane)) st.notify(Message::Level::Warning, "The lane is locked: unlock it (L) before removing it");
        else st.execute(std::make_unique<timeline::RemoveLane>(removeLane));
    }

    // ---- clips ----
    const timeline::Composition* comp = st.composition();
    dl->PushClipRect(ImVec2(v.tracksX, v.tracksY), ImVec2(x1, y1), true);
    for (int i = v.firstLane; i < numLanes; ++i) {
        const Lane& lane = doc.lanes[static_cast<size_t>(i)];
        float ly0 = v.tracksY + (i - v.firstLane) * v.laneHeight;
        if (ly0 >= y1) break;
        for (const Clip* c : doc.clipsOnLane(lane.id)) {
            float cx0 = v.xAt(c->start), cx1 = std::max(cx0 + 3.0f, v.xAt(c->end()));
            if (cx1 < v.tracksX || cx0 > x1) continue;
            ClipRect r{c->id, cx0, ly0 + 2, cx1, ly0 + v.laneHeight - 3, cx0, cx1};
            rects.push_back(r);
            ClipState cs = clipState(st, *c);
            ImU32 fill = darken(lane.color, 0.75f), border = IM_COL32(0, 0, 0, 160);
            const char* tag = "";
            switch (cs) {
                case ClipState::Generating: fill = darken(lane.color, 0.45f); tag = "generating..."; break;
                case ClipState::Ready: break;
                case ClipState::Fallback: fill = IM_COL32(176, 128, 36, 255); tag = "not understood / unused words"; break;
                case ClipState::Error: fill = IM_COL32(170, 50, 50, 255); tag = "error"; break;
                case ClipState::Conflict: tag = "gives up parts"; break;
            }
            if (c->mute) fill = IM_COL32(70, 70, 70, 255);
            dl->AddRectFilled(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), fill, 4.0f);
            if (cs == ClipState::Conflict)  // lost some parts to a clip with fewer parts (SINC rule)
                dl->AddRectFilled(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y0 + 3), IM_COL32(190, 110, 230, 255), 4.0f);
            if (st.isSelected(c->id)) border = IM_COL32(255, 255, 255, 255);
            dl->AddRect(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), border, 4.0f, 0, st.isSelected(c->id) ? 2.0f : 1.0f);
            if (lane.locked)  // hatched: nothing on a locked lane can be changed
                for (float hx = r.x0 - (r.y1 - r.y0); hx < r.x1; hx += 9.0f)
                    dl->AddLine(ImVec2(std::max(r.x0, hx), r.y1 - (std::max(r.x0, hx) - hx)),
                                ImVec2(std::min(r.x1, hx + (r.y1 - r.y0)), r.y1 - (std::min(r.x1, hx + (r.y1 - r.y0)) - hx)),
                                IM_COL32(0, 0, 0, 70), 1.0f);
            dl->PushClipRect(ImVec2(std::max(r.x0 + 3, v.tracksX), r.y0), ImVec2(std::min(r.x1 - 3, x1), r.y1), true);
            std::string label = !c->name.empty() ? displayText(c->name) : c->prompt.empty() ? std::string("(empty prompt)") : displayText(c->prompt);
            if (c->versions.size() > 1) label += "  [v" + std::to_string(c->versions.size()) + "]";
            dl->AddText(ImVec2(r.x0 + 5, r.y0 + 2), IM_COL32(255, 255, 255, 255), label.c_str());
            if (*tag) dl->AddText(ImVec2(r.x0 + 5 + 7 * 10, r.y1 - 15), IM_COL32(255, 255, 255, 170), tag);
            // Part badges: root, spine, head, left arm, right arm, left leg, right leg.
            unsigned parts = partsFor(v, st, *c);
            for (int p = 0; p < kNumParts; ++p) {
                float bx = r.x0 + 5 + p * 9.0f, by = r.y1 - 11;
                bool on = parts & (1u << p);
                dl->AddRectFilled(ImVec2(bx, by), ImVec2(bx + 7, by + 7), on ? IM_COL32(255, 255, 255, 230) : IM_COL32(0, 0, 0, 90));
                if (c->partsOverride) dl->AddRect(ImVec2(bx - 1, by - 1), ImVec2(bx + 8, by + 8), IM_COL32(255, 220, 80, 255));
            }
            dl->PopClipRect();
            // Blend handles: the ramp in (transition-in) from the start, the ramp out (crossfade
            // when the clip lets go of its parts) to the end; the knob on top drags each.
            const float hin = std::min(r.x1, r.x0 + static_cast<float>(c->transitionIn * v.pixelsPerSecond));
            const float hout = std::max(r.x0, r.x1 - static_cast<float>(c->blendOverlap * v.pixelsPerSecond));
            const ImU32 ramp = IM_COL32(255, 255, 255, st.isSelected(c->id) ? 150 : 70);
            dl->AddLine(ImVec2(r.x0, r.y1), ImVec2(hin, r.y0), ramp, 1.5f);
            dl->AddLine(ImVec2(hout, r.y0), ImVec2(r.x1, r.y1), ramp, 1.5f);
            const float k = 4.0f;
            dl->AddRectFilled(ImVec2(hin - k, r.y0), ImVec2(hin + k, r.y0 + 2 * k), IM_COL32(120, 230, 255, 235), 2.0f);
            dl->AddRectFilled(ImVec2(hout - k, r.y0), ImVec2(hout + k, r.y0 + 2 * k), IM_COL32(255, 190, 90, 235), 2.0f);
            v.widgets["clip." + std::to_string(c->id) + ".blend_in"] = {hin - k, r.y0, 2 * k, 2 * k};
            v.widgets["clip." + std::to_string(c->id) + ".blend_out"] = {hout - k, r.y0, 2 * k, 2 * k};
            rects.back().hin = hin;
            rects.back().hout = hout;
        }
    }
    // Outside the playback range is shaded over lanes and clips; the range is a bar under the ruler.
    if (doc.rangeIn >= 0 || doc.rangeOut >= 0) {
        const float a = std::max(v.tracksX, doc.rangeIn >= 0 ? v.xAt(doc.rangeIn) : v.tracksX);
        const float b = std::min(x1, doc.rangeOut >= 0 ? v.xAt(doc.rangeOut) : x1);
        dl->PushClipRect(ImVec2(v.tracksX, origin.y), ImVec2(x1, y1), true);
        if (a > v.tracksX) dl->AddRectFilled(ImVec2(v.tracksX, v.tracksY), ImVec2(a, y1), IM_COL32(0, 0, 0, 110));
        if (b < x1) dl->AddRectFilled(ImVec2(b, v.tracksY), ImVec2(x1, y1), IM_COL32(0, 0, 0, 110));
        if (b > a) dl->AddRectFilled(ImVec2(a, v.tracksY - 4), ImVec2(b, v.tracksY), IM_COL32(90, 200, 120, 220));
        dl->PopClipRect();
    }
    // Playhead.
    float px = v.xAt(st.playhead);
    if (px >= v.tracksX && px <= x1) {
        dl->AddLine(ImVec2(px, origin.y), ImVec2(px, y1), IM_COL32(255, 80, 60, 255), 2.0f);
        dl->AddTriangleFilled(ImVec2(px - 6, origin.y), ImVec2(px + 6, origin.y), ImVec2(px, origin.y + 8), IM_COL32(255, 80, 60, 255));
    }
    dl->PopClipRect();
    (void)comp;

    // ---- interaction over the tracks ----
    ImGui::SetCursorScreenPos(ImVec2(v.tracksX, origin.y));
    ImGui::InvisibleButton("##tracks", ImVec2(v.tracksW, avail.y),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
    const bool hovered = ImGui::IsItemHovered();
    const ImVec2 mp = io.MousePos;
    auto hitClip = [&](float x, float y) -> const ClipRect* {
        for (auto it = rects.rbegin(); it != rects.rend(); ++it)
            if (x >= it->x0 && x <= it->x1 && y >= it->y0 && y <= it->y1) return &*it;
        return nullptr;
    };

    if (hovered && io.MouseWheel != 0.0f) {
        if (io.KeyCtrl) {
            double tMouse = v.timeAt(mp.x);
            v.pixelsPerSecond = std::clamp(v.pixelsPerSecond * std::pow(1.15, io.MouseWheel), 5.0, 1000.0);
            v.scrollSeconds = tMouse - (mp.x - v.tracksX) / v.pixelsPerSecond;
        } else if (io.KeyShift) {
            v.firstLane -= static_cast<int>(io.MouseWheel);
        } else {
            v.scrollSeconds -= io.MouseWheel * 60.0 / v.pixelsPerSecond;
        }
    }
    if (hovered && io.MouseWheelH != 0.0f) v.scrollSeconds -= io.MouseWheelH * 60.0 / v.pixelsPerSecond;
    v.scrollSeconds = std::max(-0.5, v.scrollSeconds);

    if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Middle)) v.drag = TimelineView::Drag::Pan;
    if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && mp.y < v.tracksY) {
        for (size_t i = 0; i < doc.markers.size(); ++i)
            if (mp.y >= v.tracksY - 14 && std::fabs(mp.x - v.xAt(doc.markers[i].time)) <= 6) {
                std::vector<timeline::Marker> ms = doc.markers;
                ms.erase(ms.begin() + static_cast<std::ptrdiff_t>(i));
                st.execute(std::make_unique<timeline::SetMarkers>(std::move(ms), "Remove marker"));
                break;
            }
    } else if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
        if (const ClipRect* r = hitClip(mp.x, mp.y)) {
            if (!st.isSelected(r->id)) st.select(r->id, false);
            ImGui::OpenPopup("##clipmenu");
        }
    }

    if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        const ClipRect* r = hitClip(mp.x, mp.y);
        const bool dbl = ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
        int onMarker = -1;
        for (size_t i = 0; i < doc.markers.size(); ++i)
            if (mp.y < v.tracksY && mp.y >= v.tracksY - 14 && std::fabs(mp.x - v.xAt(doc.markers[i].time)) <= 6) onMarker = static_cast<int>(i);
        if (onMarker >= 0) {
            st.playing = false;
            st.playhead = doc.markers[static_cast<size_t>(onMarker)].time;
            v.drag = TimelineView::Drag::None;
            if (dbl) {  // rename it
                v.renamingMarker = onMarker;
                v.markerText = doc.markers[static_cast<size_t>(onMarker)].name;
                v.markerFocus = true;
            }
        } else if (mp.y < v.tracksY) {
            v.drag = TimelineView::Drag::Scrub;
        } else if (dbl) {
            v.drag = TimelineView::Drag::None;
            if (r && refuseLocked(st, r->id)) {
                st.select(r->id, false);
            } else if (r) {
                v.editingClip = r->id;
                v.editText = doc.clip(r->id)->prompt;
                v.editFocus = true;
                    v.editAge = 0;
                v.editCreated = false;
                st.select(r->id, false);
            } else if (int li = laneIndexAt(mp.y); li >= 0) {
                LaneId lane = doc.lanes[static_cast<size_t>(li)].id;
                newClip(st, v, lane, std::max(0.0, snapTime(st, v, v.timeAt(mp.x), 0.0, lane, {})));
            }
        } else if (r) {
            const Clip* c = doc.clip(r->id);
            // Part badge?
            int badge = -1;
            if (mp.y >= r->y1 - 12 && mp.y <= r->y1 - 3)
                for (int p = 0; p < kNumParts; ++p) {
                    float bx = r->x0 + 5 + p * 9.0f;
                    if (mp.x >= bx - 1 && mp.x <= bx + 8) badge = p;
                }
            const bool locked = c && laneLocked(st, c->lane);
            if (badge >= 0 && c && !locked) {
                unsigned parts = partsFor(v, st, *c) ^ (1u << badge);
                st.execute(timeline::setPartsOverride(c->id, parts));
                v.drag = TimelineView::Drag::None;
            } else {
                const bool additive = io.KeyCtrl || io.KeyShift;
                if (additive) st.select(r->id, true);
                else if (!st.isSelected(r->id)) st.select(r->id, false);
                else st.currentLane = c ? c->lane : st.currentLane;
                const float edge = std::min(6.0f, (r->x1 - r->x0) / 4);
                const bool knobRow = mp.y <= r->y0 + 9;
                v.pendingMode = knobRow && std::fabs(mp.x - r->hin) <= 5 ? TimelineView::Drag::BlendIn
                                : knobRow && std::fabs(mp.x - r->hout) <= 5 ? TimelineView::Drag::BlendOut
                                : mp.x <= r->x0 + edge ? TimelineView::Drag::ResizeStart
                                : mp.x >= r->x1 - edge ? TimelineView::Drag::ResizeEnd
                                                       : TimelineView::Drag::Move;
                v.drag = st.isSelected(r->id) && !locked ? TimelineView::Drag::Pending : TimelineView::Drag::None;
                v.dragClip = r->id;
                v.pressX = mp.x;
                v.pressY = mp.y;
                v.pressTime = v.timeAt(mp.x);
                v.dragOrigins.clear();
                for (ClipId s : st.selection)
                    if (const Clip* sc = doc.clip(s)) v.dragOrigins[s] = sc->start;
            }
        } else if (int li = laneIndexAt(mp.y); li >= 0) {
            if (!io.KeyCtrl && !io.KeyShift) st.selection.clear();
            st.currentLane = doc.lanes[static_cast<size_t>(li)].id;
            v.drag = TimelineView::Drag::None;
        } else {
            st.selection.clear();
        }
    }

    // Ongoing gestures.
    if (v.drag == TimelineView::Drag::Scrub) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
            st.playing = false;
            st.playhead = std::clamp(std::round(v.timeAt(mp.x) * doc.fps) / doc.fps, 0.0, std::max(0.0, st.duration()));
        } else v.drag = TimelineView::Drag::None;
    } else if (v.drag == TimelineView::Drag::Pan) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Middle)) v.scrollSeconds -= io.MouseDelta.x / v.pixelsPerSecond;
        else v.drag = TimelineView::Drag::None;
    } else if (v.drag == TimelineView::Drag::Pending) {
        if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
            // A plain click on a selected clip among several selects just it.
            if (!io.KeyCtrl && !io.KeyShift && st.selection.size() > 1) st.select(v.dragClip, false);
            v.drag = TimelineView::Drag::None;
        } else if (std::fabs(mp.x - v.pressX) > 3 || std::fabs(mp.y - v.pressY) > 3) {
            v.drag = v.pendingMode;
            st.history.beginGroup(v.drag == TimelineView::Drag::Move      ? "Move clip"
                                  : v.drag == TimelineView::Drag::BlendIn  ? "Blend in"
                                  : v.drag == TimelineView::Drag::BlendOut ? "Blend out"
                                                                           : "Resize clip");
            v.groupOpen = true;
            if (const Clip* dc = doc.clip(v.dragClip)) {
                v.scaleDuration0 = dc->duration;
                v.scaleSpeed0 = dc->speed;
            }
            v.mergeId = (static_cast<uint64_t>(ImGui::GetFrameCount()) << 20) ^ static_cast<uint64_t>(v.dragClip) ^ 0x9E3779B97F4A7C15ull;
        }
    }
    if (v.drag == TimelineView::Drag::Move || v.drag == TimelineView::Drag::ResizeStart || v.drag == TimelineView::Drag::ResizeEnd) {
        const Clip* c = doc.clip(v.dragClip);
        if (!c) v.drag = TimelineView::Drag::None;
        else if (v.drag == TimelineView::Drag::Move) {
            double dt = v.timeAt(mp.x) - v.pressTime;
            auto it = v.dragOrigins.find(c->id);
            double base = it != v.dragOrigins.end() ? it->second : c->start;
            LaneId targetLane = c->lane;
            if (v.dragOrigins.size() == 1)
                if (int li = laneIndexAt(mp.y); li >= 0 && !doc.lanes[static_cast<size_t>(li)].locked) targetLane = doc.lanes[static_cast<size_t>(li)].id;
            double newStart = snapTime(st, v, std::max(0.0, base + dt), c->duration, targetLane, v.dragOrigins);
            double shift = std::max(newStart - base, -[&] {
                double m = 1e300;
                for (auto& [id, s] : v.dragOrigins) m = std::min(m, s);
                return m;
            }());
            for (auto& [id, s] : v.dragOrigins) {
                const Clip* mc = doc.clip(id);
                if (!mc) continue;
                double ns = std::max(0.0, s + shift);
                LaneId nl = id == c->id && targetLane != mc->lane ? targetLane : kNoId;
                if (std::fabs(ns - mc->start) < 1e-12 && nl == kNoId) continue;
                auto cmd = std::make_unique<timeline::MoveClip>(id, ns, nl);
                cmd->setMergeId(v.mergeId);
                st.execute(std::move(cmd));
            }
        } else {
            double t = snapTime(st, v, std::max(0.0, v.timeAt(mp.x)), 0.0, c->lane, {{c->id, 0.0}});
            if (v.drag == TimelineView::Drag::ResizeStart) t = std::min(t, c->end() - timeline::kMinClipDuration);
            else t = std::max(t, c->start + timeline::kMinClipDuration);
            bool changed = v.drag == TimelineView::Drag::ResizeStart ? std::fabs(t - c->start) > 1e-12 : std::fabs(t - c->end()) > 1e-12;
            // Alt-drag time-scales: the speed follows the length so the same content plays
            // slower or faster; a plain resize keeps the speed (more or less of the motion).
            if (io.KeyAlt && v.scaleSpeed0 > 0) {
                const double d = v.drag == TimelineView::Drag::ResizeStart ? c->end() - t : t - c->start;
                const double lo = v.scaleDuration0 * v.scaleSpeed0 / timeline::kMaxSpeed, hi = v.scaleDuration0 * v.scaleSpeed0 / timeline::kMinSpeed;
                const double dc = std::clamp(d, lo, hi);
                t = v.drag == TimelineView::Drag::ResizeStart ? c->end() - dc : c->start + dc;
                changed = v.drag == TimelineView::Drag::ResizeStart ? std::fabs(t - c->start) > 1e-12 : std::fabs(t - c->end()) > 1e-12;
            }
            if (changed) {
                auto cmd = std::make_unique<timeline::ResizeClip>(
                    c->id, v.drag == TimelineView::Drag::ResizeStart ? timeline::Edge::Start : timeline::Edge::End, t);
                cmd->setMergeId(v.mergeId);
                const ClipId id = c->id;
                if (st.execute(std::move(cmd)) && io.KeyAlt && v.scaleSpeed0 > 0)
                    if (const Clip* now = doc.clip(id)) {
                        auto sp = timeline::setSpeed(id, std::clamp(v.scaleSpeed0 * v.scaleDuration0 / now->duration, timeline::kMinSpeed, timeline::kMaxSpeed));
                        sp->setMergeId(v.mergeId);
                        st.execute(std::move(sp));
                    }
            }
        }
        if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) v.drag = TimelineView::Drag::None;
    }
    if (v.drag == TimelineView::Drag::BlendIn || v.drag == TimelineView::Drag::BlendOut) {
        if (const Clip* c = doc.clip(v.dragClip)) {
            const bool in = v.drag == TimelineView::Drag::BlendIn;
            double secs = in ? v.timeAt(mp.x) - c->start : c->end() - v.timeAt(mp.x);
            secs = std::round(std::max(0.0, secs) * doc.fps) / doc.fps;  // whole frames
            secs = std::min(secs, in ? std::min(c->duration, timeline::kMaxTransitionIn) : timeline::kMaxBlendOverlap);
            if (std::fabs(secs - (in ? c->transitionIn : c->blendOverlap)) > 1e-9) {
                auto cmd = in ? timeline::setTransitionIn(c->id, secs) : timeline::setBlendOverlap(c->id, secs);
                cmd->setMergeId(v.mergeId);
                st.execute(std::move(cmd));
            }
            ImGui::SetTooltip("%s %s", in ? "blend in" : "blend out", formatNumber(secs, "%.2f s").c_str());
        }
        if (!ImGui::IsMouseDown(ImGuiMouseButton_Left) || !doc.clip(v.dragClip)) v.drag = TimelineView::Drag::None;
    }
    if (v.drag == TimelineView::Drag::None && v.groupOpen) {
        st.history.endGroup();
        v.groupOpen = false;
    }

    // Hover cursor and tooltip.
    if (hovered && v.drag == TimelineView::Drag::None) {
        if (const ClipRect* r = hitClip(mp.x, mp.y)) {
            if (mp.x <= r->x0 + 6 || mp.x >= r->x1 - 6) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
            if (const Clip* c = doc.clip(r->id)) {
                ImGui::BeginTooltip();
                ImGui::Text("%s", displayText(c->prompt.empty() ? "(empty prompt)" : c->prompt, 300).c_str());
                ImGui::Text("%s - %s  (%s)", formatNumber(c->start, "%.2f s").c_str(), formatNumber(c->end(), "%.2f s").c_str(),
                            formatNumber(c->duration, "%.2f s").c_str());
                ImGui::TextDisabled("badges: root spine head L-arm R-arm L-leg R-leg (click to override)");
                ImGui::EndTooltip();
            }
        }
    }

    // Context menu.
    if (ImGui::BeginPopup("##clipmenu")) {
        ClipId c = st.primarySelection();
        if (ImGui::MenuItem("Edit prompt") && c != kNoId && !refuseLocked(st, c)) {
            v.editingClip = c;
            v.editText = doc.clip(c)->prompt;
            v.editFocus = true;
                    v.editAge = 0;
            v.editCreated = false;
        }
        if (ImGui::MenuItem("Split at playhead") && c != kNoId && !refuseLocked(st, c)) st.execute(std::make_unique<timeline::SplitClip>(c, st.playhead));
        if (ImGui::MenuItem("Duplicate", "Ctrl+D") && c != kNoId && !refuseLocked(st, c)) st.execute(std::make_unique<timeline::DuplicateClip>(c));
        if (const Clip* cl = doc.clip(c))
            if (ImGui::MenuItem(cl->mute ? "Unmute" : "Mute") && !refuseLocked(st, c)) st.execute(timeline::setClipMute(c, !cl->mute));
        if (ImGui::MenuItem("Bake to keys", nullptr, false, c != kNoId) && !refuseLocked(st, c)) bakeToKeys(st, c);
        if (ImGui::MenuItem("Delete", "Del")) deleteSelection(st);
        ImGui::EndPopup();
    }

    // ---- inline prompt editor ----
    if (v.editingClip != kNoId) {
        const Clip* c = doc.clip(v.editingClip);
        const ClipRect* r = nullptr;
        for (const auto& cr : rects)
            if (cr.id == v.editingClip) r = &cr;
        if (!c || (!r && v.editAge > 3)) {
            v.editingClip = kNoId;  // removed, or scrolled out of view
            v.heldChars.clear();
        } else if (!r) {
            ++v.editAge;  // created this frame: it is drawn (and edited) from the next one
            keepTypedCharacters(v.heldChars);
        } else {
            ImGui::SetCursorScreenPos(ImVec2(r->x0, r->y0));
            ImGui::SetNextItemWidth(std::max(320.0f, r->x1 - r->x0));
            if (v.editFocus) {
                ImGui::SetKeyboardFocusHere();
                v.editLive = false;
            }
            // SetKeyboardFocusHere activates the field on the next frame, and ImGui 1.86 drops
            // characters in the frame a field is activated; what is typed until the field takes
            // input is held and replayed into it then (in order, before newer characters).
            if (!v.editLive) keepTypedCharacters(v.heldChars);
            else requeueCharacters(v.heldChars);
            bool enter = inputString("##inlineprompt", &v.editText, ImGuiInputTextFlags_EnterReturnsTrue);
            if (ImGui::IsItemActive() && !ImGui::IsItemActivated()) v.editLive = true;
            v.editFocus = false;
            ++v.editAge;
            bool esc = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape));
            if (!ImGui::IsItemActive() && v.editAge > 3 && !enter) {
                // Focus went elsewhere: commit what was typed.
                enter = true;
            }
            if (esc) {
                v.heldChars.clear();
                if (v.editCreated && c->prompt.empty()) st.execute(std::make_unique<timeline::RemoveClip>(c->id));
                v.editingClip = kNoId;
            } else if (enter) {
                // Held characters the field never took (it lost focus first) still count.
                for (unsigned ch : v.heldChars) {
                    if (ch < 32 || ch == 127) continue;
                    if (ch < 0x80) v.editText.push_back(static_cast<char>(ch));
                    else if (ch < 0x800) v.editText += {static_cast<char>(0xC0 | (ch >> 6)), static_cast<char>(0x80 | (ch & 0x3F))};
                    else v.editText += {static_cast<char>(0xE0 | (ch >> 12)), static_cast<char>(0x80 | ((ch >> 6) & 0x3F)), static_cast<char>(0x80 | (ch & 0x3F))};
                }
                v.heldChars.clear();
                commitPrompt(st, c->id, v.editText);
                if (const Clip* now = doc.clip(v.editingClip); now && now->prompt.find_first_not_of(" \t") == std::string::npos &&
                    std::none_of(now->versions.begin(), now->versions.end(), [](const timeline::Version& x) { return static_cast<bool>(x.source); }))
                    st.notify(Message::Level::Warning, clipName(doc, *now) + " has no prompt: type one in the Inspector, or delete the clip");
                v.editingClip = kNoId;
            }
        }
    }
}

}  // namespace mar::ui
