#include "core/timeline/project_json.h"

#include "core/util/file_io.h"
#include "core/util/json_util.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/io/motion_json.h"
#include "core/timeline/validate.h"

namespace mar::timeline {
namespace {

using nlohmann::json;

// Thrown inside this file only; projectFromJson turns it into a Result.
struct ReadError {
    std::string msg;
    Code code = Code::Parse;  // a field of the wrong shape unless said otherwise
};

std::string at(const std::string& base, const char* key) { return base.empty() ? key : base + "." + key; }
std::string at(const std::string& base, size_t i) { return base + "[" + std::to_string(i) + "]"; }

[[noreturn]] void fail(const std::string& path, const std::string& what, Code code = Code::Parse) {
    throw ReadError{path + " " + what, code};
}

// Typed access to one JSON object, remembering its path for messages and its known keys for
// the unknown-field warnings.
class Obj {
public:
    Obj(const json& j, std::string path, std::vector<std::string>* warnings)
        : j_(j), path_(std::move(path)), warnings_(warnings) {
        if (!j.is_object()) fail(path_.empty() ? "the project" : path_, "must be an object (got " + jsonTypeName(j) + ")");
    }
    ~Obj() = default;
    Obj(const Obj&) = delete;
    Obj& operator=(const Obj&) = delete;

    const json* find(const char* key) {
        known_.push_back(key);
        auto it = j_.find(key);
        return it == j_.end() ? nullptr : &*it;
    }
    const json& need(const char* key) {
        const json* v = find(key);
        if (!v) fail(at(path_, key), "is missing");
        return *v;
    }
    double number(const char* key, std::optional<double> def = std::nullopt) {
        const json* v = def ? find(key) : &need(key);
        if (!v) return *def;
        if (!v->is_number()) fail(at(path_, key), "must be a number (got " + jsonTypeName(*v) + ")");
        return v->get<double>();
    }
    int64_t integer(const char* key, int64_t lo, int64_t hi, std::optional<int64_t> def = std::nullopt) {
        const json* v = def ? find(key) : &need(key);
        if (!v) return *def;
        return toInteger(*v, at(path_, key), lo, hi);
    }
    static int64_t toInteger(const json& v, const std::string& path, int64_t lo, int64_t hi) {
        int64_t x = 0;
        if (v.is_number_unsigned()) {
            uint64_t u = v.get<uint64_t>();
            if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) fail(path, "is out of range", Code::OutOfRange);
            x = static_cast<int64_t>(u);
        } else if (v.is_number_integer()) {
            x = v.get<int64_t>();
        } else if (v.is_number_float()) {
            double d = v.get<double>();
            if (!(d == std::floor(d)) || std::fabs(d) > 9.0e15) fail(path, "must be a whole number");
            x = static_cast<int64_t>(d);
        } else {
            fail(path, "must be a whole number (got " + jsonTypeName(v) + ")");
        }
        if (x < lo || x > hi) fail(path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi), Code::OutOfRange);
        return x;
    }
    bool boolean(const char* key, bool def) {
        const json* v = find(key);
        if (!v) return def;
        if (!v->is_boolean()) fail(at(path_, key), "must be true or false (got " + jsonTypeName(*v) + ")");
        return v->get<bool>();
    }
    std::string string(const char* key, std::optional<std::string> def = std::nullopt) {
        const json* v = def ? find(key) : &need(key);
        if (!v) return *def;
        return toString(*v, at(path_, key));
    }
    static std::string toString(const json& v, const std::string& path) {
        if (!v.is_string()) fail(path, "must be a string (got " + jsonTypeName(v) + ")");
        const std::string& s = v.get_ref<const std::string&>();
        if (s.size() > kMaxStringBytes) fail(path, "is longer than " + std::to_string(kMaxStringBytes) + " bytes", Code::OutOfRange);
        return s;
    }
    // An array field, at most `cap` long.
    const json& array(const char* key, size_t cap) {
        const json& v = need(key);
        if (!v.is_array()) fail(at(path_, key), "must be an array (got " + jsonTypeName(v) + ")");
        if (v.size() > cap)
            fail(at(path_, key), "has " + std::to_string(v.size()) + " entries (at most " + std::to_string(cap) + ")", Code::OutOfRange);
        return v;
    }
    // Warns about every key that no accessor asked for.
    void finish() {
        if (!warnings_) return;
        for (auto it = j_.begin(); it != j_.end(); ++it)
            if (std::find(known_.begin(), known_.end(), it.key()) == known_.end())
                warnings_->push_back(at(path_, it.key().c_str()) + ": unknown field, ignored");
    }
    const std::string& path() const { return path_; }

private:
    const json& j_;
    std::string path_;
    std::vector<std::string>* warnings_;
    std::vector<std::string> known_;
};

