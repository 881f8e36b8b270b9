// Numbers written in words or digits: "four", "twenty five", "one hundred and eighty",
// "four and a half", "3", "2 and a half". Quantities ("a few" ≈ 3, "several" ≈ 4, "a couple
// of" = 2) and counts ("once", "twice") are vocabulary entries the parser reads directly.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace mar::text {

struct NumberToken {
    std::string key;      // vocabulary key (lower-case word), empty for digits
    bool digits = false;  // a numeral already parsed by the tokenizer
    double value = 0.0;
};

struct NumberMatch {
    double value = 0.0;
    size_t length = 0;  // tokens consumed
};

// Reads the number starting at toks[i], if any. `words` maps number words to values
// (zero..nineteen, tens, hundred, thousand). Values are capped at 1e6.
std::optional<NumberMatch> matchNumber(const std::vector<NumberToken>& toks, size_t i,
                                       const std::unordered_map<std::string, double>& words);

}  // namespace mar::text
