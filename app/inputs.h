// What commands read: motion files directly, timelines (.txt STMC, project .json) composed, and
// the motion model a command generates with (--model).
#pragma once
#include <filesystem>

#include "app/cli.h"
#include "core/model/motion_model.h"
#include "core/motion/motion.h"
#include "core/timeline/document.h"

namespace mar::app {

// --model NAME (auto, procedural, ...): the option line every generating command lists (a
// function, so the option tables of other files may use it during static initialisation).
OptionSpec modelOption();
// The built-in models with --model's choice as the default; an unknown name is an error.
Result<model::ModelSet> modelsFromArgs(const Args& args);

// A timeline file: STMC text, or a JSON file that is a Marionette project.
bool isTimelineFile(const std::filesystem::path& p);
Result<timeline::Document> loadTimeline(const std::filesystem::path& p);
// A motion from any input: motion files directly, timelines validated and composed with `models`.
Result<Motion> loadMotionOrTimeline(const std::filesystem::path& p, const model::ModelSet& models);

}  // namespace mar::app
