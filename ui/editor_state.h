// The editor's state (no GL, no ImGui): the document and its undo history, the selection,
// playback, the camera, view toggles, messages, file handling with autosave/recovery, and the
// composition worker that turns the document into motion off the UI thread.
//
// Ownership: EditorState owns the Document; History points at it, so EditorState is neither
// copyable nor movable. Every change to the document goes through execute() (commands.h).
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/timeline/commands.h"
#include "core/timeline/composer.h"
#include "core/timeline/validate.h"
#include "render/camera.h"

namespace mar {
struct Character;
}

namespace mar::ui {

using timeline::ClipId;
using timeline::LaneId;
using timeline::VersionId;
using timeline::kNoId;

// The absolute form of p for messages (p itself when that cannot be computed).
inline std::string fullPath(const std::filesystem::path& p) {
    std::error_code ec;
    std::filesystem::path a = std::filesystem::absolute(p, ec);
    return (ec ? p : a.lexically_normal()).string();
}

// Names for people: "Clip 3 · walk forward" (3 = its place in the document, not its id) and
// versions numbered per clip, v1 the original, in creation order.
std::string clipName(const timeline::Document& doc, const timeline::Clip& c);
int versionNumber(const timeline::Clip& c, VersionId v);  // 0 when c has no such version

struct Message {
    enum class Level { Info, Warning, Error };
    Level level = Level::Info;
    std::string text;
};

struct ViewToggles {
    bool ghosts = false;        // onion skin: translucent bodies before and after the playhead
    bool trajectories = true;   // root and hand paths
    bool contacts = true;       // foot-contact markers
    bool partColors = true;     // body parts coloured by the lane that drives them
    bool skeleton = false;
    bool grid = true;
    bool follow = true;         // the camera target follows the pelvis over the ground
    bool fullQualityPlayback = false;  // off: the 3D view renders at half resolution while moving
    bool stats = false;         // debug figures (frames, compose time, view size) in the viewport
    float resolution = 1.0f;    // 3D view pixels per screen pixel; below 1 is cheaper (long soak runs, slow GL)
};

// Composes documents on a background thread. post() hands over a copy and its revision; the
// newest posted request replaces an older one that has not started. take() returns a result
// only when it belongs to `wantRevision` (stale results are dropped).
class ComposeWorker {
public:
    ComposeWorker();
    ~ComposeWorker();
    ComposeWorker(const ComposeWorker&) = delete;
    ComposeWorker& operator=(const ComposeWorker&) = delete;

    void post(const timeline::Document& doc, uint64_t revision);
    std::optional<timeline::Composition> take(uint64_t wantRevision, double* seconds = nullptr);
    bool busy() const;  // a request queued or running
    // Swaps the composer's models before the next request; a result composed with the old ones
    // is dropped (the caller posts again).
    void setModels(model::ModelSet models);

private:
    void loop();
    mutable std::mutex m_;
    std::condition_variable cv_;
    std::optional<std::pair<timeline::Document, uint64_t>> pending_;
    std::optional<std::pair<timeline::Composition, uint64_t>> done_;
    double doneSeconds_ = 0;
    bool running_ = false, quit_ = false;
    std::optional<model::ModelSet> newModels_;
    uint64_t modelsGeneration_ = 0;
    timeline::Composer composer_;
    std::thread thread_;
};

struct EditorOptions {
    bool autosave = true;
    double autosaveInterval = 5.0;       // seconds between autosaves while dirty
    std::filesystem::path stateDir;      // empty: $XDG_STATE_HOME/marionette or ~/.local/state/marionette
};

class EditorState {
public:
    explicit EditorState(EditorOptions opt = {});
    EditorState(const EditorState&) = delete;
    EditorState& operator=(const EditorState&) = delete;

    timeline::Document doc;
    timeline::History history{doc};

    // Selection: clip ids (multi-select), the current lane (where new clips go).
    std::vector<ClipId> selection;
    LaneId currentLane = kNoId;
    bool isSelected(ClipId c) const;
    void select(ClipId c, bool additive);
    ClipId primarySelection() const;  // the last selected clip that still exists, or kNoId

