#include "core/timeline/validate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>

#include "core/models/builtin.h"
#include "core/util/text_format.h"

namespace mar::timeline {
namespace {

std::string num(double v) { return formatNumber(v, "%.3g"); }
std::string secs(double v) { return formatNumber(v, "%.2f s"); }
bool isBlank(const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); });
}

class Checker {
public:
    explicit Checker(const Document& d) : d_(d) {}

    std::vector<Issue> run() {
        checkDocument();
        checkIds();
        for (const auto& l : d_.lanes) checkLaneOrder(l);
        for (const auto& c : d_.clips) checkClip(c);
        for (const auto& l : d_.lanes) checkOverlaps(l);
        return std::move(out_);
    }

private:
    void add(const char* rule, std::string msg, ClipId clip, LaneId lane, bool error = true) {
        out_.push_back(Issue{rule, std::move(msg), clip, lane, error});
    }
    void clipIssue(const char* rule, const Clip& c, const std::string& what, bool error = true) {
        add(rule, describeClip(c) + ": " + what, c.id, c.lane, error);
    }

    void checkDocument() {
        if (!std::isfinite(d_.fps)) add("not-finite", "the document frame rate is not a finite number", kNoId, kNoId);
        else if (d_.fps <= 0.0 || d_.fps > 1000.0)
            add("bad-fps", "the document frame rate " + num(d_.fps) + " is outside (0, 1000] fps", kNoId, kNoId);
    }

    void checkIds() {
        std::unordered_map<int64_t, std::string> seen;
        int64_t maxId = 0;
        auto use = [&](int64_t id, const std::string& what, ClipId clip, LaneId lane) {
            if (id < 0) {
                add("bad-id", what + " has no valid id (" + std::to_string(id) + ")", clip, lane);
                return;
            }
            maxId = std::max(maxId, id);
            auto [it, fresh] = seen.emplace(id, what);
            if (!fresh) add("duplicate-id", what + " reuses id " + std::to_string(id) + " of " + it->second, clip, lane);
        };
        for (const auto& l : d_.lanes) use(l.id, describeLane(l), kNoId, l.id);
        for (const auto& c : d_.clips) {
            use(c.id, describeClip(c), c.id, c.lane);
            for (const auto& v : c.versions)
                use(v.id, "version " + std::to_string(v.id) + " of " + describeClip(c), c.id, c.lane);
        }
        if (!seen.empty() && d_.nextId <= maxId)
            add("bad-next-id",
                "the next free id " + std::to_string(d_.nextId) + " is already in use (largest id " +
                    std::to_string(maxId) + "); new objects would collide",
                kNoId, kNoId);
    }

    void checkLaneOrder(const Lane& l) {
        for (const auto& o : d_.lanes) {
            if (&o == &l) break;
            if (o.order == l.order) {
                add("duplicate-lane-order",
                    describeLane(l) + " has the same display order (" + std::to_string(l.order) + ") as " + describeLane(o),
                    kNoId, l.id, false);
                break;
            }
        }
    }

    void checkClip(const Clip& c) {
        if (!d_.lane(c.lane)) clipIssue("unknown-lane", c, "is on lane " + std::to_string(c.lane) + ", which does not exist");

        bool startOk = std::isfinite(c.start), durOk = std::isfinite(c.duration);
        if (!startOk) clipIssue("not-finite", c, "start is not a finite number");
        else if (c.start < 0.0) clipIssue("negative-start", c, "starts before 0 s (" + secs(c.start) + ")");
        if (!durOk) clipIssue("not-finite", c, "duration is not a finite number");
        else if (c.duration <= 0.0) clipIssue("non-positive-duration", c, "duration " + secs(c.duration) + " is not positive");

        if (c.partsOverride) {
            if (*c.partsOverride & ~kAllParts)
                clipIssue("unknown-part", c, "its parts override names unknown parts (mask 0x" + hex(*c.partsOverride) + ")");
            else if (*c.partsOverride == 0)
                clipIssue("empty-parts", c, "its parts override names no part, so it drives nothing", false);
        }

        bool hasSource = std::any_of(c.versions.begin(), c.versions.end(), [](const Version& v) { return static_cast<bool>(v.source); });
        if (isBlank(c.prompt) && !hasSource) clipIssue("empty-prompt", c, "has no prompt to generate from");
        if (!c.model.empty() && !models::defaultModels().find(c.model))
            clipIssue("unknown-model", c,
                      "names an unknown motion model '" + c.model + "' (known: " + models::defaultModels().namesText() + ")");

        if (!std::isfinite(c.speed)) clipIssue("not-finite", c, "speed is not a finite number");
        else if (c.speed < kMinSpeed || c.speed > kMaxSpeed)
            clipIssue("bad-speed", c, "speed " + num(c.speed) + " is outside [" + num(kMinSpeed) + ", " + num(kMaxSpeed) + "]");
        if (c.repeat < 1 || c.repeat > kMaxRepeat)
            clipIssue("bad-repeat", c, "repeat " + std::to_string(c.repeat) + " is outside [1, " + std::to_string(kMaxRepeat) + "]");

        if (!std::isfinite(c.transitionIn)) clipIssue("not-finite", c, "transition-in is not a finite number");
        else if (c.transitionIn < 0.0) clipIssue("bad-transition", c, "transition-in " + secs(c.transitionIn) + " is negative");
        else if (durOk && c.transitionIn > c.duration)
            clipIssue("bad-transition", c,
                      "transition-in " + secs(c.transitionIn) + " is longer than the clip (" + secs(c.duration) + ")");

        if (!std::isfinite(c.blendOverlap)) clipIssue("not-finite", c, "blend overlap is not a finite number");
        else if (c.blendOverlap < 0.0 || c.blendOverlap > kMaxBlendOverlap)
            clipIssue("bad-blend", c,
                      "blend overlap " + secs(c.blendOverlap) + " is outside [0, " + secs(kMaxBlendOverlap) + "]");
        else if (durOk && c.blendOverlap > c.duration)
            clipIssue("bad-blend", c, "blend overlap " + secs(c.blendOverlap) + " is longer than the clip", false);

        checkVersions(c);
    }

