// validate(): names every rule a timeline document breaks (DESIGN §6), so the UI and
// `marionette validate` can show them. A document with issues is still a document: it loads,
// edits and saves; errors mean the composer cannot (or should not) evaluate it as it is.
//
// Rules (stable ids; E = error, W = warning):
//   not-finite           E  a NaN/inf time, duration, speed, blend, transition, fps or edit strength
//   bad-fps              E  document fps <= 0 or > 1000
//   bad-id               E  a lane, clip or version id < 0
//   duplicate-id         E  an id used twice (lanes, clips and versions share one id space)
//   bad-next-id          E  Document::nextId <= an id in use (new ids would collide)
//   unknown-lane         E  a clip on a lane that does not exist
//   negative-start       E  clip start < 0
//   non-positive-duration E clip duration <= 0
//   overlap-on-lane      E  two clips on one lane overlap in time (lanes are sequential, TEACH)
//   unknown-part         E  a parts override with bits outside kAllParts
//   empty-parts          W  a parts override with no part (the clip drives nothing)
//   empty-prompt         E  blank prompt on a generated clip (a clip whose root version has an
//                           imported source motion needs no prompt)
//   bad-speed            E  speed outside [kMinSpeed, kMaxSpeed]
//   bad-repeat           E  repeat outside [1, kMaxRepeat]
//   bad-transition       E  transition-in < 0 or longer than the clip
//   bad-blend            E  blend overlap < 0 or > kMaxBlendOverlap; W when longer than the clip
//   bad-version-tree     E  no versions, root not first or not unique, a missing parent, a cycle,
//                           or the current version not found
//   bad-strength         E  edit strength outside [kMinEditStrength, kMaxEditStrength]
//   empty-edit           W  a non-root version without edit text
//   bad-source           E  an imported source motion that fails Motion::validate()
//   duplicate-lane-order W  two lanes with the same display order
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/timeline/document.h"

namespace mar::timeline {

constexpr double kMinSpeed = 0.1;
constexpr double kMaxSpeed = 10.0;
constexpr int kMaxRepeat = 100;
constexpr double kMaxBlendOverlap = 5.0;      // seconds
constexpr double kMaxTransitionIn = 10.0;     // seconds (commands reject longer)
constexpr float kMinEditStrength = 0.0f;
constexpr float kMaxEditStrength = 2.0f;
constexpr double kMinClipDuration = 1.0 / 30.0; // seconds: commands keep clips at least one frame long
constexpr size_t kMaxTextLength = 100'000;      // prompts, edit texts, names (chars)
constexpr double kTimeEpsilon = 1e-9;         // clips touching within this do not overlap

struct Issue {
    std::string rule;     // stable id, see the table above
    std::string message;  // one human line naming the clip/lane by id and name/prompt
    ClipId clip = kNoId;
    LaneId lane = kNoId;
    bool error = true;    // false: a warning
    bool operator==(const Issue&) const = default;
};

std::vector<Issue> validate(const Document& doc);
bool hasErrors(const std::vector<Issue>& issues);
// True when the issues contain the rule (tests, UI badges).
bool hasRule(const std::vector<Issue>& issues, const std::string& rule);

// "clip 12 \"walk forward\"", "lane 3 \"Lane 1\"" (prompts longer than 40 chars are shortened).
std::string describeClip(const Clip& c);
std::string describeLane(const Lane& l);

}  // namespace mar::timeline
