// .npy / .npz reading and writing: hostile input first, then round trips and numpy's variants
// (Fortran order, big-endian, format versions, zip64, deflate). Hand-built byte streams keep the
// checks independent of the writer under test.
#include <doctest/doctest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "core/format/npz.h"
#include "support.h"

using namespace mar;

namespace {

using Bytes = std::vector<uint8_t>;

// A .npy stream with the given header dictionary text (padded the way numpy pads it).
Bytes npyBytes(const std::string& dict, const Bytes& data, int major = 1) {
    std::string h = dict;
    size_t prefix = major == 1 ? 10 : 12;
    while ((prefix + h.size() + 1) % 64) h += ' ';
    h += '\n';
    Bytes b = {0x93, 'N', 'U', 'M', 'P', 'Y', static_cast<uint8_t>(major), 0};
    uint32_t n = static_cast<uint32_t>(h.size());
    b.push_back(static_cast<uint8_t>(n));
    b.push_back(static_cast<uint8_t>(n >> 8));
    if (major != 1) {
        b.push_back(static_cast<uint8_t>(n >> 16));
        b.push_back(static_cast<uint8_t>(n >> 24));
    }
    b.insert(b.end(), h.begin(), h.end());
    b.insert(b.end(), data.begin(), data.end());
    return b;
}

template <class T>
Bytes rawBytes(const std::vector<T>& v, bool bigEndian = false) {
    Bytes b(v.size() * sizeof(T));
    if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
    if (bigEndian)
        for (size_t i = 0; i < b.size(); i += sizeof(T)) std::reverse(b.begin() + static_cast<long>(i), b.begin() + static_cast<long>(i + sizeof(T)));
    return b;
}

void put16(Bytes& o, uint32_t v) {
    o.push_back(static_cast<uint8_t>(v));
    o.push_back(static_cast<uint8_t>(v >> 8));
}
void put32(Bytes& o, uint32_t v) {
    put16(o, v & 0xFFFF);
    put16(o, v >> 16);
}

// A minimal stored (uncompressed) zip built independently of the writer under test.
// Returns the archive and, per member, the offset of its data.
Bytes rawZip(const std::vector<std::pair<std::string, Bytes>>& members, uint32_t flags = 0) {
    Bytes zip, cd;
    for (const auto& [name, body] : members) {
        uint32_t crc = static_cast<uint32_t>(crc32(0, body.data(), static_cast<uInt>(body.size())));
        uint32_t off = static_cast<uint32_t>(zip.size());
        put32(zip, 0x04034b50);
        put16(zip, 20);
        put16(zip, flags);
        put16(zip, 0);
        put16(zip, 0);
        put16(zip, 0x21);
        put32(zip, crc);
        put32(zip, static_cast<uint32_t>(body.size()));
        put32(zip, static_cast<uint32_t>(body.size()));
        put16(zip, static_cast<uint32_t>(name.size()));
        put16(zip, 0);
        zip.insert(zip.end(), name.begin(), name.end());
        zip.insert(zip.end(), body.begin(), body.end());
        put32(cd, 0x02014b50);
        put16(cd, 20);
        put16(cd, 20);
        put16(cd, flags);
        put16(cd, 0);
        put16(cd, 0);
        put16(cd, 0x21);
        put32(cd, crc);
        put32(cd, static_cast<uint32_t>(body.size()));
        put32(cd, static_cast<uint32_t>(body.size()));
        put16(cd, static_cast<uint32_t>(name.size()));
        put16(cd, 0);
        put16(cd, 0);
        put16(cd, 0);
        put16(cd, 0);
        put32(cd, 0);
        put32(cd, off);
        cd.insert(cd.end(), name.begin(), name.end());
    }
    uint32_t cdOff = static_cast<uint32_t>(zip.size());
    zip.insert(zip.end(), cd.begin(), cd.end());
    put32(zip, 0x06054b50);
    put16(zip, 0);
    put16(zip, 0);
    put16(zip, static_cast<uint32_t>(members.size()));
    put16(zip, static_cast<uint32_t>(members.size()));
    put32(zip, static_cast<uint32_t>(cd.size()));
    put32(zip, cdOff);
    put16(zip, 0);
    return zip;
}

Bytes f4Npy(const std::vector<float>& v, const std::string& shape) {
    return npyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }", rawBytes(v));
}

