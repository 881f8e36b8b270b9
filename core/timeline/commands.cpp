#include "core/timeline/commands.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/timeline/validate.h"
#include "core/util/text_format.h"

namespace mar::timeline {
namespace {

Status noLane(LaneId id) { return Status::error("there is no lane " + std::to_string(id)); }
Status noClip(ClipId id) { return Status::error("there is no clip " + std::to_string(id)); }

Status checkStart(double s) {
    if (!std::isfinite(s)) return Status::error("a clip start must be a finite number of seconds");
    if (s < 0.0) return Status::error("a clip cannot start before 0 s (got " + formatNumber(s) + " s)");
    return Status::ok();
}
Status checkDuration(double d) {
    if (!std::isfinite(d)) return Status::error("a clip duration must be a finite number of seconds");
    if (d < kMinClipDuration - kTimeEpsilon)
        return Status::error("a clip must last at least one frame (got " + formatNumber(d) + " s)");
    return Status::ok();
}
Status checkText(const std::string& s, const char* what) {
    if (s.size() > kMaxTextLength)
        return Status::error(std::string(what) + " is longer than " + std::to_string(kMaxTextLength) + " characters");
    return Status::ok();
}
bool isBlank(const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); });
}

size_t clipIndex(const Document& d, ClipId id) {
    for (size_t i = 0; i < d.clips.size(); ++i)
        if (d.clips[i].id == id) return i;
    return d.clips.size();
}
void eraseClip(Document& d, ClipId id) {
    size_t i = clipIndex(d, id);
    if (i < d.clips.size()) d.clips.erase(d.clips.begin() + static_cast<std::ptrdiff_t>(i));
}
size_t laneIndex(const Document& d, LaneId id) {
    for (size_t i = 0; i < d.lanes.size(); ++i)
        if (d.lanes[i].id == id) return i;
    return d.lanes.size();
}
void renumberLanes(Document& d) {
    for (size_t i = 0; i < d.lanes.size(); ++i) d.lanes[i].order = static_cast<int>(i);
}

// Gives a clip and its versions fresh ids from the document, remapping parents and the current
// version. Fails (changing nothing in `d`) when the tree refers to versions it does not hold.
Status assignFreshIds(Document& d, Clip& c) {
    std::map<VersionId, VersionId> map;
    for (const auto& v : c.versions)
        if (!map.emplace(v.id, 0).second)
            return Status::error("the clip's version tree repeats version " + std::to_string(v.id));
    for (const auto& v : c.versions)
        if (v.parent != kNoId && !map.count(v.parent))
            return Status::error("the clip's version tree refers to a missing version " + std::to_string(v.parent));
    if (!c.versions.empty() && !map.count(c.currentVersion))
        return Status::error("the clip's current version is not in its version tree");
    c.id = d.newId();
    for (auto& v : c.versions) map[v.id] = d.newId();
    for (auto& v : c.versions) {
        v.id = map[v.id];
        if (v.parent != kNoId) v.parent = map[v.parent];
    }
    if (!c.versions.empty()) c.currentVersion = map[c.currentVersion];
    return Status::ok();
}

}  // namespace

// ---- compound ---------------------------------------------------------------------------------

void CompoundCommand::addApplied(CommandPtr c) { cmds_.push_back(std::move(c)); }

Status CompoundCommand::apply(Document& doc) {
    for (size_t i = 0; i < cmds_.size(); ++i) {
        Status s = cmds_[i]->apply(doc);
        if (!s) {
            for (size_t k = i; k-- > 0;) cmds_[k]->undo(doc);
            return s;
        }
    }
    return Status::ok();
}

void CompoundCommand::undo(Document& doc) {
    for (size_t k = cmds_.size(); k-- > 0;) cmds_[k]->undo(doc);
}

bool CompoundCommand::mergeWith(const Command& next) {
    return !cmds_.empty() && cmds_.back()->mergeId() == next.mergeId() && cmds_.back()->mergeWith(next);
}

// ---- lanes ------------------------------------------------------------------------------------

