#include "app/cmd_parse.h"

#include <cstdio>
#include <iostream>
#include <string>

#include "app/cli.h"
#include "core/text/prompt_parser.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kParseOptions = {
    {"--json", false, "print one JSON object (input, understood, steps, unused, ...)"},
    {"--stdin", false, "read one prompt per line from stdin; one JSON object per output line"},
    {"--help", false, "show this help"},
};

void usage() {
    std::printf(
        "usage: marionette parse \"PROMPT\" [--json]\n"
        "       marionette parse --stdin < prompts.txt\n"
        "Explains a prompt: what each word became (action, part, parameter, connective, filler or\n"
        "unused) and the action plan (steps of simultaneous actions).\n\n%s",
        formatOptions(kParseOptions).c_str());
}

}  // namespace

int cmdParse(const ArgList& argv) {
    auto args = parseArgs(argv, kParseOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        usage();
        return 0;
    }
    if (args->has("--stdin")) {
        if (!args->positional.empty()) return fail("parse --stdin takes no prompt argument");
        std::string line;
        while (std::getline(std::cin, line)) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            std::printf("%s\n", planToJson(parsePrompt(line)).c_str());
        }
        return 0;
    }
    if (args->positional.empty()) return fail("parse needs a prompt (see marionette parse --help)");
    std::string prompt;
    for (const auto& p : args->positional) prompt += (prompt.empty() ? "" : " ") + p;
    text::PromptAnalysis a = text::analyzePrompt(prompt);
    if (args->has("--json")) std::printf("%s\n", text::analysisToJson(a).c_str());
    else std::printf("%s", text::formatAnalysis(a).c_str());
    return 0;
}

}  // namespace mar::app