size_t findBytes(const Bytes& hay, const std::string& needle, size_t from = 0) {
    auto it = std::search(hay.begin() + static_cast<long>(from), hay.end(), needle.begin(), needle.end());
    return it == hay.end() ? std::string::npos : static_cast<size_t>(it - hay.begin());
}

NpzArchive sampleArchive() {
    NpzArchive a;
    a["f4"] = NpyArray::fromFloats({2, 3}, {0.5f, -1.0f, 2.0f, 3.25f, 1e-7f, -0.0f});
    a["f8"] = NpyArray::fromDoubles({3}, {1.0 / 3.0, -2.5e300, 7.0});
    a["i4"] = NpyArray::fromInt32({2, 2}, {-1, 2147483647, -2147483647 - 1, 0});
    a["i8"] = NpyArray::fromInt64({2}, {-9000000000LL, 42});
    a["u1"] = NpyArray::fromUInt8({4}, {0, 1, 128, 255});
    a["u4"] = NpyArray::fromUInt32({2}, {4294967295u, 7u});
    a["gender"] = NpyArray::fromString("female");
    a["utf"] = NpyArray::fromString("caf\xc3\xa9 \xe2\x9c\x93");
    a["bytes"] = NpyArray::fromBytes("male");
    a["empty"] = NpyArray::fromFloats({0, 3}, {});
    a["scalar"] = NpyArray::fromDoubles({}, {120.0});
    return a;
}

}  // namespace

