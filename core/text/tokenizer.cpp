#include "core/text/tokenizer.h"

#include <cmath>
#include <cstdlib>

namespace mar::text {
namespace {

bool isLetter(unsigned char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool isDigit(unsigned char c) { return c >= '0' && c <= '9'; }
char lower(unsigned char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : static_cast<char>(c); }

// Length of a well-formed UTF-8 sequence starting at s[i], or 0 when malformed.
size_t utf8Length(std::string_view s, size_t i) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c <= 0xDF ? 2 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (size_t k = 1; k < n; ++k)
        if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
    return n;
}

struct Builder {
    Tokenized out;
    size_t maxTokens;
    bool push(Token t) {
        if (out.tokens.size() >= maxTokens) {
            out.truncated = true;
            return false;
        }
        out.tokens.push_back(std::move(t));
        return true;
    }
    bool word(std::string w) {
        if (w.empty()) return true;
        if (w.size() > kMaxWordLength) w.resize(kMaxWordLength);
        return push({Token::Kind::Word, std::move(w), 0.0});
    }
    bool brk(char c) {
        // Collapse runs of breaks ("...", ", ,") into one.
        if (!out.tokens.empty() && out.tokens.back().kind == Token::Kind::Break) return true;
        return push({Token::Kind::Break, std::string(1, c), 0.0});
    }
};

}  // namespace

Tokenized tokenize(std::string_view s, size_t maxTokens) {
    Builder b;
    b.maxTokens = maxTokens;
    size_t i = 0;
    const size_t n = s.size();
    auto at = [&](size_t k) -> unsigned char { return k < n ? static_cast<unsigned char>(s[k]) : 0; };
    while (i < n && !b.out.truncated) {
        unsigned char c = at(i);
        if (isLetter(c)) {
            std::string w;
            while (i < n) {
                unsigned char d = at(i);
                if (isLetter(d)) {
                    w += lower(d);
                    ++i;
                } else if ((d == '\'' || (d == 0xE2 && at(i + 1) == 0x80 && at(i + 2) == 0x99)) && isLetter(at(i + (d == '\'' ? 1 : 3)))) {
                    // Apostrophe inside a word: drop a possessive 's, join the rest ("dont").
                    size_t len = d == '\'' ? 1 : 3;
                    size_t k = i + len;
                    if ((at(k) == 's' || at(k) == 'S') && !isLetter(at(k + 1))) {
                        i = k + 1;
                        break;
                    }
                    i = k;
                } else {
                    break;
                }
            }
            if (!b.word(std::move(w))) break;
            continue;
        }
        if (isDigit(c)) {
            std::string num;
            while (i < n && isDigit(at(i)) && num.size() < 12) num += static_cast<char>(at(i++));
            while (i < n && isDigit(at(i))) ++i;  // absurdly long digit runs: keep the first 12
            double value = std::strtod(num.c_str(), nullptr);
            if ((at(i) == '.' || at(i) == ',') && isDigit(at(i + 1))) {
                std::string frac = "0.";
                ++i;
                while (i < n && isDigit(at(i))) {
                    if (frac.size() < 10) frac += static_cast<char>(at(i));
                    ++i;
                }
                value += std::strtod(frac.c_str(), nullptr);
                num += "." + frac.substr(2);
            } else if (at(i) == '/' && isDigit(at(i + 1))) {
                std::string den;
                ++i;
                while (i < n && isDigit(at(i))) {
                    if (den.size() < 9) den += static_cast<char>(at(i));
                    ++i;
                }
                double d = std::strtod(den.c_str(), nullptr);
                num += "/" + den;
                value = d > 0 ? value / d : 0.0;
            }
            if (!std::isfinite(value)) value = 0.0;
            if (!b.push({Token::Kind::Number, num, value})) break;
            // Ordinal suffixes ("2nd", "3rd") carry no extra meaning.
            if ((at(i) == 's' && at(i + 1) == 't') || (at(i) == 'n' && at(i + 1) == 'd') || (at(i) == 'r' && at(i + 1) == 'd') ||
                (at(i) == 't' && at(i + 1) == 'h')) {
                if (!isLetter(at(i + 2))) i += 2;
            }
            continue;
        }
        if (c == ',' || c == '.' || c == ';' || c == ':' || c == '!' || c == '?' || c == '/') {
            b.brk(static_cast<char>(c));
            ++i;
            continue;
        }
        if (c == '&') {
            b.word("and");
            ++i;
            continue;
        }
        if (c == 0xC2 && at(i + 1) == 0xB0) {  // degree sign
            b.word("degree");
            i += 2;
            continue;
        }
        if (c < 0x80) {
            // Spaces, hyphens, brackets, quotes, control characters: separators.
            if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) ++b.out.ignoredBytes;
            ++i;
            continue;
        }
        size_t len = utf8Length(s, i);
        if (len == 0) len = 1;  // invalid byte: skip it alone
        b.out.ignoredBytes += len;
        i += len;
    }
    return std::move(b.out);
}

}  // namespace mar::text