uint32_t parseColor(const json& v, const std::string& path) {
    if (v.is_number()) return static_cast<uint32_t>(Obj::toInteger(v, path, 0, 0xFFFFFFFFll));
    std::string s = Obj::toString(v, path);
    if (s.size() != 9 || s[0] != '#') fail(path, "must be a colour \"#RRGGBBAA\"");
    uint32_t c = 0;
    for (size_t i = 1; i < 9; ++i) {
        char ch = s[i];
        int d = ch >= '0' && ch <= '9' ? ch - '0' : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : ch >= 'A' && ch <= 'F' ? ch - 'A' + 10 : -1;
        if (d < 0) fail(path, "must be a colour \"#RRGGBBAA\"");
        c = (c << 4) | static_cast<uint32_t>(d);
    }
    return c;
}
std::string colorText(uint32_t c) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "#%08X", c);
    return buf;
}

constexpr int64_t kMaxId = int64_t(1) << 53;  // exact in a double, for tools that read JSON numbers as doubles

// ---- format_version 2 ---------------------------------------------------------------------------

Version readVersion(const json& j, const std::string& path, std::vector<std::string>* w) {
    Obj o(j, path, w);
    Version v;
    v.id = o.integer("id", 0, kMaxId);
    const json* parent = o.find("parent");
    v.parent = (!parent || parent->is_null()) ? kNoId : Obj::toInteger(*parent, at(path, "parent"), 0, kMaxId);
    v.editText = o.string("edit", std::string());
    v.prompt = o.string("prompt", std::string());
    double strength = o.number("strength", 1.0);
    if (std::fabs(strength) > 1e30) fail(at(path, "strength"), "is out of range", Code::OutOfRange);
    v.editStrength = static_cast<float>(strength);
    if (const json* src = o.find("source"); src && !src->is_null()) {
        if (!src->is_object()) fail(at(path, "source"), "must be a motion object (got " + jsonTypeName(*src) + ")");
        Result<Motion> m = motionFromJson(src->dump());
        if (!m) throw ReadError{at(path, "source") + ": " + m.message(), m.code()};
        v.source = std::move(*m);
    }
    o.finish();
    return v;
}

Clip readClip(const json& j, const std::string& path, std::vector<std::string>* w) {
    Obj o(j, path, w);
    Clip c;
    c.id = o.integer("id", 0, kMaxId);
    c.lane = o.integer("lane", 0, kMaxId);
    c.start = o.number("start");
    c.duration = o.number("duration");
    c.prompt = o.string("prompt", std::string());
    c.model = o.string("model", std::string());
    if (c.model.size() > 64) fail(at(path, "model"), "is longer than 64 characters");
    if (const json* parts = o.find("parts"); parts && !parts->is_null()) {
        std::string pp = at(path, "parts");
        if (!parts->is_array()) fail(pp, "must be null or an array of part names (got " + jsonTypeName(*parts) + ")");
        if (parts->size() > 64) fail(pp, "has too many entries");
        PartSet s = 0;
        for (size_t i = 0; i < parts->size(); ++i) {
            std::string name = Obj::toString((*parts)[i], at(pp, i));
            auto p = partFromName(name);
            if (!p) fail(at(pp, i), "names an unknown part '" + name + "'", Code::NotFound);
            s |= partBit(*p);
        }
        c.partsOverride = s;
    }
    c.seed = static_cast<uint32_t>(o.integer("seed", 0, 0xFFFFFFFFll, 1));
    c.transitionIn = o.number("transition_in", c.transitionIn);
    c.blendOverlap = o.number("blend_overlap", c.blendOverlap);
    c.speed = o.number("speed", c.speed);
    c.repeat = static_cast<int>(o.integer("repeat", std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), 1));
    c.mute = o.boolean("mute", false);
    c.name = o.string("name", std::string());
    {
        std::string e = o.string("extend", std::string("auto"));
        auto x = extendFromName(e);
        if (!x) fail(at(path, "extend"), "must be \"auto\", \"none\" or \"hold\" (got \"" + e.substr(0, 40) + "\")", Code::InvalidArgument);
        c.extend = *x;
        std::string eb = o.string("extend_before", std::string("auto"));
        auto xb = extendBeforeFromName(eb);
        if (!xb) fail(at(path, "extend_before"), "must be \"auto\", \"none\" or \"hold\" (got \"" + eb.substr(0, 40) + "\")", Code::InvalidArgument);
        c.extendBefore = xb.value_or(ExtendBefore::Auto);
    }
    const json& versions = o.array("versions", kMaxVersionsPerClip);
    std::string vp = at(path, "versions");
    c.versions.reserve(versions.size());
    for (size_t i = 0; i < versions.size(); ++i) c.versions.push_back(readVersion(versions[i], at(vp, i), w));
    c.currentVersion = o.integer("current_version", 0, kMaxId);
    o.finish();
    return c;
}