    // Playback. Time in seconds, clamped to [0, duration()].
    double playhead = 0.0;
    bool playing = false;
    bool loop = true;
    float speed = 1.0f;
    // The playback range lives in the document (saved with the project, undoable).
    bool hasRange() const { return doc.rangeIn >= 0 && doc.rangeOut > doc.rangeIn; }
    void setRange(double in, double out);
    double duration() const;          // composed length, at least the document's
    int frame() const;                // playhead frame in the composition
    void stepFrames(int n);

    render::OrbitCamera camera;
    bool frameRequest = true;         // re-frame the camera on the body at the next draw
    ViewToggles view;

    std::vector<Message> messages;
    void info(std::string t) { messages.push_back({Message::Level::Info, std::move(t)}); }
    void warn(std::string t) { messages.push_back({Message::Level::Warning, std::move(t)}); }
    void error(std::string t) { notify(Message::Level::Error, std::move(t)); }  // errors always show
    // Where the eye is: a message that also becomes the status bar line and a toast shown for
    // kToastSeconds (open failures, exports, saves with problems, overlaps, empty clips).
    static constexpr double kToastSeconds = 4.0;
    void notify(Message::Level level, std::string t);
    Message status;             // the status bar line (the newest notification)
    double toastSeconds = 0;    // > 0 while the toast of `status` shows

    // Executes a command; a failure becomes an error message (the document is unchanged).
    bool execute(timeline::CommandPtr cmd);
    bool undo();
    bool redo();

    // The newest composition (may lag the document while `generating()`).
    const timeline::Composition* composition() const { return composition_ ? &*composition_ : nullptr; }
    uint64_t compositionRevision() const { return compositionRevision_; }
    bool upToDate() const { return composition_ && compositionRevision_ == history.revision(); }
    bool generating() const { return !upToDate(); }
    double lastComposeSeconds() const { return composeSeconds_; }
    const std::vector<timeline::Issue>& issues() const { return issues_; }

    // Call once per UI frame: collects results, posts new work, advances playback, autosaves.
    void update(double dt);

    // Files. Failures are reported as messages and keep the current document.
    std::filesystem::path projectPath;
    bool dirty() const { return history.revision() != savedRevision_; }
    void newDocument();
    bool open(const std::filesystem::path& p);          // project JSON, or STMC text (.txt)
    bool save(const std::filesystem::path& p);          // project JSON
    bool importMotion(const std::filesystem::path& p);  // .bvh/.json motion -> a clip on the current lane
    // STMC timeline text whose lanes are added to the current document (new lanes, one undo step).
    bool importStmcAdd(const std::filesystem::path& p);
    // Composed motion -> any format writeMotionFile knows (.json .bvh .glb .fbx .npz). With
    // `clip` set, only that clip's span of the composition [start, end) is written. Errors
    // (unknown extension, write failures) become messages.
    bool exportMotion(const std::filesystem::path& p, ClipId clip = kNoId);
    bool exportStmcText(const std::filesystem::path& p);  // the document as STMC timeline text
    // File > Character... (ui/editor_character.cpp): the user's rig (.glb/.fbx skinned, or .bvh
    // skeleton; core/io/character.h). While one is loaded, .glb, .fbx and .bvh exports are
    // retargeted onto it (.glb needs a .glb character, .fbx one with a mesh); other formats write
    // our skeleton as before. The viewport previews it (ui/character_preview.h).
    std::shared_ptr<const Character> character;
    std::filesystem::path characterPath;
    bool loadCharacter(const std::filesystem::path& p);
    void clearCharacter();
    Status writeExportFile(const Motion& m, const std::filesystem::path& p) const;
    // The composed motion, whole or one clip's span (frames clamped to the composition); empty
    // Motion (0 frames) when nothing is composed or the clip does not exist.
    Motion exportedMotion(ClipId clip = kNoId) const;

