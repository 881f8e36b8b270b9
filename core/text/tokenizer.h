// Prompt tokeniser: splits free text into lower-case ASCII words, numbers and clause breaks.
// Robust to anything: control characters, invalid UTF-8 and other non-ASCII text are skipped
// (counted in `ignoredBytes`), at most `maxTokens` tokens are produced (the rest is dropped and
// `truncated` set), words are cut at kMaxWordLength bytes.
// Normalisation: "counter-clockwise" -> counter, clockwise (phrases re-join them later);
// "person's" -> person; "don't" -> dont; "10cm" -> 10, cm; "1,5" and "0.5" are decimals;
// "7/8" is the number 0.875; the degree sign is the word "degree"; "&" is "and";
// ',' '.' ';' ':' '!' '?' and '/' between words become Break tokens.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mar::text {

constexpr size_t kMaxTokens = 512;
constexpr size_t kMaxWordLength = 40;

struct Token {
    enum class Kind { Word, Number, Break };
    Kind kind = Kind::Word;
    std::string text;     // Word: lower-case letters; Number: as written; Break: the character
    double value = 0.0;   // Number only (finite, >= 0)
};

struct Tokenized {
    std::vector<Token> tokens;
    bool truncated = false;     // more than maxTokens tokens: the tail was dropped
    size_t ignoredBytes = 0;    // non-ASCII / control / unknown bytes skipped
};

Tokenized tokenize(std::string_view text, size_t maxTokens = kMaxTokens);

}  // namespace mar::text
