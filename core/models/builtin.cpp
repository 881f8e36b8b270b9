#include "core/models/builtin.h"

#include "core/synth/procedural_model.h"

namespace mar::models {

model::ModelSet builtinModels() {
    auto procedural = std::make_shared<synth::ProceduralModel>();
    model::ModelSet set;
    set.add(std::make_shared<model::FirstCovering>("auto", std::vector<model::ModelPtr>{procedural}));
    set.add(procedural);
    return set;
}

const model::ModelSet& defaultModels() {
    static const model::ModelSet set = builtinModels();
    return set;
}

const model::MotionModel& defaultModel() { return *defaultModels().defaultModel(); }

}  // namespace mar::models
