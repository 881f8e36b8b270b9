#include "core/io/fbx_binary.h"

#include <cstring>
#include <limits>

#include <zlib.h>

namespace mar::fbx {
namespace {

constexpr size_t kNullRecord = 13;  // end offset, property count, list length (3 x uint32) + name length

template <class T>
void put(std::vector<uint8_t>& out, T v) {
    // resize + memcpy rather than insert(range): GCC 12 reports a false -Wstringop-overflow for the
    // inlined range insert of a few bytes. Little-endian hosts only (x86-64, arm64), as the format is.
    const size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, &v, sizeof(T));
}

template <class T>
Property scalar(char type, T v) {
    Property p;
    p.type = type;
    put(p.payload, v);
    return p;
}

template <class T>
Property array(char type, const std::vector<T>& v) {
    Property p;
    p.type = type;
    const size_t bytes = v.size() * sizeof(T);
    const uint8_t* src = v.empty() ? nullptr : reinterpret_cast<const uint8_t*>(v.data());
    std::vector<uint8_t> packed;
    uint32_t encoding = 0;
    // Small arrays are not worth a zlib stream (readers accept both).
    if (bytes >= 64 && bytes <= std::numeric_limits<uLong>::max()) {
        uLongf cap = compressBound(static_cast<uLong>(bytes));
        packed.resize(cap);
        if (compress(packed.data(), &cap, src, static_cast<uLong>(bytes)) == Z_OK && cap < bytes) {
            packed.resize(cap);
            encoding = 1;
        }
    }
    if (encoding == 0) packed.assign(src, src + bytes);
    put<uint32_t>(p.payload, static_cast<uint32_t>(v.size()));
    put<uint32_t>(p.payload, encoding);
    put<uint32_t>(p.payload, static_cast<uint32_t>(packed.size()));
    p.payload.insert(p.payload.end(), packed.begin(), packed.end());
    return p;
}

Property bytesProp(char type, const uint8_t* data, size_t n) {
    Property p;
    p.type = type;
    put<uint32_t>(p.payload, static_cast<uint32_t>(n));
    if (n) p.payload.insert(p.payload.end(), data, data + n);
    return p;
}

bool writeNode(const Node& n, std::vector<uint8_t>& out, std::string& err) {
    if (n.name.empty() || n.name.size() > 255) {
        err = "FBX node name '" + n.name.substr(0, 40) + "' is empty or longer than 255 bytes";
        return false;
    }
    const size_t start = out.size();
    size_t propBytes = 0;
    for (const Property& p : n.props) propBytes += 1 + p.payload.size();
    put<uint32_t>(out, 0);  // end offset, patched below
    put<uint32_t>(out, static_cast<uint32_t>(n.props.size()));
    put<uint32_t>(out, static_cast<uint32_t>(propBytes));
    out.push_back(static_cast<uint8_t>(n.name.size()));
    out.insert(out.end(), n.name.begin(), n.name.end());
    for (const Property& p : n.props) {
        out.push_back(static_cast<uint8_t>(p.type));
        out.insert(out.end(), p.payload.begin(), p.payload.end());
    }
    for (const Node& c : n.children)
        if (!writeNode(c, out, err)) return false;
    // Nested lists end with a null record; the SDK also writes one for nodes with no properties.
    if (!n.children.empty() || n.props.empty()) out.insert(out.end(), kNullRecord, 0);
    if (out.size() > std::numeric_limits<uint32_t>::max()) {
        err = "FBX file would exceed 4 GiB (32-bit offsets of version 7.4)";
        return false;
    }
    const uint32_t end = static_cast<uint32_t>(out.size());
    std::memcpy(out.data() + start, &end, sizeof end);
    return true;
}

}  // namespace

Property boolProp(bool v) { return scalar<uint8_t>('C', v ? 1 : 0); }
Property i16(int16_t v) { return scalar('Y', v); }
Property i32(int32_t v) { return scalar('I', v); }
Property i64(int64_t v) { return scalar('L', v); }
Property f32(float v) { return scalar('F', v); }
Property f64(double v) { return scalar('D', v); }
Property str(std::string_view s) { return bytesProp('S', reinterpret_cast<const uint8_t*>(s.data()), s.size()); }
Property raw(const std::vector<uint8_t>& b) { return bytesProp('R', b.data(), b.size()); }
Property f32Array(const std::vector<float>& v) { return array('f', v); }
Property f64Array(const std::vector<double>& v) { return array('d', v); }
Property i64Array(const std::vector<int64_t>& v) { return array('l', v); }
Property i32Array(const std::vector<int32_t>& v) { return array('i', v); }
Property boolArray(const std::vector<uint8_t>& v) { return array('b', v); }

std::string objectName(std::string_view name, std::string_view cls) {
    std::string s(name);
    s.push_back('\0');
    s.push_back('\1');
    s.append(cls);
    return s;
}

Result<std::vector<uint8_t>> encode(const std::vector<Node>& topLevel, uint32_t version) {
    using R = Result<std::vector<uint8_t>>;
    if (version >= 7500) return R::error(Code::Unsupported, "FBX versions 7.5 and later (64-bit offsets) are not written");
    try {
        std::vector<uint8_t> out;
        out.reserve(1u << 16);
        static const char kMagic[] = "Kaydara FBX Binary  \0\x1a";  // + implicit '\0': 23 bytes
        out.insert(out.end(), kMagic, kMagic + 23);
        put<uint32_t>(out, version);
        std::string err;
        for (const Node& n : topLevel)
            if (!writeNode(n, out, err)) return R::error(Code::Internal, err);
        out.insert(out.end(), kNullRecord, 0);
        static const uint8_t kFooterId[16] = {0xfa, 0xbc, 0xab, 0x09, 0xd0, 0xc8, 0xd4, 0x66,
                                              0xb1, 0x76, 0xfb, 0x83, 0x1c, 0xf7, 0x26, 0x7e};
        static const uint8_t kFooterMagic[16] = {0xf8, 0x5a, 0x8c, 0x6a, 0xde, 0xf5, 0xd9, 0x7e,
                                                 0xec, 0xe9, 0x0c, 0xe3, 0x75, 0x8f, 0x29, 0x0b};
        out.insert(out.end(), kFooterId, kFooterId + 16);
        out.insert(out.end(), 4, 0);
        // Pad to a 16-byte boundary; an already aligned file gets a full 16 bytes (as the SDK does).
        size_t pad = 16 - out.size() % 16;
        out.insert(out.end(), pad, 0);
        put<uint32_t>(out, version);
        out.insert(out.end(), 120, 0);
        out.insert(out.end(), kFooterMagic, kFooterMagic + 16);
        return out;
    } catch (const std::exception& e) {
        return R::error(Code::Internal, std::string("cannot encode FBX: ") + e.what());
    }
}

}  // namespace mar::fbx
