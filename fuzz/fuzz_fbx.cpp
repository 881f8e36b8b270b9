// Binary FBX bytes -> the strict decoder that tests/test_fbx.cpp reads the writer's output with
// (tests/fbx_decoder.h): records, properties, zlib arrays, footer.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fbx_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::vector<uint8_t> bytes(data, data + size);
    const mar::fbxtest::Decoded d = mar::fbxtest::decode(bytes);
    (void)d.find("Objects");
    return 0;
}