Lane readLane(const json& j, const std::string& path, std::vector<std::string>* w) {
    Obj o(j, path, w);
    Lane l;
    l.id = o.integer("id", 0, kMaxId);
    l.name = o.string("name", std::string());
    if (const json* c = o.find("color")) l.color = parseColor(*c, at(path, "color"));
    l.mute = o.boolean("mute", false);
    l.solo = o.boolean("solo", false);
    l.locked = o.boolean("locked", false);
    l.order = static_cast<int>(o.integer("order", std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), 0));
    o.finish();
    return l;
}

Document readV2(const json& root, std::vector<std::string>* w) {
    Obj o(root, "", w);
    o.find("format");
    o.find("format_version");
    Document d;
    d.name = o.string("name", d.name);
    d.fps = o.number("fps", d.fps);
    const json* next = o.find("next_id");
    int64_t nextId = next ? Obj::toInteger(*next, "next_id", 0, kMaxId) : 0;
    const json& lanes = o.array("lanes", kMaxLanes);
    d.lanes.reserve(lanes.size());
    for (size_t i = 0; i < lanes.size(); ++i) d.lanes.push_back(readLane(lanes[i], at("lanes", i), w));
    const json& clips = o.array("clips", kMaxClips);
    d.clips.reserve(clips.size());
    for (size_t i = 0; i < clips.size(); ++i) d.clips.push_back(readClip(clips[i], at("clips", i), w));
    if (const json* ms = o.find("markers"); ms && !ms->is_null()) {
        if (!ms->is_array() || ms->size() > 10000) fail("markers", "must be an array of at most 10000 markers");
        for (size_t i = 0; i < ms->size(); ++i) {
            Obj mo((*ms)[i], at("markers", i), w);
            Marker m;
            m.time = mo.number("time", 0.0);
            if (!std::isfinite(m.time) || m.time < 0) fail(at(at("markers", i), "time"), "must be a number >= 0", Code::OutOfRange);
            m.name = mo.string("name", std::string());
            mo.finish();
            d.markers.push_back(std::move(m));
        }
    }
    if (const json* r = o.find("range"); r && !r->is_null()) {
        Obj ro(*r, "range", w);
        d.rangeIn = ro.number("in", -1.0);
        d.rangeOut = ro.number("out", -1.0);
        ro.finish();
        if (!std::isfinite(d.rangeIn) || !std::isfinite(d.rangeOut)) fail("range", "in and out must be numbers", Code::OutOfRange);
        d.rangeIn = std::max(-1.0, d.rangeIn);
        d.rangeOut = std::max(-1.0, d.rangeOut);
    }
    o.finish();

    int64_t maxId = 0;
    for (const auto& l : d.lanes) maxId = std::max(maxId, l.id);
    for (const auto& c : d.clips) {
        maxId = std::max(maxId, c.id);
        for (const auto& v : c.versions) maxId = std::max(maxId, v.id);
    }
    d.nextId = nextId;
    if (nextId <= maxId) {
        d.nextId = maxId + 1;
        if (w && next) w->push_back("next_id " + std::to_string(nextId) + " was already in use; set to " + std::to_string(d.nextId));
    }
    return d;
}

// ---- format_version 1 -> 2 ------------------------------------------------------------------------

constexpr double kV1Fps = 30.0;

