#include "core/text/edit_distance.h"

#include <algorithm>
#include <array>
#include <cstdlib>

namespace mar::text {

int editDistance(std::string_view a, std::string_view b, int limit) {
    constexpr size_t kMax = 64;
    a = a.substr(0, std::min(a.size(), kMax));
    b = b.substr(0, std::min(b.size(), kMax));
    const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
    if (std::abs(n - m) > limit) return limit + 1;
    // Three rolling rows: i-2, i-1, i (transpositions look two rows back).
    std::array<std::array<int, kMax + 1>, 3> rows{};
    for (int j = 0; j <= m; ++j) rows[0][j] = j;
    for (int i = 1; i <= n; ++i) {
        auto& cur = rows[i % 3];
        const auto& prev = rows[(i + 2) % 3];
        const auto& prev2 = rows[(i + 1) % 3];
        cur[0] = i;
        int best = cur[0];
        for (int j = 1; j <= m; ++j) {
            int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            int v = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) v = std::min(v, prev2[j - 2] + 1);
            cur[j] = v;
            best = std::min(best, v);
        }
        if (best > limit) return limit + 1;
    }
    return std::min(rows[n % 3][m], limit + 1);
}

}  // namespace mar::text
