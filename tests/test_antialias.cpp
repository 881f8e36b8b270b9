// smoothEdges: silhouettes are blended across the edge, flat areas and soft gradients untouched.
#include <doctest/doctest.h>

#include "render/antialias.h"

using namespace mar::render;

namespace {
Image filled(int w, int h, uint8_t v) {
    Image img(w, h);
    for (size_t i = 0; i < img.rgba.size(); i += 4) img.rgba[i] = img.rgba[i + 1] = img.rgba[i + 2] = v, img.rgba[i + 3] = 255;
    return img;
}
}  // namespace

TEST_CASE("smoothEdges leaves flat images and gentle gradients unchanged") {
    Image flat = filled(16, 12, 120);
    Image before = flat;
    smoothEdges(flat);
    CHECK(flat.rgba == before.rgba);
    Image ramp = filled(32, 8, 0);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 32; ++x)
            for (int k = 0; k < 3; ++k) ramp.pixel(x, y)[k] = static_cast<uint8_t>(60 + 3 * x);  // 3/255 per pixel
    before = ramp;
    smoothEdges(ramp);
    CHECK(ramp.rgba == before.rgba);
}

TEST_CASE("smoothEdges blends a hard vertical edge horizontally and keeps alpha and the border") {
    Image img = filled(10, 6, 20);
    for (int y = 0; y < 6; ++y)
        for (int x = 5; x < 10; ++x)
            for (int k = 0; k < 3; ++k) img.pixel(x, y)[k] = 220;
    smoothEdges(img);
    // The two columns beside the edge move towards each other: (2*20 + 20 + 220 + 2) / 4 = 70, (2*220 + 20 + 220 + 2) / 4 = 170.
    CHECK(img.pixel(4, 2)[0] == 70);
    CHECK(img.pixel(5, 2)[1] == 170);
    CHECK(img.pixel(2, 2)[0] == 20);   // away from the edge: untouched
    CHECK(img.pixel(8, 3)[2] == 220);
    CHECK(img.pixel(4, 0)[0] == 20);   // border rows are not filtered
    for (size_t i = 3; i < img.rgba.size(); i += 4) CHECK(img.rgba[i] == 255);
}