json migrateV1(const json& root, std::vector<std::string>* w) {
    Obj o(root, "", w);
    o.find("format");
    o.find("format_version");
    int64_t nextId = 1;
    json out = json::object();
    out["format"] = "marionette-project";
    out["format_version"] = 2;
    out["name"] = o.string("name", "untitled");
    out["fps"] = kV1Fps;
    json lanesOut = json::array(), clipsOut = json::array();
    const json& lanes = o.array("lanes", kMaxLanes);
    size_t clipCount = 0;
    for (size_t i = 0; i < lanes.size(); ++i) {
        std::string lp = at("lanes", i);
        Obj lo(lanes[i], lp, w);
        json lane = json::object();
        int64_t laneId = nextId++;
        lane["id"] = laneId;
        lane["name"] = lo.string("name", "Lane " + std::to_string(i + 1));
        if (const json* c = lo.find("color")) lane["color"] = colorText(parseColor(*c, at(lp, "color")));
        lane["mute"] = lo.boolean("muted", false);
        lane["order"] = static_cast<int64_t>(i);
        const json& clips = lo.array("clips", kMaxClips);
        clipCount += clips.size();
        if (clipCount > kMaxClips) fail("lanes[].clips", "hold more than " + std::to_string(kMaxClips) + " clips in all", Code::OutOfRange);
        for (size_t k = 0; k < clips.size(); ++k) {
            std::string cp = at(at(lp, "clips"), k);
            Obj co(clips[k], cp, w);
            json clip = json::object();
            clip["id"] = nextId++;
            clip["lane"] = laneId;
            clip["prompt"] = co.string("prompt", std::string());
            clip["start"] = co.number("start_frame") / kV1Fps;
            clip["duration"] = co.number("length_frames") / kV1Fps;
            clip["seed"] = co.integer("seed", 0, 0xFFFFFFFFll, 1);
            clip["mute"] = co.boolean("muted", false);
            if (const json* parts = co.find("parts"); parts && !parts->is_null()) {
                std::string text = Obj::toString(*parts, at(cp, "parts"));
                json names = json::array();
                size_t pos = 0;
                while (pos <= text.size()) {
                    size_t plus = text.find('+', pos);
                    std::string name = text.substr(pos, plus == std::string::npos ? std::string::npos : plus - pos);
                    if (!partFromName(name)) fail(at(cp, "parts"), "names an unknown part '" + name + "'", Code::NotFound);
                    names.push_back(name);
                    if (plus == std::string::npos) break;
                    pos = plus + 1;
                }
                clip["parts"] = names;
            }
            int64_t root = nextId++;
            clip["versions"] = json::array({json{{"id", root}, {"parent", nullptr}, {"edit", ""}, {"strength", 1.0}}});
            clip["current_version"] = root;
            co.finish();
            clipsOut.push_back(std::move(clip));
        }
        lo.finish();
        lanesOut.push_back(std::move(lane));
    }
    o.finish();
    out["next_id"] = nextId;
    out["lanes"] = std::move(lanesOut);
    out["clips"] = std::move(clipsOut);
    if (w) w->push_back("converted from format_version 1 (frames at 30 fps to seconds); saving writes format_version 2");
    return out;
}

Document readAny(const json& root, std::vector<std::string>* w) {
    if (!root.is_object()) throw ReadError{"a project file must hold a JSON object (got " + jsonTypeName(root) + ")"};
    auto f = root.find("format");
    if (f == root.end() || !f->is_string() || f->get_ref<const std::string&>() != "marionette-project")
        throw ReadError{"not a Marionette project (\"format\" must be \"marionette-project\")"};
    auto v = root.find("format_version");
    if (v == root.end()) throw ReadError{"format_version is missing"};
    int64_t version = Obj::toInteger(*v, "format_version", 0, std::numeric_limits<int64_t>::max());
    if (version > kProjectFormatVersion)
        throw ReadError{"format_version " + std::to_string(version) + " is newer than this Marionette supports (" +
                            std::to_string(kProjectFormatVersion) + "); update Marionette to open it",
                        Code::Unsupported};
    if (version < 1) throw ReadError{"format_version " + std::to_string(version) + " is not a known version"};
    if (version == 1) {
        std::vector<std::string> migrationWarnings;  // v1 paths; unknown fields reported once, here
        json v2 = migrateV1(root, w);
        return readV2(v2, &migrationWarnings);
    }
    return readV2(root, w);
}

