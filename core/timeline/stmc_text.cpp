#include "core/timeline/stmc_text.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/timeline/project_json.h"
#include "core/timeline/validate.h"
#include "core/util/text_format.h"

namespace mar::timeline {
namespace {

constexpr size_t kMaxLineBytes = 100'000;
constexpr double kCoverEpsilon = 1e-6;

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}
bool isComment(std::string_view t) { return (!t.empty() && t[0] == '#') || t.substr(0, 2) == "//"; }

// Shortest text that reads back as the same double.
std::string exactNumber(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

struct Line {
    int number;
    std::string_view text;  // trimmed
};
// Non-blank, non-comment lines grouped into timelines (blank lines separate them).
std::vector<std::vector<Line>> splitTimelines(std::string_view text) {
    std::vector<std::vector<Line>> out(1);
    int number = 0;
    size_t pos = 0;
    while (pos < text.size()) {
        size_t nl = text.find('\n', pos);
        std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
        pos = nl == std::string_view::npos ? text.size() : nl + 1;
        ++number;
        std::string_view t = trim(raw);
        if (t.empty()) {
            if (!out.back().empty()) out.emplace_back();
        } else if (!isComment(t)) {
            out.back().push_back({number, t});
        }
    }
    if (out.back().empty()) out.pop_back();
    return out;
}

std::string normaliseName(std::string_view s) {
    std::string out;
    for (char ch : trim(s)) {
        char c = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        if (c == '_' || c == '-' || std::isspace(static_cast<unsigned char>(c))) c = ' ';
        if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
        out += c;
    }
    if (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

struct Interval {
    int line;
    std::string text;
    double start, end;
    std::optional<PartSet> parts;
};

}  // namespace

std::optional<PartSet> stmcParts(std::string_view name) {
    const PartSet la = partBit(Part::LeftArm), ra = partBit(Part::RightArm);
    struct Alias {
        const char* name;
        PartSet parts;
    };
    static const Alias kAliases[] = {
        {"left arm", la},  {"left hand", la},  {"left wrist", la},  {"left shoulder", la},
        {"right arm", ra}, {"right hand", ra}, {"right wrist", ra}, {"right shoulder", ra},
        {"arms", la | ra}, {"hands", la | ra}, {"both arms", la | ra}, {"both hands", la | ra},
        {"legs", kLegsAndRoot}, {"feet", kLegsAndRoot}, {"both legs", kLegsAndRoot},
        {"left leg", partBit(Part::LeftLeg)}, {"left foot", partBit(Part::LeftLeg)},
        {"right leg", partBit(Part::RightLeg)}, {"right foot", partBit(Part::RightLeg)},
        {"head", partBit(Part::Head)}, {"neck", partBit(Part::Head)},
        {"spine", partBit(Part::Spine)}, {"torso", partBit(Part::Spine)}, {"back", partBit(Part::Spine)},
        {"chest", partBit(Part::Spine)},
        {"root", partBit(Part::Root)}, {"hips", partBit(Part::Root)}, {"waist", partBit(Part::Root)},
        {"pelvis", partBit(Part::Root)}, {"buttocks", partBit(Part::Root)}, {"global", partBit(Part::Root)},
    };
    std::string n = normaliseName(name);
    for (const auto& a : kAliases)
        if (n == a.name) return a.parts;
    return std::nullopt;
}

std::vector<std::string> stmcPartNames(PartSet s) {
    std::vector<std::string> out;
    if (s & partBit(Part::LeftArm)) out.push_back("left arm");
    if (s & partBit(Part::RightArm)) out.push_back("right arm");
    if ((s & kLegsAndRoot) == kLegsAndRoot) {
        out.push_back("legs");
    } else {
        if (s & partBit(Part::Root)) out.push_back("root");
        if (s & partBit(Part::LeftLeg)) out.push_back("left leg");
        if (s & partBit(Part::RightLeg)) out.push_back("right leg");
    }
    if (s & partBit(Part::Head)) out.push_back("head");
    if (s & partBit(Part::Spine)) out.push_back("spine");
    return out;
}

int countStmcTimelines(std::string_view text) { return static_cast<int>(splitTimelines(text).size()); }

Result<Document> importStmc(std::string_view text, std::vector<StmcIssue>* issues, int index) {
    std::vector<StmcIssue> local;
    std::vector<StmcIssue>& out = issues ? *issues : local;
    auto report = [&](int line, const char* rule, const std::string& msg, bool error) {
        out.push_back({line, rule, (line > 0 ? "line " + std::to_string(line) + ": " : std::string()) + msg, error});
    };

    auto timelines = splitTimelines(text);
    if (timelines.empty()) return Result<Document>::error(Code::Parse, "the STMC text holds no interval lines");
    if (index < 0 || index >= static_cast<int>(timelines.size()))
        return Result<Document>::error(Code::OutOfRange, "the STMC text holds " + std::to_string(timelines.size()) +
                                       " timeline(s); index " + std::to_string(index) + " does not exist");
    for (size_t t = 0; t < timelines.size(); ++t)
        if (static_cast<int>(t) != index)
            report(timelines[t].front().number, "ignored-timeline",
                   "timeline " + std::to_string(t + 1) + " of " + std::to_string(timelines.size()) +
                       " was not imported (importing timeline " + std::to_string(index + 1) + ")",
                   false);

    std::vector<Interval> intervals;
    double cursor = 0.0;  // end of the plain sequence so far
    bool sawSequence = false, sawInterval = false, reportedMixed = false;
    for (const Line& ln : timelines[static_cast<size_t>(index)]) {
        if (ln.text.size() > kMaxLineBytes) {
            report(ln.number, "malformed-line", "line is longer than " + std::to_string(kMaxLineBytes) + " bytes", true);
            continue;
        }
        if (intervals.size() >= kMaxClips) {
            report(ln.number, "too-many", "more than " + std::to_string(kMaxClips) + " intervals; the rest are ignored", true);
            break;
        }
        std::vector<std::string_view> f;
        size_t p = 0;
        while (true) {
            size_t h = ln.text.find('#', p);
            f.push_back(trim(ln.text.substr(p, h == std::string_view::npos ? std::string_view::npos : h - p)));
            if (h == std::string_view::npos) break;
            p = h + 1;
        }
        if (f.size() < 2) {
            report(ln.number, "malformed-line",
                   "no '#' separator; expected 'text # start # end # part ...' or 'text # duration'", true);
            continue;
        }
        // Parses field i as seconds; reports and returns nullopt when it is not a finite number.
        auto number = [&](size_t i, const char* what) -> std::optional<double> {
            std::string_view s = f[i];
            if (!s.empty() && s[0] == '+') s.remove_prefix(1);
            double v = 0.0;
            auto r = std::from_chars(s.data(), s.data() + s.size(), v);
            if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
                report(ln.number, "malformed-line", std::string(what) + " '" + std::string(f[i]) + "' is not a number", true);
                return std::nullopt;
            }
            if (!std::isfinite(v)) {
                report(ln.number, "not-finite", std::string(what) + " '" + std::string(f[i]) + "' is not finite", true);
                return std::nullopt;
            }
            return v;
        };
        Interval iv{ln.number, std::string(f[0]), 0.0, 0.0, std::nullopt};
        if (f.size() == 2) {
            auto d = number(1, "duration");
            if (!d) continue;
            if (*d <= 0.0) {
                report(ln.number, "non-positive-duration", "duration " + formatNumber(*d) + " s is not positive", true);
                continue;
            }
            sawSequence = true;
            iv.start = cursor;
            iv.end = cursor + *d;
            cursor = iv.end;
        } else {
            auto s = number(1, "start");
            auto e = number(2, "end");
            if (!s || !e) continue;
            if (*s < 0.0 || *e < 0.0) {
                report(ln.number, "negative-time", "times must not be negative (" + formatNumber(*s) + " to " + formatNumber(*e) + " s)", true);
                continue;
            }
            if (*e <= *s) {
                report(ln.number, "reversed-interval",
                       "the interval ends (" + formatNumber(*e) + " s) before or when it starts (" + formatNumber(*s) + " s)", true);
                continue;
            }
            sawInterval = true;
            iv.start = *s;
            iv.end = *e;
            PartSet parts = 0;
            bool any = false;
            for (size_t i = 3; i < f.size(); ++i) {
                if (f[i].empty()) continue;  // a trailing '#'
                auto ps = stmcParts(f[i]);
                if (!ps) {
                    report(ln.number, "unknown-part",
                           "unknown part '" + std::string(f[i]) +
                               "' ignored (known: left arm, right arm, legs, head, spine and aliases)",
                           false);
                    continue;
                }
                parts |= *ps;
                any = true;
            }
            if (any) iv.parts = parts;
        }
        if (sawSequence && sawInterval && !reportedMixed) {
            report(ln.number, "mixed-timeline",
                   "this timeline mixes 'text # duration' and 'text # start # end' lines; durations run from 0", false);
            reportedMixed = true;
        }
        intervals.push_back(std::move(iv));
    }
    if (intervals.empty()) return Result<Document>::error(Code::Parse, "no usable interval in timeline " + std::to_string(index + 1));

    std::stable_sort(intervals.begin(), intervals.end(), [](const Interval& a, const Interval& b) { return a.start < b.start; });

    // Coverage: STMC wants every instant from 0 to the end covered.
    double covered = 0.0;
    for (const Interval& iv : intervals) {
        if (iv.start > covered + kCoverEpsilon)
            report(iv.line, "gap",
                   "nothing covers " + formatNumber(covered) + " to " + formatNumber(iv.start) + " s (before \"" + iv.text + "\")", false);
        covered = std::max(covered, iv.end);
    }

    Document d;
    d.name = "STMC timeline";
    std::vector<double> laneEnd;
    std::vector<LaneId> laneIds;
    for (const Interval& iv : intervals) {
        size_t lane = 0;
        while (lane < laneEnd.size() && laneEnd[lane] > iv.start + kTimeEpsilon) ++lane;
        if (lane == laneEnd.size()) {
            if (laneEnd.size() >= kMaxLanes) {
                report(iv.line, "too-many", "more than " + std::to_string(kMaxLanes) + " simultaneous intervals; skipped", true);
                continue;
            }
            laneEnd.push_back(0.0);
            laneIds.push_back(addLane(d, "Track " + std::to_string(laneEnd.size())).id);
        }
        laneEnd[lane] = iv.end;
        Clip& c = addClip(d, laneIds[lane], iv.start, iv.end - iv.start, iv.text);
        c.partsOverride = iv.parts;
    }
    return d;
}

std::string exportStmc(const Document& doc) {
    std::vector<const Clip*> clips;
    for (const auto& c : doc.clips) clips.push_back(&c);
    auto laneOrder = [&](const Clip* c) {
        for (size_t i = 0; i < doc.lanes.size(); ++i)
            if (doc.lanes[i].id == c->lane) return static_cast<int>(i);
        return static_cast<int>(doc.lanes.size());
    };
    std::stable_sort(clips.begin(), clips.end(), [&](const Clip* a, const Clip* b) {
        if (a->start != b->start) return a->start < b->start;
        return laneOrder(a) < laneOrder(b);
    });
    std::string out;
    for (const Clip* c : clips) {
        std::string text;
        for (char ch : c->prompt) text += (ch == '#' || ch == '\n' || ch == '\r' || ch == '\t') ? ' ' : ch;
        std::string t(trim(text));
        while (t.substr(0, 2) == "//") t = std::string(trim(t.substr(1)));  // would read as a comment
        if (t.empty()) t = "(untitled)";
        out += t + " # " + exactNumber(c->start) + " # " + exactNumber(c->end());
        if (c->partsOverride)
            for (const auto& n : stmcPartNames(*c->partsOverride)) out += " # " + n;
        out += '\n';
    }
    return out;
}

}  // namespace mar::timeline