Status AddLane::apply(Document& doc) {
    if (index_ < -1 || index_ > static_cast<int>(doc.lanes.size()))
        return Status::error("lane position " + std::to_string(index_) + " is out of range");
    if (Status s = checkText(name_, "a lane name"); !s) return s;
    before_ = doc.lanes;
    nextIdBefore_ = doc.nextId;
    Lane l;
    l.color = nextLaneColor(doc);
    l.id = doc.newId();
    l.name = name_;
    size_t at = index_ < 0 ? doc.lanes.size() : static_cast<size_t>(index_);
    doc.lanes.insert(doc.lanes.begin() + static_cast<std::ptrdiff_t>(at), l);
    renumberLanes(doc);
    created_ = l.id;
    return Status::ok();
}
void AddLane::undo(Document& doc) {
    doc.lanes = std::move(before_);
    doc.nextId = nextIdBefore_;
}

Status RemoveLane::apply(Document& doc) {
    size_t li = laneIndex(doc, lane_);
    if (li == doc.lanes.size()) return noLane(lane_);
    lanesBefore_ = doc.lanes;
    removedClips_.clear();
    std::vector<Clip> kept;
    kept.reserve(doc.clips.size());
    for (size_t i = 0; i < doc.clips.size(); ++i) {
        if (doc.clips[i].lane == lane_) removedClips_.emplace_back(i, std::move(doc.clips[i]));
        else kept.push_back(std::move(doc.clips[i]));
    }
    doc.clips = std::move(kept);
    doc.lanes.erase(doc.lanes.begin() + static_cast<std::ptrdiff_t>(li));
    renumberLanes(doc);
    return Status::ok();
}
void RemoveLane::undo(Document& doc) {
    doc.lanes = std::move(lanesBefore_);
    for (auto& [i, c] : removedClips_) doc.clips.insert(doc.clips.begin() + static_cast<std::ptrdiff_t>(i), std::move(c));
    removedClips_.clear();
}

Status RenameLane::apply(Document& doc) {
    Lane* l = doc.lane(lane_);
    if (!l) return noLane(lane_);
    if (Status s = checkText(name_, "a lane name"); !s) return s;
    old_ = l->name;
    l->name = name_;
    return Status::ok();
}
void RenameLane::undo(Document& doc) {
    if (Lane* l = doc.lane(lane_)) l->name = old_;
}
bool RenameLane::mergeWith(const Command& next) {
    auto* n = dynamic_cast<const RenameLane*>(&next);
    if (!n || n->lane_ != lane_) return false;
    name_ = n->name_;
    return true;
}

Status ReorderLane::apply(Document& doc) {
    size_t li = laneIndex(doc, lane_);
    if (li == doc.lanes.size()) return noLane(lane_);
    if (index_ < 0 || index_ >= static_cast<int>(doc.lanes.size()))
        return Status::error("lane position " + std::to_string(index_) + " is out of range");
    before_ = doc.lanes;
    Lane l = doc.lanes[li];
    doc.lanes.erase(doc.lanes.begin() + static_cast<std::ptrdiff_t>(li));
    doc.lanes.insert(doc.lanes.begin() + index_, l);
    renumberLanes(doc);
    return Status::ok();
}
void ReorderLane::undo(Document& doc) { doc.lanes = std::move(before_); }

Status SetLaneFlag::apply(Document& doc) {
    Lane* l = doc.lane(lane_);
    if (!l) return noLane(lane_);
    bool& f = flag_ == LaneFlag::Mute ? l->mute : flag_ == LaneFlag::Solo ? l->solo : l->locked;
    old_ = f;
    f = value_;
    return Status::ok();
}
void SetLaneFlag::undo(Document& doc) {
    if (Lane* l = doc.lane(lane_)) (flag_ == LaneFlag::Mute ? l->mute : flag_ == LaneFlag::Solo ? l->solo : l->locked) = old_;
}
std::string SetLaneFlag::label() const {
    if (flag_ == LaneFlag::Lock) return value_ ? "Lock lane" : "Unlock lane";
    return std::string(value_ ? "" : "Un") + (flag_ == LaneFlag::Mute ? (value_ ? "Mute lane" : "mute lane")
                                                                       : (value_ ? "Solo lane" : "solo lane"));
}

