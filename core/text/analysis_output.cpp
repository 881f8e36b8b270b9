#include "core/text/analysis_output.h"

#include <algorithm>

namespace mar::text {

std::string dumpJson(const nlohmann::json& j) {
    try {
        return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    } catch (const std::exception&) {
        return "{}";
    }
}

std::string formatWordRows(const std::vector<WordRow>& rows, std::string (*clean)(const std::string&)) {
    std::string out;
    size_t width = 4;
    for (const auto& w : rows) width = std::max(width, std::min<size_t>(w.word.size(), 28));
    for (const auto& w : rows) {
        std::string word = w.word.size() > 28 ? w.word.substr(0, 25) + "..." : w.word;
        word.resize(width, ' ');
        std::string role = w.role;
        role.resize(11, ' ');
        out += "  " + (clean ? clean(word) : word) + "  " + role + (w.detail.empty() ? "" : " " + w.detail);
        if (!w.corrected.empty()) out += "  [read as '" + w.corrected + "']";
        out += "\n";
    }
    return out;
}

}  // namespace mar::text
