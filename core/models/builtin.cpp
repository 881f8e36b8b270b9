#include "core/models/builtin.h"

#include "core/mocap/mocap_model.h"
#include "core/synth/procedural_model.h"

namespace mar::models {

namespace {
std::string& libraryPath() {
    static std::string p;
    return p;
}
std::string& note() {
    static std::string n;
    return n;
}
}  // namespace

void setLibraryPath(const std::string& path) { libraryPath() = path; }
const std::string& libraryNote() { return note(); }

model::ModelSet builtinModels() {
    auto procedural = std::make_shared<synth::ProceduralModel>();
    std::string why;
    std::filesystem::path file;
    auto db = mocap::loadLibrary(libraryPath(), &why, true, &file);
    model::ModelSet set;
    if (!db) {
        // No database: "auto" is the procedural library alone ("mocap" is not offered).
        note() = why;
        set.add(std::make_shared<model::FirstCovering>("auto", std::vector<model::ModelPtr>{procedural}));
        set.add(procedural);
        return set;
    }
    note().clear();
    auto mocapModel = std::make_shared<mocap::MocapModel>(db, file);
    set.add(std::make_shared<model::FirstCovering>("auto", std::vector<model::ModelPtr>{mocapModel, procedural}));
    set.add(mocapModel);
    set.add(procedural);
    return set;
}

const model::ModelSet& defaultModels() {
    static const model::ModelSet set = builtinModels();
    return set;
}

const model::MotionModel& defaultModel() { return *defaultModels().defaultModel(); }

}  // namespace mar::models
