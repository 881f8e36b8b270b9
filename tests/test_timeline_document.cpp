// Timeline document layer: project files reject malformed and hostile input with a reason,
// commands undo and redo exactly (random sequences), a drag is one undo step, validate() names
// each broken rule, saving is atomic, v1 files migrate, and STMC text imports and exports.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/timeline/commands.h"
#include "core/timeline/project_json.h"
#include "core/timeline/stmc_text.h"
#include "core/timeline/validate.h"
#include "support.h"

using namespace mar;
using namespace mar::timeline;
using nlohmann::json;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Two lanes, three clips, a short version history on the first clip.
Document sampleDoc() {
    Document d;
    d.name = "sample";
    LaneId a = addLane(d, "Body").id;
    LaneId b = addLane(d, "Arms").id;
    Clip& walk = addClip(d, a, 0.0, 3.0, "walk forward");
    walk.seed = 11;
    Version e1;
    e1.id = d.newId();
    e1.parent = walk.versions[0].id;
    e1.editText = "faster";
    e1.editStrength = 0.75f;
    walk.versions.push_back(e1);
    Version e2;
    e2.id = d.newId();
    e2.parent = e1.id;
    e2.editText = "and higher";
    walk.versions.push_back(e2);
    walk.currentVersion = e2.id;
    addClip(d, a, 3.0, 2.0, "sit down");
    Clip& wave = addClip(d, b, 1.0, 2.5, "wave with the right hand");
    wave.partsOverride = partBit(Part::RightArm);
    wave.speed = 1.25;
    return d;
}

Motion smallMotion(int frames) {
    Motion m;
    for (int f = 0; f < frames; ++f) {
        Pose p = Pose::rest();
        p.root = vec3(0.0f, 0.9f, 0.02f * f);
        p.rot[16] = glm::angleAxis(0.1f * f, vec3(0, 0, 1));
        m.frames.push_back(p);
    }
    return m;
}

std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

json validProjectJson() { return json::parse(projectToJson(sampleDoc())); }

std::string loadError(const std::string& text) {
    auto r = projectFromJson(text);
    REQUIRE_FALSE(r.isOk());
    return r.message();
}

}  // namespace

// ---- project files: invalid and hostile input first --------------------------------------------

TEST_CASE("project JSON: malformed, truncated and non-project files are rejected with a reason") {
    CHECK(contains(loadError(""), "not valid JSON"));
    CHECK(contains(loadError("{\"format\": \"marionette-project\", \"format_version\": 2,"), "not valid JSON (byte"));
    CHECK(contains(loadError("hello"), "byte 1"));
    std::string full = projectToJson(sampleDoc());
    CHECK(contains(loadError(full.substr(0, full.size() / 2)), "not valid JSON"));  // truncated file
    CHECK(contains(loadError("[1,2,3]"), "must hold a JSON object"));
    CHECK(contains(loadError("{\"format_version\": 2, \"lanes\": [], \"clips\": []}"), "not a Marionette project"));
    CHECK(contains(loadError("{\"format\": \"marionette-motion\", \"format_version\": 1}"), "not a Marionette project"));
    CHECK(contains(loadError("{\"format\": \"marionette-project\"}"), "format_version is missing"));
    CHECK(contains(loadError("{\"format\": \"marionette-project\", \"format_version\": \"2\"}"), "format_version must be a whole number"));
    CHECK(contains(loadError("{\"format\": \"marionette-project\", \"format_version\": 0}"), "not a known version"));
    std::string newer = loadError("{\"format\": \"marionette-project\", \"format_version\": 3, \"lanes\": [], \"clips\": []}");
    CHECK(contains(newer, "format_version 3 is newer"));
    CHECK(contains(newer, "update Marionette"));
    // The kind of failure, for callers that branch on it.
    CHECK(projectFromJson("hello").code() == Code::Parse);
    CHECK(projectFromJson("[1,2,3]").code() == Code::Parse);
    CHECK(projectFromJson("{\"format\": \"marionette-project\", \"format_version\": 3}").code() == Code::Unsupported);
}

TEST_CASE("project JSON: wrong types name the field path") {
    auto withClip = [](const char* key, json value) {
        json j = validProjectJson();
        j["clips"][2][key] = std::move(value);
        return loadError(j.dump());
    };
    CHECK(contains(withClip("duration", "long"), "clips[2].duration must be a number (got a string)"));
    CHECK(contains(withClip("start", nullptr), "clips[2].start must be a number (got null)"));
    CHECK(contains(withClip("prompt", 5), "clips[2].prompt must be a string"));
    CHECK(contains(withClip("seed", -1), "clips[2].seed must be between"));
    json negativeSeed = validProjectJson();
    negativeSeed["clips"][2]["seed"] = -1;
    CHECK(projectFromJson(negativeSeed.dump()).code() == Code::OutOfRange);
    CHECK(contains(withClip("repeat", 1.5), "clips[2].repeat must be a whole number"));
    CHECK(contains(withClip("mute", "yes"), "clips[2].mute must be true or false"));
    CHECK(contains(withClip("parts", json::array({"left_arm", "tail"})), "clips[2].parts[1] names an unknown part 'tail'"));
    json tail = validProjectJson();
    tail["clips"][2]["parts"] = json::array({"tail"});
    CHECK(projectFromJson(tail.dump()).code() == Code::NotFound);
    CHECK(contains(withClip("parts", "left_arm"), "clips[2].parts must be null or an array"));
    CHECK(contains(withClip("versions", json::object()), "clips[2].versions must be an array"));
    json noDuration = validProjectJson();
    noDuration["clips"][0].erase("duration");
    CHECK(contains(loadError(noDuration.dump()), "clips[0].duration is missing"));
    json badLane = validProjectJson();
    badLane["lanes"][1]["name"] = json::array();
    CHECK(contains(loadError(badLane.dump()), "lanes[1].name must be a string (got an array)"));
    badLane = validProjectJson();
    badLane["lanes"][0]["color"] = "#12345";
    CHECK(contains(loadError(badLane.dump()), "lanes[0].color must be a colour"));
    json badVersion = validProjectJson();
    badVersion["clips"][0]["versions"][1]["parent"] = "root";
    CHECK(contains(loadError(badVersion.dump()), "clips[0].versions[1].parent must be a whole number"));
    json badSource = validProjectJson();
    badSource["clips"][1]["versions"][0]["source"] = json{{"fps", 30}};
    CHECK(contains(loadError(badSource.dump()), "clips[1].versions[0].source: "));
    json clipsNotArray = validProjectJson();
    clipsNotArray["clips"] = 3;
    CHECK(contains(loadError(clipsNotArray.dump()), "clips must be an array (got a number)"));
    json clipNotObject = validProjectJson();
    clipNotObject["clips"][1] = "clip";
    CHECK(contains(loadError(clipNotObject.dump()), "clips[1] must be an object"));
}

