// appendGltfAccessor (core/io/gltf_accessor): the one bufferView/accessor writer shared by the
// character glb export and the bench's character builder.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/io/gltf_accessor.h"
#include "core/io/tinygltf.h"

using namespace mar;

TEST_CASE("appended accessors are aligned views over their own bytes") {
    tinygltf::Model m;  // no buffer yet: the helper makes buffer 0
    const uint8_t three[3] = {7, 8, 9};
    int a0 = appendGltfAccessor(m, three, 3, 1, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
    const std::vector<float> f = {1.5f, -2.0f, 4.25f, 8.0f};
    int a1 = appendGltfAccessor(m, f.data(), f.size() * 4, 1, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT);
    REQUIRE(m.buffers.size() == 1);
    CHECK(a0 == 0);
    CHECK(a1 == 1);
    REQUIRE(m.accessors.size() == 2);
    REQUIRE(m.bufferViews.size() == 2);
    const auto& v1 = m.bufferViews[m.accessors[a1].bufferView];
    CHECK(v1.byteOffset == 4);  // padded from 3 to the next 4-byte boundary
    CHECK(v1.byteLength == 16);
    CHECK(m.buffers[0].data.size() == 20);
    CHECK(m.accessors[a1].componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
    CHECK(m.accessors[a1].type == TINYGLTF_TYPE_VEC4);
    CHECK(m.accessors[a1].count == 1);
    float back[4];
    std::memcpy(back, m.buffers[0].data.data() + v1.byteOffset, 16);
    CHECK(back[2] == 4.25f);
    CHECK(m.buffers[0].data[m.bufferViews[0].byteOffset + 1] == 8);
}
