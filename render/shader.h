// Compiling and linking the shaders embedded from shaders/ at build time.
#pragma once
#include <string>
#include <vector>

#include "core/util/result.h"

namespace mar::render {
// Source text of an embedded shader file ("body.vert"), or nullptr.
const char* embeddedShader(const char* name);
// Builds a program from two embedded files; `feedbackVaryings` are captured when non-empty.
Result<unsigned> buildProgram(const char* vertName, const char* fragName,
                              const std::vector<const char*>& feedbackVaryings = {});
}  // namespace mar::render
