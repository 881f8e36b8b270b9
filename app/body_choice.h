// The body every command draws: the built-in mannequin, or a user's SMPL model (--body).
#pragma once
#include <optional>
#include <string>

#include "core/body/body_mesh.h"

namespace mar::app {
Result<BodyMesh> loadBody(const std::optional<std::string>& smplPath);
}  // namespace mar::app
