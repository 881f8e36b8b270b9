// Project JSON -> projectFromJson -> validate (every rule), and a save/load round trip of what
// it read (projectToJson of an accepted document must be accepted again, same lanes and clips).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline/project_json.h"
#include "core/timeline/validate.h"

using namespace mar::timeline;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<std::string> warnings;
    auto doc = projectFromJson(std::string_view(reinterpret_cast<const char*>(data), size), &warnings);
    if (!doc) return 0;
    const auto issues = validate(doc.value());
    for (const Issue& i : issues) (void)i.message.size();
    if (hasErrors(issues)) return 0;
    auto again = projectFromJson(projectToJson(doc.value()));
    if (!again || again.value().lanes.size() != doc.value().lanes.size() ||
        again.value().clips.size() != doc.value().clips.size())
        std::abort();
    return 0;
}
