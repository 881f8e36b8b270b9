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

namespace {
model::ModelSet setWith(std::shared_ptr<const mocap::Database> db, const std::filesystem::path& file, const std::string& why) {
    auto procedural = std::make_shared<synth::ProceduralModel>();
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
}  // namespace

model::ModelSet builtinModels() {
    std::string why;
    std::filesystem::path file;
    auto db = mocap::loadLibrary(libraryPath(), &why, true, &file);
    return setWith(db, file, why);
}

Result<model::ModelSet> modelsWithLibrary(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        return Result<model::ModelSet>::error(Code::NotFound, "no motion library at " + file.string());
    std::string why;
    std::filesystem::path found;
    auto db = mocap::loadLibrary(file, &why, false, &found);
    if (!db) return Result<model::ModelSet>::error(Code::InvalidArgument, file.string() + ": " + (why.empty() ? "not a motion library" : why));
    const std::string keep = note();
    model::ModelSet set = setWith(db, found, why);
    note() = keep;  // the default set's note stays about the default set
    return set;
}

const model::ModelSet& defaultModels() {
    static const model::ModelSet set = builtinModels();
    return set;
}

const model::MotionModel& defaultModel() { return *defaultModels().defaultModel(); }

}  // namespace mar::models
