// Small file helpers shared by the writers and readers.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/util/result.h"

namespace mar {

// Writes `data` to a temporary file beside `path` and renames it over `path`, so a failure or a
// crash mid-write leaves any previous file intact. The folder must exist.
Status writeFileAtomic(const std::filesystem::path& path, std::string_view data);

// Reads a whole file as bytes. Fails with "cannot read PATH: reason" for missing files,
// folders, files larger than `maxBytes` and short reads.
Result<std::string> readFileText(const std::filesystem::path& path, uintmax_t maxBytes);

// Rejects JSON text nesting deeper than `maxDepth` arrays/objects in one linear scan, before a
// parser builds a DOM (a hostile file of a million '[' must not cost a million nodes).
// `what` names the document in the message ("motion JSON", "project file").
Status checkJsonDepth(std::string_view text, int maxDepth, const std::string& what);

}  // namespace mar
