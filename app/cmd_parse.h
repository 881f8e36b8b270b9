// `marionette parse`: explain how a prompt is understood (DESIGN §8), and the prompt-coverage
// benchmark behind `marionette bench --prompts FILE`.
#pragma once
#include <string>

#include "app/commands.h"

namespace mar::app {

// marionette parse "PROMPT" [--json] | --stdin [--json]
int cmdParse(const ArgList& args);

// Parses every non-empty line of `path` and prints: number of prompts, share understood (mapped
// to at least one known action without fallback), the 30 most frequent unused words, and the
// median parse time per prompt. Returns 0, or 1 with a one-line reason when the file is unreadable.
int runPromptCoverage(const std::string& path);

}  // namespace mar::app
