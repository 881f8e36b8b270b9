// Every change to a timeline Document is a Command (DESIGN §6), so that it can be undone and
// redone exactly. Commands name lanes, clips and versions by id, never by pointer, so they stay
// valid while the document's vectors grow and shrink.
//
// Contract of a Command:
//  - apply(doc) either changes the document and returns ok, or returns an error naming what is
//    wrong and leaves the document exactly as it was (all checks happen before any change).
//  - undo(doc) is only called right after a successful apply (or redo) on the same document
//    state, and restores it exactly, including Document::nextId (so redo hands out the same ids).
//  - apply may be called again after undo (redo); it then produces the same state as the first time.
//
// Commands check the hard invariants only (ids exist, numbers finite, durations >=
// kMinClipDuration, starts >= 0, texts <= kMaxTextLength, parts within kAllParts, speed, repeat,
// strength, blend and transition in range; see validate.h). Context-dependent problems, notably
// overlapping clips on one lane (which a drag passes through), are reported by validate() instead.
//
// Decisions:
//  - SplitClip: the right-hand piece is a new clip with a new id and a COPY of the whole version
//    tree (fresh version ids, same structure, its current version = the copy of the current one),
//    so both halves look and edit as the clip did. Imported source motions are copied as they are
//    (the document has no source offset field yet, so the right piece replays the source from 0).
//  - DeleteVersion: the root cannot be deleted; the deleted version's children are re-parented to
//    its parent (later edits are kept, now applied on top of the grandparent; children of a
//    re-prompt or a bake take over its prompt or source); when the deleted version was current,
//    its parent becomes current.
//  - RemoveLane removes the lane's clips as well; undo puts them back at their old positions.
//  - ReorderLane moves the lane within Document::lanes and renumbers every Lane::order to its index.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/timeline/document.h"
#include "core/util/result.h"

namespace mar::timeline {

class Command {
public:
    virtual ~Command() = default;
    virtual Status apply(Document& doc) = 0;
    virtual void undo(Document& doc) = 0;
    virtual std::string label() const = 0;
    // Called by History when `next` (already applied) follows this command with the same non-zero
    // merge id: absorb it so that undoing this undoes both. Return false when not mergeable.
    virtual bool mergeWith(const Command& /*next*/) { return false; }

    // Commands with the same non-zero merge id executed one after another become one undo step
    // (for example every MoveClip of one drag gesture carries the gesture's id).
    uint64_t mergeId() const { return mergeId_; }
    void setMergeId(uint64_t id) { mergeId_ = id; }

private:
    uint64_t mergeId_ = 0;
};

using CommandPtr = std::unique_ptr<Command>;

// Several commands as one: applied in order; if one fails, those already applied are undone in
// reverse and the failure is returned. Undo runs in reverse order.
class CompoundCommand : public Command {
public:
    explicit CompoundCommand(std::string label) : label_(std::move(label)) {}
    CompoundCommand(std::string label, std::vector<CommandPtr> cmds) : label_(std::move(label)), cmds_(std::move(cmds)) {}
    void add(CommandPtr c) { cmds_.push_back(std::move(c)); }
    // Appends a command that the caller has already applied (History's groups use this).
    void addApplied(CommandPtr c);
    bool empty() const { return cmds_.empty(); }
    size_t size() const { return cmds_.size(); }
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return label_; }
    bool mergeWith(const Command& next) override;

private:
    std::string label_;
    std::vector<CommandPtr> cmds_;
};

// ---- lanes ----------------------------------------------------------------------------------

class AddLane : public Command {
public:
    // index: position in Document::lanes (and so display order); -1 = at the bottom.
    explicit AddLane(std::string name, int index = -1) : name_(std::move(name)), index_(index) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Add lane \"" + name_ + "\""; }
    LaneId createdId() const { return created_; }  // valid after apply

private:
    std::string name_;
    int index_;
    LaneId created_ = kNoId;
    std::vector<Lane> before_;
    int64_t nextIdBefore_ = 0;
};

class RemoveLane : public Command {
public:
    explicit RemoveLane(LaneId lane) : lane_(lane) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Remove lane"; }

private:
    LaneId lane_;
    std::vector<Lane> lanesBefore_;
    std::vector<std::pair<size_t, Clip>> removedClips_;  // (index in Document::clips, clip), ascending
};