Status SetLaneColor::apply(Document& doc) {
    Lane* l = doc.lane(lane_);
    if (!l) return noLane(lane_);
    old_ = l->color;
    l->color = color_;
    return Status::ok();
}
void SetLaneColor::undo(Document& doc) {
    if (Lane* l = doc.lane(lane_)) l->color = old_;
}
bool SetLaneColor::mergeWith(const Command& next) {
    auto* n = dynamic_cast<const SetLaneColor*>(&next);
    if (!n || n->lane_ != lane_) return false;
    color_ = n->color_;
    return true;
}

// ---- clips ------------------------------------------------------------------------------------

Status AddClip::apply(Document& doc) {
    if (!doc.lane(lane_)) return noLane(lane_);
    if (Status s = checkStart(start_); !s) return s;
    if (Status s = checkDuration(duration_); !s) return s;
    if (Status s = checkText(prompt_, "a prompt"); !s) return s;
    nextIdBefore_ = doc.nextId;
    created_ = addClip(doc, lane_, start_, duration_, prompt_).id;
    return Status::ok();
}
void AddClip::undo(Document& doc) {
    eraseClip(doc, created_);
    doc.nextId = nextIdBefore_;
}

Status InsertClip::apply(Document& doc) {
    if (!doc.lane(clip_.lane)) return noLane(clip_.lane);
    if (Status s = checkStart(clip_.start); !s) return s;
    if (Status s = checkDuration(clip_.duration); !s) return s;
    if (Status s = checkText(clip_.prompt, "a prompt"); !s) return s;
    Clip c = clip_;
    nextIdBefore_ = doc.nextId;
    if (c.versions.empty()) {
        c.versions.emplace_back();
        c.versions[0].id = 0;
        c.currentVersion = 0;
    }
    if (Status s = assignFreshIds(doc, c); !s) {
        doc.nextId = nextIdBefore_;
        return s;
    }
    created_ = c.id;
    doc.clips.push_back(std::move(c));
    return Status::ok();
}
void InsertClip::undo(Document& doc) {
    eraseClip(doc, created_);
    doc.nextId = nextIdBefore_;
}

Status RemoveClip::apply(Document& doc) {
    index_ = clipIndex(doc, clip_);
    if (index_ == doc.clips.size()) return noClip(clip_);
    removed_ = std::move(doc.clips[index_]);
    doc.clips.erase(doc.clips.begin() + static_cast<std::ptrdiff_t>(index_));
    return Status::ok();
}
void RemoveClip::undo(Document& doc) {
    if (!removed_) return;
    doc.clips.insert(doc.clips.begin() + static_cast<std::ptrdiff_t>(std::min(index_, doc.clips.size())),
                     std::move(*removed_));
    removed_.reset();
}

Status MoveClip::apply(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    if (Status s = checkStart(start_); !s) return s;
    if (lane_ != kNoId && !doc.lane(lane_)) return noLane(lane_);
    oldStart_ = c->start;
    oldLane_ = c->lane;
    c->start = start_;
    if (lane_ != kNoId) c->lane = lane_;
    return Status::ok();
}
void MoveClip::undo(Document& doc) {
    if (Clip* c = doc.clip(clip_)) {
        c->start = oldStart_;
        c->lane = oldLane_;
    }
}
bool MoveClip::mergeWith(const Command& next) {
    auto* n = dynamic_cast<const MoveClip*>(&next);
    if (!n || n->clip_ != clip_) return false;
    start_ = n->start_;
    if (n->lane_ != kNoId) lane_ = n->lane_;
    return true;
}

Status ResizeClip::apply(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    if (!std::isfinite(time_)) return Status::error("a clip edge must be at a finite time");
    double start = c->start, duration = c->duration;
    if (edge_ == Edge::Start) {
        start = time_;
        duration = c->end() - time_;
    } else {
        duration = time_ - c->start;
    }
    if (Status s = checkStart(start); !s) return s;
    if (Status s = checkDuration(duration); !s) return s;
    oldStart_ = c->start;
    oldDuration_ = c->duration;
    c->start = start;
    c->duration = duration;
    return Status::ok();
}
void ResizeClip::undo(Document& doc) {
    if (Clip* c = doc.clip(clip_)) {
        c->start = oldStart_;
        c->duration = oldDuration_;
    }
}
bool ResizeClip::mergeWith(const Command& next) {
    auto* n = dynamic_cast<const ResizeClip*>(&next);
    if (!n || n->clip_ != clip_ || n->edge_ != edge_) return false;
    time_ = n->time_;
    return true;
}