TEST_CASE("npy parsing rejects hostile headers with a message") {
    const std::vector<float> v = {1, 2, 3};
    Bytes good = f4Npy(v, "(3,)");
    REQUIRE(parseNpy(good).isOk());

    CHECK(parseNpy({}).code() == Code::Corrupt);
    Bytes magic = good;
    magic[1] = 'X';
    CHECK(parseNpy(magic).code() == Code::Corrupt);
    for (size_t n : {size_t(3), size_t(9), size_t(11), size_t(40), good.size() - 13, good.size() - 1}) {
        auto r = parseNpy(std::span<const uint8_t>(good.data(), n));
        CHECK_MESSAGE(r.code() == Code::Corrupt, "prefix " << n);
        CHECK_FALSE(r.message().empty());
    }
    Bytes longer = good;
    longer.push_back(0);
    CHECK(parseNpy(longer).message().find("needs") != std::string::npos);
    Bytes version = good;
    version[6] = 4;
    CHECK(parseNpy(version).code() == Code::Unsupported);

    const Bytes d12 = rawBytes(v);
    for (const char* dict : {"", "{", "{'descr': '<f4', 'shape': (3,), }", "{'descr': '<f4', 'fortran_order': Maybe, 'shape': (3,), }",
                             "{'descr': '<f4', 'fortran_order': False, 'shape': (3.5,), }",
                             "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), 'extra': 1, }",
                             "{'descr': '<f4, 'fortran_order': False, 'shape': (3,), }",
                             "{'descr': '<f4', 'fortran_order': False, 'shape': (3,) } junk", "['descr']"}) {
        auto r = parseNpy(npyBytes(dict, d12));
        CHECK_MESSAGE(r.code() == Code::Corrupt, dict);
        CHECK_MESSAGE(r.message().find("header") != std::string::npos, r.message());
    }
    // Shape product overflow, an absurd shape with tiny data, shape/data mismatch: no allocation.
    CHECK_FALSE(parseNpy(npyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (4294967296, 4294967296, 16), }", d12)).isOk());
    auto huge = parseNpy(npyBytes("{'descr': '<f8', 'fortran_order': False, 'shape': (100000, 100000), }", d12));
    CHECK(huge.message().find("limit") != std::string::npos);
    CHECK(parseNpy(npyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", d12)).message().find("needs") != std::string::npos);
    CHECK_FALSE(parseNpy(npyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", d12)).isOk());
}

TEST_CASE("undecodable dtypes are reported per member, not as a crash") {
    const Bytes junk = {0x80, 0x02, 'c', 'x', '.'};
    for (const char* descr : {"|O", "<c8", "<M8[ns]", "|V4", "<f3", "<i3"}) {
        auto r = parseNpy(npyBytes(std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (), }", junk));
        REQUIRE_MESSAGE(r.isOk(), descr);  // the member exists; its values cannot be decoded
        CHECK_FALSE(r->unreadable.empty());
        CHECK(r->data.empty());
        CHECK_FALSE(r->toFloats().isOk());
        CHECK_FALSE(r->asString().isOk());
    }
    auto structured = parseNpy(npyBytes("{'descr': [('x', '<f4'), ('y', '<i4')], 'fortran_order': False, 'shape': (1,), }", Bytes(8)));
    REQUIRE(structured.isOk());
    CHECK(structured->unreadable.find("structured") != std::string::npos);

    // Inside an archive: the other members still load, the object member names itself.
    Bytes obj = npyBytes("{'descr': '|O', 'fortran_order': False, 'shape': (), }", junk);
    auto arch = readNpzFromMemory(rawZip({{"v.npy", f4Npy({1, 2}, "(2,)")}, {"gender.npy", obj}}));
    REQUIRE_MESSAGE(arch.isOk(), arch.message());
    CHECK(arch->at("v").toFloats().isOk());
    auto g = arch->at("gender").asString();
    REQUIRE_FALSE(g.isOk());
    CHECK(g.message().find("'gender'") != std::string::npos);
    CHECK(g.message().find("pickled") != std::string::npos);
}

TEST_CASE("npz reading rejects broken archives") {
    Bytes zip = rawZip({{"a.npy", f4Npy({1, 2, 3, 4}, "(2, 2)")}, {"b.npy", f4Npy({5}, "(1,)")}});
    REQUIRE(readNpzFromMemory(zip).isOk());

    CHECK(readNpzFromMemory({}).code() == Code::Corrupt);
    Bytes notZip(300, 0x42);
    CHECK(readNpzFromMemory(notZip).code() == Code::Corrupt);
    CHECK(readNpzFromMemory(f4Npy({1}, "(1,)")).message().find(".npy") != std::string::npos);
    // Every truncation of the archive fails cleanly.
    for (size_t n = 0; n < zip.size(); ++n) {
        auto r = readNpzFromMemory(std::span<const uint8_t>(zip.data(), n));
        REQUIRE_MESSAGE(!r.isOk(), "prefix " << n);
        CHECK_FALSE(r.message().empty());
    }
    // Chopping bytes off the front leaves every offset wrong.
    for (size_t drop = 1; drop + 22 < zip.size(); drop += 7)
        CHECK_FALSE(readNpzFromMemory(std::span<const uint8_t>(zip.data() + drop, zip.size() - drop)).isOk());
    // Any single corrupted byte is either detected or harmless, never a crash (run under ASan).
    size_t detected = 0;
    for (size_t i = 0; i < zip.size(); ++i) {
        Bytes z = zip;
        z[i] ^= 0x5A;
        detected += readNpzFromMemory(z).isOk() ? 0 : 1;
    }
    CHECK(detected > zip.size() * 3 / 4);
    // CRC mismatch: flip one data byte of a stored member.
    Bytes crc = zip;
    size_t at = findBytes(crc, "a.npy") + 5 + 128;  // inside member a's float data
    crc[at] ^= 0x01;
    CHECK(readNpzFromMemory(crc).message().find("CRC") != std::string::npos);

    // Unsupported method and encryption (patched in both headers).
    Bytes method = zip;
    for (size_t p = 0; (p = findBytes(method, "PK", p)) != std::string::npos; p += 2) {
        if (method[p + 2] == 3 && method[p + 3] == 4) method[p + 8] = 12;
        if (method[p + 2] == 1 && method[p + 3] == 2) method[p + 10] = 12;
    }
    CHECK(readNpzFromMemory(method).message().find("method 12") != std::string::npos);
    CHECK(readNpzFromMemory(rawZip({{"a.npy", f4Npy({1}, "(1,)")}}, 1)).message().find("encrypted") != std::string::npos);

    // Duplicate member, shape/data mismatch inside an archive (names the member).
    CHECK(readNpzFromMemory(rawZip({{"a.npy", f4Npy({1}, "(1,)")}, {"a.npy", f4Npy({2}, "(1,)")}})).message().find("twice") !=
          std::string::npos);
    auto mism = readNpzFromMemory(rawZip({{"poses.npy", f4Npy({1, 2, 3}, "(2, 3)")}}));
    CHECK(mism.message().find("'poses'") != std::string::npos);
    CHECK(mism.message().find("needs") != std::string::npos);

    // Two directory entries sharing one member's bytes (the overlapping zip-bomb trick).
    {
        Bytes one = rawZip({{"a.npy", f4Npy({1, 2}, "(2,)")}});
        size_t eocdAt = one.size() - 22;
        size_t cdAt = findBytes(one, std::string("PK\x01\x02", 4));
        Bytes entry(one.begin() + static_cast<long>(cdAt), one.begin() + static_cast<long>(eocdAt));
        Bytes twin = entry;
        twin[46] = 'b';
        Bytes bomb(one.begin(), one.begin() + static_cast<long>(eocdAt));
        bomb.insert(bomb.end(), twin.begin(), twin.end());
        bomb.insert(bomb.end(), one.begin() + static_cast<long>(eocdAt), one.end());
        size_t e = bomb.size() - 22;
        bomb[e + 8] = bomb[e + 10] = 2;
        bomb[e + 12] = static_cast<uint8_t>(entry.size() * 2);
        CHECK(readNpzFromMemory(bomb).message().find("overlap") != std::string::npos);
    }
    // Central directory entry count larger than the directory can hold.
    Bytes count = zip;
    size_t eocd = count.size() - 22;
    count[eocd + 10] = 0xFF;
    count[eocd + 8] = 0xFE;
    CHECK_FALSE(readNpzFromMemory(count).isOk());
}

TEST_CASE("npz reading rejects absurd declared sizes before allocating") {
    NpzArchive small;
    small["x"] = NpyArray::fromFloats({4}, {1, 2, 3, 4});
    // Deflated member declaring 3.75 GiB: over the cap.
    auto comp = writeNpzToMemory(small, true);
    REQUIRE(comp.isOk());
    Bytes big = *comp;
    size_t cdir = findBytes(big, std::string("PK\x01\x02", 4));
    REQUIRE(cdir != std::string::npos);
    big[cdir + 24] = 0x00, big[cdir + 25] = 0x00, big[cdir + 26] = 0x00, big[cdir + 27] = 0xF0;
    CHECK(readNpzFromMemory(big).message().find("limit") != std::string::npos);
    // Under the cap but impossible for deflate: 1 MiB from a few dozen bytes.
    Bytes ratio = *comp;
    ratio[cdir + 24] = 0x00, ratio[cdir + 25] = 0x00, ratio[cdir + 26] = 0x10, ratio[cdir + 27] = 0x00;
    CHECK(readNpzFromMemory(ratio).message().find("ratio") != std::string::npos);
    // Declared size smaller than the stream really inflates to.
    Bytes shortDecl = *comp;
    shortDecl[cdir + 24] = 0x10, shortDecl[cdir + 25] = 0x00;
    CHECK(readNpzFromMemory(shortDecl).message().find("declared") != std::string::npos);
    // Corrupted deflate stream.
    Bytes bad = *comp;
    size_t data = findBytes(bad, "x.npy") + 5;
    for (size_t i = 0; i < 8; ++i) bad[data + i] ^= 0xA5;
    CHECK_FALSE(readNpzFromMemory(bad).isOk());

    // Zip64: a huge size in the extended-information field.
    auto z64 = writeNpzToMemory(small, false, true);
    REQUIRE(z64.isOk());
    REQUIRE(readNpzFromMemory(*z64).isOk());
    Bytes z = *z64;
    size_t cd64 = findBytes(z, std::string("PK\x01\x02", 4));
    size_t extra = cd64 + 46 + 5;  // after the name "x.npy": id, len, then usize (8 bytes)
    REQUIRE(z[extra] == 1);
    z[extra + 4 + 5] = 0x01;  // usize += 2^40
    CHECK(readNpzFromMemory(z).message().find("limit") != std::string::npos);
    // A zip64 extra field too short for the saturated values it must carry.
    Bytes zs = *z64;
    zs[extra + 2] = 8;
    CHECK_FALSE(readNpzFromMemory(zs).isOk());
    // A zip64 locator pointing nowhere.
    Bytes loc = *z64;
    size_t l = loc.size() - 22 - 20;
    REQUIRE(loc[l] == 'P');
    loc[l + 8] = 0xEE;
    loc[l + 9] = 0xEE;
    CHECK(readNpzFromMemory(loc).message().find("zip64") != std::string::npos);
}

TEST_CASE("npz round trip keeps dtype, shape and values exactly") {
    const NpzArchive src = sampleArchive();
    for (bool compress : {false, true})
        for (bool zip64 : {false, true}) {
            CAPTURE(compress);
            CAPTURE(zip64);
            auto bytes = writeNpzToMemory(src, compress, zip64);
            REQUIRE(bytes.isOk());
            auto back = readNpzFromMemory(*bytes);
            REQUIRE_MESSAGE(back.isOk(), back.message());
            REQUIRE(back->size() == src.size());
            for (const auto& [k, a] : src) {
                CAPTURE(k);
                const NpyArray& b = back->at(k);
                CHECK(b.name == k);
                CHECK(b.dtype == a.dtype);
                CHECK(b.shape == a.shape);
                CHECK(b.data == a.data);
            }
            CHECK(back->at("gender").asString().value() == "female");
            CHECK(back->at("utf").asString().value() == "caf\xc3\xa9 \xe2\x9c\x93");
            CHECK(back->at("utf").dtype == "U6");
            CHECK(back->at("bytes").asString().value() == "male");
            CHECK(back->at("u1").toInts().value() == std::vector<int64_t>{0, 1, 128, 255});
            CHECK(back->at("u4").toInts().value() == std::vector<int64_t>{4294967295LL, 7});
            CHECK(back->at("i8").toFloats().value() == std::vector<float>{-9.0e9f, 42.0f});
            CHECK(back->at("scalar").toDoubles().value() == std::vector<double>{120.0});
            CHECK(back->at("empty").size() == 0);
        }
    // Compression actually shrinks a redundant array.
    NpzArchive zeros;
    zeros["z"] = NpyArray::fromFloats({1000, 10}, std::vector<float>(10000, 0.0f));
    CHECK(writeNpzToMemory(zeros, true)->size() * 20 < writeNpzToMemory(zeros, false)->size());
}

TEST_CASE("npz file write and read, skipping directories and macOS forks") {
    auto path = test::outputDir() / "npz_roundtrip.npz";
    REQUIRE(writeNpz(path, sampleArchive(), true).isOk());
    auto back = readNpz(path);
    REQUIRE_MESSAGE(back.isOk(), back.message());
    CHECK(back->at("f8").toDoubles().value()[0] == 1.0 / 3.0);
    CHECK_FALSE(std::filesystem::exists(path.string() + ".tmp"));

    auto missing = readNpz(test::outputDir() / "does_not_exist.npz");
    CHECK(missing.code() == Code::Io);
    CHECK(missing.message().find("does_not_exist") != std::string::npos);  // names the file
    CHECK(writeNpz(test::outputDir() / "no_such_dir" / "x.npz", sampleArchive(), false).code() == Code::Io);
    NpzArchive bad;
    bad["x"] = NpyArray::fromFloats({3}, {1, 2});  // shape disagrees with the values
    CHECK_FALSE(writeNpzToMemory(bad, false).isOk());

    auto arch = readNpzFromMemory(rawZip({{"dir/", {}}, {"__MACOSX/._a.npy", {0, 5, 22}}, {"dir/a.npy", f4Npy({7}, "()")}}));
    REQUIRE_MESSAGE(arch.isOk(), arch.message());
    REQUIRE(arch->size() == 1);
    CHECK(arch->at("dir/a").toFloats().value() == std::vector<float>{7});

    auto npyPath = test::outputDir() / "lone.npy";
    Bytes lone = f4Npy({1, 2, 3}, "(3,)");
    std::ofstream(npyPath, std::ios::binary).write(reinterpret_cast<const char*>(lone.data()), static_cast<long>(lone.size()));
    auto single = readNpy(npyPath);
    REQUIRE(single.isOk());
    CHECK(single->toFloats().value() == std::vector<float>{1, 2, 3});
}

TEST_CASE("Fortran order, big-endian and npy versions 2.0/3.0 read in C order") {
    // A 2x3x4 array whose C-order values are 0..23, stored column-major.
    std::vector<float> fort(24);
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 4; ++k) fort[static_cast<size_t>(i + 2 * (j + 3 * k))] = static_cast<float>(i * 12 + j * 4 + k);
    auto f = parseNpy(npyBytes("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3, 4), }", rawBytes(fort)));
    REQUIRE(f.isOk());
    CHECK(f->fortranOrder);
    auto c = f->toFloats().value();
    for (size_t i = 0; i < 24; ++i) CHECK(c[i] == static_cast<float>(i));
    // Writing keeps the Fortran layout; reading it back still yields C order.
    NpzArchive fa;
    fa["f"] = *f;
    auto fb = readNpzFromMemory(*writeNpzToMemory(fa, false));
    REQUIRE(fb.isOk());
    CHECK(fb->at("f").fortranOrder);
    CHECK(fb->at("f").toFloats().value() == c);

    auto be = parseNpy(npyBytes("{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }", rawBytes(std::vector<double>{1.5, -3.0}, true)));
    REQUIRE(be.isOk());
    CHECK(be->toDoubles().value() == std::vector<double>{1.5, -3.0});
    auto bi = parseNpy(npyBytes("{'descr': '>i4', 'fortran_order': False, 'shape': (3,), }", rawBytes(std::vector<int32_t>{-1, 70000, 3}, true)));
    CHECK(bi->toInts().value() == std::vector<int64_t>{-1, 70000, 3});
    auto bu = parseNpy(npyBytes("{'descr': '>U4', 'fortran_order': False, 'shape': (), }",
                                rawBytes(std::vector<uint32_t>{'m', 'a', 'l', 'e'}, true)));
    CHECK(bu->asString().value() == "male");

    for (int major : {2, 3}) {
        auto r = parseNpy(npyBytes("{\"descr\": \"<i8\", \"fortran_order\": False, \"shape\": (2L,)}", rawBytes(std::vector<int64_t>{5, -6}), major));
        REQUIRE_MESSAGE(r.isOk(), r.message());
        CHECK(r->toInts().value() == std::vector<int64_t>{5, -6});
    }
    auto half = parseNpy(npyBytes("{'descr': '<f2', 'fortran_order': False, 'shape': (3,), }", rawBytes(std::vector<uint16_t>{0x3E00, 0xC080, 0x0001})));
    auto hv = half->toFloats().value();
    CHECK(hv[0] == 1.5f);
    CHECK(hv[1] == -2.25f);
    CHECK(hv[2] == doctest::Approx(5.96e-8f).epsilon(0.01));
}

TEST_CASE("conversions and strings") {
    auto frac = parseNpy(f4Npy({1.0f, 2.5f}, "(2,)"));
    CHECK(frac->toInts().code() == Code::Corrupt);
    auto uroot = parseNpy(npyBytes("{'descr': '<u8', 'fortran_order': False, 'shape': (2,), }", rawBytes(std::vector<uint64_t>{~0ull, 3})));
    CHECK(uroot->toInts().value() == std::vector<int64_t>{-1, 3});
    auto boolean = parseNpy(npyBytes("{'descr': '|b1', 'fortran_order': False, 'shape': (3,), }", Bytes{1, 0, 1}));
    CHECK(boolean->toFloats().value() == std::vector<float>{1, 0, 1});
    CHECK_FALSE(frac->asString().isOk());
    CHECK_FALSE(NpyArray::fromString("x").toFloats().isOk());

    // A 1-d array of single characters joins; several longer strings do not.
    auto chars = parseNpy(npyBytes("{'descr': '|S1', 'fortran_order': False, 'shape': (4,), }", Bytes{'m', 'a', 'l', 'e'}));
    CHECK(chars->asString().value() == "male");
    auto two = parseNpy(npyBytes("{'descr': '|S3', 'fortran_order': False, 'shape': (2,), }", Bytes{'a', 'b', 0, 'c', 'd', 'e'}));
    CHECK_FALSE(two->asString().isOk());
    CHECK(two->asStrings().value() == std::vector<std::string>{"ab", "cde"});
    auto oneIn1d = parseNpy(npyBytes("{'descr': '<U6', 'fortran_order': False, 'shape': (1,), }",
                                     rawBytes(std::vector<uint32_t>{'n', 'e', 'u', 't', 'r', 'l'})));
    CHECK(oneIn1d->asString().value() == "neutrl");
    auto badChar = parseNpy(npyBytes("{'descr': '<U1', 'fortran_order': False, 'shape': (), }", rawBytes(std::vector<uint32_t>{0xD800})));
    CHECK_FALSE(badChar->asString().isOk());
}
