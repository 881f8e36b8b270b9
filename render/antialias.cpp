#include "render/antialias.h"

#include <algorithm>
#include <array>
#include <cstdlib>

namespace mar::render {

void smoothEdges(Image& img) {
    const int w = img.width, h = img.height;
    if (w < 3 || h < 3) return;
    const size_t stride = static_cast<size_t>(w) * 4;
    // Three rolling rows (above, this, below) of the unmodified pixels and their luma (x 1024,
    // integer Rec. 601 weights): the filter reads only originals without copying the image.
    std::array<std::vector<uint8_t>, 3> px;
    std::array<std::vector<int>, 3> lu;
    auto load = [&](int slot, int y) {
        px[slot].assign(img.rgba.begin() + y * stride, img.rgba.begin() + (y + 1) * stride);
        lu[slot].resize(w);
        const uint8_t* p = px[slot].data();
        for (int x = 0; x < w; ++x, p += 4) lu[slot][x] = 306 * p[0] + 601 * p[1] + 117 * p[2];
    };
    load(0, 0);
    load(1, 1);
    for (int y = 1; y < h - 1; ++y) {
        const int up = (y - 1) % 3, mid = y % 3, dn = (y + 1) % 3;
        load(dn, y + 1);
        const int *n = lu[up].data(), *m = lu[mid].data(), *s = lu[dn].data();
        uint8_t* out = img.pixel(0, y);
        for (int x = 1; x < w - 1; ++x) {
            const int c = m[x], e = m[x + 1], wv = m[x - 1];
            const int hi = std::max({c, n[x], s[x], e, wv}), lo = std::min({c, n[x], s[x], e, wv});
            // Stronger thresholds than FXAA (3/10 of the local maximum, at least 1/10) leave the shader-
            // antialiased grid lines and the soft shadow alone: only silhouettes get blended.
            if (hi - lo < std::max(255 * 1024 / 10, hi * 3 / 10)) continue;
            // A horizontal edge (contrast between the rows above and below) blends vertically.
            const bool horizontal = std::abs(n[x] + s[x] - 2 * c) >= std::abs(e + wv - 2 * c);
            const uint8_t* pc = &px[mid][x * 4];
            const uint8_t* pa = horizontal ? &px[up][x * 4] : pc - 4;
            const uint8_t* pb = horizontal ? &px[dn][x * 4] : pc + 4;
            for (int k = 0; k < 3; ++k) out[x * 4 + k] = static_cast<uint8_t>((2 * pc[k] + pa[k] + pb[k] + 2) / 4);
        }
    }
}

}  // namespace mar::render
