#include "ui/editor_state.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/io/motion_file.h"
#include "core/models/builtin.h"
#include "core/timeline/project_json.h"
#include "core/timeline/stmc_text.h"

namespace mar::ui {

// ---- ComposeWorker ------------------------------------------------------------------------

ComposeWorker::ComposeWorker() : thread_([this] { loop(); }) {}

ComposeWorker::~ComposeWorker() {
    {
        std::lock_guard<std::mutex> lk(m_);
        quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
}

void ComposeWorker::post(const timeline::Document& doc, uint64_t revision) {
    {
        std::lock_guard<std::mutex> lk(m_);
        pending_.emplace(doc, revision);
    }
    cv_.notify_all();
}

std::optional<timeline::Composition> ComposeWorker::take(uint64_t wantRevision, double* seconds) {
    std::lock_guard<std::mutex> lk(m_);
    if (!done_) return std::nullopt;
    if (done_->second != wantRevision) {  // the document changed meanwhile: stale
        done_.reset();
        return std::nullopt;
    }
    std::optional<timeline::Composition> out(std::move(done_->first));
    if (seconds) *seconds = doneSeconds_;
    done_.reset();
    return out;
}

void ComposeWorker::setModels(model::ModelSet models) {
    std::lock_guard<std::mutex> lk(m_);
    newModels_ = std::move(models);
    ++modelsGeneration_;
    done_.reset();
}

bool ComposeWorker::busy() const {
    std::lock_guard<std::mutex> lk(m_);
    return pending_.has_value() || running_;
}

void ComposeWorker::loop() {
    for (;;) {
        std::pair<timeline::Document, uint64_t> job;
        {
            std::unique_lock<std::mutex> lk(m_);
            cv_.wait(lk, [&] { return quit_ || pending_.has_value(); });
            if (quit_) return;
            job = std::move(*pending_);
            pending_.reset();
            running_ = true;
            if (newModels_) {
                composer_.setModels(std::move(*newModels_));
                newModels_.reset();
            }
        }
        const uint64_t generation = [&] {
            std::lock_guard<std::mutex> lk(m_);
            return modelsGeneration_;
        }();
        auto t0 = std::chrono::steady_clock::now();
        timeline::Composition c;
        try {
            c = composer_.compose(job.first);
        } catch (const std::exception& e) {
            // compose() should not throw; keep the UI alive if it does.
            c = timeline::Composition{};
            c.motion.frames.resize(1);
            timeline::ClipResult r;
            r.error = std::string("composer failed: ") + e.what();
            c.clips.push_back(r);
        }
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        {
            std::lock_guard<std::mutex> lk(m_);
            if (generation == modelsGeneration_) done_.emplace(std::move(c), job.second);
            doneSeconds_ = secs;
            running_ = false;
        }
    }
}

// ---- EditorState --------------------------------------------------------------------------

EditorState::EditorState(EditorOptions opt) : opt_(std::move(opt)) {
    doc.name = "untitled";
    savedRevision_ = autosavedRevision_ = history.revision();
    loadRecent();
    if (opt_.autosave || !opt_.stateDir.empty()) {
        std::ifstream in(settingsPath());
        std::string line;
        while (std::getline(in, line)) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            if (line.rfind("library=", 0) == 0 && line.size() > 8) setLibrary(line.substr(8));
        }
    }
}

std::filesystem::path EditorState::settingsPath() const { return stateDir() / "settings.txt"; }

const model::ModelSet& EditorState::models() const { return models_ ? *models_ : models::defaultModels(); }

bool EditorState::setLibrary(const std::filesystem::path& p) {
    auto set = models::modelsWithLibrary(p);
    if (!set) {
        notify(Message::Level::Error, "Motion library not changed: " + set.message());
        return false;
    }
    models_ = *set;
    worker_.setModels(*set);
    compareWorker_.setModels(*set);
    libraryPath_ = fullPath(p);
    postedRevision_ = compositionRevision_ = static_cast<uint64_t>(-1);  // recompose with it
    compareKey_.clear();
    saveSettings();
    notify(Message::Level::Info, "Motion library: " + libraryPath_.string());
    return true;
}

void EditorState::useDefaultLibrary() {
    models_.reset();
    worker_.setModels(models::defaultModels());
    compareWorker_.setModels(models::defaultModels());
    libraryPath_.clear();
    postedRevision_ = compositionRevision_ = static_cast<uint64_t>(-1);
    compareKey_.clear();
    saveSettings();
    notify(Message::Level::Info, "Motion library: the default");
}

void EditorState::saveSettings() {
    if (!opt_.autosave && opt_.stateDir.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(stateDir(), ec);
    std::ofstream out(settingsPath(), std::ios::trunc);
    if (!libraryPath_.empty()) out << "library=" << libraryPath_.string() << '\n';
    if (!out) warn("Cannot write the editor settings " + settingsPath().string());
}

bool EditorState::isSelected(ClipId c) const { return std::find(selection.begin(), selection.end(), c) != selection.end(); }

void EditorState::select(ClipId c, bool additive) {
    if (!additive) selection.clear();
    auto it = std::find(selection.begin(), selection.end(), c);
    if (it != selection.end()) {
        if (additive) selection.erase(it);
        return;
    }
    if (c != kNoId) selection.push_back(c);
    if (const timeline::Clip* cl = doc.clip(c)) currentLane = cl->lane;
}

ClipId EditorState::primarySelection() const {
    for (auto it = selection.rbegin(); it != selection.rend(); ++it)
        if (doc.clip(*it)) return *it;
    return kNoId;
}

double EditorState::duration() const {
    double d = doc.duration();
    if (composition_ && composition_->motion.numFrames() > 0)
        d = std::max(d, (composition_->motion.numFrames() - 1) / static_cast<double>(composition_->motion.fps));
    return d;
}

int EditorState::frame() const {
    if (!composition_ || composition_->motion.numFrames() == 0) return 0;
    int f = static_cast<int>(std::floor(playhead * composition_->motion.fps + 1e-6));
    return std::clamp(f, 0, composition_->motion.numFrames() - 1);
}

void EditorState::stepFrames(int n) {
    playing = false;
    double fps = composition_ ? composition_->motion.fps : doc.fps;
    playhead = std::clamp((frame() + n) / fps, 0.0, duration());
}

void EditorState::setRange(double in, double out) {
    if (in == doc.rangeIn && out == doc.rangeOut) return;
    execute(std::make_unique<timeline::SetPlaybackRange>(in, out));
}

bool EditorState::execute(timeline::CommandPtr cmd) {
    std::string label = cmd ? cmd->label() : "";
    Status s = history.execute(std::move(cmd));
    if (!s) {
        error(label + ": " + s.message());
        return false;
    }
    return true;
}

bool EditorState::undo() {
    std::string l = history.undoLabel();
    if (!history.undo()) return false;
    info("Undo: " + l);
    return true;
}

bool EditorState::redo() {
    std::string l = history.redoLabel();
    if (!history.redo()) return false;
    info("Redo: " + l);
    return true;
}

std::string clipName(const timeline::Document& doc, const timeline::Clip& c) {
    size_t n = 0;
    while (n < doc.clips.size() && doc.clips[n].id != c.id) ++n;
    std::string name = "Clip " + std::to_string(n + 1);
    if (!c.name.empty()) return name + " \u00b7 " + c.name.substr(0, 60) + (c.name.size() > 60 ? "..." : "");  // renamed
    std::string prompt = c.prompt.substr(0, 60);
    if (!prompt.empty()) name += " \u00b7 " + prompt + (c.prompt.size() > 60 ? "..." : "");
    return name;
}

int versionNumber(const timeline::Clip& c, VersionId v) {
    for (size_t i = 0; i < c.versions.size(); ++i)
        if (c.versions[i].id == v) return static_cast<int>(i) + 1;
    return 0;
}

void EditorState::notify(Message::Level level, std::string t) {
    status = {level, t};
    toastSeconds = kToastSeconds;
    messages.push_back({level, std::move(t)});
}

void EditorState::update(double dt) {
    if (toastSeconds > 0 && std::isfinite(dt) && dt > 0) toastSeconds = std::max(0.0, toastSeconds - dt);
    const uint64_t rev = history.revision();
    if (rev != postedRevision_) {
        worker_.post(doc, rev);
        postedRevision_ = rev;
    }
    double secs = 0;
    if (auto c = worker_.take(rev, &secs)) {
        composition_ = std::move(*c);
        compositionRevision_ = rev;
        composeSeconds_ = secs;
    }
    updateCompare();
    if (issuesRevision_ != rev) {
        std::vector<timeline::Issue> old = std::move(issues_);
        issues_ = timeline::validate(doc);
        issuesRevision_ = rev;
        // A problem this change introduced shows where the eye is (an empty prompt is the normal
        // state of a clip being typed; the timeline reports it when the editor closes empty).
        for (const auto& i : issues_)
            if (i.rule != "empty-prompt" && std::find(old.begin(), old.end(), i) == old.end() && !loading_) {
                notify(i.error ? Message::Level::Error : Message::Level::Warning, i.message);
                break;
            }
        loading_ = false;
    }
    // Selection ids of removed clips are dropped lazily.
    selection.erase(std::remove_if(selection.begin(), selection.end(), [&](ClipId c) { return !doc.clip(c); }), selection.end());
    if (currentLane != kNoId && !doc.lane(currentLane)) currentLane = kNoId;

    if (playing && std::isfinite(dt) && dt > 0) {
        playhead += dt * speed;
        double d = duration();
        if (hasRange()) {
            // The playback range: play from its in to its out, looping inside it.
            const double a = std::min(doc.rangeIn, d), b = std::min(doc.rangeOut, d);
            if (playhead < a - 1e-9) playhead = a;
            if (playhead > b) {
                if (loop && b > a) playhead = a + std::fmod(playhead - a, b - a);
                else {
                    playhead = b;
                    playing = false;
                }
            }
        } else if (playhead > d) {
            if (loop && d > 0) playhead = std::fmod(playhead, d);
            else {
                playhead = d;
                playing = false;
            }
        }
    }
    playhead = std::clamp(playhead, 0.0, std::max(0.0, duration()));

    if (opt_.autosave && std::isfinite(dt)) {
        sinceAutosave_ += dt;
        if (sinceAutosave_ >= opt_.autosaveInterval && dirty() && autosavedRevision_ != rev) {
            sinceAutosave_ = 0;
            std::error_code ec;
            std::filesystem::create_directories(autosavePath().parent_path(), ec);
            if (Status s = timeline::saveProject(doc, autosavePath()); s) {
                autosavedRevision_ = rev;
                writeOrigin();
            } else warn("Autosave failed: " + s.message());
        }
    }
}

void EditorState::afterLoad() {
    history.setDocument(doc);
    savedRevision_ = autosavedRevision_ = history.revision();
    selection.clear();
    currentLane = doc.lanes.empty() ? kNoId : doc.lanes.front().id;
    playhead = 0;
    frameRequest = true;
}

void EditorState::replaceDocument(timeline::Document d, const std::filesystem::path& path) {
    doc = std::move(d);
    loading_ = true;
    projectPath = path;
    afterLoad();
}

void EditorState::newDocument() {
    replaceDocument(timeline::Document{}, {});
    info("New project");
}

bool EditorState::open(const std::filesystem::path& p) {
    std::vector<std::string> warnings;
    std::string ext = fileExtension(p);
    if (ext == "txt") {
        std::ifstream in(p, std::ios::binary);
        if (!in) {
            error("Cannot open " + p.string() + ": the file cannot be read");
            return false;
        }
        std::stringstream ss;
        ss << in.rdbuf();
        std::vector<timeline::StmcIssue> issues;
        auto d = timeline::importStmc(ss.str(), &issues);
        for (const auto& i : issues) (i.error ? messages.push_back({Message::Level::Error, i.message}) : warn(i.message));
        if (!d) {
            error("Cannot import " + p.string() + ": " + d.message());
            return false;
        }
        replaceDocument(std::move(*d), {});
        info("Imported STMC timeline " + p.string());
        return true;
    }
    auto d = timeline::loadProject(p, &warnings);
    if (!d) {
        error("Cannot open " + p.string() + ": " + d.message());
        return false;
    }
    for (auto& w : warnings) warn(p.filename().string() + ": " + w);
    replaceDocument(std::move(*d), p);
    addRecent(p);
    notify(Message::Level::Info, "Opened " + fullPath(p));
    return true;
}

bool EditorState::save(const std::filesystem::path& p) {
    if (p.empty()) {
        error("Save: no file name given");
        return false;
    }
    if (Status s = timeline::saveProject(doc, p); !s) {
        error("Cannot save " + p.string() + ": " + s.message());
        return false;
    }
    discardRecovery();  // the autosave under the old name (untitled, or the project saved as another)
    projectPath = p;
    addRecent(p);
    savedRevision_ = history.revision();
    discardRecovery();
    notify(Message::Level::Info, "Saved " + fullPath(p));
    return true;
}

LaneId EditorState::ensureLane() {
    if (currentLane != kNoId && doc.lane(currentLane)) return currentLane;
    if (!doc.lanes.empty()) return currentLane = doc.lanes.front().id;
    auto cmd = std::make_unique<timeline::AddLane>("Lane 1");
    auto* raw = cmd.get();
    if (!execute(std::move(cmd))) return kNoId;
    return currentLane = raw->createdId();
}

bool EditorState::importMotion(const std::filesystem::path& p) {
    auto m = readMotionFile(p);
    if (!m) {
        error("Cannot import " + p.string() + ": " + m.message());
        return false;
    }
    LaneId lane = ensureLane();
    if (lane == kNoId) return false;
    timeline::Clip c;
    c.lane = lane;
    double start = 0;
    for (const timeline::Clip* o : doc.clipsOnLane(lane)) start = std::max(start, o->end());
    c.start = start;
    c.duration = std::max<double>(timeline::kMinClipDuration, m->duration());
    c.prompt = "imported " + p.filename().string();
    timeline::Version v;
    v.id = 0;
    v.source = std::move(*m);
    c.versions.push_back(std::move(v));
    c.currentVersion = 0;
    auto cmd = std::make_unique<timeline::InsertClip>(std::move(c));
    auto* raw = cmd.get();
    if (!execute(std::move(cmd))) return false;
    select(raw->createdId(), false);
    info("Imported " + p.string());
    return true;
}


std::filesystem::path EditorState::stateDir() const {
    std::filesystem::path dir = opt_.stateDir;
    if (dir.empty()) {
        if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x) dir = std::filesystem::path(x) / "marionette";
        else if (const char* h = std::getenv("HOME"); h && *h) dir = std::filesystem::path(h) / ".local/state/marionette";
        else dir = std::filesystem::temp_directory_path() / "marionette";
    }
    return dir;
}

namespace {

std::string utcText(int64_t ms) {
    const std::time_t t = static_cast<std::time_t>(ms / 1000);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[40];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
    return buf;
}

std::filesystem::path originPath(const std::filesystem::path& autosave) { return autosave.string() + ".origin"; }

}  // namespace

std::string EditorState::autosaveName(const std::filesystem::path& project) {
    if (project.empty()) return "autosave-untitled.json";
    // The stem keeps the name readable; the hash of the absolute path keeps two projects with
    // the same name apart.
    const std::string abs = fullPath(project);
    uint32_t h = 2166136261u;
    for (unsigned char c : abs) h = (h ^ c) * 16777619u;
    std::string stem;
    for (char c : project.stem().string()) {
        if (stem.size() >= 40) break;
        stem.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_');
    }
    char hex[12];
    std::snprintf(hex, sizeof hex, "%08x", h);
    return "autosave-" + (stem.empty() ? std::string("project") : stem) + "-" + hex + ".json";
}

std::filesystem::path EditorState::autosavePath() const { return stateDir() / autosaveName(projectPath); }

void EditorState::writeOrigin() const {
    const int64_t ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    std::ofstream o(originPath(autosavePath()), std::ios::trunc);
    o << (projectPath.empty() ? std::string() : fullPath(projectPath)) << "\n" << ms << "\n";
}

std::string EditorState::Recovery::describe() const {
    const std::string what = project.empty() ? std::string("an untitled project") : project.filename().string() + " (" + project.string() + ")";
    return what + ", autosaved " + taken;
}

std::vector<EditorState::Recovery> EditorState::recoveries() const {
    std::vector<Recovery> out;
    if (!opt_.autosave) return out;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(stateDir(), ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind("autosave", 0) != 0 || it->path().extension() != ".json") continue;
        Recovery r;
        r.autosave = it->path();
        std::ifstream in(originPath(r.autosave));
        std::string projectLine, msLine;
        if (in && std::getline(in, projectLine) && std::getline(in, msLine)) {
            r.project = projectLine;
            r.takenMs = std::strtoll(msLine.c_str(), nullptr, 10);
        } else {  // no sidecar (an older autosave): the file's time
            std::error_code e2;
            auto ft = std::filesystem::last_write_time(r.autosave, e2);
            if (!e2)
                r.takenMs = std::chrono::duration_cast<std::chrono::milliseconds>(
                                std::chrono::file_clock::to_sys(ft).time_since_epoch()).count();
        }
        r.taken = utcText(r.takenMs);
        out.push_back(std::move(r));
    }
    std::sort(out.begin(), out.end(), [](const Recovery& a, const Recovery& b) {
        return a.takenMs != b.takenMs ? a.takenMs > b.takenMs : a.autosave < b.autosave;
    });
    return out;
}
std::filesystem::path EditorState::recentListPath() const { return stateDir() / "recent.txt"; }

