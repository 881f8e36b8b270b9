#include "app/cmd_editor.h"

#include <cstdio>

#include "app/cli.h"
#include "ui/editor_app.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kEditorOptions = {
    {"--screenshot", true, "render one frame of the whole editor headlessly (OSMesa/EGL) into this PNG and exit"},
    {"--size", true, "screenshot size WxH (default 1280x720)"},
    {"--help", false, "show this help"},
};

}  // namespace

int cmdEditor(const ArgList& argv) {
    auto args = parseArgs(argv, kEditorOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        std::printf("usage: marionette editor [PROJECT]\n"
                    "       marionette editor --screenshot out.png [--size WxH] [PROJECT]\n"
                    "Opens the timeline editor (a project .json or an STMC timeline .txt). Without a display use\n"
                    "--screenshot, which renders the editor headlessly (a demo timeline when no project is given).\n\n%s",
                    formatOptions(kEditorOptions).c_str());
        return 0;
    }
    if (args->positional.size() > 1) return fail("editor takes at most one project file");
    std::optional<std::filesystem::path> project;
    if (!args->positional.empty()) project = args->positional[0];
    if (auto out = args->get("--screenshot")) {
        int w = 1280, h = 720;
        if (auto sz = args->get("--size")) {
            auto s = parseSize(*sz);
            if (!s) return fail(s.message());
            w = s->first;
            h = s->second;
        }
        return ui::runEditorScreenshot(*out, w, h, project);
    }
    if (args->has("--size")) return fail("--size only applies with --screenshot");
    return ui::runEditor(project);
}

}  // namespace mar::app