TEST_CASE("project JSON: huge counts, long strings and deep nesting are refused") {
    json j = validProjectJson();
    j["lanes"] = json::array();
    for (size_t i = 0; i <= kMaxLanes; ++i) j["lanes"].push_back(json::object());
    CHECK(contains(loadError(j.dump()), "lanes has 1001 entries (at most 1000)"));

    std::string manyClips = "{\"format\":\"marionette-project\",\"format_version\":2,\"lanes\":[],\"clips\":[";
    for (size_t i = 0; i <= kMaxClips; ++i) manyClips += i ? ",{}" : "{}";
    manyClips += "]}";
    CHECK(contains(loadError(manyClips), "clips has 100001 entries (at most 100000)"));
    CHECK(projectFromJson(manyClips).code() == Code::OutOfRange);

    j = validProjectJson();
    json versions = json::array();
    for (size_t i = 0; i <= kMaxVersionsPerClip; ++i) versions.push_back(json::object());
    j["clips"][0]["versions"] = versions;
    CHECK(contains(loadError(j.dump()), "clips[0].versions has 10001 entries"));

    j = validProjectJson();
    j["clips"][1]["prompt"] = std::string(kMaxStringBytes + 1, 'a');
    CHECK(contains(loadError(j.dump()), "clips[1].prompt is longer than 100000 bytes"));

    std::string deep(10'000, '[');
    CHECK(contains(loadError(deep), "nests deeper than 64 levels"));
    CHECK(projectFromJson(deep).code() == Code::Parse);
    // Brackets inside strings do not count.
    j = validProjectJson();
    j["clips"][0]["prompt"] = std::string(500, '[');
    CHECK(projectFromJson(j.dump()).isOk());
    CHECK(contains(loadError("{\"format\":\"marionette-project\",\"format_version\":2,\"fps\":1e999}"), "could not be read"));
}

TEST_CASE("project JSON: unknown fields are warnings, a stale next_id is repaired") {
    json j = validProjectJson();
    j["author"] = "someone";
    j["lanes"][0]["height"] = 40;
    j["clips"][1]["colour"] = "red";
    j["clips"][0]["versions"][0]["thumbnail"] = "x.png";
    j["next_id"] = 2;
    std::vector<std::string> w;
    auto r = projectFromJson(j.dump(), &w);
    REQUIRE(r.isOk());
    auto has = [&](const std::string& s) {
        return std::any_of(w.begin(), w.end(), [&](const std::string& x) { return contains(x, s); });
    };
    CHECK(has("author: unknown field"));
    CHECK(has("lanes[0].height: unknown field"));
    CHECK(has("clips[1].colour: unknown field"));
    CHECK(has("clips[0].versions[0].thumbnail: unknown field"));
    CHECK(has("next_id 2 was already in use"));
    CHECK(r->nextId == sampleDoc().nextId);
    CHECK_FALSE(hasRule(validate(*r), "bad-next-id"));
}

TEST_CASE("project JSON: a document survives the JSON and file round trip") {
    Document d = sampleDoc();
    d.lanes[1].color = 0xF59030C0u;
    d.lanes[1].solo = true;
    d.lanes[0].mute = true;
    d.clips[1].transitionIn = 0.1 + 0.2;  // not a short decimal: the exact double must survive
    d.clips[1].blendOverlap = 1.0 / 3.0;
    d.clips[1].repeat = 3;
    d.clips[1].mute = true;
    d.clips[2].partsOverride = partBit(Part::LeftArm) | partBit(Part::Head);
    d.clips[0].seed = 4000000000u;
    d.name = "caf\xc3\xa9 \"quoted\"\n";
    // A source clip: imported motion, no prompt.
    Clip& src = addClip(d, d.lanes[1].id, 4.0, 1.0, "");
    src.versions[0].source = smallMotion(12);

    auto r = projectFromJson(projectToJson(d));
    REQUIRE_MESSAGE(r.isOk(), r.message());
    CHECK(*r == d);
    const Motion& a = *d.clips.back().versions[0].source;
    const Motion& b = *r->clips.back().versions[0].source;
    REQUIRE(b.numFrames() == a.numFrames());
    for (int f = 0; f < a.numFrames(); ++f) {
        CHECK(b.frames[f].root == a.frames[f].root);
        for (int j = 0; j < kNumJoints; ++j) CHECK(std::fabs(glm::dot(b.frames[f].rot[j], a.frames[f].rot[j])) > 1.0f - 1e-6f);
    }
    CHECK_FALSE(contains(projectToJson(d), "\"positions\""));  // the embedded motion stays compact

    auto path = test::outputDir() / "timeline_roundtrip.json";
    REQUIRE(saveProject(d, path).isOk());
    std::vector<std::string> w;
    auto loaded = loadProject(path, &w);
    REQUIRE_MESSAGE(loaded.isOk(), loaded.message());
    CHECK(*loaded == d);
    CHECK(w.empty());
}

TEST_CASE("project JSON: the v1 fixture migrates to v2 with converted times and fresh ids") {
    std::vector<std::string> w;
    auto r = loadProject(test::sourceDir() / "tests" / "fixtures" / "project_v1.json", &w);
    REQUIRE_MESSAGE(r.isOk(), r.message());
    const Document& d = *r;
    CHECK(d.name == "walk and wave (v1)");
    REQUIRE(d.lanes.size() == 2);
    REQUIRE(d.clips.size() == 4);
    CHECK(d.lanes[0].name == "Body");
    CHECK(d.lanes[0].color == 0x4C8AF5FFu);
    CHECK_FALSE(d.lanes[0].mute);
    CHECK(d.lanes[1].mute);
    CHECK(d.lanes[1].order == 1);
    // Frames at 30 fps became seconds.
    const Clip& walk = d.clips[0];
    CHECK(walk.prompt == "walk forward");
    CHECK(walk.lane == d.lanes[0].id);
    CHECK(walk.start == doctest::Approx(0.0));
    CHECK(walk.duration == doctest::Approx(3.0));
    CHECK(walk.seed == 7u);
    CHECK_FALSE(walk.partsOverride.has_value());
    const Clip& sit = d.clips[1];
    CHECK(sit.start == doctest::Approx(3.0));
    CHECK(sit.duration == doctest::Approx(1.5));
    CHECK(sit.mute);
    const Clip& wave = d.clips[2];
    CHECK(wave.lane == d.lanes[1].id);
    CHECK(wave.start == doctest::Approx(0.5));
    CHECK(wave.duration == doctest::Approx(2.0));
    CHECK(wave.partsOverride == std::optional<PartSet>(partBit(Part::RightArm)));
    CHECK(d.clips[3].partsOverride == std::optional<PartSet>(partBit(Part::LeftArm) | partBit(Part::RightArm)));
    CHECK(d.clips[3].seed == 1u);  // default
    // Every clip has exactly one root version, current, and the defaults of v2.
    for (const auto& c : d.clips) {
        REQUIRE(c.versions.size() == 1);
        CHECK(c.versions[0].parent == kNoId);
        CHECK(c.currentVersion == c.versions[0].id);
        CHECK(c.speed == 1.0);
        CHECK(c.repeat == 1);
    }
    CHECK(validate(d).empty());
    CHECK(std::any_of(w.begin(), w.end(), [](const std::string& s) { return contains(s, "format_version 1"); }));
    // Saved again it is a v2 file that reads back equal.
    auto again = projectFromJson(projectToJson(d));
    REQUIRE(again.isOk());
    CHECK(*again == d);
    CHECK(json::parse(projectToJson(d))["format_version"] == 2);

    // v1 type errors name v1 paths.
    json v1 = json::parse(readText(test::sourceDir() / "tests" / "fixtures" / "project_v1.json"));
    v1["lanes"][1]["clips"][0]["length_frames"] = "sixty";
    CHECK(contains(loadError(v1.dump()), "lanes[1].clips[0].length_frames must be a number"));
    v1 = json::parse(readText(test::sourceDir() / "tests" / "fixtures" / "project_v1.json"));
    v1["lanes"][0]["clips"][1]["parts"] = "left_arm+wing";
    CHECK(contains(loadError(v1.dump()), "lanes[0].clips[1].parts names an unknown part 'wing'"));
}

// ---- saving is atomic ---------------------------------------------------------------------------

TEST_CASE("saveProject: an interrupted or refused save leaves the previous file intact") {
    namespace fs = std::filesystem;
    fs::path dir = test::outputDir() / "timeline_atomic";
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::path path = dir / "project.json";
    Document first = sampleDoc();
    REQUIRE(saveProject(first, path).isOk());
    const std::string before = readText(path);

    Document second = sampleDoc();
    second.name = "second";
    addClip(second, second.lanes[0].id, 5.0, 1.0, "jump");
    for (size_t crash : {size_t(0), size_t(1), projectToJson(second).size() / 2, projectToJson(second).size() - 1}) {
        SaveFaults f;
        f.crashAfterBytes = crash;
        Status s = saveProject(second, path, &f);
        CHECK(s.code() == Code::Io);
        CHECK(readText(path) == before);
        auto r = loadProject(path);
        REQUIRE(r.isOk());
        CHECK(*r == first);
    }
    // Not finite: refused before anything is written.
    Document bad = sampleDoc();
    bad.clips[0].speed = std::numeric_limits<double>::quiet_NaN();
    Status s = saveProject(bad, path);
    CHECK(s.code() == Code::InvalidArgument);
    CHECK(contains(s.message(), "speed is not a finite number"));  // names the field
    CHECK(readText(path) == before);
    CHECK(saveProject(first, dir / "missing" / "p.json").code() == Code::Io);

    // A read-only folder: no temporary can be created (root ignores permissions: skip then).
    if (::geteuid() != 0) {
        ::chmod(dir.c_str(), 0555);
        Status ro = saveProject(second, path);
        ::chmod(dir.c_str(), 0755);
        CHECK(ro.code() == Code::Io);
        CHECK(readText(path) == before);
    }
    // And a good save replaces the file.
    REQUIRE(saveProject(second, path).isOk());
    auto r = loadProject(path);
    REQUIRE(r.isOk());
    CHECK(*r == second);
    CHECK(loadProject(dir).code() == Code::Io);
    CHECK(loadProject(dir / "nope.json").code() == Code::Io);
}

// ---- commands: invalid input first ----------------------------------------------------------------

TEST_CASE("commands reject bad ids and values and leave the document unchanged") {
    Document d = sampleDoc();
    const Document original = d;
    History h(d);
    const LaneId lane = d.lanes[0].id;
    const ClipId clip = d.clips[0].id;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::pair<CommandPtr, std::string>> bad;
    bad.emplace_back(std::make_unique<RemoveLane>(999), "no lane 999");
    bad.emplace_back(std::make_unique<RenameLane>(999, "x"), "no lane");
    bad.emplace_back(std::make_unique<ReorderLane>(lane, 5), "out of range");
    bad.emplace_back(std::make_unique<AddLane>("x", 7), "out of range");
    bad.emplace_back(std::make_unique<SetLaneFlag>(998, LaneFlag::Solo, true), "no lane");
    bad.emplace_back(std::make_unique<AddClip>(999, 0.0, 1.0, "x"), "no lane");
    bad.emplace_back(std::make_unique<AddClip>(lane, -1.0, 1.0, "x"), "before 0");
    bad.emplace_back(std::make_unique<AddClip>(lane, 0.0, 0.0, "x"), "at least one frame");
    bad.emplace_back(std::make_unique<AddClip>(lane, nan, 1.0, "x"), "finite");
    bad.emplace_back(std::make_unique<AddClip>(lane, 0.0, 1.0, std::string(kMaxTextLength + 1, 'a')), "longer than");
    bad.emplace_back(std::make_unique<RemoveClip>(999), "no clip 999");
    bad.emplace_back(std::make_unique<MoveClip>(clip, -0.5), "before 0");
    bad.emplace_back(std::make_unique<MoveClip>(clip, 1.0, 999), "no lane");
    bad.emplace_back(std::make_unique<ResizeClip>(clip, Edge::End, 0.01), "at least one frame");
    bad.emplace_back(std::make_unique<ResizeClip>(clip, Edge::Start, 3.5), "at least one frame");
    bad.emplace_back(std::make_unique<ResizeClip>(clip, Edge::Start, -1.0), "before 0");
    bad.emplace_back(setSpeed(clip, 0.0), "speed");
    bad.emplace_back(setSpeed(clip, nan), "speed");
    bad.emplace_back(setRepeat(clip, 0), "repeat");
    bad.emplace_back(setTransitionIn(clip, -0.1), "transition");
    bad.emplace_back(setBlendOverlap(clip, 99.0), "blend");
    bad.emplace_back(setPartsOverride(clip, PartSet(1u << 9)), "unknown part");
    bad.emplace_back(setPartsOverride(clip, PartSet(0)), "at least one part");
    bad.emplace_back(setPrompt(999, "x"), "no clip");
    bad.emplace_back(std::make_unique<SplitClip>(clip, 0.0), "inside the clip");
    bad.emplace_back(std::make_unique<SplitClip>(clip, 3.01), "inside the clip");
    bad.emplace_back(std::make_unique<DuplicateClip>(clip, 1.0, 999), "no lane");
    bad.emplace_back(std::make_unique<AddVersion>(clip, "   "), "needs some text");
    bad.emplace_back(std::make_unique<AddVersion>(clip, "faster", 3.0f), "strength");
    bad.emplace_back(std::make_unique<SetCurrentVersion>(clip, 999), "has no version 999");
    bad.emplace_back(std::make_unique<DeleteVersion>(clip, d.clips[0].versions[0].id), "root version");
    bad.emplace_back(std::make_unique<DeleteVersion>(clip, 999), "has no version");
    for (auto& [cmd, why] : bad) {
        std::string label = cmd->label();
        Status s = h.execute(std::move(cmd));
        CHECK_MESSAGE(!s.isOk(), label);
        CHECK_MESSAGE(contains(s.message(), why), (label + ": " + s.message()));
        CHECK(d == original);
    }
    CHECK_FALSE(h.canUndo());
    CHECK(h.revision() == 0);
    // A compound that fails halfway undoes its first half.
    std::vector<CommandPtr> parts;
    parts.push_back(std::make_unique<MoveClip>(clip, 10.0));
    parts.push_back(setSpeed(clip, 2.0));
    parts.push_back(std::make_unique<RemoveClip>(12345));
    CHECK_FALSE(h.execute(std::make_unique<CompoundCommand>("Move and speed", std::move(parts))).isOk());
    CHECK(d == original);
    CHECK_FALSE(h.execute(nullptr).isOk());
}

// ---- commands: behaviour ----------------------------------------------------------------------------

TEST_CASE("commands: remove restores a clip exactly, split copies the version tree, versions re-parent") {
    Document d = sampleDoc();
    History h(d);
    const Document original = d;
    const ClipId walk = d.clips[0].id;

    REQUIRE(h.execute(std::make_unique<RemoveClip>(walk)).isOk());
    CHECK(d.clip(walk) == nullptr);
    REQUIRE(h.undo());
    CHECK(d == original);
    CHECK(d.clips[0].versions.size() == 3);

    // Split: two clips covering the same time, the right one with a copied tree.
    auto split = std::make_unique<SplitClip>(walk, 1.2);
    SplitClip* sp = split.get();
    REQUIRE(h.execute(std::move(split)).isOk());
    const Clip* left = d.clip(walk);
    const Clip* right = d.clip(sp->createdId());
    REQUIRE(left);
    REQUIRE(right);
    CHECK(left->duration == doctest::Approx(1.2));
    CHECK(right->start == doctest::Approx(1.2));
    CHECK(right->end() == doctest::Approx(3.0));
    CHECK(right->prompt == left->prompt);
    REQUIRE(right->versions.size() == left->versions.size());
    for (size_t i = 0; i < right->versions.size(); ++i) {
        CHECK(right->versions[i].id != left->versions[i].id);
        CHECK(right->versions[i].editText == left->versions[i].editText);
    }
    CHECK(right->current()->editText == "and higher");
    CHECK(right->versions[2].parent == right->versions[1].id);
    CHECK(validate(d).empty());
    REQUIRE(h.undo());
    CHECK(d == original);

    // Delete the middle version: its child moves to the root; the current one stays.
    const Clip& c = *d.clip(walk);
    VersionId root = c.versions[0].id, mid = c.versions[1].id, leaf = c.versions[2].id;
    REQUIRE(h.execute(std::make_unique<DeleteVersion>(walk, mid)).isOk());
    CHECK(d.clip(walk)->versions.size() == 2);
    CHECK(d.clip(walk)->version(leaf)->parent == root);
    CHECK(d.clip(walk)->currentVersion == leaf);
    // Delete the current leaf: the current moves to its parent.
    REQUIRE(h.execute(std::make_unique<DeleteVersion>(walk, leaf)).isOk());
    CHECK(d.clip(walk)->currentVersion == root);
    CHECK(validate(d).empty());
    REQUIRE(h.undo());
    REQUIRE(h.undo());
    CHECK(d == original);

    // Add a version: parent = current, becomes current.
    auto add = std::make_unique<AddVersion>(walk, "bend down a bit more", 0.5f);
    AddVersion* av = add.get();
    REQUIRE(h.execute(std::move(add)).isOk());
    const Version* nv = d.clip(walk)->current();
    REQUIRE(nv);
    CHECK(nv->id == av->createdId());
    CHECK(nv->parent == leaf);
    CHECK(nv->editStrength == 0.5f);
    REQUIRE(h.execute(std::make_unique<SetCurrentVersion>(walk, root)).isOk());
    CHECK(d.clip(walk)->currentVersion == root);

    // Duplicate after the original; remove a lane with its clips; reorder.
    auto dup = std::make_unique<DuplicateClip>(d.clips[1].id);
    DuplicateClip* dp = dup.get();
    REQUIRE(h.execute(std::move(dup)).isOk());
    CHECK(d.clip(dp->createdId())->start == doctest::Approx(5.0));
    CHECK(validate(d).empty());
    const Document beforeLane = d;
    REQUIRE(h.execute(std::make_unique<RemoveLane>(d.lanes[0].id)).isOk());
    CHECK(d.lanes.size() == 1);
    CHECK(d.clips.size() == 1);
    CHECK(d.lanes[0].order == 0);
    REQUIRE(h.undo());
    CHECK(d == beforeLane);
    REQUIRE(h.execute(std::make_unique<ReorderLane>(d.lanes[1].id, 0)).isOk());
    CHECK(d.lanes[0].name == "Arms");
    CHECK(d.lanes[1].order == 1);
    while (h.undo()) {
    }
    CHECK(d == original);
}

TEST_CASE("history: a drag of 60 moves is one undo step; revision changes on every change") {
    Document d = sampleDoc();
    const Document original = d;
    History h(d);
    const ClipId wave = d.clips[2].id;
    const LaneId body = d.lanes[0].id;
    uint64_t rev = h.revision();
    for (int i = 1; i <= 60; ++i) {
        auto m = std::make_unique<MoveClip>(wave, 1.0 + 0.05 * i, i == 30 ? body : kNoId);
        m->setMergeId(77);  // the drag gesture
        REQUIRE(h.execute(std::move(m)).isOk());
        CHECK(h.revision() > rev);
        rev = h.revision();
    }
    CHECK(h.undoCount() == 1);
    CHECK(d.clip(wave)->start == doctest::Approx(4.0));
    CHECK(d.clip(wave)->lane == body);
    REQUIRE(h.undo());
    CHECK(h.revision() > rev);
    CHECK(d == original);
    CHECK_FALSE(h.canUndo());
    REQUIRE(h.redo());
    CHECK(d.clip(wave)->start == doctest::Approx(4.0));
    CHECK(d.clip(wave)->lane == body);

    // A second gesture is a second step, even on the same clip.
    auto m = std::make_unique<MoveClip>(wave, 6.0);
    m->setMergeId(78);
    REQUIRE(h.execute(std::move(m)).isOk());
    CHECK(h.undoCount() == 2);
    // Commands without a merge id never merge.
    REQUIRE(h.execute(std::make_unique<MoveClip>(wave, 6.5)).isOk());
    REQUIRE(h.execute(std::make_unique<MoveClip>(wave, 7.0)).isOk());
    CHECK(h.undoCount() == 4);

    // Multi-select drag through a group: 60 moves of two clips and a resize, one step.
    const Document beforeGroup = d;
    h.beginGroup("Move 2 clips");
    for (int i = 1; i <= 60; ++i) {
        auto a = std::make_unique<MoveClip>(d.clips[0].id, 0.01 * i);
        auto b = std::make_unique<MoveClip>(d.clips[1].id, 3.0 + 0.01 * i);
        a->setMergeId(90);
        b->setMergeId(91);
        REQUIRE(h.execute(std::move(a)).isOk());
        REQUIRE(h.execute(std::move(b)).isOk());
    }
    h.beginGroup("nested");
    REQUIRE(h.execute(std::make_unique<ResizeClip>(d.clips[1].id, Edge::End, 5.5)).isOk());
    h.endGroup();
    CHECK(h.inGroup());
    h.endGroup();
    CHECK(h.undoCount() == 5);
    CHECK(h.undoLabel() == "Move 2 clips");
    CHECK(d.clips[1].end() == doctest::Approx(5.5));
    REQUIRE(h.undo());
    CHECK(d == beforeGroup);
    CHECK(h.redoLabel() == "Move 2 clips");
    REQUIRE(h.redo());
    CHECK(d.clips[0].start == doctest::Approx(0.6));
    // An empty group adds nothing.
    h.beginGroup("nothing");
    h.endGroup();
    CHECK(h.undoCount() == 5);
    // A new command clears the redo stack.
    REQUIRE(h.undo());
    CHECK(h.canRedo());
    REQUIRE(h.execute(setSeed(wave, 5)).isOk());
    CHECK_FALSE(h.canRedo());
    CHECK(h.undoLabels().back() == "Set seed");
}

TEST_CASE("history: the step limit drops the oldest steps") {
    Document d = sampleDoc();
    History h(d, 10);
    for (int i = 0; i < 25; ++i) REQUIRE(h.execute(setSeed(d.clips[0].id, static_cast<uint32_t>(100 + i))).isOk());
    CHECK(h.undoCount() == 10);
    int undone = 0;
    while (h.undo()) ++undone;
    CHECK(undone == 10);
    CHECK(d.clips[0].seed == 114u);  // the 15 oldest steps are gone for good
}

namespace {

// A random command, valid or not (unknown ids, bad numbers), built from the current document.
CommandPtr randomCommand(std::mt19937& rng, const Document& d) {
    std::uniform_int_distribution<int> kind(0, 23);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto pick = [&](auto& vec) -> int64_t {
        if (vec.empty() || u(rng) < 0.08) return 9000 + static_cast<int64_t>(u(rng) * 10);  // unknown id
        return vec[static_cast<size_t>(u(rng) * vec.size()) % vec.size()].id;
    };
    auto time = [&]() {
        double r = u(rng);
        if (r < 0.04) return -1.0;
        if (r < 0.06) return std::numeric_limits<double>::quiet_NaN();
        return std::round(u(rng) * 200.0) / 20.0;
    };
    ClipId clip = pick(d.clips);
    const Clip* c = d.clip(clip);
    VersionId version = 9999;
    if (c && !c->versions.empty() && u(rng) < 0.9) version = pick(c->versions);
    switch (kind(rng)) {
        case 0: return std::make_unique<AddLane>("lane " + std::to_string(d.nextId), u(rng) < 0.5 ? -1 : static_cast<int>(u(rng) * 4));
        case 1: return std::make_unique<RemoveLane>(pick(d.lanes));
        case 2: return std::make_unique<RenameLane>(pick(d.lanes), "renamed " + std::to_string(d.nextId));
        case 3: return std::make_unique<ReorderLane>(pick(d.lanes), static_cast<int>(u(rng) * 4));
        case 4: return std::make_unique<SetLaneFlag>(pick(d.lanes), u(rng) < 0.5 ? LaneFlag::Mute : LaneFlag::Solo, u(rng) < 0.5);
        case 5: return std::make_unique<SetLaneColor>(pick(d.lanes), static_cast<uint32_t>(rng()));
        case 6:
        case 7: return std::make_unique<AddClip>(pick(d.lanes), time(), time(), u(rng) < 0.1 ? "" : "jump");
        case 8: return std::make_unique<RemoveClip>(clip);
        case 9: return std::make_unique<MoveClip>(clip, time(), u(rng) < 0.5 ? kNoId : pick(d.lanes));
        case 10: return std::make_unique<ResizeClip>(clip, u(rng) < 0.5 ? Edge::Start : Edge::End, time());
        case 11: return setPrompt(clip, u(rng) < 0.2 ? "" : "turn left");
        case 12: return setPartsOverride(clip, u(rng) < 0.3 ? std::nullopt : std::optional<PartSet>(static_cast<PartSet>(rng() % 300)));
        case 13: return setSeed(clip, static_cast<uint32_t>(rng()));
        case 14: return setTransitionIn(clip, time() / 5.0);
        case 15: return setBlendOverlap(clip, time() / 2.0);
        case 16: return setSpeed(clip, time() / 4.0);
        case 17: return setRepeat(clip, static_cast<int>(u(rng) * 120) - 5);
        case 18: return setClipMute(clip, u(rng) < 0.5);
        case 19: return std::make_unique<SplitClip>(clip, c ? c->start + u(rng) * c->duration * 1.2 : 1.0);
        case 20: return std::make_unique<DuplicateClip>(clip, u(rng) < 0.5 ? -1.0 : time());
        case 21: return std::make_unique<AddVersion>(clip, u(rng) < 0.1 ? " " : "faster", static_cast<float>(u(rng) * 2.4));
        case 22: return std::make_unique<SetCurrentVersion>(clip, version);
        default: {
            if (u(rng) < 0.5) return std::make_unique<DeleteVersion>(clip, version);
            std::vector<CommandPtr> cmds;  // a multi-select edit, sometimes with a failing member
            cmds.push_back(std::make_unique<MoveClip>(clip, time()));
            cmds.push_back(setSpeed(pick(d.clips), 1.5));
            return std::make_unique<CompoundCommand>("multi", std::move(cmds));
        }
    }
}

}  // namespace

TEST_CASE("history: random command sequences undo to the original and redo to the final document") {
    for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
        std::mt19937 rng(seed);
        Document d = sampleDoc();
        const Document original = d;
        History h(d);
        int applied = 0, refused = 0;
        for (int i = 0; i < 200; ++i) {
            CommandPtr cmd = randomCommand(rng, d);
            if (rng() % 10 == 0) cmd->setMergeId(1 + rng() % 3);  // some merge into their neighbours
            const Document before = d;
            const uint64_t rev = h.revision();
            Status s = h.execute(std::move(cmd));
            if (s) {
                ++applied;
                CHECK(h.revision() != rev);
            } else {
                ++refused;
                CHECK(d == before);  // a refused command changes nothing
                CHECK(h.revision() == rev);
            }
        }
        CHECK(applied > 60);
        CHECK(refused > 10);
        // The document stays structurally sound whatever was applied.
        for (const Issue& i : validate(d)) {
            CHECK_MESSAGE(i.rule != "duplicate-id", i.message);
            CHECK_MESSAGE(i.rule != "bad-version-tree", i.message);
            CHECK_MESSAGE(i.rule != "unknown-lane", i.message);
            CHECK_MESSAGE(i.rule != "not-finite", i.message);
            CHECK_MESSAGE(i.rule != "bad-next-id", i.message);
        }
        const Document final = d;
        const std::string finalJson = projectToJson(d);
        size_t steps = h.undoCount();
        size_t undone = 0;
        while (h.undo()) ++undone;
        CHECK(undone == steps);
        CHECK(d == original);
        while (h.redo()) {
        }
        CHECK(d == final);
        CHECK(projectToJson(d) == finalJson);
    }
}

// ---- validate: one small document per rule ------------------------------------------------------

TEST_CASE("validate names each broken rule") {
    auto base = []() {
        Document d;
        LaneId l = addLane(d, "Lane 1").id;
        addClip(d, l, 0.0, 2.0, "walk forward");
        addClip(d, l, 2.0, 1.0, "sit down");
        return d;
    };
    REQUIRE(validate(base()).empty());
    const double nan = std::numeric_limits<double>::quiet_NaN();

    auto expect = [&](const char* rule, bool error, auto mutate) {
        Document d = base();
        mutate(d);
        auto issues = validate(d);
        auto it = std::find_if(issues.begin(), issues.end(), [&](const Issue& i) { return i.rule == rule; });
        REQUIRE_MESSAGE(it != issues.end(), rule);
        CHECK_MESSAGE(it->error == error, rule);
        CHECK_FALSE(it->message.empty());
        return *it;
    };
    Issue ov = expect("overlap-on-lane", true, [](Document& d) { d.clips[1].start = 1.5; });
    CHECK(contains(ov.message, "\"sit down\""));
    CHECK(contains(ov.message, "\"walk forward\""));
    CHECK(contains(ov.message, "lane 1 \"Lane 1\""));
    CHECK(ov.clip == base().clips[1].id);  // the later clip is the one reported
    expect("non-positive-duration", true, [](Document& d) { d.clips[0].duration = 0.0; });
    expect("non-positive-duration", true, [](Document& d) { d.clips[0].duration = -1.0; });
    expect("unknown-part", true, [](Document& d) { d.clips[0].partsOverride = PartSet(1u << 8); });
    expect("empty-parts", false, [](Document& d) { d.clips[0].partsOverride = PartSet(0); });
    Issue ep = expect("empty-prompt", true, [](Document& d) { d.clips[0].prompt = "  \t"; });
    CHECK(contains(ep.message, "(no prompt)"));
    expect("negative-start", true, [](Document& d) { d.clips[0].start = -0.5; });
    expect("not-finite", true, [&](Document& d) { d.clips[0].start = nan; });
    expect("not-finite", true, [&](Document& d) { d.clips[0].blendOverlap = std::numeric_limits<double>::infinity(); });
    expect("not-finite", true, [&](Document& d) { d.fps = nan; });
    expect("not-finite", true, [&](Document& d) { d.clips[1].versions[0].editStrength = std::nanf(""); });
    expect("bad-fps", true, [](Document& d) { d.fps = 0.0; });
    Issue ul = expect("unknown-lane", true, [](Document& d) { d.clips[1].lane = 42; });
    CHECK(contains(ul.message, "lane 42"));
    expect("duplicate-id", true, [](Document& d) { d.clips[1].id = d.clips[0].id; });
    expect("duplicate-id", true, [](Document& d) { d.clips[1].versions[0].id = d.lanes[0].id; });
    expect("bad-id", true, [](Document& d) { d.clips[1].id = -5; });
    expect("bad-next-id", true, [](Document& d) { d.nextId = 2; });
    expect("bad-version-tree", true, [](Document& d) { d.clips[0].versions.clear(); });
    expect("bad-version-tree", true, [](Document& d) { d.clips[0].currentVersion = 77; });
    expect("bad-version-tree", true, [](Document& d) {
        Version v;
        v.id = d.newId();
        v.parent = 555;  // missing parent
        v.editText = "faster";
        d.clips[0].versions.push_back(v);
    });
    Issue cyc = expect("bad-version-tree", true, [](Document& d) {
        Version a, b;
        a.id = d.newId();
        b.id = d.newId();
        a.parent = b.id;
        b.parent = a.id;
        a.editText = b.editText = "loop";
        d.clips[0].versions.push_back(a);
        d.clips[0].versions.push_back(b);
    });
    CHECK(contains(cyc.message, "cycle"));
    expect("bad-version-tree", true, [](Document& d) {
        Version second;
        second.id = d.newId();  // a second root
        d.clips[0].versions.push_back(second);
    });
    expect("empty-edit", false, [](Document& d) {
        Version v;
        v.id = d.newId();
        v.parent = d.clips[0].versions[0].id;
        d.clips[0].versions.push_back(v);
    });
    expect("bad-strength", true, [](Document& d) {
        d.clips[0].versions[0].editStrength = 2.5f;
    });
    expect("bad-speed", true, [](Document& d) { d.clips[0].speed = 0.0; });
    expect("bad-speed", true, [](Document& d) { d.clips[0].speed = 50.0; });
    expect("bad-repeat", true, [](Document& d) { d.clips[0].repeat = 0; });
    expect("bad-transition", true, [](Document& d) { d.clips[1].transitionIn = 1.5; });
    expect("bad-transition", true, [](Document& d) { d.clips[1].transitionIn = -0.1; });
    expect("bad-blend", true, [](Document& d) { d.clips[1].blendOverlap = -1.0; });
    expect("bad-blend", false, [](Document& d) { d.clips[1].blendOverlap = 1.5; });
    expect("bad-source", true, [](Document& d) {
        Motion m = smallMotion(3);
        m.frames[1].rot[3] = quat(0, 0, 0, 0);
        d.clips[0].versions[0].source = m;
    });
    expect("duplicate-lane-order", false, [](Document& d) {
        addLane(d, "Lane 2");
        d.lanes[1].order = d.lanes[0].order;
    });

    // A source clip may have no prompt; touching clips do not overlap; a muted lane is fine.
    Document ok = base();
    ok.clips[0].prompt = "";
    ok.clips[0].versions[0].source = smallMotion(5);
    ok.lanes[0].mute = true;
    CHECK(validate(ok).empty());
    // Clips on different lanes may overlap (simultaneous, SINC/STMC).
    LaneId second = addLane(ok, "Lane 2").id;
    addClip(ok, second, 0.5, 2.0, "wave");
    CHECK(validate(ok).empty());
    CHECK_FALSE(hasErrors({Issue{"empty-parts", "m", kNoId, kNoId, false}}));
}

// ---- STMC timeline text ------------------------------------------------------------------------------

TEST_CASE("STMC import: issues carry line numbers; bad lines are skipped") {
    const std::string text =
        "// a comment\n"                              // 1
        "walk forward # 0 # 4 # legs\n"               // 2
        "wave # 1 # 3 # right hand # tail\n"          // 3
        "# a comment that starts like a separator\n"  // 4
        "jump # 6 # 5 # legs\n"                       // 5  reversed
        "kick # 5 # 7 # legs\n"                       // 6  gap 4..5
        "sit # -1 # 2\n"                              // 7  negative
        "no separator here\n"                         // 8  malformed
        "spin # a # 3\n"                              // 9  malformed number
        "raise arms # nan # 3\n"                      // 10 not finite
        "stand # 7 # 7.5 # spine\n";                  // 11
    std::vector<StmcIssue> issues;
    auto r = importStmc(text, &issues);
    REQUIRE_MESSAGE(r.isOk(), r.message());
    auto find = [&](const char* rule) -> const StmcIssue* {
        for (const auto& i : issues)
            if (i.rule == rule) return &i;
        return nullptr;
    };
    REQUIRE(find("unknown-part"));
    CHECK(find("unknown-part")->line == 3);
    CHECK(contains(find("unknown-part")->message, "line 3: unknown part 'tail'"));
    CHECK_FALSE(find("unknown-part")->error);
    REQUIRE(find("reversed-interval"));
    CHECK(find("reversed-interval")->line == 5);
    REQUIRE(find("gap"));
    CHECK(find("gap")->line == 6);
    CHECK(contains(find("gap")->message, "4 to 5 s"));
    REQUIRE(find("negative-time"));
    CHECK(find("negative-time")->line == 7);
    REQUIRE(find("malformed-line"));
    CHECK(find("malformed-line")->line == 8);
    CHECK(std::count_if(issues.begin(), issues.end(), [](const StmcIssue& i) { return i.rule == "malformed-line"; }) == 2);
    REQUIRE(find("not-finite"));
    CHECK(find("not-finite")->line == 10);
    // Comments (lines 1 and 4) are not intervals and not errors.
    for (const auto& i : issues) CHECK(i.line != 1);
    for (const auto& i : issues) CHECK(i.line != 4);
    // Kept: walk, wave (right arm), kick, stand.
    const Document& d = *r;
    REQUIRE(d.clips.size() == 4);
    const Clip* wave = nullptr;
    for (const auto& c : d.clips)
        if (c.prompt == "wave") wave = &c;
    REQUIRE(wave);
    CHECK(wave->partsOverride == std::optional<PartSet>(partBit(Part::RightArm)));
    CHECK(d.clips[0].partsOverride == std::optional<PartSet>(kLegsAndRoot));

    // Nothing usable, bad index.
    CHECK(importStmc("").code() == Code::Parse);
    CHECK(importStmc("# only a comment\n// and another\n\n").code() == Code::Parse);
    CHECK(importStmc("jump # 3 # 1\n").code() == Code::Parse);
    CHECK(importStmc("a # 0 # 1\n", nullptr, 2).code() == Code::OutOfRange);
}

TEST_CASE("STMC import: overlapping intervals go on separate lanes (greedy colouring)") {
    // Three mutually overlapping intervals: three lanes.
    auto r = importStmc("walk # 0 # 4 # legs\nwave # 1 # 3 # right arm\nnod # 2 # 5 # head\n");
    REQUIRE(r.isOk());
    CHECK(r->lanes.size() == 3);
    std::set<LaneId> lanes;
    for (const auto& c : r->clips) lanes.insert(c.lane);
    CHECK(lanes.size() == 3);
    CHECK(validate(*r).empty());

    // A nested interval sits on its own lane; a later one reuses the first free lane.
    auto n = importStmc("walk # 0 # 10 # legs\nwave # 2 # 4 # left arm\nclap # 5 # 6 # arms\nstop # 10 # 12 # legs\n");
    REQUIRE(n.isOk());
    CHECK(n->lanes.size() == 2);
    auto laneOf = [&](const char* prompt) {
        for (const auto& c : n->clips)
            if (c.prompt == prompt) return c.lane;
        return kNoId;
    };
    CHECK(laneOf("wave") != laneOf("walk"));
    CHECK(laneOf("clap") == laneOf("wave"));
    CHECK(laneOf("stop") == laneOf("walk"));
    CHECK(validate(*n).empty());

    // Plain sequences: back to back on one lane, with extra spaces and \r\n endings.
    std::vector<StmcIssue> issues;
    auto s = importStmc("  walk forward   #  2.5 \r\n\tsit down # 1.5\r\nwave#1\r\n", &issues);
    REQUIRE(s.isOk());
    CHECK(issues.empty());
    REQUIRE(s->clips.size() == 3);
    CHECK(s->lanes.size() == 1);
    CHECK(s->clips[0].prompt == "walk forward");
    CHECK(s->clips[1].start == doctest::Approx(2.5));
    CHECK(s->clips[2].start == doctest::Approx(4.0));
    CHECK(s->clips[2].end() == doctest::Approx(5.0));
    CHECK_FALSE(s->clips[0].partsOverride.has_value());
}

TEST_CASE("STMC import: several timelines, pick one by index") {
    const std::string text = "walk # 0 # 2\n\n\nrun # 0 # 1 # legs\njump # 1 # 2 # legs\n\n// tail comment\nsit # 3\n";
    CHECK(countStmcTimelines(text) == 3);
    std::vector<StmcIssue> issues;
    auto first = importStmc(text, &issues);
    REQUIRE(first.isOk());
    CHECK(first->clips.size() == 1);
    int ignored = 0;
    for (const auto& i : issues)
        if (i.rule == "ignored-timeline") {
            ++ignored;
            CHECK((i.line == 4 || i.line == 8));
        }
    CHECK(ignored == 2);
    auto second = importStmc(text, nullptr, 1);
    REQUIRE(second.isOk());
    REQUIRE(second->clips.size() == 2);
    CHECK(second->clips[1].prompt == "jump");
    auto third = importStmc(text, nullptr, 2);
    REQUIRE(third.isOk());
    CHECK(third->clips[0].duration == doctest::Approx(3.0));
}

TEST_CASE("STMC export then import reproduces starts, ends, prompts and parts") {
    Document d;
    LaneId a = addLane(d, "A").id, b = addLane(d, "B").id, c = addLane(d, "C").id;
    auto clip = [&](LaneId l, double s, double e, const char* p, std::optional<PartSet> parts) {
        Clip& k = addClip(d, l, s, e - s, p);
        k.partsOverride = parts;
    };
    clip(a, 0.0, 3.1, "walk in a circle", kLegsAndRoot);
    clip(a, 3.1, 6.0, "sit down", std::nullopt);
    clip(b, 0.7, 2.9, "wave with the left hand", partBit(Part::LeftArm));
    clip(b, 3.3, 5.25, "look around", partBit(Part::Head) | partBit(Part::Spine));
    clip(c, 1.0 / 3.0, 2.0, "kick", partBit(Part::RightLeg));  // not expressible as STMC "legs": own name
    clip(c, 4.0, 4.5, "clap", partBit(Part::LeftArm) | partBit(Part::RightArm));
    std::string text = exportStmc(d);
    CHECK(contains(text, "walk in a circle # 0 # 3.1 # legs\n"));
    CHECK(contains(text, "# right leg"));
    std::vector<StmcIssue> issues;
    auto r = importStmc(text, &issues);
    REQUIRE(r.isOk());
    CHECK(issues.empty());
    REQUIRE(r->clips.size() == d.clips.size());
    for (const auto& orig : d.clips) {
        const Clip* back = nullptr;
        for (const auto& k : r->clips)
            if (k.prompt == orig.prompt) back = &k;
        REQUIRE_MESSAGE(back, orig.prompt);
        CHECK(back->start == orig.start);
        CHECK(back->end() == doctest::Approx(orig.end()).epsilon(1e-12));
        CHECK(back->partsOverride == orig.partsOverride);
    }
    CHECK(validate(*r).empty());
    // Prompts that would break the format are cleaned.
    Document odd;
    LaneId l = addLane(odd, "L").id;
    addClip(odd, l, 0.0, 1.0, "# not a comment");
    addClip(odd, l, 1.0, 1.0, "");
    addClip(odd, l, 2.0, 1.0, "a#b\nc");
    auto o = importStmc(exportStmc(odd));
    REQUIRE(o.isOk());
    REQUIRE(o->clips.size() == 3);
    CHECK(o->clips[0].prompt == "not a comment");
    CHECK(o->clips[1].prompt == "(untitled)");
    CHECK(o->clips[2].prompt == "a b c");
}

TEST_CASE("STMC part names and aliases") {
    CHECK(stmcParts("left arm") == std::optional<PartSet>(partBit(Part::LeftArm)));
    CHECK(stmcParts("Left  Hand") == std::optional<PartSet>(partBit(Part::LeftArm)));
    CHECK(stmcParts("right_hand") == std::optional<PartSet>(partBit(Part::RightArm)));
    CHECK(stmcParts("torso") == std::optional<PartSet>(partBit(Part::Spine)));
    CHECK(stmcParts("neck") == std::optional<PartSet>(partBit(Part::Head)));
    CHECK(stmcParts("legs") == std::optional<PartSet>(kLegsAndRoot));
    CHECK(stmcParts("left_leg") == std::optional<PartSet>(partBit(Part::LeftLeg)));
    CHECK_FALSE(stmcParts("hand").has_value());  // no side: ambiguous
    CHECK_FALSE(stmcParts("tail").has_value());
    CHECK(stmcPartNames(kAllParts) == std::vector<std::string>{"left arm", "right arm", "legs", "head", "spine"});
    CHECK(stmcPartNames(partBit(Part::Root)) == std::vector<std::string>{"root"});
}
