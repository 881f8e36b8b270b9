// .npz (zip of .npy) and bare .npy bytes -> readNpzFromMemory / parseNpy, then every accessor on
// every member (C-order copy, numeric and string conversions), as the AMASS and SMPL readers use them.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/format/npz.h"

static void touch(const mar::NpyArray& a) {
    (void)a.shapeString();
    (void)a.cOrderData();
    if (a.isNumeric()) {
        (void)a.toFloats();
        (void)a.toDoubles();
        (void)a.toInts();
    } else {
        (void)a.asString();
        (void)a.asStrings();
    }
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::span<const uint8_t> bytes(data, size);
    if (auto z = mar::readNpzFromMemory(bytes))
        for (const auto& [name, a] : z.value()) touch(a);
    if (auto a = mar::parseNpy(bytes)) touch(a.value());
    return 0;
}
