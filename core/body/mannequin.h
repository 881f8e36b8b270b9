// The built-in mannequin (DESIGN §7): an artist's-mannequin body generated on the SMPL skeleton.
// A union of smooth implicit primitives per bone (ellipsoids, tapered round cones), blended with a
// polynomial smooth minimum, polygonised with surface nets, relaxed on the isosurface, and bound
// with skin weights derived from each bone's own primitives and smoothed over the surface.
#pragma once
#include "core/body/body_mesh.h"

namespace mar {

// Builds the mannequin for `skel`'s rest pose (T-pose, facing +Z, left = +X, Y up, metres).
// With defaultSkeleton() the body is ~1.75 m tall, soles at y ~ 0, about 10k vertices.
// Proportions scale with the skeleton's ankle-to-head height; the grid resolution scales too,
// so the vertex count stays in 5k..15k. The result is closed (watertight, manifold), triangles
// counter-clockwise seen from outside, at most 4 joint weights per vertex, normalised; left-side
// vertices never take weight from right-limb joints and vice versa. Deterministic.
// A skeleton with non-finite or degenerate offsets (no usable ankle-to-head height, or a body
// larger than 10 m) is not meshed: the default skeleton's mannequin is returned instead, and
// its `skeleton` field says so (it equals defaultSkeleton()).
//
// Meshing costs ~0.2 s, so buildMannequin() returns a copy kept in memory for the last skeleton and
// otherwise reads a disk cache keyed by the skeleton and the mesher's own source (mannequin_cache.h).
// meshMannequin() always meshes; the two are bit-identical.
BodyMesh buildMannequin(const Skeleton& skel = defaultSkeleton());
BodyMesh meshMannequin(const Skeleton& skel = defaultSkeleton());

}  // namespace mar
