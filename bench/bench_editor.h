// `marionette bench --editor` (bench/bench_editor.cpp): UI frame time median/p95 at 1280x720
// with a 4-lane 60 s project, time from typing a prompt to seeing its motion, peak memory.
#pragma once
#include "core/timeline/document.h"

namespace mar::app {
// Prints the figures; returns 0, or 1 with a one-line reason when no OSMesa context starts or
// the composition times out.
int runEditorBench();
// `bench --editor-memory`: the editor (headless harness, 1280x720, OSMesa) with `doc` composed and
// played for 60 UI frames; prints its peak RSS. The default bench runs it as a child process,
// which reports its own peak at exit (runChild).
int runEditorMemory(timeline::Document doc);
}  // namespace mar::app
