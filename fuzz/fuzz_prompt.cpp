// Prompt text -> parsePrompt (the plan) -> planToJson, and the explained analysis (word roles,
// JSON and the human-readable table) that `marionette parse --explain` prints.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/text/prompt_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const mar::ActionPlan plan = mar::parsePrompt(text);
    (void)mar::planToJson(plan);
    const mar::text::PromptAnalysis a = mar::text::analyzePrompt(text);
    (void)mar::text::analysisToJson(a);
    (void)mar::text::formatAnalysis(a);
    return 0;
}