class RenameLane : public Command {
public:
    RenameLane(LaneId lane, std::string name) : lane_(lane), name_(std::move(name)) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Rename lane to \"" + name_ + "\""; }
    bool mergeWith(const Command& next) override;

private:
    LaneId lane_;
    std::string name_, old_;
};

class ReorderLane : public Command {
public:
    ReorderLane(LaneId lane, int newIndex) : lane_(lane), index_(newIndex) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Reorder lanes"; }

private:
    LaneId lane_;
    int index_;
    std::vector<Lane> before_;
};

enum class LaneFlag { Mute, Solo, Lock };
class SetLaneFlag : public Command {
public:
    SetLaneFlag(LaneId lane, LaneFlag flag, bool value) : lane_(lane), flag_(flag), value_(value) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override;

private:
    LaneId lane_;
    LaneFlag flag_;
    bool value_, old_ = false;
};

class SetLaneColor : public Command {
public:
    SetLaneColor(LaneId lane, uint32_t rgba) : lane_(lane), color_(rgba) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Set lane colour"; }
    bool mergeWith(const Command& next) override;  // a colour-picker drag

private:
    LaneId lane_;
    uint32_t color_, old_ = 0;
};

// ---- clips ----------------------------------------------------------------------------------

// A new clip with one root version (generated from the prompt).
class AddClip : public Command {
public:
    AddClip(LaneId lane, double start, double duration, std::string prompt)
        : lane_(lane), start_(start), duration_(duration), prompt_(std::move(prompt)) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Add clip \"" + prompt_ + "\""; }
    ClipId createdId() const { return created_; }

private:
    LaneId lane_;
    double start_, duration_;
    std::string prompt_;
    ClipId created_ = kNoId;
    int64_t nextIdBefore_ = 0;
};

// Inserts a complete clip (paste, import): the clip and its versions get fresh ids (parents and
// the current version remapped); its lane must exist.
class InsertClip : public Command {
public:
    explicit InsertClip(Clip clip) : clip_(std::move(clip)) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Insert clip \"" + clip_.prompt + "\""; }
    ClipId createdId() const { return created_; }

private:
    Clip clip_;
    ClipId created_ = kNoId;
    int64_t nextIdBefore_ = 0;
};

class RemoveClip : public Command {
public:
    explicit RemoveClip(ClipId clip) : clip_(clip) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Remove clip"; }

private:
    ClipId clip_;
    size_t index_ = 0;
    std::optional<Clip> removed_;
};

// Moves a clip to a new start time (seconds, >= 0) and lane (kNoId = keep its lane).
// Consecutive moves of the same clip with the same merge id collapse into one.
class MoveClip : public Command {
public:
    MoveClip(ClipId clip, double newStart, LaneId newLane = kNoId) : clip_(clip), start_(newStart), lane_(newLane) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Move clip"; }
    bool mergeWith(const Command& next) override;

private:
    ClipId clip_;
    double start_;
    LaneId lane_;
    double oldStart_ = 0.0;
    LaneId oldLane_ = kNoId;
};

// Drags one edge of a clip to `time` (seconds): Edge::Start keeps the end fixed, Edge::End keeps
// the start fixed. The resulting duration must stay > 0 and the start >= 0.
enum class Edge { Start, End };
class ResizeClip : public Command {
public:
    ResizeClip(ClipId clip, Edge edge, double time) : clip_(clip), edge_(edge), time_(time) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Resize clip"; }
    bool mergeWith(const Command& next) override;

private:
    ClipId clip_;
    Edge edge_;
    double time_;
    double oldStart_ = 0.0, oldDuration_ = 0.0;
};

