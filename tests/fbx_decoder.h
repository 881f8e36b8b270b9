// A small, strict binary FBX 7.4 decoder, independent of core/io/fbx_binary.cpp: it walks every
// node record (end offsets, null records, zlib arrays) and checks the footer. Used by test_fbx.cpp
// to read the writer's output back and by fuzz/fuzz_fbx.cpp (so it must survive any bytes).
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <zlib.h>

namespace mar::fbxtest {

struct DProp {
    char type = 0;
    int64_t i = 0;
    double d = 0;
    std::string s;
    std::vector<double> nums;    // any numeric array, widened
};
struct DNode {
    std::string name;
    std::vector<DProp> props;
    std::vector<DNode> children;
    const DNode* child(const std::string& n) const {
        for (const DNode& c : children)
            if (c.name == n) return &c;
        return nullptr;
    }
    std::vector<const DNode*> all(const std::string& n) const {
        std::vector<const DNode*> r;
        for (const DNode& c : children)
            if (c.name == n) r.push_back(&c);
        return r;
    }
};

struct Decoder {
    const std::vector<uint8_t>& b;
    size_t pos = 0;
    std::string err;
    int arraysCompressed = 0;

    template <class T>
    bool get(T& v) {
        if (pos + sizeof(T) > b.size()) return fail("read past end");
        std::memcpy(&v, b.data() + pos, sizeof(T));
        pos += sizeof(T);
        return true;
    }
    bool fail(const std::string& m) {
        if (err.empty()) err = m + " at byte " + std::to_string(pos);
        return false;
    }
    template <class T>
    bool arrayOf(DProp& p) {
        uint32_t n = 0, enc = 0, len = 0;
        if (!get(n) || !get(enc) || !get(len)) return false;
        if (pos + len > b.size()) return fail("array past end");
        std::vector<uint8_t> data;
        if (enc == 0) {
            if (len != n * sizeof(T)) return fail("raw array length mismatch");
            data.assign(b.begin() + pos, b.begin() + pos + len);
        } else if (enc == 1) {
            // Deflate expands at most ~1032:1; a count beyond that is a lie (and a huge allocation).
            if (size_t(n) * sizeof(T) > size_t(len) * 1032 + 64) return fail("zlib array larger than its data allows");
            ++arraysCompressed;
            data.resize(size_t(n) * sizeof(T));
            uLongf out = static_cast<uLongf>(data.size());
            if (uncompress(data.data(), &out, b.data() + pos, len) != Z_OK || out != data.size()) return fail("bad zlib array");
        } else {
            return fail("unknown array encoding");
        }
        pos += len;
        for (uint32_t k = 0; k < n; ++k) {
            T v{};
            std::memcpy(&v, data.data() + k * sizeof(T), sizeof(T));
            p.nums.push_back(static_cast<double>(v));
        }
        return true;
    }
    bool prop(DProp& p) {
        uint8_t t = 0;
        if (!get(t)) return false;
        p.type = static_cast<char>(t);
        switch (p.type) {
            case 'C': { uint8_t v = 0; if (!get(v)) return false; p.i = v; return true; }
            case 'Y': { int16_t v = 0; if (!get(v)) return false; p.i = v; return true; }
            case 'I': { int32_t v = 0; if (!get(v)) return false; p.i = v; return true; }
            case 'L': { int64_t v = 0; if (!get(v)) return false; p.i = v; return true; }
            case 'F': { float v = 0; if (!get(v)) return false; p.d = v; return true; }
            case 'D': { double v = 0; if (!get(v)) return false; p.d = v; return true; }
            case 'S': case 'R': {
                uint32_t n = 0;
                if (!get(n)) return false;
                if (pos + n > b.size()) return fail("string past end");
                p.s.assign(reinterpret_cast<const char*>(b.data() + pos), n);
                pos += n;
                return true;
            }
            case 'f': return arrayOf<float>(p);
            case 'd': return arrayOf<double>(p);
            case 'l': return arrayOf<int64_t>(p);
            case 'i': return arrayOf<int32_t>(p);
            case 'b': return arrayOf<uint8_t>(p);
            default: return fail(std::string("unknown property type '") + p.type + "'");
        }
    }
    // Reads one record; false with empty err at a null record.
    bool node(DNode& n, bool& isNull) {
        const size_t start = pos;
        uint32_t end = 0, count = 0, listLen = 0;
        uint8_t nameLen = 0;
        if (!get(end) || !get(count) || !get(listLen) || !get(nameLen)) return false;
        isNull = end == 0 && count == 0 && listLen == 0 && nameLen == 0;
        if (isNull) return true;
        if (end <= start || end > b.size()) return fail("end offset out of range");
        if (pos + nameLen > b.size()) return fail("name past end");
        n.name.assign(reinterpret_cast<const char*>(b.data() + pos), nameLen);
        pos += nameLen;
        const size_t propStart = pos;
        for (uint32_t k = 0; k < count; ++k) {
            DProp p;
            if (!prop(p)) return false;
            n.props.push_back(std::move(p));
        }
        if (pos - propStart != listLen) return fail("property list length wrong for " + n.name);
        if (pos < end) {  // nested list, closed by a null record that ends exactly at `end`
            for (;;) {
                DNode c;
                bool cNull = false;
                if (!node(c, cNull)) return false;
                if (cNull) break;
                n.children.push_back(std::move(c));
            }
        }
        if (pos != end) return fail("end offset of " + n.name + " is " + std::to_string(end) + ", record ends at " + std::to_string(pos));
        return true;
    }
};

struct Decoded {
    uint32_t version = 0;
    std::vector<DNode> top;
    std::string err;
    int compressed = 0;
    const DNode* find(const std::string& n) const {
        for (const DNode& t : top)
            if (t.name == n) return &t;
        return nullptr;
    }
};

inline Decoded decode(const std::vector<uint8_t>& b) {
    Decoded d;
    static const char kMagic[] = "Kaydara FBX Binary  \0\x1a";
    if (b.size() < 27 || std::memcmp(b.data(), kMagic, 23) != 0) { d.err = "bad magic"; return d; }
    std::memcpy(&d.version, b.data() + 23, 4);
    Decoder dec{b, 27, {}, 0};
    for (;;) {
        DNode n;
        bool isNull = false;
        if (!dec.node(n, isNull)) { d.err = dec.err; return d; }
        if (isNull) break;
        d.top.push_back(std::move(n));
    }
    d.compressed = dec.arraysCompressed;
    // Footer: id, 4 zeros, padding to 16 (1..16 bytes), version, 120 zeros, fixed magic.
    static const uint8_t kId[16] = {0xfa, 0xbc, 0xab, 0x09, 0xd0, 0xc8, 0xd4, 0x66, 0xb1, 0x76, 0xfb, 0x83, 0x1c, 0xf7, 0x26, 0x7e};
    static const uint8_t kEnd[16] = {0xf8, 0x5a, 0x8c, 0x6a, 0xde, 0xf5, 0xd9, 0x7e, 0xec, 0xe9, 0x0c, 0xe3, 0x75, 0x8f, 0x29, 0x0b};
    size_t p = dec.pos;
    if (p + 20 > b.size() || std::memcmp(b.data() + p, kId, 16) != 0) { d.err = "footer id missing"; return d; }
    p += 20;
    size_t pad = 16 - p % 16;
    if (p + pad + 4 + 120 + 16 != b.size()) { d.err = "footer size wrong"; return d; }
    for (size_t k = 0; k < pad; ++k)
        if (b[p + k] != 0) { d.err = "footer padding not zero"; return d; }
    p += pad;
    uint32_t v2 = 0;
    std::memcpy(&v2, b.data() + p, 4);
    if (v2 != d.version) { d.err = "footer version differs"; return d; }
    p += 4;
    for (size_t k = 0; k < 120; ++k)
        if (b[p + k] != 0) { d.err = "footer zeros missing"; return d; }
    if (std::memcmp(b.data() + p + 120, kEnd, 16) != 0) d.err = "footer magic wrong";
    return d;
}

}  // namespace mar::fbxtest
