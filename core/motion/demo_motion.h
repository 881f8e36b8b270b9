// A hand-authored test motion (no text involved): the mannequin steps in place, swings its
// arms and waves. Used by the viewer before any prompt is typed and by the headless demo.
#pragma once
#include "core/motion/motion.h"

namespace mar {
// `seconds` long (clamped to [0.1, 600]) at 30 fps, looping seamlessly every 4 s.
Motion demoMotion(float seconds = 4.0f);
}  // namespace mar
