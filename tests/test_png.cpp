// writePng (libpng: RGB when opaque, fast settings) reads back exactly through stb.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "render/image.h"

using namespace mar::render;

namespace {
// Runs, gradients and noise, so every deflate path (matches, literals) is exercised.
Image pattern(int w, int h, bool translucent) {
    Image img(w, h);
    uint32_t s = 12345;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t* p = img.pixel(x, y);
            s = s * 1664525u + 1013904223u;
            const bool noisy = (x / 64 + y / 32) % 3 == 0;
            p[0] = noisy ? static_cast<uint8_t>(s >> 24) : static_cast<uint8_t>(y);
            p[1] = noisy ? static_cast<uint8_t>(s >> 16) : 40;
            p[2] = static_cast<uint8_t>(x + y);
            p[3] = translucent ? static_cast<uint8_t>(x * 7) : 255;
        }
    return img;
}
std::filesystem::path tempPng(const char* name) {
    return std::filesystem::temp_directory_path() / ("marionette_test_png_" + std::to_string(::getpid()) + "_" + name + ".png");
}
}  // namespace

TEST_CASE("writePng round-trips opaque and translucent images, small and large") {
    for (bool translucent : {false, true})
        for (auto [w, h] : {std::pair{1, 1}, std::pair{37, 5}, std::pair{1200, 700}}) {
            CAPTURE(translucent);
            CAPTURE(w);
            Image img = pattern(w, h, translucent);
            auto path = tempPng(translucent ? "rgba" : "rgb");
            REQUIRE(writePng(path, img));
            auto back = readPng(path);
            REQUIRE(back);
            CHECK(back->width == w);
            CHECK(back->height == h);
            CHECK(back->rgba == img.rgba);
            std::filesystem::remove(path);
        }
}

TEST_CASE("writePng refuses empty images and unwritable paths") {
    CHECK_FALSE(writePng(tempPng("empty"), Image()));
    CHECK_FALSE(writePng("/proc/marionette_no_such_dir/x.png", pattern(4, 4, false)));
}
