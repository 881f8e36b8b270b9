// Whole-body and lower-body actions: sitting, squatting, kneeling, kicks, floor work.
#include "core/synth/synth.h"

namespace mar::synth {
void registerLowerBody(std::vector<std::pair<std::string, Generator>>&) {}
}  // namespace mar::synth
