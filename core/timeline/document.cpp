#include "core/timeline/document.h"

#include <algorithm>

namespace mar::timeline {

const std::string& Clip::promptOf(VersionId v) const {
    for (int guard = 0; v != kNoId && guard < 100000; ++guard) {
        const Version* ver = version(v);
        if (!ver) break;
        if (!ver->prompt.empty()) return ver->prompt;
        v = ver->parent;
    }
    return prompt;
}

const Version* Clip::version(VersionId v) const {
    for (const auto& x : versions)
        if (x.id == v) return &x;
    return nullptr;
}

Lane* Document::lane(LaneId id) {
    for (auto& l : lanes)
        if (l.id == id) return &l;
    return nullptr;
}
const Lane* Document::lane(LaneId id) const { return const_cast<Document*>(this)->lane(id); }
Clip* Document::clip(ClipId id) {
    for (auto& c : clips)
        if (c.id == id) return &c;
    return nullptr;
}
const Clip* Document::clip(ClipId id) const { return const_cast<Document*>(this)->clip(id); }

std::vector<const Clip*> Document::clipsOnLane(LaneId id) const {
    std::vector<const Clip*> out;
    for (const auto& c : clips)
        if (c.lane == id) out.push_back(&c);
    std::stable_sort(out.begin(), out.end(), [](const Clip* a, const Clip* b) { return a->start < b->start; });
    return out;
}

double Document::duration() const {
    double d = 0.0;
    for (const auto& c : clips) d = std::max(d, c.end());
    return d;
}

uint32_t nextLaneColor(const Document& d) {
    static constexpr uint32_t kPalette[] = {0x4C8BF5FFu, 0xF5A04CFFu, 0x5CC85CFFu, 0xB07CF0FFu,
                                            0xF0607AFFu, 0x4CCFD0FFu, 0xE0D050FFu, 0xA0A0A8FFu};
    for (uint32_t c : kPalette)
        if (std::none_of(d.lanes.begin(), d.lanes.end(), [&](const Lane& l) { return l.color == c; })) return c;
    return kPalette[d.lanes.size() % std::size(kPalette)];
}

Lane& addLane(Document& d, const std::string& name) {
    Lane l;
    l.color = nextLaneColor(d);
    l.id = d.newId();
    l.name = name;
    l.order = static_cast<int>(d.lanes.size());
    d.lanes.push_back(l);
    return d.lanes.back();
}

Clip& addClip(Document& d, LaneId lane, double start, double duration, const std::string& prompt) {
    Clip c;
    c.id = d.newId();
    c.lane = lane;
    c.start = start;
    c.duration = duration;
    c.prompt = prompt;
    Version root;
    root.id = d.newId();
    c.versions.push_back(root);
    c.currentVersion = root.id;
    d.clips.push_back(c);
    return d.clips.back();
}

const char* extendName(Extend e) {
    switch (e) {
        case Extend::Auto: return "auto";
        case Extend::None: return "none";
        case Extend::HoldLast: return "hold";
    }
    return "auto";
}

std::optional<Extend> extendFromName(const std::string& s) {
    for (Extend e : {Extend::Auto, Extend::None, Extend::HoldLast})
        if (s == extendName(e)) return e;
    return std::nullopt;
}

const char* extendBeforeName(ExtendBefore e) {
    switch (e) {
        case ExtendBefore::Auto: return "auto";
        case ExtendBefore::None: return "none";
        case ExtendBefore::HoldFirst: return "hold";
    }
    return "auto";
}

std::optional<ExtendBefore> extendBeforeFromName(const std::string& s) {
    for (ExtendBefore e : {ExtendBefore::Auto, ExtendBefore::None, ExtendBefore::HoldFirst})
        if (s == extendBeforeName(e)) return e;
    return std::nullopt;
}

}  // namespace mar::timeline
