// Project files (DESIGN §4.7): a timeline Document as JSON, written atomically, read defensively,
// with migrations from older format versions.
//
// Layout (format_version 2, current). Times in seconds; ids are the document's stable ids:
//   {"format":"marionette-project", "format_version":2, "name":"...", "fps":30, "next_id":12,
//    "lanes":[{"id":1, "name":"Lane 1", "color":"#4C8BF5FF", "mute":false, "solo":false, "order":0}, ...],
//    "clips":[{"id":2, "lane":1, "start":0, "duration":3, "prompt":"walk forward",
//              "parts":null | ["left_arm","right_arm",...],   (null = parts from the text)
//              "seed":1, "transition_in":0.2667, "blend_overlap":0.5, "speed":1, "repeat":1,
//              "mute":false, "current_version":3,
//              "versions":[{"id":3, "parent":null, "edit":"", "strength":1,
//                           "source":{motion JSON, core/io/motion_json.h, without "positions"}}, ...]}, ...]}
// One lane or clip per line, so that files diff well.
//
// format_version 1 (read only, migrated on load): no ids, no version trees, times in frames at
// 30 fps, clips nested in their lanes:
//   {"format":"marionette-project", "format_version":1, "name":"...",
//    "lanes":[{"name":"...", "color":<RGBA integer>, "muted":false,
//              "clips":[{"prompt":"...", "start_frame":0, "length_frames":90, "seed":7,
//                        "parts":"left_arm+right_arm" (optional), "muted":false}, ...]}, ...]}
// Migration assigns ids in file order (lane, then its clips, each clip then its root version),
// converts frames to seconds, and gives every clip one root version; other fields get defaults.
//
// Reading contract: the text must be a JSON object with "format":"marionette-project" and an
// integer "format_version" in [1, kProjectFormatVersion] (newer files are refused with a request
// to update). Nesting deeper than kMaxProjectDepth is refused before parsing; counts and string
// lengths are capped (below). Wrong types are errors naming the field path, e.g.
// "clips[3].duration must be a number (got a string)". Unknown fields are reported as warnings
// ("clips[0].colour: unknown field, ignored") and do not fail. A missing or too small "next_id"
// is repaired (with a warning). The loaded document is not validated: call validate() for rules.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline/document.h"
#include "core/util/result.h"

namespace mar::timeline {

constexpr int kProjectFormatVersion = 2;
constexpr size_t kMaxLanes = 1000;
constexpr size_t kMaxClips = 100'000;
constexpr size_t kMaxVersionsPerClip = 10'000;
constexpr size_t kMaxStringBytes = 100'000;      // any string field, in bytes of UTF-8
constexpr int kMaxProjectDepth = 64;             // nesting of [ and {; the format needs 9
constexpr std::uintmax_t kMaxProjectBytes = 1ull << 30;

// Serialises the document (format_version 2). Non-finite numbers are written as null, which
// reading rejects: saveProject refuses such documents.
std::string projectToJson(const Document& doc);

// Parses a project (any supported format_version). Warnings (unknown fields, repairs, migration)
// are appended to `warnings` when given.
Result<Document> projectFromJson(std::string_view text, std::vector<std::string>* warnings = nullptr);

// Test hook for saveProject: simulate a crash after writing this many bytes of the temporary
// file (the temporary is left behind as a real crash would leave it, the target is not touched).
struct SaveFaults {
    size_t crashAfterBytes = static_cast<size_t>(-1);
};

// Writes the project atomically: a temporary file in the same folder, fsync, rename over the
// target, fsync of the folder. Any failure leaves the previous file intact. Refuses documents
// with non-finite numbers or unusable source motions (they could not be read back).
Status saveProject(const Document& doc, const std::filesystem::path& path, const SaveFaults* faults = nullptr);
Result<Document> loadProject(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

}  // namespace mar::timeline