namespace {
// Reads or writes the field `f` of a clip through a ClipValue.
void copyField(ClipField f, const Clip& c, ClipValue& v) {
    switch (f) {
        case ClipField::Prompt: v.prompt = c.prompt; break;
        case ClipField::Parts: v.parts = c.partsOverride; break;
        case ClipField::Seed: v.seed = c.seed; break;
        case ClipField::TransitionIn: v.number = c.transitionIn; break;
        case ClipField::BlendOverlap: v.number = c.blendOverlap; break;
        case ClipField::Speed: v.number = c.speed; break;
        case ClipField::Repeat: v.repeat = c.repeat; break;
        case ClipField::Mute: v.mute = c.mute; break;
        case ClipField::Model: v.model = c.model; break;
        case ClipField::Extend: v.extend = c.extend; break;
        case ClipField::ExtendBefore: v.extendBefore = c.extendBefore; break;
        case ClipField::Name: v.name = c.name; break;
    }
}
void storeField(ClipField f, const ClipValue& v, Clip& c) {
    switch (f) {
        case ClipField::Prompt: c.prompt = v.prompt; break;
        case ClipField::Parts: c.partsOverride = v.parts; break;
        case ClipField::Seed: c.seed = v.seed; break;
        case ClipField::TransitionIn: c.transitionIn = v.number; break;
        case ClipField::BlendOverlap: c.blendOverlap = v.number; break;
        case ClipField::Speed: c.speed = v.number; break;
        case ClipField::Repeat: c.repeat = v.repeat; break;
        case ClipField::Mute: c.mute = v.mute; break;
        case ClipField::Model: c.model = v.model; break;
        case ClipField::Extend: c.extend = v.extend; break;
        case ClipField::ExtendBefore: c.extendBefore = v.extendBefore; break;
        case ClipField::Name: c.name = v.name; break;
    }
}
Status checkRange(double x, double lo, double hi, const char* what) {
    if (!std::isfinite(x) || x < lo || x > hi)
        return Status::error(std::string(what) + " must be between " + formatNumber(lo) + " and " + formatNumber(hi) + " (got " + formatNumber(x) + ")");
    return Status::ok();
}
Status checkField(ClipField f, const ClipValue& v) {
    switch (f) {
        case ClipField::Prompt: return checkText(v.prompt, "a prompt");
        case ClipField::Name: return v.name.size() > 200 ? Status::error("a clip name is at most 200 characters") : Status::ok();
        case ClipField::Parts:
            if (v.parts && (*v.parts & ~kAllParts))
                return Status::error("the parts override names an unknown part (bits outside the 7 parts)");
            if (v.parts && *v.parts == 0) return Status::error("a parts override needs at least one part");
            return Status::ok();
        case ClipField::TransitionIn: return checkRange(v.number, 0.0, kMaxTransitionIn, "the transition-in (s)");
        case ClipField::BlendOverlap: return checkRange(v.number, 0.0, kMaxBlendOverlap, "the blend overlap (s)");
        case ClipField::Speed: return checkRange(v.number, kMinSpeed, kMaxSpeed, "the speed");
        case ClipField::Repeat: return checkRange(v.repeat, 1, kMaxRepeat, "the repeat count");
        case ClipField::Model:
            if (v.model.size() > 64) return Status::error(Code::InvalidArgument, "a model name is at most 64 characters");
            for (char ch : v.model)
                if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
                    return Status::error(Code::InvalidArgument, "a model name has only letters, digits, '_', '-' and '.'");
            return Status::ok();
        case ClipField::Seed:
        case ClipField::Mute: return Status::ok();
        case ClipField::Extend:
            return extendName(v.extend) == std::string("auto") && v.extend != Extend::Auto ? Status::error("unknown extend mode") : Status::ok();
        case ClipField::ExtendBefore:
            return extendBeforeName(v.extendBefore) == std::string("auto") && v.extendBefore != ExtendBefore::Auto
                       ? Status::error("unknown hold-before mode")
                       : Status::ok();
    }
    return Status::ok();
}
}  // namespace

