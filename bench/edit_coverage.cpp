// Edit coverage: the share of real edit instructions that map to at least one operator, the
// most frequent unused words and unparsed edits' phrases, and the median parse time. Prints
// figures; never fails because of a figure.
#include "app/edit_coverage.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "app/cmd_parse.h"
#include "core/text/edit_parser.h"

namespace mar::app {

int runEditCoverage(const std::string& path) {
    std::ifstream in(path);
    if (!in) return fail("cannot read edit file '" + path + "'");
    std::vector<std::string> edits;
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") != std::string::npos) edits.push_back(line);
    }
    if (edits.empty()) return fail("edit file '" + path + "' has no edits");
    using Clock = std::chrono::steady_clock;
    parseEdit("warm up the vocabularies");  // the first call loads both vocabularies
    size_t mapped = 0;
    std::map<std::string, int> unused, unparsed, ops;
    std::vector<double> ms;
    ms.reserve(edits.size());
    for (const auto& e : edits) {
        auto t0 = Clock::now();
        EditProgram p = parseEdit(e);
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (p.understood) ++mapped;
        for (const auto& w : p.unused) ++(p.understood ? unused : unparsed)[w];
        for (const auto& o : p.ops) ++ops[editOpName(o.op)];
    }
    std::sort(ms.begin(), ms.end());
    auto top = [](const std::map<std::string, int>& m) {
        std::vector<std::pair<int, std::string>> v;
        for (const auto& [w, n] : m) v.push_back({-n, w});
        std::sort(v.begin(), v.end());
        return v;
    };
    std::printf("edit coverage: %s\n", path.c_str());
    std::printf("  edits                   %zu\n", edits.size());
    std::printf("  mapped to an operator   %zu (%.1f%%)\n", mapped, 100.0 * static_cast<double>(mapped) / static_cast<double>(edits.size()));
    std::printf("  median parse time       %.3f ms\n", ms[ms.size() / 2]);
    std::printf("  operators:");
    for (const auto& [n, w] : top(ops)) std::printf(" %s %d", w.c_str(), -n);
    std::printf("\n  words of unparsed edits (most frequent):\n");
    auto un = top(unparsed);
    for (size_t i = 0; i < un.size() && i < 30; ++i) std::printf("    %4d  %s\n", -un[i].first, un[i].second.c_str());
    std::printf("  unused words in parsed edits (most frequent):\n");
    auto uu = top(unused);
    for (size_t i = 0; i < uu.size() && i < 30; ++i) std::printf("    %4d  %s\n", -uu[i].first, uu[i].second.c_str());
    return 0;
}

}  // namespace mar::app
