// `marionette validate PROJECT.json [--json]`: loads a project and lists every rule it breaks
// (core/timeline/validate.h). Exit 0 when there are no errors (warnings allowed), 1 otherwise,
// including when the file cannot be loaded (the reason is printed).
#pragma once
#include "app/commands.h"

namespace mar::app {

int cmdValidate(const ArgList& args);

}  // namespace mar::app
