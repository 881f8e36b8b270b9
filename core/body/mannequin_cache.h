// Where buildMannequin() keeps meshed bodies between runs. Meshing is deterministic, so a body is
// stored once per (skeleton, mesher source) and every later command reads it in a few milliseconds.
#pragma once
#include <optional>
#include <string>

#include "core/body/body_mesh.h"

namespace mar {

// The cache folder: $MARIONETTE_CACHE_DIR, else $XDG_CACHE_HOME/marionette, else ~/.cache/marionette.
// MARIONETTE_CACHE_DIR=none turns the disk cache off (an empty optional).
std::optional<std::string> mannequinCacheDir();

// The cache file name for `skel`: the mesher's source hash and the skeleton's offsets, hashed.
std::string mannequinCacheName(const Skeleton& skel);

// Binary form of a body: magic, version, counts, arrays, trailing checksum. Reading checks every
// size against the bytes present and validates the mesh, so a truncated or foreign file is refused.
std::string encodeBodyMesh(const BodyMesh& m);
std::optional<BodyMesh> decodeBodyMesh(const std::string& bytes);

}  // namespace mar