// Sets one plain field of a clip. Each kind checks its value's range before changing anything.
enum class ClipField { Prompt, Parts, Seed, TransitionIn, BlendOverlap, Speed, Repeat, Mute, Model, Extend, ExtendBefore, Name };
struct ClipValue {
    std::string prompt;
    std::string model;    // motion model id, "" = the default
    std::string name;     // the clip's own name
    std::optional<PartSet> parts;
    uint32_t seed = 1;
    double number = 0.0;  // transition-in, blend overlap (seconds, >= 0) or speed
    int repeat = 1;
    bool mute = false;
    Extend extend = Extend::Auto;
    ExtendBefore extendBefore = ExtendBefore::Auto;
};
class SetClipField : public Command {
public:
    SetClipField(ClipId clip, ClipField field, ClipValue value) : clip_(clip), field_(field), value_(std::move(value)) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override;
    bool mergeWith(const Command& next) override;  // typing in a field, dragging a slider

private:
    ClipId clip_;
    ClipField field_;
    ClipValue value_, old_;
};

// Convenience constructors for SetClipField.
CommandPtr setPrompt(ClipId clip, std::string prompt);
CommandPtr setPartsOverride(ClipId clip, std::optional<PartSet> parts);  // nullopt clears the override
CommandPtr setSeed(ClipId clip, uint32_t seed);
CommandPtr setTransitionIn(ClipId clip, double seconds);
CommandPtr setBlendOverlap(ClipId clip, double seconds);
CommandPtr setSpeed(ClipId clip, double speed);
CommandPtr setRepeat(ClipId clip, int repeat);
CommandPtr setClipMute(ClipId clip, bool mute);
CommandPtr setClipModel(ClipId clip, std::string model);  // "" = the composer's default
CommandPtr setClipExtend(ClipId clip, Extend extend);
CommandPtr setClipExtendBefore(ClipId clip, ExtendBefore before);
CommandPtr setClipName(ClipId clip, std::string name);  // "" = the automatic name

// Replaces the timeline markers (added, moved, renamed or removed in one step); kept sorted by time.
class SetMarkers : public Command {
public:
    explicit SetMarkers(std::vector<Marker> markers, std::string label = "Set markers")
        : markers_(std::move(markers)), label_(std::move(label)) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return label_; }

private:
    std::vector<Marker> markers_, old_;
    std::string label_;
};

// Sets the playback range (in/out seconds, < 0 = unset); saved with the project.
class SetPlaybackRange : public Command {
public:
    SetPlaybackRange(double in, double out) : in_(in), out_(out) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Set playback range"; }

private:
    double in_, out_, oldIn_ = -1, oldOut_ = -1;
};

// Splits a clip at `time` (seconds, strictly inside it, both pieces at least kMinClipDuration long).
class SplitClip : public Command {
public:
    SplitClip(ClipId clip, double time) : clip_(clip), time_(time) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Split clip"; }
    ClipId createdId() const { return created_; }  // the right-hand piece

private:
    ClipId clip_;
    double time_;
    double oldDuration_ = 0.0;
    ClipId created_ = kNoId;
    int64_t nextIdBefore_ = 0;
};

// Copies a clip (fresh clip and version ids) to `start` on `lane` (kNoId = the same lane; a
// negative start = right after the original).
class DuplicateClip : public Command {
public:
    DuplicateClip(ClipId clip, double start = -1.0, LaneId lane = kNoId) : clip_(clip), start_(start), lane_(lane) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Duplicate clip"; }
    ClipId createdId() const { return created_; }

private:
    ClipId clip_;
    double start_;
    LaneId lane_;
    ClipId created_ = kNoId;
    int64_t nextIdBefore_ = 0;
};

// ---- versions -------------------------------------------------------------------------------

// A new version made by a text edit of the current version (its parent), which becomes current.
// editText must not be blank; strength in [kMinEditStrength, kMaxEditStrength].
class AddVersion : public Command {
public:
    AddVersion(ClipId clip, std::string editText, float strength = 1.0f)
        : clip_(clip), text_(std::move(editText)), strength_(strength) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Edit \"" + text_ + "\""; }
    VersionId createdId() const { return created_; }

private:
    ClipId clip_;
    std::string text_;
    float strength_;
    VersionId created_ = kNoId, oldCurrent_ = kNoId;
    int64_t nextIdBefore_ = 0;
};

