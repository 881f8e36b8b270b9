#include <cstdio>
#include <string>
#include <vector>

#include "app/cmd_edit.h"
#include "app/cmd_editor.h"
#include "app/cmd_metrics.h"
#include "app/cmd_parse.h"
#include "app/cmd_validate.h"
#include "app/commands.h"

namespace mar::app {
int fail(const std::string& msg) {
    std::fprintf(stderr, "marionette: %s\n", msg.c_str());
    return 1;
}
}  // namespace mar::app

int main(int argc, char** argv) {
    using namespace mar::app;
    ArgList args(argv + 1, argv + argc);
    if (!args.empty() && args[0].size() && args[0][0] != '-') {
        std::string cmd = args[0];
        ArgList rest(args.begin() + 1, args.end());
        if (cmd == "render") return cmdRender(rest);
        if (cmd == "editor") return cmdEditor(rest);
        if (cmd == "edit") return cmdEdit(rest);
        if (cmd == "export") return cmdExport(rest);
        if (cmd == "import") return cmdImport(rest);
        if (cmd == "generate") return cmdGenerate(rest);
        if (cmd == "parse") return cmdParse(rest);
        if (cmd == "metrics") return cmdMetrics(rest);
        if (cmd == "validate") return cmdValidate(rest);
        if (cmd == "bench") return cmdBench(rest);
        return fail("unknown command '" + cmd + "' (see marionette --help)");
    }
    return cmdMain(args);
}
