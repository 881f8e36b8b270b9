// The timeline widget: lanes (add/remove/rename/mute/solo), clips (create by double-click with an
// inline prompt editor, move with snapping, resize by the edges, split, duplicate, delete,
// multi-select with ctrl/shift, part badges that override parts), a ruler in seconds with
// playhead scrubbing, zoom (ctrl+wheel) and pan (wheel, middle drag). Alt-dragging an edge
// time-scales the clip (sets its speed). Knobs on a clip's top edge drag its blend in
// (Clip::transitionIn) and blend out (Clip::blendOverlap, the crossfade when it lets go).
//
// All of its view and gesture state lives in a caller-owned TimelineView (no statics); every
// document change goes through EditorState::execute, and a drag is one undo step (History group).
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>

#include "ui/editor_state.h"

namespace mar::ui {

struct TimelineView {
    double pixelsPerSecond = 60.0;  // zoom, clamped to [5, 1000]
    double scrollSeconds = 0.0;     // time at the left edge of the tracks
    int firstLane = 0;              // vertical scroll, in lanes
    float laneHeight = 46.0f;
    float headerWidth = 168.0f;
    float rulerHeight = 22.0f;
    bool snap = true;
    bool rulerFrames = false;       // ruler labels in frame numbers instead of seconds
    int toolbarLines = 1;           // lines the toolbar wrapped to in the last frame (the layout makes room)

    enum class Drag { None, Pending, Move, ResizeStart, ResizeEnd, Scrub, Pan, BlendIn, BlendOut };
    Drag drag = Drag::None;
    Drag pendingMode = Drag::None;  // what a Pending press becomes once the mouse moves
    ClipId dragClip = kNoId;
    float pressX = 0, pressY = 0;
    double pressTime = 0;
    std::map<ClipId, double> dragOrigins;  // selected clips' starts at the press
    uint64_t mergeId = 0;
    double scaleDuration0 = 0, scaleSpeed0 = 0;  // the dragged clip's length and speed at the press (alt-drag)
    bool groupOpen = false;

    // Inline prompt editor (opened by double-click).
    ClipId editingClip = kNoId;
    std::string editText;
    bool editFocus = false;
    int editAge = 0;                // frames since the editor opened (focus takes a frame)
    bool editCreated = false;       // the clip was created by this double-click (Esc removes it)
    std::vector<unsigned> heldChars;  // typed before the editor's field took input (replayed)
    bool editLive = false;            // the field has taken input since it opened

    LaneId renamingLane = kNoId;
    std::string renameText;
    bool renameFocus = false;
    int renamingMarker = -1;  // index of the marker whose name is edited (double-click on its flag)
    std::string markerText;
    bool markerFocus = false;

    // Screen rectangle of the tracks after the last draw (tests and the harness use it).
    float tracksX = 0, tracksY = 0, tracksW = 0, tracksH = 0;
    std::unordered_map<std::string, unsigned> partsCache;
    // Screen rectangles (x, y, w, h) of named widgets in the last frame, for the test harness
    // ("timeline.add_lane", "edit.text", "edit.apply", "inspector.new_variation", ...).
    std::map<std::string, std::array<float, 4>> widgets;
    void noteWidget(const std::string& name);  // records ImGui's last item rectangle  // prompt -> parts from its text

    double timeAt(float x) const { return scrollSeconds + (x - tracksX) / pixelsPerSecond; }
    float xAt(double t) const { return tracksX + static_cast<float>((t - scrollSeconds) * pixelsPerSecond); }
    // Centre of a lane row on screen (lane index in display order), for tests.
    float laneCenterY(int index) const { return tracksY + (static_cast<float>(index - firstLane) + 0.5f) * laneHeight; }
};

void drawTimeline(EditorState& st, TimelineView& v);
// A new empty clip on `lane` at time t (moved past a clip covering t; it ends at the next clip
// or after 3 s), selected, with the inline prompt editor open (Escape on it removes the clip).
ClipId newClip(EditorState& st, TimelineView& v, LaneId lane, double t);
// The same at the playhead on the selected lane (a lane is created when there is none).
ClipId newClipAtPlayhead(EditorState& st, TimelineView& v);
// Lane lock: a locked lane's clips are not changed; refuseLocked says so (status line, toast)
// and returns true when `clip` is on a locked lane.
bool laneLocked(const EditorState& st, LaneId lane);
bool refuseLocked(EditorState& st, ClipId clip);
void deleteSelection(EditorState& st);  // skips (and reports) clips on locked lanes
// Playback range ends at the playhead (I / O) and a marker at the playhead (M).
void setRangeIn(EditorState& st);
void setRangeOut(EditorState& st);
void addMarkerAtPlayhead(EditorState& st);
// "Bake to keys": the clip's composed motion over its span becomes its imported source (a new
// root version), so edits and exports treat it like any imported clip. One undo step.
bool bakeToKeys(EditorState& st, ClipId clip);

// Commits a typed prompt (one undo step): a changed prompt starts a new version
// (timeline::ChangePrompt); the first prompt of an empty clip also gives the clip the prompt's
// natural duration (timeline::naturalDuration), up to the next clip on its lane.
void commitPrompt(EditorState& st, ClipId clip, const std::string& prompt);

// ImGui::InputText over a std::string of any length (grows through the resize callback).
bool inputString(const char* label, std::string* s, int flags = 0);
bool inputStringMultiline(const char* label, std::string* s, float w, float h, int flags = 0);

}  // namespace mar::ui
