// One helper for writing glTF models with tinygltf: raw data appended to buffer 0 as a new
// bufferView plus an accessor over it. Used by the character glb export and the bench's
// character builder, so both lay out their binary chunks the same way.
#pragma once
#include <cstddef>

namespace tinygltf {
class Model;
}

namespace mar {

// Appends `bytes` bytes of `data` to m.buffers[0] (padded to a 4-byte boundary first; the buffer
// is created when the model has none), adds a bufferView over them and an accessor of `count`
// elements of `type` (TINYGLTF_TYPE_*) and `componentType` (TINYGLTF_COMPONENT_TYPE_*).
// Returns the accessor's index; callers set minValues/maxValues where glTF asks for them.
int appendGltfAccessor(tinygltf::Model& m, const void* data, size_t bytes, size_t count, int type, int componentType);

}  // namespace mar
