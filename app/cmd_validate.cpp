#include "app/cmd_validate.h"

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "core/timeline/project_json.h"
#include "core/timeline/validate.h"

namespace mar::app {
namespace {

const std::vector<OptionSpec> kValidateOptions = {
    {"--json", false, "print one JSON object: file, ok, issues [{rule, message, clip, lane, error}], warnings"},
    {"--help", false, "show this help"},
};

void usage() {
    std::printf(
        "usage: marionette validate PROJECT.json [--json]\n"
        "Loads a project and prints every rule it breaks, one per line: \"error|warning RULE: message\".\n"
        "Exit status 0 when there are no errors (warnings are allowed), 1 otherwise or when the file\n"
        "cannot be loaded.\n\n%s",
        formatOptions(kValidateOptions).c_str());
}

std::string dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

}  // namespace

int cmdValidate(const ArgList& argv) {
    auto args = parseArgs(argv, kValidateOptions);
    if (!args) return fail(args.message());
    if (args->has("--help")) {
        usage();
        return 0;
    }
    if (args->positional.size() != 1) return fail("validate needs exactly one project file (see marionette validate --help)");
    const std::string file = args->positional[0];
    const bool asJson = args->has("--json");

    std::vector<std::string> warnings;
    auto doc = timeline::loadProject(file, &warnings);
    if (!doc) {
        if (asJson) {
            nlohmann::json j = {{"file", file}, {"ok", false}, {"error", doc.message()},
                                {"issues", nlohmann::json::array()}, {"warnings", warnings}};
            std::printf("%s\n", dump(j).c_str());
        }
        return fail(doc.message());
    }
    std::vector<timeline::Issue> issues = timeline::validate(*doc);
    const bool ok = !timeline::hasErrors(issues);
    if (asJson) {
        nlohmann::json list = nlohmann::json::array();
        for (const auto& i : issues)
            list.push_back({{"rule", i.rule}, {"message", i.message}, {"clip", i.clip}, {"lane", i.lane}, {"error", i.error}});
        nlohmann::json j = {{"file", file}, {"ok", ok}, {"issues", list}, {"warnings", warnings}};
        std::printf("%s\n", dump(j).c_str());
    } else {
        for (const auto& w : warnings) std::printf("warning load: %s\n", w.c_str());
        int errors = 0;
        for (const auto& i : issues) {
            errors += i.error;
            std::printf("%s %s: %s\n", i.error ? "error" : "warning", i.rule.c_str(), i.message.c_str());
        }
        std::fprintf(stderr, "%s: %d error(s), %d warning(s)\n", file.c_str(), errors,
                     static_cast<int>(issues.size()) - errors + static_cast<int>(warnings.size()));
    }
    return ok ? 0 : 1;
}

}  // namespace mar::app
