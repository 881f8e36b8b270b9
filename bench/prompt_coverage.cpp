// Prompt coverage: how many real prompts the parser maps to known actions, which words it does
// not use, and how long parsing takes. Prints figures; never fails because of a figure.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "app/cmd_parse.h"
#include "core/text/prompt_parser.h"

namespace mar::app {

int runPromptCoverage(const std::string& path) {
    std::ifstream in(path);
    if (!in) return fail("cannot read prompt file '" + path + "'");
    std::vector<std::string> prompts;
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") != std::string::npos) prompts.push_back(line);
    }
    if (prompts.empty()) return fail("prompt file '" + path + "' has no prompts");
    using Clock = std::chrono::steady_clock;
    parsePrompt("warm up the vocabulary");  // the first call loads the vocabulary
    size_t understood = 0;
    std::map<std::string, int> unused;
    std::vector<double> ms;
    ms.reserve(prompts.size());
    for (const auto& p : prompts) {
        auto t0 = Clock::now();
        ActionPlan plan = parsePrompt(p);
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (plan.understood && !plan.fallback) ++understood;
        for (const auto& w : plan.unused) ++unused[w];
    }
    std::sort(ms.begin(), ms.end());
    std::vector<std::pair<int, std::string>> top;
    for (const auto& [w, n] : unused) top.push_back({-n, w});
    std::sort(top.begin(), top.end());
    std::printf("prompt coverage: %s\n", path.c_str());
    std::printf("  prompts                 %zu\n", prompts.size());
    std::printf("  understood              %zu (%.1f%%)\n", understood, 100.0 * static_cast<double>(understood) / static_cast<double>(prompts.size()));
    std::printf("  median parse time       %.3f ms\n", ms[ms.size() / 2]);
    std::printf("  most frequent unused words:\n");
    for (size_t i = 0; i < top.size() && i < 30; ++i) std::printf("    %4d  %s\n", -top[i].first, top[i].second.c_str());
    return 0;
}

}  // namespace mar::app
