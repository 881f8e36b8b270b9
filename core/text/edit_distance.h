// Damerau–Levenshtein distance (optimal string alignment: insertions, deletions, substitutions
// and transpositions of adjacent characters each cost 1), used to match misspelled prompt words
// against the vocabulary.
#pragma once
#include <bit>
#include <cstdint>
#include <string_view>

namespace mar::text {

// Distance between a and b, or limit + 1 as soon as it is known to exceed `limit` (cheap
// rejection). Inputs longer than 64 bytes are compared on their first 64 bytes only. Only the
// band |i - j| <= limit of the table is computed: a typo search costs O(length * limit).
int editDistance(std::string_view a, std::string_view b, int limit = 3);

// The set of bytes in the first 64 bytes of s, hashed to 64 bits (byte & 63).
inline uint64_t charMask(std::string_view s) {
    uint64_t m = 0;
    for (size_t i = 0; i < s.size() && i < 64; ++i) m |= uint64_t{1} << (static_cast<unsigned char>(s[i]) & 63);
    return m;
}

// False when editDistance(a, b, limit) is certainly > limit, from the strings' charMask()s:
// every edit removes at most one character of a and adds at most one of b, so each byte class
// present in one string and absent from the other costs at least one edit. A cheap filter in
// front of editDistance for searches over a whole vocabulary (never changes their result).
inline bool maybeWithin(uint64_t maskA, uint64_t maskB, int limit) {
    return std::popcount(maskA & ~maskB) <= limit && std::popcount(maskB & ~maskA) <= limit;
}

}  // namespace mar::text
