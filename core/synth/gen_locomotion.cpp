// Locomotion and dynamic actions: idle, gait (walk/run/...), turns, steps, jumps, hops.
#include "core/synth/synth.h"

namespace mar::synth {
void registerLocomotion(std::vector<std::pair<std::string, Generator>>&) {}
}  // namespace mar::synth