// Changing a clip's prompt so the version list stays an honest history: the first prompt of an
// empty clip is simply set; any later change adds a "re-prompt" version (child of the current
// one, Version::prompt = the new text, no edit text) that becomes current, so the old prompt's
// edit chain is not applied to the new prompt and switching back to an older version brings
// its prompt back. The root records the original prompt the first time.
class ChangePrompt : public Command {
public:
    ChangePrompt(ClipId clip, std::string prompt) : clip_(clip), prompt_(std::move(prompt)) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Change prompt to \"" + prompt_ + "\""; }
    VersionId createdId() const { return created_; }  // kNoId when the prompt was simply set

private:
    ClipId clip_;
    std::string prompt_;
    std::optional<Clip> before_;
    VersionId created_ = kNoId;
    int64_t nextIdBefore_ = 0;
};

// "Bake to keys": a version whose motion is `source` (the clip's composed motion), a child of
// the current version that becomes current; like a re-prompt, earlier edits are not applied to
// it, later edits and exports treat it as an imported source.
class AddBakedVersion : public Command {
public:
    AddBakedVersion(ClipId clip, Motion source) : clip_(clip), source_(std::move(source)) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Bake to keys"; }
    VersionId createdId() const { return created_; }

private:
    ClipId clip_;
    MotionRef source_;
    VersionId created_ = kNoId, oldCurrent_ = kNoId;
    int64_t nextIdBefore_ = 0;
};

// Switching versions also switches to the prompt that version was generated from (promptOf).
class SetCurrentVersion : public Command {
public:
    SetCurrentVersion(ClipId clip, VersionId v) : clip_(clip), version_(v) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Switch version"; }
    bool mergeWith(const Command& next) override;  // stepping through versions

private:
    ClipId clip_;
    VersionId version_, old_ = kNoId;
    std::string oldPrompt_;
};

class DeleteVersion : public Command {
public:
    DeleteVersion(ClipId clip, VersionId v) : clip_(clip), version_(v) {}
    Status apply(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Delete version"; }

private:
    ClipId clip_;
    VersionId version_;
    size_t index_ = 0;
    std::optional<Version> removed_;
    std::vector<Version> reparented_;  // the children as they were
    VersionId oldCurrent_ = kNoId;
};

// ---- history --------------------------------------------------------------------------------

// The undo/redo stacks of one document. revision() changes on every applied change (execute,
// undo, redo), so caches (the composer's, the UI's) can tell when to recompute.
class History {
public:
    explicit History(Document& doc, size_t limit = 500) : doc_(&doc), limit_(limit < 1 ? 1 : limit) {}

    // Applies the command. On success it becomes the newest undo step (or merges into it, see
    // Command::mergeId and beginGroup), the redo stack is cleared and the revision changes.
    // On failure the document, the stacks and the revision are unchanged and the Status says why.
    Status execute(CommandPtr cmd);
    bool undo();  // false when there is nothing to undo
    bool redo();
    bool canUndo() const { return !undo_.empty() || (group_ && !group_->empty()); }
    bool canRedo() const { return !redo_.empty(); }
    std::string undoLabel() const;  // "" when none
    std::string redoLabel() const;
    std::vector<std::string> undoLabels() const;  // oldest first
    std::vector<std::string> redoLabels() const;  // next redo first
    size_t undoCount() const { return undo_.size(); }
    size_t redoCount() const { return redo_.size(); }

    // Everything executed between beginGroup and the matching endGroup becomes one undo step
    // (a drag, a multi-select move). Groups nest; only the outermost one counts. undo() and
    // redo() close an open group first.
    void beginGroup(std::string label);
    void endGroup();
    bool inGroup() const { return groupDepth_ > 0; }

    uint64_t revision() const { return revision_; }
    size_t limit() const { return limit_; }
    void clear();  // forget all steps (after loading another document)
    Document& document() { return *doc_; }
    void setDocument(Document& doc) {
        clear();
        doc_ = &doc;
        ++revision_;
    }

private:
    void push(CommandPtr cmd);
    void closeGroup();

    Document* doc_;
    size_t limit_;
    std::vector<CommandPtr> undo_, redo_;
    std::unique_ptr<CompoundCommand> group_;
    int groupDepth_ = 0;
    bool mergeOpen_ = false;  // the newest undo step was executed last (no undo/redo/group since)
    uint64_t revision_ = 0;
};

}  // namespace mar::timeline
