// Upper-body actions: gestures, reaches, head and torso movements.
#include "core/synth/synth.h"

namespace mar::synth {
void registerUpperBody(std::vector<std::pair<std::string, Generator>>&) {}
}  // namespace mar::synth
