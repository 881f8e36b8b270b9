// `marionette editor` / `marionette` with no arguments: the authoring editor (ui/editor_app.h).
//   marionette editor [PROJECT]                                   open the editor window
//   marionette editor --screenshot out.png [--size WxH] [PROJECT]  one headless frame as PNG
#pragma once
#include "app/commands.h"

namespace mar::app {

int cmdEditor(const ArgList& args);

}  // namespace mar::app