Status SetClipField::apply(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    if (Status s = checkField(field_, value_); !s) return s;
    copyField(field_, *c, old_);
    storeField(field_, value_, *c);
    return Status::ok();
}
void SetClipField::undo(Document& doc) {
    if (Clip* c = doc.clip(clip_)) storeField(field_, old_, *c);
}
bool SetClipField::mergeWith(const Command& next) {
    auto* n = dynamic_cast<const SetClipField*>(&next);
    if (!n || n->clip_ != clip_ || n->field_ != field_) return false;
    value_ = n->value_;
    return true;
}
std::string SetClipField::label() const {
    switch (field_) {
        case ClipField::Prompt: return "Set prompt";
        case ClipField::Parts: return value_.parts ? "Set parts" : "Clear parts override";
        case ClipField::Seed: return "Set seed";
        case ClipField::TransitionIn: return "Set transition";
        case ClipField::BlendOverlap: return "Set blend overlap";
        case ClipField::Speed: return "Set speed";
        case ClipField::Repeat: return "Set repeat";
        case ClipField::Mute: return value_.mute ? "Mute clip" : "Unmute clip";
        case ClipField::Model: return "Set model";
        case ClipField::Extend: return "Set hold after end";
        case ClipField::ExtendBefore: return "Set hold before start";
        case ClipField::Name: return value_.name.empty() ? "Clear clip name" : "Rename clip";
    }
    return "Set clip field";
}

CommandPtr setPrompt(ClipId clip, std::string prompt) {
    ClipValue v;
    v.prompt = std::move(prompt);
    return std::make_unique<SetClipField>(clip, ClipField::Prompt, std::move(v));
}
CommandPtr setPartsOverride(ClipId clip, std::optional<PartSet> parts) {
    ClipValue v;
    v.parts = parts;
    return std::make_unique<SetClipField>(clip, ClipField::Parts, std::move(v));
}
CommandPtr setClipModel(ClipId clip, std::string model) {
    ClipValue v;
    v.model = std::move(model);
    return std::make_unique<SetClipField>(clip, ClipField::Model, std::move(v));
}
CommandPtr setSeed(ClipId clip, uint32_t seed) {
    ClipValue v;
    v.seed = seed;
    return std::make_unique<SetClipField>(clip, ClipField::Seed, std::move(v));
}
CommandPtr setTransitionIn(ClipId clip, double seconds) {
    ClipValue v;
    v.number = seconds;
    return std::make_unique<SetClipField>(clip, ClipField::TransitionIn, std::move(v));
}
CommandPtr setBlendOverlap(ClipId clip, double seconds) {
    ClipValue v;
    v.number = seconds;
    return std::make_unique<SetClipField>(clip, ClipField::BlendOverlap, std::move(v));
}
CommandPtr setSpeed(ClipId clip, double speed) {
    ClipValue v;
    v.number = speed;
    return std::make_unique<SetClipField>(clip, ClipField::Speed, std::move(v));
}
CommandPtr setClipName(ClipId clip, std::string name) {
    ClipValue v;
    v.name = std::move(name);
    return std::make_unique<SetClipField>(clip, ClipField::Name, std::move(v));
}
CommandPtr setClipExtend(ClipId clip, Extend extend) {
    ClipValue v;
    v.extend = extend;
    return std::make_unique<SetClipField>(clip, ClipField::Extend, v);
}
CommandPtr setClipExtendBefore(ClipId clip, ExtendBefore before) {
    ClipValue v;
    v.extendBefore = before;
    return std::make_unique<SetClipField>(clip, ClipField::ExtendBefore, v);
}

CommandPtr setRepeat(ClipId clip, int repeat) {
    ClipValue v;
    v.repeat = repeat;
    return std::make_unique<SetClipField>(clip, ClipField::Repeat, std::move(v));
}
CommandPtr setClipMute(ClipId clip, bool mute) {
    ClipValue v;
    v.mute = mute;
    return std::make_unique<SetClipField>(clip, ClipField::Mute, std::move(v));
}

