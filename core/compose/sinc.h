// SINC composition in space (DESIGN §4.4): stitching simultaneous actions by body parts.
#pragma once
#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace mar::compose {

struct PartMotion {
    const Motion* motion = nullptr;
    PartSet parts = 0;
    std::string label;   // for conflict reports (clip name, action id)
};

struct Conflict {
    std::string winner, loser;
    PartSet parts = 0;   // parts the loser wanted but did not get
};

struct StitchResult {
    Motion motion;
    std::vector<PartSet> owned;          // per input: the parts it ended up supplying
    std::vector<Conflict> conflicts;
};

// Two motions, the SINC rules: B is the one with no more parts; trimmed to the shorter; if B
// involves a leg or the root, B supplies both legs, the root rotation and the translation,
// otherwise A does; A supplies every part B does not; B's parts overwrite A's.
StitchResult stitchPair(const PartMotion& a, const PartMotion& b);

// Any number of simultaneous motions: the base is the one with legs or root (else the most
// parts) and owns every part; the others, in decreasing part count, take their parts, so the
// one with fewer parts wins a conflict. Conflicts are reported, never silent.
StitchResult stitchAll(const std::vector<PartMotion>& inputs);

// Part ownership only (no motion data), shared with the timeline composer: index of the
// owner of each part, -1 when no input claims it (the base then supplies it).
std::array<int, kNumParts> assignParts(const std::vector<PartSet>& parts, std::vector<Conflict>* conflicts = nullptr,
                                       const std::vector<std::string>* labels = nullptr);

}  // namespace mar::compose
