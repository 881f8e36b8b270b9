// The models Marionette ships, by name: "procedural" (the action library), "mocap" (the motion
// database, when one is found) and "auto", which routes each plan step to the first model
// covering it (mocap, then procedural).
// The only place that names the implementations (scripts/check_layers.sh enforces it).
#pragma once
#include <filesystem>

#include "core/model/motion_model.h"
#include "core/util/result.h"

namespace mar::models {

// The motion database to load (--library FILE); empty = the default search (core/mocap). Set it
// before the first builtinModels()/defaultModels() call.
void setLibraryPath(const std::string& path);
// Why the mocap model is absent from the last builtinModels() ("" when present).
const std::string& libraryNote();

// The built-in set with the motion database at `file` (a user's library, read in full so a
// corrupt file is refused here, not at its first use); an error saying why when it cannot be read.
Result<model::ModelSet> modelsWithLibrary(const std::filesystem::path& file);

// A fresh set of the built-in models; "auto" is the default. Cheap: models are stateless or
// share their loaded data.
model::ModelSet builtinModels();

// The built-in set, built once (read-only afterwards) for callers that inject nothing.
const model::ModelSet& defaultModels();
// defaultModels().defaultModel(): what a plan, an edit or a clip uses when it names no model.
const model::MotionModel& defaultModel();

}  // namespace mar::models