    static std::string hex(unsigned v) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%x", v);
        return buf;
    }

    void checkVersions(const Clip& c) {
        if (c.versions.empty()) {
            clipIssue("bad-version-tree", c, "has no versions");
            return;
        }
        std::unordered_map<VersionId, size_t> index;
        for (size_t i = 0; i < c.versions.size(); ++i)
            if (!index.emplace(c.versions[i].id, i).second) return;  // reported as duplicate-id
        if (c.versions[0].parent != kNoId) clipIssue("bad-version-tree", c, "its first version is not the root");
        size_t roots = 0;
        for (const auto& v : c.versions) {
            std::string vname = "version " + std::to_string(v.id);
            if (v.parent == kNoId) ++roots;
            else if (!index.count(v.parent))
                clipIssue("bad-version-tree", c, vname + " has a missing parent " + std::to_string(v.parent));
            if (!std::isfinite(v.editStrength)) clipIssue("not-finite", c, vname + " edit strength is not a finite number");
            else if (v.editStrength < kMinEditStrength || v.editStrength > kMaxEditStrength)
                clipIssue("bad-strength", c,
                          vname + " edit strength " + num(v.editStrength) + " is outside [" + num(kMinEditStrength) + ", " +
                              num(kMaxEditStrength) + "]");
            if (v.parent != kNoId && isBlank(v.editText) && v.prompt.empty() && !v.source) clipIssue("empty-edit", c, vname + " has no edit text", false);
            if (v.source) {
                if (Status s = v.source->validate(); !s)
                    clipIssue("bad-source", c, vname + " has an unusable source motion: " + s.message());
            }
        }
        if (roots > 1) clipIssue("bad-version-tree", c, "has " + std::to_string(roots) + " root versions");

        // Cycle search: 0 = unvisited, 1 = on the current path, 2 = known to reach a root or a gap.
        std::vector<char> state(c.versions.size(), 0);
        for (size_t start = 0; start < c.versions.size(); ++start) {
            std::vector<size_t> path;
            size_t i = start;
            while (true) {
                if (state[i] == 2) break;
                if (state[i] == 1) {
                    clipIssue("bad-version-tree", c, "its version history has a cycle through version " +
                                                          std::to_string(c.versions[i].id));
                    break;
                }
                state[i] = 1;
                path.push_back(i);
                auto it = index.find(c.versions[i].parent);
                if (c.versions[i].parent == kNoId || it == index.end()) break;
                i = it->second;
            }
            for (size_t k : path) state[k] = 2;
        }
        if (!index.count(c.currentVersion))
            clipIssue("bad-version-tree", c, "its current version " + std::to_string(c.currentVersion) + " does not exist");
    }

    void checkOverlaps(const Lane& l) {
        std::vector<const Clip*> clips;
        for (const Clip* c : d_.clipsOnLane(l.id))
            if (std::isfinite(c->start) && std::isfinite(c->duration) && c->duration > 0.0) clips.push_back(c);
        const Clip* reach = nullptr;  // the clip reaching furthest so far
        for (const Clip* c : clips) {
            if (reach && c->start < reach->end() - kTimeEpsilon)
                add("overlap-on-lane",
                    describeClip(*c) + " (" + secs(c->start) + "–" + secs(c->end()) + ") overlaps " + describeClip(*reach) +
                        " (" + secs(reach->start) + "–" + secs(reach->end()) + ") on " + describeLane(l) +
                        "; clips on one lane play one after another",
                    c->id, l.id);
            if (!reach || c->end() > reach->end()) reach = c;
        }
    }

    const Document& d_;
    std::vector<Issue> out_;
};

}  // namespace

std::vector<Issue> validate(const Document& doc) { return Checker(doc).run(); }

bool hasErrors(const std::vector<Issue>& issues) {
    return std::any_of(issues.begin(), issues.end(), [](const Issue& i) { return i.error; });
}
bool hasRule(const std::vector<Issue>& issues, const std::string& rule) {
    return std::any_of(issues.begin(), issues.end(), [&](const Issue& i) { return i.rule == rule; });
}

namespace {
std::string quoted(const std::string& s) {
    std::string t;
    for (char ch : s) t += (ch == '\n' || ch == '\r' || ch == '\t') ? ' ' : ch;
    if (t.size() > 40) {
        size_t cut = 37;
        while (cut > 0 && (static_cast<unsigned char>(t[cut]) & 0xC0) == 0x80) --cut;  // keep UTF-8 whole
        t = t.substr(0, cut) + "...";
    }
    return "\"" + t + "\"";
}
}  // namespace

std::string describeClip(const Clip& c) {
    return "clip " + std::to_string(c.id) + " " + (isBlank(c.prompt) ? std::string("(no prompt)") : quoted(c.prompt));
}
std::string describeLane(const Lane& l) {
    return "lane " + std::to_string(l.id) + " " + (l.name.empty() ? std::string("(unnamed)") : quoted(l.name));
}

}  // namespace mar::timeline
