// Damerau–Levenshtein distance (optimal string alignment: insertions, deletions, substitutions
// and transpositions of adjacent characters each cost 1), used to match misspelled prompt words
// against the vocabulary.
#pragma once
#include <string_view>

namespace mar::text {

// Distance between a and b, or limit + 1 as soon as it is known to exceed `limit` (cheap
// rejection). Inputs longer than 64 bytes are compared on their first 64 bytes only.
int editDistance(std::string_view a, std::string_view b, int limit = 3);

}  // namespace mar::text
