#include "core/text/numbers.h"

#include <algorithm>

namespace mar::text {

std::optional<NumberMatch> matchNumber(const std::vector<NumberToken>& toks, size_t i,
                                       const std::unordered_map<std::string, double>& words) {
    auto wordValue = [&](size_t k) -> std::optional<double> {
        if (k >= toks.size() || toks[k].digits) return std::nullopt;
        auto it = words.find(toks[k].key);
        if (it == words.end()) return std::nullopt;
        return it->second;
    };
    auto is = [&](size_t k, const char* w) { return k < toks.size() && !toks[k].digits && toks[k].key == w; };
    if (i >= toks.size()) return std::nullopt;

    double total = 0.0, group = 0.0;
    size_t k = i;
    if (toks[k].digits) {
        group = toks[k].value;
        ++k;
    } else {
        // Word numbers: units/teens/tens combine ("twenty five"); hundred/thousand multiply.
        bool any = false;
        double lastAdded = 0.0;
        while (auto v = wordValue(k)) {
            double x = *v;
            if (x == 100.0 || x == 1000.0) {
                if (group == 0.0) group = 1.0;
                group *= x;
                if (x == 1000.0) {
                    total += group;
                    group = 0.0;
                }
            } else if (any && lastAdded >= 20.0 && lastAdded < 100.0 && x < 10.0 && x > 0.0) {
                group += x;  // twenty five
            } else if (any && lastAdded < 100.0 && !(lastAdded == 0.0 && group >= 100.0)) {
                break;  // "two three": two separate numbers
            } else {
                group += x;
            }
            lastAdded = x;
            any = true;
            ++k;
            // "one hundred and eighty"
            if (is(k, "and") && group >= 100.0 && wordValue(k + 1) && *wordValue(k + 1) < 100.0) ++k;
        }
        if (!any) return std::nullopt;
    }
    total += group;
    // "... and a half" / "... and half"
    if (is(k, "and") && is(k + 1, "a") && is(k + 2, "half")) {
        total += 0.5;
        k += 3;
    } else if (is(k, "and") && is(k + 1, "half")) {
        total += 0.5;
        k += 2;
    }
    return NumberMatch{std::min(total, 1e6), k - i};
}

}  // namespace mar::text
