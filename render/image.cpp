#include "render/image.h"

#include <stb_image.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <thread>

namespace mar::render {

namespace {

using Bytes = std::vector<uint8_t, HugePageAllocator<uint8_t>>;

void putU32(uint8_t* p, uint32_t v) {
    for (int k = 0; k < 4; ++k) p[k] = static_cast<uint8_t>(v >> (24 - 8 * k));
}

// Rows [y0, y1) with PNG's Sub filter, deflated at level 1 with run-length matches (sky, ground and
// the sheet's background are long runs) into `out`. All but the last part end on a sync flush, so
// the parts concatenate into one deflate stream, as pigz does it.
bool deflateRows(const Image& img, int channels, int y0, int y1, bool last, Bytes& out, uLong& adler) {
    z_stream z{};
    if (deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) != Z_OK) return false;
    const size_t rowBytes = static_cast<size_t>(img.width) * channels + 1;
    out.resize(deflateBound(&z, static_cast<uLong>(rowBytes * (y1 - y0))) + 64);
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    std::vector<uint8_t> row(rowBytes);
    adler = adler32(0, nullptr, 0);
    bool ok = true;
    for (int y = y0; y < y1 && ok; ++y) {
        const uint8_t* src = img.pixel(0, y);
        row[0] = 1;  // Sub
        uint8_t* d = row.data() + 1;
        for (int x = 0; x < img.width; ++x, src += 4, d += channels)
            for (int c = 0; c < channels; ++c) d[c] = static_cast<uint8_t>(src[c] - (x ? src[c - 4] : 0));
        adler = adler32(adler, row.data(), static_cast<uInt>(rowBytes));
        z.next_in = row.data();
        z.avail_in = static_cast<uInt>(rowBytes);
        const int flush = y + 1 < y1 ? Z_NO_FLUSH : last ? Z_FINISH : Z_SYNC_FLUSH;
        const int rc = deflate(&z, flush);
        ok = z.avail_in == 0 && (flush == Z_FINISH ? rc == Z_STREAM_END : rc == Z_OK);  // the bound leaves room
    }
    out.resize(out.size() - z.avail_out);
    deflateEnd(&z);
    return ok;
}

}  // namespace

Status writePng(const std::filesystem::path& path, const Image& img) {
    if (img.width <= 0 || img.height <= 0 || img.rgba.size() != static_cast<size_t>(img.width) * img.height * 4)
        return Status::error("cannot write an empty image");
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    // Our own encoder: RGB when every pixel is opaque, zlib level 1 with run-length matches, the rows
    // split over the cores. libpng's fast setting (level 3, RGBA, one thread) was ~15 % of a
    // contact sheet's CPU, all of it on one core.
    bool opaque = true;
    for (size_t i = 3; i < img.rgba.size() && opaque; i += 4) opaque = img.rgba[i] == 255;
    const int channels = opaque ? 3 : 4;
    const size_t rowBytes = static_cast<size_t>(img.width) * channels + 1;
    const size_t bytes = rowBytes * img.height;
    const int parts = static_cast<int>(std::clamp<size_t>(bytes / (size_t(1) << 20), 1, std::max(1u, std::thread::hardware_concurrency())));
    std::vector<Bytes> out(parts);
    std::vector<uLong> adler(parts);
    std::vector<char> ok(parts, 0);
    auto rowOf = [&](int k) { return static_cast<int>(static_cast<long>(img.height) * k / parts); };
    auto part = [&](int k) { ok[k] = deflateRows(img, channels, rowOf(k), rowOf(k + 1), k + 1 == parts, out[k], adler[k]); };
    std::vector<std::thread> pool;
    for (int k = 1; k < parts; ++k) pool.emplace_back(part, k);
    part(0);
    for (auto& t : pool) t.join();
    uLong sum = adler[0];
    size_t idatLen = 2 + 4;  // zlib header and Adler-32 around the deflate stream
    for (int k = 0; k < parts; ++k) {
        if (!ok[k]) return Status::error("cannot compress PNG '" + path.string() + "'");
        if (k) sum = adler32_combine(sum, adler[k], static_cast<z_off_t>(rowBytes * (rowOf(k + 1) - rowOf(k))));
        idatLen += out[k].size();
    }
    uint8_t head[8 + 25 + 10] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
    putU32(head + 16, static_cast<uint32_t>(img.width));
    putU32(head + 20, static_cast<uint32_t>(img.height));
    head[24] = 8, head[25] = opaque ? 2 : 6;  // 8 bits, RGB or RGBA; deflate, adaptive filters, no interlace
    putU32(head + 29, static_cast<uint32_t>(crc32(0, head + 12, 17)));
    putU32(head + 33, static_cast<uint32_t>(idatLen));
    head[37] = 'I', head[38] = 'D', head[39] = 'A', head[40] = 'T', head[41] = 0x78, head[42] = 0x01;  // zlib: 32 KiB window, fastest
    uLong crc = crc32(0, head + 37, 6);
    for (const Bytes& o : out) crc = crc32(crc, o.data(), static_cast<uInt>(o.size()));
    uint8_t tail[4 + 4 + 12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    putU32(tail, static_cast<uint32_t>(sum));
    crc = crc32(crc, tail, 4);
    putU32(tail + 4, static_cast<uint32_t>(crc));
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return Status::error("cannot write PNG '" + path.string() + "'");
    bool written = std::fwrite(head, 1, sizeof head, f) == sizeof head;
    for (const Bytes& o : out) written = written && std::fwrite(o.data(), 1, o.size(), f) == o.size();
    written = written && std::fwrite(tail, 1, sizeof tail, f) == sizeof tail;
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