Status SplitClip::apply(Document& doc) {
    size_t i = clipIndex(doc, clip_);
    if (i == doc.clips.size()) return noClip(clip_);
    const Clip& c = doc.clips[i];
    if (!std::isfinite(time_)) return Status::error("the split time must be finite");
    if (time_ - c.start < kMinClipDuration - kTimeEpsilon || c.end() - time_ < kMinClipDuration - kTimeEpsilon)
        return Status::error("split at " + formatNumber(time_) + " s: the time must lie inside the clip (" + formatNumber(c.start) + "–" +
                             formatNumber(c.end()) + " s), at least one frame from either end");
    Clip right = c;
    nextIdBefore_ = doc.nextId;
    if (Status s = assignFreshIds(doc, right); !s) {
        doc.nextId = nextIdBefore_;
        return Status::error("cannot split: " + s.message());
    }
    right.start = time_;
    right.duration = c.end() - time_;
    oldDuration_ = c.duration;
    doc.clips[i].duration = time_ - c.start;
    created_ = right.id;
    doc.clips.insert(doc.clips.begin() + static_cast<std::ptrdiff_t>(i + 1), std::move(right));
    return Status::ok();
}
void SplitClip::undo(Document& doc) {
    eraseClip(doc, created_);
    if (Clip* c = doc.clip(clip_)) c->duration = oldDuration_;
    doc.nextId = nextIdBefore_;
}

Status DuplicateClip::apply(Document& doc) {
    const Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    if (lane_ != kNoId && !doc.lane(lane_)) return noLane(lane_);
    Clip copy = *c;
    if (start_ >= 0.0 || !std::isfinite(start_)) {
        if (Status s = checkStart(start_); !s) return s;
        copy.start = start_;
    } else {
        copy.start = c->end();
    }
    if (lane_ != kNoId) copy.lane = lane_;
    nextIdBefore_ = doc.nextId;
    if (Status s = assignFreshIds(doc, copy); !s) {
        doc.nextId = nextIdBefore_;
        return Status::error("cannot duplicate: " + s.message());
    }
    created_ = copy.id;
    doc.clips.push_back(std::move(copy));
    return Status::ok();
}
void DuplicateClip::undo(Document& doc) {
    eraseClip(doc, created_);
    doc.nextId = nextIdBefore_;
}

// ---- versions ---------------------------------------------------------------------------------

Status AddVersion::apply(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    if (isBlank(text_)) return Status::error("an edit needs some text");
    if (Status s = checkText(text_, "an edit text"); !s) return s;
    if (!std::isfinite(strength_) || strength_ < kMinEditStrength || strength_ > kMaxEditStrength)
        return Status::error("the edit strength must be between " + formatNumber(kMinEditStrength) + " and " + formatNumber(kMaxEditStrength));
    if (!c->current()) return Status::error(describeClip(*c) + " has no current version to edit");
    nextIdBefore_ = doc.nextId;
    oldCurrent_ = c->currentVersion;
    Version v;
    v.id = doc.newId();
    v.parent = c->currentVersion;
    v.editText = text_;
    v.editStrength = strength_;
    c->versions.push_back(std::move(v));
    c->currentVersion = c->versions.back().id;
    created_ = c->currentVersion;
    return Status::ok();
}
void AddVersion::undo(Document& doc) {
    if (Clip* c = doc.clip(clip_)) {
        std::erase_if(c->versions, [&](const Version& v) { return v.id == created_; });
        c->currentVersion = oldCurrent_;
    }
    doc.nextId = nextIdBefore_;
}

Status SetMarkers::apply(Document& doc) {
    for (const auto& m : markers_) {
        if (!std::isfinite(m.time) || m.time < 0) return Status::error("a marker time must be a number >= 0");
        if (Status s = checkText(m.name, "a marker name"); !s) return s;
    }
    old_ = doc.markers;
    doc.markers = markers_;
    std::stable_sort(doc.markers.begin(), doc.markers.end(), [](const Marker& a, const Marker& b) { return a.time < b.time; });
    return Status::ok();
}
void SetMarkers::undo(Document& doc) { doc.markers = old_; }

Status SetPlaybackRange::apply(Document& doc) {
    if (!std::isfinite(in_) || !std::isfinite(out_)) return Status::error("a playback range needs finite times");
    oldIn_ = doc.rangeIn;
    oldOut_ = doc.rangeOut;
    doc.rangeIn = in_ < 0 ? -1.0 : in_;
    doc.rangeOut = out_ < 0 ? -1.0 : out_;
    return Status::ok();
}
void SetPlaybackRange::undo(Document& doc) {
    doc.rangeIn = oldIn_;
    doc.rangeOut = oldOut_;
}

