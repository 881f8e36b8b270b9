#include "render/image.h"

#include <stb_image.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>

namespace mar::render {

namespace {

// libpng reports errors by longjmp; only trivially destructible state lives across it.
bool writeRows(std::FILE* f, const Image& img, bool opaque) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 8,
                 opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    // Renders are long runs (sky, ground, the sheet's background): the Sub filter with zlib's
    // fastest level and run-length matches is ~3 % bigger than libpng's defaults at a fraction of
    // the time, which was ~15 % of a contact sheet's CPU.
    png_set_filter(png, 0, PNG_FILTER_SUB);
    png_set_compression_level(png, 1);
    png_set_compression_strategy(png, Z_RLE);
    png_write_info(png, info);
    if (opaque) png_set_filler(png, 0, PNG_FILLER_AFTER);  // the rows carry alpha: drop it
    for (int y = 0; y < img.height; ++y) png_write_row(png, img.pixel(0, y));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

Status writePng(const std::filesystem::path& path, const Image& img) {
    if (img.width <= 0 || img.height <= 0 || img.rgba.size() != static_cast<size_t>(img.width) * img.height * 4)
        return Status::error("cannot write an empty image");
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    bool opaque = true;  // RGB files when every pixel is opaque: a quarter less to compress
    for (size_t i = 3; i < img.rgba.size() && opaque; i += 4) opaque = img.rgba[i] == 255;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return Status::error("cannot write PNG '" + path.string() + "'");
    bool written = writeRows(f, img, opaque);
    written = std::fclose(f) == 0 && written;
    if (!written) return Status::error("cannot write PNG '" + path.string() + "'");
    return Status::ok();
}

Result<Image> readPng(const std::filesystem::path& path) {
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
    if (!data) return Result<Image>::error("cannot read image '" + path.string() + "': " + stbi_failure_reason());
    Image img(w, h);
    std::copy(data, data + static_cast<size_t>(w) * h * 4, img.rgba.begin());
    stbi_image_free(data);
    return img;
}

Result<double> meanAbsDifference(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) return Result<double>::error("image sizes differ");
    if (a.rgba.empty()) return Result<double>::error("empty images");
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c, ++n) sum += std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])) / 255.0;
    return sum / static_cast<double>(n);
}

Image diffImage(const Image& a, const Image& b) {
    Image d(std::min(a.width, b.width), std::min(a.height, b.height));
    for (int y = 0; y < d.height; ++y)
        for (int x = 0; x < d.width; ++x) {
            const uint8_t* pa = a.pixel(x, y);
            const uint8_t* pb = b.pixel(x, y);
            uint8_t* o = d.pixel(x, y);
            for (int c = 0; c < 3; ++c) o[c] = static_cast<uint8_t>(std::min(255, 4 * std::abs(int(pa[c]) - int(pb[c]))));
            o[3] = 255;
        }
    return d;
}

Image tile(const std::vector<Image>& tiles, int cols, uint8_t background) {
    if (tiles.empty() || cols <= 0) return {};
    int tw = 0, th = 0;
    for (const Image& t : tiles) {
        tw = std::max(tw, t.width);
        th = std::max(th, t.height);
    }
    int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
    int c = std::min(cols, static_cast<int>(tiles.size()));
    Image out(c * tw, rows * th);
    for (size_t i = 0; i < out.rgba.size(); i += 4) {
        out.rgba[i] = out.rgba[i + 1] = out.rgba[i + 2] = background;
        out.rgba[i + 3] = 255;
    }
    for (size_t i = 0; i < tiles.size(); ++i) {
        int ox = static_cast<int>(i % cols) * tw, oy = static_cast<int>(i / cols) * th;
        const Image& t = tiles[i];
        for (int y = 0; y < t.height; ++y)
            std::copy(t.pixel(0, y), t.pixel(0, y) + t.width * 4, out.pixel(ox, oy + y));
    }
    return out;
}

}  // namespace mar::render
