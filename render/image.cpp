#include "render/image.h"

#include <stb_image.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace mar::render {

Status writePng(const std::filesystem::path& path, const Image& img) {
    if (img.width <= 0 || img.height <= 0 || img.rgba.size() != static_cast<size_t>(img.width) * img.height * 4)
        return Status::error("cannot write an empty image");
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    // libpng with zlib's fast setting: stb's own deflate was a third of a contact sheet's time.
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(img.width);
    png.height = static_cast<png_uint_32>(img.height);
    png.format = PNG_FORMAT_RGBA;
    png.flags = PNG_IMAGE_FLAG_FAST;
    if (!png_image_write_to_file(&png, path.c_str(), 0, img.rgba.data(), img.width * 4, nullptr)) {
        std::string why = png.message;
        png_image_free(&png);
        return Status::error("cannot write PNG '" + path.string() + "': " + why);
    }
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
