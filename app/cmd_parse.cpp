#include "app/cmd_parse.h"

#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "app/inputs.h"
#include "core/text/analysis_output.h"
#include "core/text/edit_parser.h"
#include "core/text/prompt_parser.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kParseOptions = {
    {"--json", false, "print one JSON object (input, understood, steps, unused, ...)"},
    {"--edit", false, "read the text as an edit instruction: operators (op, parts, window, magnitude, words)"},
    {"--stdin", false, "read one prompt per line from stdin; one JSON object per output line"},
    modelOption(),
    {"--help", false, "show this help"},
};

// Adds "model" (the model that would make it) to every action of a plan's JSON.
std::string withModels(const std::string& planJsonText, const ActionPlan& plan, const model::MotionModel& m) {
    nlohmann::json j = nlohmann::json::parse(planJsonText);
    if (!j.contains("steps")) return planJsonText;
    auto& steps = j["steps"];
    for (size_t i = 0; i < steps.size() && i < plan.steps.size(); ++i)
        for (size_t k = 0; k < steps[i].size() && k < plan.steps[i].size(); ++k) steps[i][k]["model"] = m.chooses(plan.steps[i][k]);
    return text::dumpJson(j);
}

void usage() {
    std::printf(
        "usage: marionette parse \"PROMPT\" [--json]\n"
        "       marionette parse --stdin < prompts.txt\n"
        "       marionette parse --edit \"EDIT\" [--json]    (or --edit --stdin < edits.txt)\n"
        "Explains a prompt: what each word became (action, part, parameter, connective, filler or\n"
        "unused) and the action plan (steps of simultaneous actions). With --edit, explains an edit\n"
        "instruction (\"faster and a little higher\"): each word's role and the edit operators.\n\n%s",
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
    const bool edit = args->has("--edit");
    auto models = modelsFromArgs(*args);
    if (!models) return fail(models.message());
    if (args->has("--stdin")) {
        if (!args->positional.empty()) return fail(edit ? "parse --edit --stdin takes no edit argument" : "parse --stdin takes no prompt argument");
        std::string line;
        while (std::getline(std::cin, line)) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            if (edit) std::printf("%s\n", editProgramToJson(parseEdit(line)).c_str());
            else {
                ActionPlan plan = parsePrompt(line);
                std::printf("%s\n", withModels(planToJson(plan), plan, *models->defaultModel()).c_str());
            }
        }
        return 0;
    }
    if (edit) {
        if (args->positional.empty()) return fail("parse --edit needs an edit text (see marionette parse --help)");
        std::string text;
        for (const auto& p : args->positional) text += (text.empty() ? "" : " ") + p;
        text::EditAnalysis a = text::analyzeEdit(text);
        if (args->has("--json")) std::printf("%s\n", text::editAnalysisToJson(a).c_str());
        else std::printf("%s", text::formatEditAnalysis(a).c_str());
        return 0;
    }
    if (args->positional.empty()) return fail("parse needs a prompt (see marionette parse --help)");
    std::string prompt;
    for (const auto& p : args->positional) prompt += (prompt.empty() ? "" : " ") + p;
    text::PromptAnalysis a = text::analyzePrompt(prompt);
    const model::MotionModel& m = *models->defaultModel();
    if (args->has("--json")) {
        std::printf("%s\n", withModels(text::analysisToJson(a), a.plan, m).c_str());
    } else {
        std::printf("%s", text::formatAnalysis(a).c_str());
        std::string made;
        for (const auto& step : a.plan.steps)
            for (const auto& act : step) made += (made.empty() ? "" : ", ") + act.action + " -> " + m.chooses(act);
        if (!made.empty()) std::printf("models (%s): %s\n", m.id().c_str(), made.c_str());
    }
    return 0;
}

}  // namespace mar::app