Status AddBakedVersion::apply(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    if (!source_ || source_->numFrames() == 0) return Status::error("there is no motion to bake");
    if (Status s = source_->validate(); !s) return Status::error("the baked motion is unusable: " + s.message());
    if (!c->current()) return Status::error(describeClip(*c) + " has no current version");
    nextIdBefore_ = doc.nextId;
    oldCurrent_ = c->currentVersion;
    Version v;
    v.id = doc.newId();
    v.parent = c->currentVersion;
    v.source = source_;
    c->versions.push_back(std::move(v));
    c->currentVersion = created_ = c->versions.back().id;
    return Status::ok();
}
void AddBakedVersion::undo(Document& doc) {
    if (Clip* c = doc.clip(clip_)) {
        std::erase_if(c->versions, [&](const Version& v) { return v.id == created_; });
        c->currentVersion = oldCurrent_;
    }
    doc.nextId = nextIdBefore_;
}

Status ChangePrompt::apply(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    if (Status s = checkText(prompt_, "a prompt"); !s) return s;
    if (!c->current()) return Status::error(describeClip(*c) + " has no current version");
    before_ = *c;
    nextIdBefore_ = doc.nextId;
    created_ = kNoId;
    const bool firstPrompt = isBlank(c->prompt) && c->versions.size() == 1 && !c->versions.front().source;
    if (firstPrompt || prompt_ == c->prompt) {
        c->prompt = prompt_;
        if (!c->versions.front().prompt.empty()) c->versions.front().prompt = prompt_;
        return Status::ok();
    }
    if (c->versions.front().prompt.empty()) c->versions.front().prompt = c->prompt;
    Version v;
    v.id = doc.newId();
    v.parent = c->currentVersion;
    v.prompt = prompt_;
    c->versions.push_back(std::move(v));
    c->currentVersion = c->versions.back().id;
    c->prompt = prompt_;
    created_ = c->currentVersion;
    return Status::ok();
}
void ChangePrompt::undo(Document& doc) {
    if (Clip* c = doc.clip(clip_); c && before_) *c = *before_;
    doc.nextId = nextIdBefore_;
}

Status SetCurrentVersion::apply(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    if (!c->version(version_))
        return Status::error(describeClip(*c) + " has no version " + std::to_string(version_));
    old_ = c->currentVersion;
    oldPrompt_ = c->prompt;
    c->currentVersion = version_;
    c->prompt = c->promptOf(version_);
    return Status::ok();
}
void SetCurrentVersion::undo(Document& doc) {
    if (Clip* c = doc.clip(clip_)) {
        c->currentVersion = old_;
        c->prompt = oldPrompt_;
    }
}
bool SetCurrentVersion::mergeWith(const Command& next) {
    auto* n = dynamic_cast<const SetCurrentVersion*>(&next);
    if (!n || n->clip_ != clip_) return false;
    version_ = n->version_;
    return true;
}

Status DeleteVersion::apply(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c) return noClip(clip_);
    size_t i = 0;
    while (i < c->versions.size() && c->versions[i].id != version_) ++i;
    if (i == c->versions.size()) return Status::error(describeClip(*c) + " has no version " + std::to_string(version_));
    if (c->versions[i].parent == kNoId) return Status::error("the root version of a clip cannot be deleted");
    index_ = i;
    removed_ = c->versions[i];
    oldCurrent_ = c->currentVersion;
    reparented_.clear();
    // Children of a re-prompt or a bake keep what they were made from: they take over its
    // prompt (or baked source), so they never silently move onto the parent's prompt.
    const bool startsChain = !removed_->prompt.empty() || removed_->source;
    for (auto& v : c->versions)
        if (v.parent == version_) {
            reparented_.push_back(v);
            v.parent = removed_->parent;
            if (startsChain && v.prompt.empty() && !v.source) {
                v.prompt = removed_->prompt;
                v.source = removed_->source;
            }
        }
    if (c->currentVersion == version_) c->currentVersion = removed_->parent;
    c->versions.erase(c->versions.begin() + static_cast<std::ptrdiff_t>(i));
    return Status::ok();
}
void DeleteVersion::undo(Document& doc) {
    Clip* c = doc.clip(clip_);
    if (!c || !removed_) return;
    for (auto& v : c->versions)
        for (const Version& before : reparented_)
            if (v.id == before.id) v = before;
    c->versions.insert(c->versions.begin() + static_cast<std::ptrdiff_t>(std::min(index_, c->versions.size())),
                       std::move(*removed_));
    removed_.reset();
    c->currentVersion = oldCurrent_;
}

