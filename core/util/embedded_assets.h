// Files under assets/ (JSON vocabularies, action tables) compiled into the binary, so the
// program runs from any directory. Name = path relative to assets/, e.g. "text/vocabulary.json".
#pragma once

namespace mar {
// Returns the file's text, or nullptr when no such asset was embedded.
const char* embeddedAsset(const char* name);
}  // namespace mar