// The list is only persisted where the user's state is (autosave on) or a test named a folder,
// so headless harness runs never rewrite the user's own list.
void EditorState::loadRecent() {
    recent.clear();
    if (!opt_.autosave && opt_.stateDir.empty()) return;
    std::ifstream in(recentListPath());
    std::string line;
    while (recent.size() < kMaxRecent && std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (!line.empty()) recent.emplace_back(line);
    }
}

void EditorState::saveRecent() {
    if (!opt_.autosave && opt_.stateDir.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(stateDir(), ec);
    std::ofstream out(recentListPath(), std::ios::trunc);
    for (const auto& r : recent) out << r.string() << '\n';
    if (!out) warn("Cannot write the recent-files list " + recentListPath().string());
}

void EditorState::addRecent(const std::filesystem::path& p) {
    std::error_code ec;
    std::filesystem::path a = std::filesystem::absolute(p, ec);
    if (ec) a = p;
    a = a.lexically_normal();
    recent.erase(std::remove(recent.begin(), recent.end(), a), recent.end());
    recent.insert(recent.begin(), a);
    if (recent.size() > kMaxRecent) recent.resize(kMaxRecent);
    saveRecent();
}

bool EditorState::openRecent(size_t i) {
    if (i >= recent.size()) return false;
    std::filesystem::path p = recent[i];
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) {
        recent.erase(recent.begin() + static_cast<std::ptrdiff_t>(i));
        saveRecent();
        warn("Recent file no longer exists, removed from the list: " + p.string());
        return false;
    }
    return open(p);
}