// ---- history ----------------------------------------------------------------------------------

Status History::execute(CommandPtr cmd) {
    if (!cmd) return Status::error("no command");
    Status s = cmd->apply(*doc_);
    if (!s) return s;
    ++revision_;
    redo_.clear();
    if (group_) {
        if (!(cmd->mergeId() != 0 && group_->mergeWith(*cmd))) group_->addApplied(std::move(cmd));
        return Status::ok();
    }
    if (mergeOpen_ && cmd->mergeId() != 0 && !undo_.empty() && undo_.back()->mergeId() == cmd->mergeId()) {
        Command& top = *undo_.back();
        if (top.mergeWith(*cmd)) return Status::ok();
        auto* compound = dynamic_cast<CompoundCommand*>(&top);
        if (!compound) {
            auto wrap = std::make_unique<CompoundCommand>(top.label());
            wrap->setMergeId(top.mergeId());
            wrap->addApplied(std::move(undo_.back()));
            undo_.back() = std::move(wrap);
            compound = static_cast<CompoundCommand*>(undo_.back().get());
        }
        compound->addApplied(std::move(cmd));
        return Status::ok();
    }
    push(std::move(cmd));
    mergeOpen_ = true;
    return Status::ok();
}

void History::push(CommandPtr cmd) {
    undo_.push_back(std::move(cmd));
    if (undo_.size() > limit_) undo_.erase(undo_.begin(), undo_.begin() + static_cast<std::ptrdiff_t>(undo_.size() - limit_));
}

bool History::undo() {
    closeGroup();
    mergeOpen_ = false;
    if (undo_.empty()) return false;
    CommandPtr cmd = std::move(undo_.back());
    undo_.pop_back();
    cmd->undo(*doc_);
    redo_.push_back(std::move(cmd));
    ++revision_;
    return true;
}

bool History::redo() {
    closeGroup();
    mergeOpen_ = false;
    if (redo_.empty()) return false;
    CommandPtr cmd = std::move(redo_.back());
    redo_.pop_back();
    if (!cmd->apply(*doc_)) {  // cannot happen when every change went through this History
        redo_.clear();
        return false;
    }
    push(std::move(cmd));
    ++revision_;
    return true;
}

std::string History::undoLabel() const {
    if (group_ && !group_->empty()) return group_->label();
    return undo_.empty() ? std::string() : undo_.back()->label();
}
std::string History::redoLabel() const { return redo_.empty() ? std::string() : redo_.back()->label(); }
std::vector<std::string> History::undoLabels() const {
    std::vector<std::string> out;
    for (const auto& c : undo_) out.push_back(c->label());
    if (group_ && !group_->empty()) out.push_back(group_->label());
    return out;
}
std::vector<std::string> History::redoLabels() const {
    std::vector<std::string> out;
    for (size_t i = redo_.size(); i-- > 0;) out.push_back(redo_[i]->label());
    return out;
}

void History::beginGroup(std::string label) {
    if (groupDepth_++ == 0) group_ = std::make_unique<CompoundCommand>(std::move(label));
}
void History::endGroup() {
    if (groupDepth_ == 0) return;
    if (--groupDepth_ == 0) closeGroup();
}
void History::closeGroup() {
    groupDepth_ = 0;
    if (!group_) return;
    std::unique_ptr<CompoundCommand> g = std::move(group_);
    if (!g->empty()) {
        push(std::move(g));
        mergeOpen_ = false;
    }
}

void History::clear() {
    undo_.clear();
    redo_.clear();
    group_.reset();
    groupDepth_ = 0;
    mergeOpen_ = false;
}

}  // namespace mar::timeline
