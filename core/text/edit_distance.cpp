#include "core/text/edit_distance.h"

#include <algorithm>
#include <array>
#include <cstdlib>

namespace mar::text {

int editDistance(std::string_view a, std::string_view b, int limit) {
    constexpr int kMax = 64;
    a = a.substr(0, std::min<size_t>(a.size(), kMax));
    b = b.substr(0, std::min<size_t>(b.size(), kMax));
    const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
    if (limit < 0 || std::abs(n - m) > limit) return limit + 1;
    // Cells outside the band |i - j| <= limit are > limit; they hold `over` (limit + 1), which
    // keeps every cell <= limit exact and every other cell > limit, so the clamped result equals
    // the full table's. Three rolling rows: i-2, i-1, i (transpositions look two rows back).
    const int over = limit + 1;
    std::array<std::array<int, kMax + 2>, 3> rows;
    const int hi0 = std::min(m, limit);
    for (int j = 0; j <= hi0; ++j) rows[0][j] = j;
    if (hi0 < m) rows[0][hi0 + 1] = over;
    for (int i = 1; i <= n; ++i) {
        auto& cur = rows[i % 3];
        const auto& prev = rows[(i + 2) % 3];
        const auto& prev2 = rows[(i + 1) % 3];
        const int lo = std::max(1, i - limit), hi = std::min(m, i + limit);
        cur[lo - 1] = lo == 1 ? std::min(i, over) : over;
        int best = cur[lo - 1];
        for (int j = lo; j <= hi; ++j) {
            int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            int v = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) v = std::min(v, prev2[j - 2] + 1);
            cur[j] = v;
            best = std::min(best, v);
        }
        if (hi < m) cur[hi + 1] = over;
        if (best > limit) return limit + 1;
    }
    return std::min(rows[n % 3][m], limit + 1);
}

}  // namespace mar::text
