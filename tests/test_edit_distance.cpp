// editDistance's banded table and the charMask filter against a plain full-table reference:
// the typo search relies on both giving exactly the full table's clamped answer.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "core/text/edit_distance.h"

namespace {

// Optimal string alignment distance over the whole table, first 64 bytes of each input.
int referenceDistance(std::string a, std::string b) {
    a = a.substr(0, 64);
    b = b.substr(0, 64);
    const size_t n = a.size(), m = b.size();
    std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
    for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
    for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
    for (size_t i = 1; i <= n; ++i)
        for (size_t j = 1; j <= m; ++j) {
            int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

}  // namespace

TEST_CASE("editDistance: the banded table equals the full table, clamped at limit + 1") {
    std::mt19937 rng(16);
    // Small alphabets make near misses (transpositions, repeats) common.
    for (std::string_view alphabet : {"ab", "abcd", "abcdefghijklmnopqrstuvwxyz"}) {
        auto word = [&](int maxLen) {
            std::string s(std::uniform_int_distribution<int>(0, maxLen)(rng), 'a');
            for (char& c : s) c = alphabet[std::uniform_int_distribution<size_t>(0, alphabet.size() - 1)(rng)];
            return s;
        };
        for (int k = 0; k < 3000; ++k) {
            std::string a = word(k % 10 == 0 ? 80 : 12), b = word(k % 10 == 0 ? 80 : 12);
            if (k % 3 == 0 && !a.empty()) {  // b a near copy of a
                b = a;
                size_t p = std::uniform_int_distribution<size_t>(0, b.size() - 1)(rng);
                if (k % 2 && p + 1 < b.size()) std::swap(b[p], b[p + 1]);
                else b.erase(p, 1);
            }
            const int ref = referenceDistance(a, b);
            for (int limit : {0, 1, 2, 3, 5, 64, 100}) {
                const int got = mar::text::editDistance(a, b, limit);
                CAPTURE(a);
                CAPTURE(b);
                CAPTURE(limit);
                REQUIRE(got == std::min(ref, limit + 1));
                // The mask filter never rejects a pair that is within the limit.
                if (ref <= limit) REQUIRE(mar::text::maybeWithin(mar::text::charMask(a), mar::text::charMask(b), limit));
            }
        }
    }
    CHECK(mar::text::maybeWithin(mar::text::charMask("walk"), mar::text::charMask("wakl"), 0));
    CHECK_FALSE(mar::text::maybeWithin(mar::text::charMask("walk"), mar::text::charMask("jump"), 2));
}