// ---- writing ------------------------------------------------------------------------------------

json motionObject(const Motion& m) {
    json j = json::parse(motionToJson(m));
    j.erase("positions");  // derived by FK on reading; keeps the project compact
    return j;
}

json laneJson(const Lane& l) {
    json j{{"id", l.id},     {"name", l.name}, {"color", colorText(l.color)},
           {"mute", l.mute}, {"solo", l.solo}, {"order", l.order}};
    if (l.locked) j["locked"] = true;  // files without it read as unlocked
    return j;
}

json clipJson(const Clip& c) {
    json j = json::object();
    j["id"] = c.id;
    j["lane"] = c.lane;
    j["start"] = c.start;
    j["duration"] = c.duration;
    j["prompt"] = c.prompt;
    if (!c.model.empty()) j["model"] = c.model;
    if (c.partsOverride) {
        json parts = json::array();
        for (int p = 0; p < kNumParts; ++p)
            if (*c.partsOverride & partBit(static_cast<Part>(p))) parts.push_back(partName(static_cast<Part>(p)));
        j["parts"] = std::move(parts);
    } else {
        j["parts"] = nullptr;
    }
    j["seed"] = c.seed;
    j["transition_in"] = c.transitionIn;
    j["blend_overlap"] = c.blendOverlap;
    j["speed"] = c.speed;
    j["repeat"] = c.repeat;
    j["mute"] = c.mute;
    if (!c.name.empty()) j["name"] = c.name;
    if (c.extend != Extend::Auto) j["extend"] = extendName(c.extend);  // files without it read as auto
    if (c.extendBefore != ExtendBefore::Auto) j["extend_before"] = extendBeforeName(c.extendBefore);
    j["current_version"] = c.currentVersion;
    json versions = json::array();
    for (const auto& v : c.versions) {
        json jv = json::object();
        jv["id"] = v.id;
        jv["parent"] = v.parent == kNoId ? json(nullptr) : json(v.parent);
        jv["edit"] = v.editText;
        if (!v.prompt.empty()) jv["prompt"] = v.prompt;  // re-prompts (absent in older files)
        jv["strength"] = static_cast<double>(v.editStrength);
        if (v.source) jv["source"] = motionObject(*v.source);
        versions.push_back(std::move(jv));
    }
    j["versions"] = std::move(versions);
    return j;
}

std::string dumpLine(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

Status writeAll(int fd, std::string_view data, size_t limit) {
    size_t done = 0, end = std::min(limit, data.size());
    while (done < end) {
        ssize_t n = ::write(fd, data.data() + done, end - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            return Status::error(Code::Io, std::strerror(errno));
        }
        done += static_cast<size_t>(n);
    }
    if (end < data.size()) return Status::error(Code::Io, "simulated crash while writing");
    return Status::ok();
}

std::atomic<unsigned> gTempCounter{0};

// Removes "<name>.tmp-<pid>-<n>" files beside `path` that a writer killed mid-save left behind
// (its process no longer exists). A live writer's temporaries (this process, another editor
// saving the same file) are kept; a reused pid only keeps a stale file a while longer.
void removeStaleTemporaries(const std::filesystem::path& dir, const std::string& name) {
    std::error_code ec;
    const std::string prefix = name + ".tmp-";
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string f = it->path().filename().string();
        if (f.size() <= prefix.size() || f.compare(0, prefix.size(), prefix) != 0) continue;
        const size_t dash = f.find('-', prefix.size());
        if (dash == std::string::npos || dash == prefix.size()) continue;
        const std::string digits = f.substr(prefix.size(), dash - prefix.size());
        if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
        const pid_t pid = static_cast<pid_t>(std::stol(digits));
        if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
        std::error_code rec;
        std::filesystem::remove(it->path(), rec);
    }
}

}  // namespace

