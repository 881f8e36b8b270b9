// The words-and-clauses front end the prompt parser (prompt_parser.cpp) and the edit grammar
// (edit_words.cpp) share: matching a multi-word phrase against the words, with articles and
// pronouns allowed between its words. Each parser keeps its own word type (anything with a
// `brk` flag: a clause break the phrase may not cross) and its own vocabulary.
#pragma once
#include <cstddef>
#include <optional>
#include <vector>

namespace mar::text {

struct PhraseMatch {
    size_t end = 0;  // one past the phrase's last word
    int gaps = 0;    // gap words skipped inside it
};

// Does the phrase of `length` words whose first word is w[i] continue at w[i+1...]? Before each
// further word k, up to two gap words (gap(word)) may be skipped - two per word when
// `gapsPerWord`, else two in the whole phrase - but never a break, nor a word where stop(word, k)
// (the phrase word itself). accept(word, k) then decides whether word is phrase word k.
template <class Word, class Stop, class Accept, class Gap>
std::optional<PhraseMatch> matchPhrase(const std::vector<Word>& w, size_t i, size_t length, Stop stop, Accept accept, Gap gap, bool gapsPerWord) {
    size_t j = i + 1;
    int gaps = 0, total = 0;
    for (size_t k = 1; k < length; ++k) {
        if (gapsPerWord) gaps = 0;
        while (j < w.size() && !stop(w[j], k) && !w[j].brk && gap(w[j]) && gaps < 2) {
            ++j;
            ++gaps;
            ++total;
        }
        if (j < w.size() && accept(w[j], k)) ++j;
        else return std::nullopt;
    }
    return PhraseMatch{j, total};
}

}  // namespace mar::text