    // Recent projects (newest first, at most kMaxRecent), persisted as recent.txt next to the
    // autosave. Paths are stored absolute; duplicates collapse to the newest.
    static constexpr size_t kMaxRecent = 8;
    std::vector<std::filesystem::path> recent;
    void addRecent(const std::filesystem::path& p);
    // Opens recent[i]; a file that no longer exists is removed from the list with a message.
    bool openRecent(size_t i);
    std::filesystem::path recentListPath() const;

    // "Source vs edit" overlay: the motion of `compareClip`'s parent version (the clip composed
    // alone on its own worker), shown in red next to the current version. compareMotion() is
    // null until that composition is ready or when the clip's current version has no parent.
    ClipId compareClip = kNoId;
    const Motion* compareMotion() const;
    bool compareReady() const { return compareMotion() != nullptr; }
    void replaceDocument(timeline::Document d, const std::filesystem::path& path);

    // Autosave and recovery: one autosave per project, named for it (autosaveName), with a
    // sidecar "<autosave>.origin" that records the project's absolute path and when the autosave
    // was taken, so recovery says which project and when, and restores the link to its file.
    static std::string autosaveName(const std::filesystem::path& project);  // "autosave-walk-1a2b3c4d.json"
    std::filesystem::path autosavePath() const;  // the current project's
    struct Recovery {
        std::filesystem::path autosave;
        std::filesystem::path project;  // empty: untitled (or an autosave of an older version)
        int64_t takenMs = 0;            // Unix time, milliseconds
        std::string taken;              // "2026-12-17 01:04 UTC"
        std::string describe() const;   // "walk.json (/path/walk.json), autosaved 2026-12-17 01:04 UTC"
    };
    std::vector<Recovery> recoveries() const;  // every autosave in the state folder, newest first
    bool recoveryAvailable() const;   // an autosave exists
    bool recover();                   // the newest autosave
    bool recover(const Recovery& r);  // loads it; the project path comes back, the work stays unsaved
    void discardRecovery();           // removes the current project's autosave
    void discardRecovery(const Recovery& r);

    // The motion library (Preferences > Motion library): a user's .mdb replaces the default
    // database of the "mocap" and "auto" models. A missing or corrupt file is refused with an
    // error in the status line; the library in use stays. Remembered in settings.txt next to the
    // recent-files list and loaded at start. Empty path = the default search.
    bool setLibrary(const std::filesystem::path& p);
    void useDefaultLibrary();
    const std::filesystem::path& libraryPath() const { return libraryPath_; }
    const model::ModelSet& models() const;  // what the composer uses (the inspector's list)
    std::filesystem::path settingsPath() const;

    // A lane to put new clips on (creates "Lane 1" when the document has none).
    LaneId ensureLane();

private:
    void afterLoad();
    void loadRecent();
    void saveRecent();
    void saveSettings();
    std::filesystem::path libraryPath_;
    std::optional<model::ModelSet> models_;  // none = models::defaultModels()
    void updateCompare();
    void writeOrigin() const;  // the autosave's sidecar: project path and time
    std::filesystem::path stateDir() const;
    EditorOptions opt_;
    ComposeWorker worker_;
    ComposeWorker compareWorker_;
    uint64_t compareRevision_ = 0;         // bumped per posted compare request
    std::string compareKey_;               // what was posted (clip, version, document revision)
    std::optional<timeline::Composition> compareComp_;
    bool compareValid_ = false;
    std::optional<timeline::Composition> composition_;
    uint64_t compositionRevision_ = static_cast<uint64_t>(-1);
    uint64_t postedRevision_ = static_cast<uint64_t>(-1);
    uint64_t savedRevision_ = 0;
    uint64_t autosavedRevision_ = 0;
    uint64_t issuesRevision_ = static_cast<uint64_t>(-1);
    double sinceAutosave_ = 0;
    double composeSeconds_ = 0;
    std::vector<timeline::Issue> issues_;
    bool loading_ = true;  // the next issue check follows a load: its problems are listed, not toasted
};

}  // namespace mar::ui