std::string projectToJson(const Document& d) {
    std::string out = "{\n";
    out += "\"format\": \"marionette-project\",\n";
    out += "\"format_version\": " + std::to_string(kProjectFormatVersion) + ",\n";
    out += "\"name\": " + dumpLine(d.name) + ",\n";
    out += "\"fps\": " + dumpLine(d.fps) + ",\n";
    out += "\"next_id\": " + std::to_string(d.nextId) + ",\n";
    out += "\"lanes\": [";
    for (size_t i = 0; i < d.lanes.size(); ++i) out += (i ? ",\n  " : "\n  ") + dumpLine(laneJson(d.lanes[i]));
    out += d.lanes.empty() ? "],\n" : "\n],\n";
    out += "\"clips\": [";
    for (size_t i = 0; i < d.clips.size(); ++i) out += (i ? ",\n  " : "\n  ") + dumpLine(clipJson(d.clips[i]));
    out += d.clips.empty() ? "]" : "\n]";
    if (!d.markers.empty()) {  // absent when there are none, as older files have it
        json ms = json::array();
        for (const auto& m : d.markers) ms.push_back(json{{"time", m.time}, {"name", m.name}});
        out += ",\n\"markers\": " + dumpLine(ms);
    }
    if (d.rangeIn >= 0 || d.rangeOut >= 0)  // absent when unset, as older files have it
        out += ",\n\"range\": " + dumpLine(json{{"in", d.rangeIn}, {"out", d.rangeOut}});
    out += "\n}\n";
    return out;
}

Result<Document> projectFromJson(std::string_view text, std::vector<std::string>* warnings) {
    if (Status s = checkJsonDepth(text, kMaxProjectDepth, "project file"); !s) return s;
    try {
        json root = json::parse(text.begin(), text.end());
        return readAny(root, warnings);
    } catch (const ReadError& e) {
        return Result<Document>::error(e.code, e.msg);
    } catch (const json::parse_error& e) {
        return Result<Document>::error(Code::Parse, "project file is not valid JSON (byte " + std::to_string(e.byte) +
                                       "): " + cleanJsonError(e.what()));
    } catch (const json::exception& e) {
        return Result<Document>::error(Code::Parse, "project file could not be read: " + cleanJsonError(e.what()));
    } catch (const std::exception& e) {
        return Result<Document>::error(Code::Parse, std::string("project file could not be read: ") + e.what());
    }
}

Status saveProject(const Document& doc, const std::filesystem::path& path, const SaveFaults* faults) {
    namespace fs = std::filesystem;
    const std::string where = "cannot save " + path.string() + ": ";
    for (const Issue& i : validate(doc))
        if (i.rule == "not-finite" || i.rule == "bad-source") return Status::error(Code::InvalidArgument, where + i.message);
    std::string text;
    try {
        text = projectToJson(doc);
    } catch (const std::exception& e) {
        return Status::error(Code::Internal, where + e.what());
    }
    std::error_code ec;
    fs::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    if (!fs::is_directory(dir, ec)) return Status::error(Code::Io, where + "folder does not exist");
    fs::path tmp = path;
    tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(gTempCounter.fetch_add(1));
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) return Status::error(Code::Io, where + "cannot create a temporary file there (" + std::strerror(errno) + ")");
    Status s = writeAll(fd, text, faults ? faults->crashAfterBytes : text.size());
    if (faults && faults->crashAfterBytes < text.size()) {
        ::close(fd);  // a crash leaves the partial temporary behind and never reaches the rename
        return Status::error(s.code(), where + s.message());
    }
    if (s && ::fsync(fd) != 0) s = Status::error(Code::Io, std::string("fsync failed: ") + std::strerror(errno));
    if (::close(fd) != 0 && s) s = Status::error(Code::Io, std::string("close failed: ") + std::strerror(errno));
    if (s && ::rename(tmp.c_str(), path.c_str()) != 0) s = Status::error(Code::Io, std::strerror(errno));
    if (!s) {
        ::unlink(tmp.c_str());
        return Status::error(s.code(), where + s.message());
    }
    // Make the rename itself durable.
    int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
    removeStaleTemporaries(dir, path.filename().string());
    return Status::ok();
}

Result<Document> loadProject(const std::filesystem::path& path, std::vector<std::string>* warnings) {
    try {
        auto text = readFileText(path, kMaxProjectBytes);
        if (!text) return text.status();
        Result<Document> r = projectFromJson(*text, warnings);
        if (!r) return Result<Document>::error(r.code(), path.filename().string() + ": " + r.message());
        return r;
    } catch (const std::exception& e) {
        return Result<Document>::error(Code::Io, "cannot read " + path.string() + ": " + e.what());
    }
}

}  // namespace mar::timeline