bool EditorState::importStmcAdd(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) {
        error("Cannot import " + p.string() + ": the file cannot be read");
        return false;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    std::vector<timeline::StmcIssue> issues;
    auto d = timeline::importStmc(ss.str(), &issues);
    for (const auto& i : issues) (i.error ? error(i.message) : warn(i.message));
    if (!d) {
        error("Cannot import " + p.string() + ": " + d.message());
        return false;
    }
    const uint64_t before = history.revision();
    history.beginGroup("Import STMC " + p.filename().string());
    bool ok = true;
    size_t clips = 0;
    std::vector<timeline::Lane> lanes = d->lanes;
    std::sort(lanes.begin(), lanes.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
    for (const auto& l : lanes) {
        auto add = std::make_unique<timeline::AddLane>(p.stem().string() + " " + l.name);
        auto* raw = add.get();
        if (!(ok = execute(std::move(add)))) break;
        for (const timeline::Clip* c : d->clipsOnLane(l.id)) {
            timeline::Clip copy = *c;
            copy.lane = raw->createdId();
            if (!(ok = execute(std::make_unique<timeline::InsertClip>(std::move(copy))))) break;
            ++clips;
        }
        if (!ok) break;
    }
    history.endGroup();
    if (!ok) {
        // A partial import is taken back as a whole (it is one undo step).
        if (history.revision() != before) history.undo();
        return false;
    }
    info("Imported " + std::to_string(lanes.size()) + " lanes, " + std::to_string(clips) + " clips from " + p.string());
    return true;
}

Motion EditorState::exportedMotion(ClipId clip) const {
    if (!composition_ || composition_->motion.numFrames() == 0) return Motion{};
    const Motion& m = composition_->motion;
    if (clip == kNoId) return m;
    const timeline::Clip* c = doc.clip(clip);
    if (!c) return Motion{};
    const int n = m.numFrames();
    const double fps = m.fps > 0 ? m.fps : 30.0;
    int a = std::clamp(static_cast<int>(std::lround(c->start * fps)), 0, n - 1);
    int b = std::clamp(static_cast<int>(std::lround(c->end() * fps)), a + 1, n);
    Motion out;
    out.fps = m.fps;
    out.skeleton = m.skeleton;
    out.frames.assign(m.frames.begin() + a, m.frames.begin() + b);
    if (m.hasContacts()) out.contacts.assign(m.contacts.begin() + a, m.contacts.begin() + b);
    return out;
}

bool EditorState::exportMotion(const std::filesystem::path& p, ClipId clip) {
    if (!composition_ || composition_->motion.numFrames() == 0) {
        error("Export: nothing composed yet");
        return false;
    }
    Motion m = exportedMotion(clip);
    if (m.numFrames() == 0) {
        error("Export: the clip to export no longer exists");
        return false;
    }
    Status s = Status::ok();
    try {  // a writer still being built must not take the editor down
        s = writeExportFile(m, p);
    } catch (const std::exception& e) {
        s = Status::error(e.what());
    }
    if (!s) {
        error("Cannot export " + p.string() + ": " + s.message());
        return false;
    }
    notify(Message::Level::Info, "Exported " + std::string(clip == kNoId || !doc.clip(clip) ? "the timeline" : clipName(doc, *doc.clip(clip))) + " (" +
                                     std::to_string(m.numFrames()) + " frames) to " + fullPath(p));
    return true;
}

bool EditorState::exportStmcText(const std::filesystem::path& p) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    if (out) out << timeline::exportStmc(doc);
    if (!out) {
        error("Cannot write " + p.string());
        return false;
    }
    notify(Message::Level::Info, "Exported the STMC timeline to " + fullPath(p));
    return true;
}

