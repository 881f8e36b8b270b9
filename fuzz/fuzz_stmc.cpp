// STMC timeline text -> countStmcTimelines, importStmc (first and second timeline) -> validate,
// exportStmc and a re-import of the export (the documented round trip must parse).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "core/timeline/stmc_text.h"
#include "core/timeline/validate.h"

using namespace mar::timeline;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const int n = countStmcTimelines(text);
    for (int index = 0; index < 2 && index < n; ++index) {
        std::vector<StmcIssue> issues;
        auto doc = importStmc(text, &issues, index);
        if (!doc) continue;
        (void)validate(doc.value());
        const std::string out = exportStmc(doc.value());
        std::vector<StmcIssue> issues2;
        auto again = importStmc(out, &issues2);
        if (!doc.value().clips.empty() && !again) std::abort();
    }
    return 0;
}
