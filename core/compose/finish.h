// The timeline composer's last stage, kept between calls so a small change costs only its span:
// sign continuity (sanitize), foot contacts, foot locking near handovers, the ground clamp and
// the final contacts. Each stage keeps its previous output; a call compares its input with the
// last one frame by frame and recomputes only the frames a change can reach:
//   sanitize   sequential: from a changed frame until the output meets the previous one again;
//   contacts   a flag depends on the frames 3 either side (speed, then the 3-frame minimum);
//   foot lock  a pin holds over a whole contact interval: recomputed between "clean" frames
//              (5 frames without contact on either foot and without change), where no
//              interval or blend-out crosses;
//   clamp      per frame.
// The result is bit-identical to running the stages over the whole motion (`finishMotion`).
#pragma once
#include <cstdint>
#include <vector>

#include "core/motion/motion.h"

namespace mar::compose {

struct FinishOptions {
    bool footLock = true;
    bool groundClamp = true;
    bool operator==(const FinishOptions&) const = default;
};

// The whole-motion reference: sanitize, contacts, lockFeet(4 blend frames, only `near` frames),
// clampToGround, contacts again.
// `floor` (optional, one height per frame): the ground the clamp keeps the soles above, lower
// than 0 where an action stands on its own ground (stair treads); absent = y = 0 everywhere.
Motion finishMotion(std::vector<Pose> frames, const std::vector<uint8_t>& near, const FinishOptions& opt,
                    const std::vector<float>* floor = nullptr);

class IncrementalFinish {
public:
    // Same result as finishMotion(frames, near, opt); `frames` and `near` have one entry per frame.
    // `frames` is kept as the next call's reference input: pass it by move where the caller is done with it.
    const Motion& run(std::vector<Pose> frames, const std::vector<uint8_t>& near, const FinishOptions& opt,
                      const std::vector<float>* floor = nullptr);
    void clear() { valid_ = false; }
    // The last call's input frames (null before the first call or after clear()).
    const std::vector<Pose>* lastInput() const { return valid_ ? &in_ : nullptr; }
    const Motion& output() const { return out_; }  // the last call's result
    int lastRecomputed() const { return recomputed_; }  // frames foot-locked by the last run (statistics)

private:
    bool valid_ = false;
    FinishOptions opt_;
    std::vector<Pose> in_;                 // the last input
    std::vector<uint8_t> near_;
    std::vector<float> floor_;             // the clamp's floor per frame (0 where none was given)
    std::vector<Pose> sane_;               // after sanitize
    std::vector<FootContact> contacts_;    // of sane_
    Motion out_;                           // locked and clamped frames, final contacts
    int recomputed_ = 0;
};

}  // namespace mar::compose