const Motion* EditorState::compareMotion() const {
    return compareValid_ && compareComp_ && compareComp_->motion.numFrames() > 0 ? &compareComp_->motion : nullptr;
}

// The parent version composed alone: a one-lane, one-clip document at the clip's own start, so
// the frames line up with the main composition's.
void EditorState::updateCompare() {
    const timeline::Clip* c = doc.clip(compareClip);
    const timeline::Version* v = c ? c->current() : nullptr;
    if (!v || v->parent == kNoId || !c->version(v->parent)) {
        compareValid_ = false;
        compareComp_.reset();
        compareKey_.clear();
        return;
    }
    std::string key = std::to_string(c->id) + ":" + std::to_string(v->parent) + ":" + std::to_string(history.revision());
    if (key != compareKey_) {
        timeline::Document d;
        d.name = "compare";
        const timeline::Lane* lane = doc.lane(c->lane);
        timeline::Lane l = lane ? *lane : timeline::Lane{};
        l.mute = l.solo = false;
        d.lanes.push_back(l);
        timeline::Clip copy = *c;
        copy.lane = l.id;
        copy.mute = false;
        copy.currentVersion = v->parent;
        copy.prompt = c->promptOf(v->parent);  // a re-prompt's parent had another prompt
        d.clips.push_back(std::move(copy));
        d.nextId = doc.nextId;
        compareWorker_.post(d, ++compareRevision_);
        compareKey_ = key;
        compareValid_ = false;
    }
    if (auto r = compareWorker_.take(compareRevision_)) {
        compareComp_ = std::move(*r);
        compareValid_ = true;
    }
}

bool EditorState::recoveryAvailable() const { return !recoveries().empty(); }

bool EditorState::recover() {
    auto all = recoveries();
    if (all.empty()) {
        error("There is no autosave to recover");
        return false;
    }
    return recover(all.front());
}

bool EditorState::recover(const Recovery& r) {
    std::vector<std::string> warnings;
    auto d = timeline::loadProject(r.autosave, &warnings);
    if (!d) {
        error("Cannot recover the autosave " + r.autosave.string() + ": " + d.message());
        return false;
    }
    replaceDocument(std::move(*d), r.project);  // the link to the project file comes back
    savedRevision_ = history.revision() - 1;  // recovered work is unsaved
    notify(Message::Level::Info, "Recovered " + r.describe());
    return true;
}

void EditorState::discardRecovery() {
    std::error_code ec;
    std::filesystem::remove(autosavePath(), ec);
    std::filesystem::remove(originPath(autosavePath()), ec);
}

void EditorState::discardRecovery(const Recovery& r) {
    std::error_code ec;
    std::filesystem::remove(r.autosave, ec);
    std::filesystem::remove(originPath(r.autosave), ec);
}

}  // namespace mar::ui
