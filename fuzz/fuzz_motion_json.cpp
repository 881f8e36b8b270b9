// Motion JSON -> motionFromJson -> Motion::validate, and a write/read round trip of what it read
// (a motion the reader accepts must be written in a form it accepts again).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/io/motion_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto m = mar::motionFromJson(std::string_view(reinterpret_cast<const char*>(data), size));
    if (!m) return 0;
    if (!m.value().validate()) return 0;
    auto again = mar::motionFromJson(mar::motionToJson(m.value()));
    if (!again || again.value().numFrames() != m.value().numFrames()) std::abort();
    return 0;
}
