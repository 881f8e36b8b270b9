// Edit text -> parseEdit (the program) -> editProgramToJson, and the explained analysis.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/text/edit_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const mar::EditProgram p = mar::parseEdit(text);
    (void)mar::editProgramToJson(p);
    const mar::text::EditAnalysis a = mar::text::analyzeEdit(text);
    (void)mar::text::editAnalysisToJson(a);
    (void)mar::text::formatEditAnalysis(a);
    return 0;
}
