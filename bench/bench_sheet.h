// `marionette bench --sheet [--peer]` (bench/bench_sheet.cpp): a 12-frame 480x270 contact sheet of
// a 5 s clip as a user renders it (the whole command: start-up, body, GL, PNG), wall time and peak
// memory; with --peer, Blender (when installed) renders the same frames of our glb headlessly with
// its workbench engine in the same run, and the ratio is printed.
#pragma once

namespace mar::app {
struct GoalTable;
// Adds its figures to `goals` when given.
int runSheetBench(bool peer, int reps, GoalTable* goals = nullptr);
}  // namespace mar::app
