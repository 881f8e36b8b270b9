// ASF + AMC text -> parseAsf, parseAmc, asfAmcToBvhClip and the retargeter (importAsfAmc's path).
// Input: the ASF, then a line "#AMC" and the AMC ('#' starts a comment in both formats, so a
// seed is also two readable files pasted together). Without the separator only the ASF is parsed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/asf_amc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    constexpr std::string_view kSep = "\n#AMC\n";
    const size_t cut = text.find(kSep);
    auto asf = mar::parseAsf(text.substr(0, cut));
    if (!asf || cut == std::string_view::npos) return 0;
    auto amc = mar::parseAmc(text.substr(cut + kSep.size()), asf.value());
    if (!amc) return 0;
    auto clip = mar::asfAmcToBvhClip(asf.value(), amc.value());
    if (!clip) return 0;
    if (auto m = mar::retargetBvh(clip.value())) (void)m.value().validate();
    return 0;
}
