#include "core/io/tinygltf.h"

#include "core/io/gltf_accessor.h"

namespace mar {

int appendGltfAccessor(tinygltf::Model& m, const void* data, size_t bytes, size_t count, int type, int componentType) {
    if (m.buffers.empty()) m.buffers.emplace_back();
    auto& bin = m.buffers[0].data;
    while (bin.size() % 4) bin.push_back(0);  // accessors must be aligned to their component size
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = bin.size();
    v.byteLength = bytes;
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + bytes);
    m.bufferViews.push_back(v);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
    a.componentType = componentType;
    a.type = type;
    a.count = count;
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size()) - 1;
}

}  // namespace mar
