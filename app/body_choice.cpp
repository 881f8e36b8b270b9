#include "app/body_choice.h"

#include "core/body/mannequin.h"
#include "core/body/smpl_model.h"

namespace mar::app {

Result<BodyMesh> loadBody(const std::optional<std::string>& smplPath) {
    if (!smplPath) return buildMannequin();
    auto model = loadSmplModel(*smplPath);
    if (!model) return Result<BodyMesh>::error(model.code(), "cannot load SMPL body '" + *smplPath + "': " + model.message());
    return model->mesh;
}

}  // namespace mar::app
