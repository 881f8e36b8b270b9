// `marionette bench --character` (bench/bench_character.cpp): the user's-character pipeline on a
// 60 s clip and a 65-bone Mixamo-named character (body + 40 finger joints, ~10k skinned vertices)
// made here: read, retarget (with and without foot IK), glb export, bvh export.
#pragma once

namespace mar::app {
int runCharacterBench(int reps);
}  // namespace mar::app
