// RGBA8 images: PNG write (libpng) and read (stb), comparison for golden tests, contact-sheet tiling.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/util/result.h"
#include "render/huge_page_allocator.h"

namespace mar::render {

struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t, HugePageAllocator<uint8_t>> rgba;  // row 0 is the TOP row
    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 0) {}
    uint8_t* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
    const uint8_t* pixel(int x, int y) const { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
};

Status writePng(const std::filesystem::path& path, const Image& img);
Result<Image> readPng(const std::filesystem::path& path);

// Mean over pixels and RGB channels of |a - b| / 255. Sizes must match.
Result<double> meanAbsDifference(const Image& a, const Image& b);
// Per-pixel |a - b| amplified for viewing.
Image diffImage(const Image& a, const Image& b);
// Places tiles in a grid (row-major), `cols` per row, with a background colour.
Image tile(const std::vector<Image>& tiles, int cols, uint8_t background = 40);

}  // namespace mar::render
