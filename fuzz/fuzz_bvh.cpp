// BVH text -> parseBvh -> the SMPL conversion and the retargeter (what importBvhFile runs), plus
// the per-joint evaluation helpers on the first and last frames.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/bvh.h"
#include "core/io/bvh_retarget.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto clip = mar::parseBvh(text);
    if (!clip) return 0;
    const mar::BvhClip& c = clip.value();
    if (c.numFrames() > 0)
        for (int j = 0; j < static_cast<int>(c.skel.joints.size()); ++j) {
            (void)mar::bvhJointRotation(c, c.numFrames() - 1, j);
            (void)mar::bvhJointTranslation(c, 0, j);
        }
    (void)c.skel.restPositions();
    if (auto m = mar::bvhToMotion(c)) (void)m.value().validate();
    mar::RetargetReport report;
    if (auto m = mar::retargetBvh(c, {}, &report)) (void)m.value().validate();
    return 0;
}
