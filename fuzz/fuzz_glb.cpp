// .glb bytes -> readGlbFromMemory (header, chunks, accessors, skin mapping, animation sampling)
// -> Motion::validate.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/io/gltf_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (auto m = mar::readGlbFromMemory(std::span<const uint8_t>(data, size))) (void)m.value().validate();
    return 0;
}
