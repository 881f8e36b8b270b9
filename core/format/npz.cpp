// [SECTION] byte helpers
// [SECTION] dtype and header dictionary
// [SECTION] npy parsing
// [SECTION] NpyArray accessors and builders
// [SECTION] zip reading
// [SECTION] npy / zip writing
#include "core/format/npz.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string_view>
#include <system_error>

namespace mar {
namespace {

// ---------------------------------------------------------------- [SECTION] byte helpers

uint16_t rd16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t rd32(const uint8_t* p) {
    return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
           (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
uint64_t rd64(const uint8_t* p) { return static_cast<uint64_t>(rd32(p)) | (static_cast<uint64_t>(rd32(p + 4)) << 32); }

void wr16(std::vector<uint8_t>& o, uint32_t v) {
    o.push_back(static_cast<uint8_t>(v));
    o.push_back(static_cast<uint8_t>(v >> 8));
}
void wr32(std::vector<uint8_t>& o, uint32_t v) {
    wr16(o, v & 0xFFFFu);
    wr16(o, v >> 16);
}
void wr64(std::vector<uint8_t>& o, uint64_t v) {
    wr32(o, static_cast<uint32_t>(v));
    wr32(o, static_cast<uint32_t>(v >> 32));
}

// Reverses each `width`-byte element in place.
void swapElements(uint8_t* p, size_t bytes, size_t width) {
    if (width < 2) return;
    for (size_t i = 0; i + width <= bytes; i += width) std::reverse(p + i, p + i + width);
}

bool mulOverflow(uint64_t a, uint64_t b, uint64_t& out) { return __builtin_mul_overflow(a, b, &out); }

std::string label(const std::string& name) { return name.empty() ? std::string("array") : "member '" + name + "'"; }

uint32_t crc32Of(const uint8_t* p, size_t n) { return static_cast<uint32_t>(crc32_z(0, p, n)); }

// ------------------------------------------------------ [SECTION] dtype and header dictionary

struct Dtype {
    char kind = 0;
    size_t itemSize = 0;
    bool swap = false;           // file byte order differs from the host's
    std::string unreadable;      // why it cannot be decoded, when it cannot
    std::string normalised;
};

Dtype parseDescr(const std::string& d) {
    Dtype t;
    size_t i = 0;
    char order = '=';
    if (i < d.size() && (d[i] == '<' || d[i] == '>' || d[i] == '|' || d[i] == '=')) order = d[i++];
    bool fileBig = order == '>' || (order == '=' && std::endian::native == std::endian::big);
    t.swap = fileBig != (std::endian::native == std::endian::big);
    if (i >= d.size()) {
        t.unreadable = "empty dtype";
        return t;
    }
    char k = d[i++];
    uint64_t n = 0;
    bool haveDigits = false;
    for (; i < d.size(); ++i) {
        if (d[i] < '0' || d[i] > '9' || n > (1u << 30)) {
            t.unreadable = "unsupported dtype '" + d + "'";
            return t;
        }
        n = n * 10 + static_cast<uint64_t>(d[i] - '0');
        haveDigits = true;
    }
    if (k == 'O') {
        t.unreadable = "is a pickled Python object array (dtype 'O'), which Marionette cannot read; re-save it "
                       "with a plain dtype (e.g. np.asarray(x, dtype=np.float32) or str(x))";
        t.normalised = "O";
        return t;
    }
    if (k == '?') k = 'b', n = 1, haveDigits = true;
    if (k == 'a') k = 'S';
    auto bad = [&] {
        t.unreadable = "has unsupported dtype '" + d + "'";
        t.normalised = d;
        return t;
    };
    if (!haveDigits) return bad();
    switch (k) {
        case 'f':
            if (n != 2 && n != 4 && n != 8) return bad();
            t.itemSize = n;
            break;
        case 'i':
        case 'u':
            if (n != 1 && n != 2 && n != 4 && n != 8) return bad();
            t.itemSize = n;
            break;
        case 'b':
            if (n != 1) return bad();
            t.itemSize = 1;
            break;
        case 'U':
            t.itemSize = n * 4;
            break;
        case 'S':
            t.itemSize = n;
            t.swap = false;
            break;
        default:
            return bad();  // complex, datetime, void, ...
    }
    t.kind = k;
    t.normalised = std::string(1, k) + std::to_string(n);
    if (k == 'U') t.normalised = "U" + std::to_string(n);
    return t;
}

struct Header {
    std::string descr;
    bool descrIsList = false;
    bool fortran = false;
    std::vector<size_t> shape;
    bool haveDescr = false, haveFortran = false, haveShape = false;
};

// The header is a Python dict literal written by numpy's repr; parse just that grammar.
class DictParser {
public:
    explicit DictParser(std::string_view s) : s_(s) {}

    Status parse(Header& h) {
        ws();
        if (!eat('{')) return fail("header does not start with '{'");
        for (;;) {
            ws();
            if (eat('}')) break;
            std::string key;
            if (Status st = str(key); !st) return st;
            ws();
            if (!eat(':')) return fail("expected ':' after key '" + key + "'");
            ws();
            if (key == "descr") {
                if (peek() == '[') {
                    h.descrIsList = true;
                    if (Status st = skipBracketed(); !st) return st;
                } else if (Status st = str(h.descr); !st) {
                    return st;
                }
                h.haveDescr = true;
            } else if (key == "fortran_order") {
                if (word("True")) h.fortran = true;
                else if (word("False")) h.fortran = false;
                else return fail("fortran_order is not True or False");
                h.haveFortran = true;
            } else if (key == "shape") {
                if (Status st = tuple(h.shape); !st) return st;
                h.haveShape = true;
            } else {
                return fail("unexpected key '" + key + "'");
            }
            ws();
            if (eat(',')) continue;
            ws();
            if (eat('}')) break;
            return fail("expected ',' or '}'");
        }
        ws();
        if (pos_ != s_.size()) return fail("trailing characters after the dictionary");
        if (!h.haveDescr || !h.haveFortran || !h.haveShape)
            return fail("header lacks one of 'descr', 'fortran_order', 'shape'");
        return Status::ok();
    }

private:
    char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
    bool eat(char c) {
        if (peek() != c) return false;
        ++pos_;
        return true;
    }
    void ws() {
        while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) ++pos_;
    }
    bool word(std::string_view w) {
        if (s_.substr(pos_, w.size()) != w) return false;
        pos_ += w.size();
        return true;
    }
    static Status fail(const std::string& m) { return Status::error(Code::Corrupt, "bad npy header: " + m); }

    Status str(std::string& out) {
        char q = peek();
        if (q != '\'' && q != '"') return fail("expected a quoted string");
        ++pos_;
        out.clear();
        while (pos_ < s_.size() && s_[pos_] != q) {
            if (s_[pos_] == '\\' && pos_ + 1 < s_.size()) ++pos_;
            out += s_[pos_++];
        }
        if (!eat(q)) return fail("unterminated string");
        return Status::ok();
    }
    Status skipBracketed() {
        int depth = 0;
        while (pos_ < s_.size()) {
            char c = s_[pos_];
            if (c == '\'' || c == '"') {
                std::string ignored;
                if (Status st = str(ignored); !st) return st;
                continue;
            }
            ++pos_;
            if (c == '[' || c == '(') ++depth;
            if (c == ']' || c == ')') {
                if (--depth == 0) return Status::ok();
            }
        }
        return fail("unterminated structured dtype");
    }
    Status tuple(std::vector<size_t>& out) {
        out.clear();
        if (!eat('(')) return fail("shape is not a tuple");
        for (;;) {
            ws();
            if (eat(')')) return Status::ok();
            if (peek() < '0' || peek() > '9') return fail("shape holds a non-integer");
            uint64_t v = 0;
            while (peek() >= '0' && peek() <= '9') {
                if (v > (std::numeric_limits<uint64_t>::max() - 9) / 10) return fail("shape dimension too large");
                v = v * 10 + static_cast<uint64_t>(peek() - '0');
                ++pos_;
            }
            eat('L');  // Python 2 longs
            if (out.size() >= 32) return fail("more than 32 dimensions");
            out.push_back(static_cast<size_t>(v));
            ws();
            if (eat(',')) continue;
            ws();
            if (eat(')')) return Status::ok();
            return fail("expected ',' or ')' in shape");
        }
    }

    std::string_view s_;
    size_t pos_ = 0;
};

// ----------------------------------------------------------------- [SECTION] npy parsing

// Parses the npy in `bytes`. When `owned` holds those same bytes, the array takes them over
// (header erased in place) instead of copying the data.
Result<NpyArray> parseNpyImpl(std::span<const uint8_t> bytes, std::vector<uint8_t>* owned) {
    static const uint8_t kMagic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
    if (bytes.size() < 10) {
        if (bytes.size() >= 6 && std::memcmp(bytes.data(), kMagic, 6) != 0) return Result<NpyArray>::error(Code::Corrupt, "not a .npy array (bad magic)");
        return Result<NpyArray>::error(Code::Corrupt, "truncated .npy header (" + std::to_string(bytes.size()) + " bytes)");
    }
    if (std::memcmp(bytes.data(), kMagic, 6) != 0) return Result<NpyArray>::error(Code::Corrupt, "not a .npy array (bad magic)");
    uint8_t major = bytes[6], minor = bytes[7];
    size_t hstart = 0, hlen = 0;
    if (major == 1) {
        hstart = 10;
        hlen = rd16(bytes.data() + 8);
    } else if (major == 2 || major == 3) {
        if (bytes.size() < 12) return Result<NpyArray>::error(Code::Corrupt, "truncated .npy header");
        hstart = 12;
        hlen = rd32(bytes.data() + 8);
    } else {
        return Result<NpyArray>::error(Code::Unsupported, "unsupported .npy format version " + std::to_string(major) + "." + std::to_string(minor));
    }
    if (hlen > bytes.size() - hstart) return Result<NpyArray>::error(Code::Corrupt, "truncated .npy header (declares " + std::to_string(hlen) + " bytes)");
    std::string_view text(reinterpret_cast<const char*>(bytes.data() + hstart), hlen);
    Header h;
    if (Status st = DictParser(text).parse(h); !st) return st;

    NpyArray a;
    a.shape = h.shape;
    a.fortranOrder = h.fortran;
    Dtype t = h.descrIsList ? Dtype{} : parseDescr(h.descr);
    if (h.descrIsList) t.unreadable = "has a structured dtype (record array), which Marionette cannot read", t.normalised = "V";
    a.dtype = t.normalised;
    if (!t.unreadable.empty()) {
        a.unreadable = t.unreadable;
        return a;
    }
    a.kind = t.kind;
    a.itemSize = t.itemSize;
    uint64_t count = 1;
    for (size_t d : a.shape)
        if (mulOverflow(count, d, count)) return Result<NpyArray>::error(Code::Corrupt, "shape " + a.shapeString() + " overflows");
    uint64_t need = 0;
    if (mulOverflow(count, a.itemSize, need) || need > kNpyMaxBytes)
        return Result<NpyArray>::error(Code::Corrupt, "shape " + a.shapeString() + " of " + a.dtype + " exceeds the " +
                                       std::to_string(kNpyMaxBytes >> 30) + " GiB array limit");
    size_t dataStart = hstart + hlen;
    size_t have = bytes.size() - dataStart;
    if (have != need)
        return Result<NpyArray>::error(Code::Corrupt, "data is " + std::to_string(have) + " bytes but shape " + a.shapeString() + " of " +
                                       a.dtype + " needs " + std::to_string(need));
    if (owned && owned->data() == bytes.data() && owned->size() == bytes.size()) {
        owned->erase(owned->begin(), owned->begin() + static_cast<std::ptrdiff_t>(dataStart));
        a.data = std::move(*owned);
    } else {
        a.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(dataStart), bytes.end());
    }
    if (t.swap) swapElements(a.data.data(), a.data.size(), a.kind == 'U' ? 4 : a.itemSize);
    return a;
}

// ------------------------------------------------- [SECTION] NpyArray accessors and builders

float halfToFloat(uint16_t h) {
    uint32_t sign = (h >> 15) & 1u, exp = (h >> 10) & 0x1Fu, man = h & 0x3FFu;
    float v;
    if (exp == 0) v = std::ldexp(static_cast<float>(man), -24);
    else if (exp == 31) v = man ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
    else v = std::ldexp(static_cast<float>(man | 0x400u), static_cast<int>(exp) - 25);
    return sign ? -v : v;
}

template <class T>
T load(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

template <size_t W>
void permuteFortranToC(const uint8_t* src, uint8_t* dst, const std::vector<size_t>& shape, size_t width) {
    size_t n = shape.size();
    std::vector<size_t> stride(n), idx(n, 0);
    size_t s = 1;
    for (size_t k = 0; k < n; ++k) stride[k] = s, s *= shape[k];
    size_t total = s, off = 0;
    for (size_t e = 0; e < total; ++e) {
        if constexpr (W > 0) std::memcpy(dst + e * W, src + off * W, W);
        else std::memcpy(dst + e * width, src + off * width, width);
        for (size_t k = n; k-- > 0;) {
            off += stride[k];
            if (++idx[k] < shape[k]) break;
            off -= stride[k] * shape[k];
            idx[k] = 0;
        }
    }
}

// Converts numeric elements to Out; `integral` rejects floats with a fraction.
template <class Out>
Status convertNumeric(const NpyArray& a, std::vector<Out>& out, bool integral) {
    if (!a.unreadable.empty()) return Status::error(Code::Corrupt, label(a.name) + " " + a.unreadable);
    if (!a.isNumeric()) return Status::error(Code::Corrupt, label(a.name) + " holds " + a.dtype + " strings, not numbers");
    size_t n = a.size();
    if (a.data.size() != n * a.itemSize) return Status::error(Code::Corrupt, label(a.name) + " data size does not match its shape");
    std::vector<uint8_t> tmp;
    const uint8_t* p = a.data.data();
    if (a.fortranOrder && a.shape.size() > 1) {
        tmp = a.cOrderData();
        p = tmp.data();
    }
    out.resize(n);
    if constexpr (std::is_same_v<Out, float>) {
        if (a.kind == 'f' && a.itemSize == 4) {
            if (n) std::memcpy(out.data(), p, n * 4);
            return Status::ok();
        }
    }
    auto fromFloat = [&](double v, size_t i) -> bool {
        if (integral) {
            if (!std::isfinite(v) || v != std::floor(v) || std::fabs(v) > 9.0e18) return false;
            out[i] = static_cast<Out>(static_cast<int64_t>(v));
        } else {
            out[i] = static_cast<Out>(v);
        }
        return true;
    };
    for (size_t i = 0; i < n; ++i) {
        const uint8_t* e = p + i * a.itemSize;
        switch (a.kind) {
            case 'f': {
                double v = a.itemSize == 8 ? load<double>(e) : a.itemSize == 4 ? double(load<float>(e)) : double(halfToFloat(load<uint16_t>(e)));
                if (!fromFloat(v, i))
                    return Status::error(Code::Corrupt, label(a.name) + " element " + std::to_string(i) + " is not an integer");
                break;
            }
            case 'i': {
                int64_t v = a.itemSize == 1 ? load<int8_t>(e) : a.itemSize == 2 ? load<int16_t>(e) : a.itemSize == 4 ? load<int32_t>(e) : load<int64_t>(e);
                out[i] = static_cast<Out>(v);
                break;
            }
            case 'u': {
                uint64_t v = a.itemSize == 1 ? load<uint8_t>(e) : a.itemSize == 2 ? load<uint16_t>(e) : a.itemSize == 4 ? load<uint32_t>(e) : load<uint64_t>(e);
                out[i] = static_cast<Out>(v);  // u8 above INT64_MAX wraps (documented)
                break;
            }
            default:  // 'b'
                out[i] = static_cast<Out>(e[0] != 0);
        }
    }
    return Status::ok();
}

void appendUtf8(std::string& s, uint32_t c) {
    if (c < 0x80) s += static_cast<char>(c);
    else if (c < 0x800) s += static_cast<char>(0xC0 | (c >> 6)), s += static_cast<char>(0x80 | (c & 0x3F));
    else if (c < 0x10000) s += static_cast<char>(0xE0 | (c >> 12)), s += static_cast<char>(0x80 | ((c >> 6) & 0x3F)), s += static_cast<char>(0x80 | (c & 0x3F));
    else s += static_cast<char>(0xF0 | (c >> 18)), s += static_cast<char>(0x80 | ((c >> 12) & 0x3F)), s += static_cast<char>(0x80 | ((c >> 6) & 0x3F)), s += static_cast<char>(0x80 | (c & 0x3F));
}

// Decodes UTF-8 to code points; invalid sequences become U+FFFD.
std::vector<uint32_t> decodeUtf8(const std::string& s) {
    std::vector<uint32_t> out;
    for (size_t i = 0; i < s.size();) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
        uint32_t cp = len == 1 ? c : len == 2 ? (c & 0x1Fu) : len == 3 ? (c & 0x0Fu) : (c & 0x07u);
        bool ok = len > 0 && i + static_cast<size_t>(len) <= s.size();
        for (int k = 1; ok && k < len; ++k) {
            unsigned char cc = static_cast<unsigned char>(s[i + static_cast<size_t>(k)]);
            if ((cc >> 6) != 2) ok = false;
            cp = (cp << 6) | (cc & 0x3Fu);
        }
        if (!ok) {
            out.push_back(0xFFFD);
            ++i;
            continue;
        }
        out.push_back(cp);
        i += static_cast<size_t>(len);
    }
    return out;
}

NpyArray makeArray(char kind, size_t itemSize, std::vector<size_t> shape, const void* src, size_t count) {
    NpyArray a;
    a.kind = kind;
    a.itemSize = itemSize;
    a.dtype = std::string(1, kind) + std::to_string(itemSize);
    a.shape = std::move(shape);
    a.data.resize(count * itemSize);
    if (count) std::memcpy(a.data.data(), src, count * itemSize);
    return a;
}

}  // namespace

size_t NpyArray::size() const {
    size_t n = 1;
    for (size_t d : shape) n *= d;
    return n;
}

std::string NpyArray::shapeString() const {
    std::string s = "(";
    for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    if (shape.size() == 1) s += ",";
    return s + ")";
}

std::vector<uint8_t> NpyArray::cOrderData() const {
    if (!fortranOrder || shape.size() < 2 || data.size() != size() * itemSize) return data;
    std::vector<uint8_t> out(data.size());
    switch (itemSize) {
        case 1: permuteFortranToC<1>(data.data(), out.data(), shape, 1); break;
        case 2: permuteFortranToC<2>(data.data(), out.data(), shape, 2); break;
        case 4: permuteFortranToC<4>(data.data(), out.data(), shape, 4); break;
        case 8: permuteFortranToC<8>(data.data(), out.data(), shape, 8); break;
        default: permuteFortranToC<0>(data.data(), out.data(), shape, itemSize);
    }
    return out;
}

Result<std::vector<float>> NpyArray::toFloats() const {
    std::vector<float> v;
    if (Status st = convertNumeric(*this, v, false); !st) return st;
    return v;
}
Result<std::vector<double>> NpyArray::toDoubles() const {
    std::vector<double> v;
    if (Status st = convertNumeric(*this, v, false); !st) return st;
    return v;
}
Result<std::vector<int64_t>> NpyArray::toInts() const {
    std::vector<int64_t> v;
    if (Status st = convertNumeric(*this, v, true); !st) return st;
    return v;
}

Result<std::vector<std::string>> NpyArray::asStrings() const {
    if (!unreadable.empty()) return Result<std::vector<std::string>>::error(Code::Corrupt, label(name) + " " + unreadable);
    if (kind != 'U' && kind != 'S')
        return Result<std::vector<std::string>>::error(Code::Corrupt, label(name) + " is " + dtype + ", not a string");
    size_t n = size();
    if (data.size() != n * itemSize) return Result<std::vector<std::string>>::error(Code::Corrupt, label(name) + " data size does not match its shape");
    std::vector<uint8_t> c = cOrderData();
    std::vector<std::string> out(n);
    for (size_t i = 0; i < n; ++i) {
        const uint8_t* e = c.data() + i * itemSize;
        std::string& s = out[i];
        if (kind == 'S') {
            size_t len = itemSize;
            while (len > 0 && e[len - 1] == 0) --len;
            s.assign(reinterpret_cast<const char*>(e), len);
        } else {
            size_t len = itemSize / 4;
            while (len > 0 && load<uint32_t>(e + (len - 1) * 4) == 0) --len;
            for (size_t k = 0; k < len; ++k) {
                uint32_t cp = load<uint32_t>(e + k * 4);
                if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
                    return Result<std::vector<std::string>>::error(Code::Corrupt, label(name) + " holds an invalid character");
                appendUtf8(s, cp);
            }
        }
    }
    return out;
}

Result<std::string> NpyArray::asString() const {
    auto all = asStrings();
    if (!all) return all.status();
    if (all->size() == 1) return (*all)[0];
    size_t chars = kind == 'U' ? itemSize / 4 : itemSize;
    if (chars == 1) {
        std::string s;
        for (const auto& e : *all) s += e;
        return s;
    }
    return Result<std::string>::error(Code::Corrupt, label(name) + " holds " + std::to_string(all->size()) + " strings, expected one");
}

NpyArray NpyArray::fromFloats(std::vector<size_t> shape, const std::vector<float>& v) { return makeArray('f', 4, std::move(shape), v.data(), v.size()); }
NpyArray NpyArray::fromDoubles(std::vector<size_t> shape, const std::vector<double>& v) { return makeArray('f', 8, std::move(shape), v.data(), v.size()); }
NpyArray NpyArray::fromInt32(std::vector<size_t> shape, const std::vector<int32_t>& v) { return makeArray('i', 4, std::move(shape), v.data(), v.size()); }
NpyArray NpyArray::fromInt64(std::vector<size_t> shape, const std::vector<int64_t>& v) { return makeArray('i', 8, std::move(shape), v.data(), v.size()); }
NpyArray NpyArray::fromUInt8(std::vector<size_t> shape, const std::vector<uint8_t>& v) { return makeArray('u', 1, std::move(shape), v.data(), v.size()); }
NpyArray NpyArray::fromUInt32(std::vector<size_t> shape, const std::vector<uint32_t>& v) { return makeArray('u', 4, std::move(shape), v.data(), v.size()); }

NpyArray NpyArray::fromString(const std::string& utf8) {
    std::vector<uint32_t> cps = decodeUtf8(utf8);
    // numpy never writes U0; an empty string is U1 holding a NUL.
    if (cps.empty()) cps.push_back(0);
    NpyArray a = makeArray('U', 4 * cps.size(), {}, cps.data(), 1);
    a.dtype = "U" + std::to_string(cps.size());
    return a;
}

NpyArray NpyArray::fromBytes(const std::string& bytes) {
    std::string b = bytes.empty() ? std::string(1, '\0') : bytes;
    NpyArray a = makeArray('S', b.size(), {}, b.data(), 1);
    return a;
}

Result<NpyArray> parseNpy(std::span<const uint8_t> bytes) {
    try {
        return parseNpyImpl(bytes, nullptr);
    } catch (const std::exception& ex) {
        return Result<NpyArray>::error(Code::Corrupt, std::string("cannot read npy: ") + ex.what());
    }
}

// ---------------------------------------------------------------- [SECTION] zip reading
namespace {

constexpr uint32_t kSigLocal = 0x04034b50, kSigCentral = 0x02014b50, kSigEocd = 0x06054b50;
constexpr uint32_t kSigZip64Eocd = 0x06064b50, kSigZip64Locator = 0x07064b50;
constexpr uint64_t kMaxMember = kNpyMaxBytes + (1u << 20);  // array data + a generous header

Status inflateRaw(const uint8_t* src, uint64_t srcLen, uint8_t* dst, uint64_t dstLen) {
    z_stream zs{};
    if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) return Status::error(Code::Internal, "cannot initialise zlib");
    const uInt kChunk = 1u << 30;
    zs.next_out = dst;
    uint64_t inLeft = srcLen, outLeft = dstLen;
    int rc = Z_OK;
    zs.next_in = const_cast<Bytef*>(src);
    for (;;) {
        if (zs.avail_in == 0 && inLeft > 0) {
            zs.avail_in = static_cast<uInt>(std::min<uint64_t>(inLeft, kChunk));
            inLeft -= zs.avail_in;
        }
        if (zs.avail_out == 0 && outLeft > 0) {
            zs.avail_out = static_cast<uInt>(std::min<uint64_t>(outLeft, kChunk));
            outLeft -= zs.avail_out;
        }
        uint8_t spare = 0;
        bool probing = zs.avail_out == 0;  // all declared output produced: anything more is an error
        if (probing) zs.next_out = &spare, zs.avail_out = 1;
        rc = inflate(&zs, Z_NO_FLUSH);
        if (probing && zs.avail_out == 0) {
            inflateEnd(&zs);
            return Status::error(Code::Corrupt, "deflate data is longer than the declared size");
        }
        if (rc == Z_STREAM_END) break;
        if (rc == Z_BUF_ERROR && zs.avail_in == 0 && inLeft == 0) {
            inflateEnd(&zs);
            return Status::error(Code::Corrupt, "deflate data is truncated");
        }
        if (rc != Z_OK && rc != Z_BUF_ERROR) {
            std::string m = zs.msg ? zs.msg : "error " + std::to_string(rc);
            inflateEnd(&zs);
            return Status::error(Code::Corrupt, "corrupt deflate data (" + m + ")");
        }
        if (probing) zs.avail_out = 0;
    }
    uint64_t produced = zs.total_out;
    inflateEnd(&zs);
    if (produced != dstLen)
        return Status::error(Code::Corrupt, "deflate data is " + std::to_string(produced) + " bytes, declared " + std::to_string(dstLen));
    return Status::ok();
}

}  // namespace

namespace {

Result<NpzArchive> readNpzImpl(std::span<const uint8_t> b) {
    using R = Result<NpzArchive>;
    const uint64_t size = b.size();
    const uint8_t* base = b.data();
    if (size >= 6 && std::memcmp(base, "\x93NUMPY", 6) == 0) return R::error(Code::Corrupt, "this is a single .npy array, not an .npz archive");
    if (size < 22) return R::error(Code::Corrupt, "not a zip archive (only " + std::to_string(size) + " bytes)");
    // End of central directory: last record, followed by at most a 64 KiB comment.
    uint64_t eocd = UINT64_MAX;
    for (uint64_t p = size - 22 + 1; p-- > 0 && size - p <= 22 + 65535;) {
        if (rd32(base + p) == kSigEocd && p + 22 + rd16(base + p + 20) <= size) {
            eocd = p;
            break;
        }
    }
    if (eocd == UINT64_MAX) {
        if (rd32(base) == kSigLocal) return R::error(Code::Corrupt, "zip archive is truncated (no end-of-central-directory record)");
        return R::error(Code::Corrupt, "not a zip archive (no end-of-central-directory record)");
    }
    const uint8_t* e = base + eocd;
    uint32_t disk = rd16(e + 4), cdDisk = rd16(e + 6);
    uint64_t entries = rd16(e + 10), cdSize = rd32(e + 12), cdOffset = rd32(e + 16);
    uint64_t cdEnd = eocd;
    if (eocd >= 20 && rd32(base + eocd - 20) == kSigZip64Locator) {
        const uint8_t* loc = base + eocd - 20;
        uint64_t z = rd64(loc + 8);
        if (z > eocd - 20 || eocd - 20 - z < 56 || rd32(base + z) != kSigZip64Eocd)
            return R::error(Code::Corrupt, "bad zip64 end-of-central-directory record");
        const uint8_t* r = base + z;
        disk = rd32(r + 16);
        cdDisk = rd32(r + 20);
        entries = rd64(r + 32);
        cdSize = rd64(r + 40);
        cdOffset = rd64(r + 48);
        cdEnd = z;
    } else if (entries == 0xFFFF || cdSize == 0xFFFFFFFFu || cdOffset == 0xFFFFFFFFu) {
        return R::error(Code::Corrupt, "zip archive needs zip64 records but has none");
    }
    if (disk != 0 || cdDisk != 0) return R::error(Code::Unsupported, "multi-part zip archives are not supported");
    if (cdOffset > cdEnd || cdSize > cdEnd - cdOffset) return R::error(Code::Corrupt, "zip central directory lies outside the file (truncated?)");
    if (entries > cdSize / 46) return R::error(Code::Corrupt, "zip central directory is too small for " + std::to_string(entries) + " entries");

    struct Entry {
        std::string key;
        uint32_t method, crc;
        uint64_t csize, usize, local, dataStart;
    };
    std::vector<Entry> list;
    uint64_t total = 0;
    uint64_t p = cdOffset;
    const uint64_t cdStop = cdOffset + cdSize;
    for (uint64_t i = 0; i < entries; ++i) {
        if (cdStop - p < 46 || rd32(base + p) != kSigCentral) return R::error(Code::Corrupt, "corrupt zip central directory entry " + std::to_string(i));
        const uint8_t* c = base + p;
        uint32_t flags = rd16(c + 8), method = rd16(c + 10), crc = rd32(c + 16);
        uint64_t csize = rd32(c + 20), usize = rd32(c + 24);
        uint32_t nameLen = rd16(c + 28), extraLen = rd16(c + 30), commentLen = rd16(c + 32);
        uint64_t local = rd32(c + 42);
        uint64_t entryLen = 46ull + nameLen + extraLen + commentLen;
        if (cdStop - p < entryLen) return R::error(Code::Corrupt, "corrupt zip central directory entry " + std::to_string(i));
        std::string name(reinterpret_cast<const char*>(c + 46), nameLen);
        // ZIP64 extended information: present values replace the saturated 32-bit ones, in order.
        const uint8_t* x = c + 46 + nameLen;
        for (uint32_t k = 0; k + 4 <= extraLen;) {
            uint32_t id = rd16(x + k), len = rd16(x + k + 2);
            if (k + 4 + len > extraLen) return R::error(Code::Corrupt, "member '" + name + "': bad zip extra field");
            if (id == 0x0001) {
                const uint8_t* z = x + k + 4;
                uint32_t used = 0;
                auto take = [&](uint64_t& field) -> bool {
                    if (used + 8 > len) return false;
                    field = rd64(z + used);
                    used += 8;
                    return true;
                };
                if ((usize == 0xFFFFFFFFu && !take(usize)) || (csize == 0xFFFFFFFFu && !take(csize)) ||
                    (local == 0xFFFFFFFFu && !take(local)))
                    return R::error(Code::Corrupt, "member '" + name + "': bad zip64 extra field");
            }
            k += 4 + len;
        }
        p += entryLen;

        if (name.empty() || name.back() == '/' || name.rfind("__MACOSX/", 0) == 0) continue;
        std::string key = name;
        if (key.size() > 4 && key.compare(key.size() - 4, 4, ".npy") == 0) key.resize(key.size() - 4);
        auto fail = [&](const std::string& m) { return R::error(Code::Corrupt, "member '" + key + "': " + m); };
        if (flags & 1u) return fail("is encrypted");
        if (method != 0 && method != 8) return fail("uses zip compression method " + std::to_string(method) + " (only stored and deflate are supported)");
        if (usize > kMaxMember) return fail("declares " + std::to_string(usize) + " bytes, over the " + std::to_string(kNpyMaxBytes >> 30) + " GiB limit");
        if (method == 0 && csize != usize) return fail("stored size " + std::to_string(csize) + " differs from its size " + std::to_string(usize));
        if (method == 8 && usize > csize * kDeflateMaxRatio + 4096)
            return fail("declares " + std::to_string(usize) + " bytes from " + std::to_string(csize) + " compressed, an impossible ratio");
        total += usize;
        if (total > kNpzMaxTotalBytes) return fail("archive holds more than " + std::to_string(kNpzMaxTotalBytes >> 30) + " GiB of arrays");
        if (local > size || size - local < 30 || rd32(base + local) != kSigLocal) return fail("local header is missing (truncated?)");
        uint64_t dataStart = local + 30ull + rd16(base + local + 26) + rd16(base + local + 28);
        if (dataStart > size || size - dataStart < csize) return fail("data is truncated");
        list.push_back({key, method, crc, csize, usize, local, dataStart});
    }
    // Overlapping members are how small zip bombs multiply; real archives never overlap.
    std::vector<const Entry*> byOffset;
    for (const Entry& en : list) byOffset.push_back(&en);
    std::sort(byOffset.begin(), byOffset.end(), [](const Entry* a, const Entry* c) { return a->local < c->local; });
    for (size_t i = 1; i < byOffset.size(); ++i)
        if (byOffset[i]->local < byOffset[i - 1]->dataStart + byOffset[i - 1]->csize)
            return R::error(Code::Corrupt, "members '" + byOffset[i - 1]->key + "' and '" + byOffset[i]->key + "' overlap in the archive");

    NpzArchive out;
    for (const Entry& en : list) {
        auto fail = [&](const std::string& m) { return R::error(Code::Corrupt, "member '" + en.key + "': " + m); };
        const uint8_t* src = base + en.dataStart;
        Result<NpyArray> arr = Result<NpyArray>::error("");
        if (en.method == 0) {
            if (crc32Of(src, en.usize) != en.crc) return fail("CRC mismatch (corrupt data)");
            arr = parseNpyImpl({src, en.usize}, nullptr);
        } else {
            std::vector<uint8_t> buf(en.usize);
            if (Status st = inflateRaw(src, en.csize, buf.data(), en.usize); !st) return fail(st.message());
            if (crc32Of(buf.data(), buf.size()) != en.crc) return fail("CRC mismatch (corrupt data)");
            arr = parseNpyImpl({buf.data(), buf.size()}, &buf);
        }
        if (!arr) return fail(arr.message());
        arr->name = en.key;
        if (!out.emplace(en.key, std::move(*arr)).second) return fail("appears twice");
    }
    return out;
}

}  // namespace

Result<NpzArchive> readNpzFromMemory(std::span<const uint8_t> bytes) {
    try {
        return readNpzImpl(bytes);
    } catch (const std::exception& ex) {
        return Result<NpzArchive>::error(Code::Corrupt, std::string("cannot read npz: ") + ex.what());
    }
}

namespace {

Result<std::vector<uint8_t>> readFile(const std::filesystem::path& path) {
    std::error_code ec;
    uint64_t n = std::filesystem::file_size(path, ec);
    if (ec) return Result<std::vector<uint8_t>>::error(Code::Io, "cannot open '" + path.string() + "': " + ec.message());
    if (n > kNpzMaxFileBytes)
        return Result<std::vector<uint8_t>>::error(Code::Io, "'" + path.string() + "' is larger than " + std::to_string(kNpzMaxFileBytes >> 30) + " GiB");
    std::ifstream f(path, std::ios::binary);
    if (!f) return Result<std::vector<uint8_t>>::error(Code::Io, "cannot open '" + path.string() + "'");
    std::vector<uint8_t> buf(n);
    if (n && !f.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(n)))
        return Result<std::vector<uint8_t>>::error(Code::Io, "cannot read '" + path.string() + "'");
    return buf;
}

}  // namespace

Result<NpzArchive> readNpz(const std::filesystem::path& path) {
    try {
        auto bytes = readFile(path);
        if (!bytes) return bytes.status();
        auto r = readNpzFromMemory(*bytes);
        if (!r) return Result<NpzArchive>::error(r.code(), path.filename().string() + ": " + r.message());
        return r;
    } catch (const std::exception& ex) {
        return Result<NpzArchive>::error(Code::Io, path.filename().string() + ": " + ex.what());
    }
}

Result<NpyArray> readNpy(const std::filesystem::path& path) {
    try {
        auto bytes = readFile(path);
        if (!bytes) return bytes.status();
        auto r = parseNpyImpl(*bytes, &*bytes);
        if (!r) return Result<NpyArray>::error(r.code(), path.filename().string() + ": " + r.message());
        return r;
    } catch (const std::exception& ex) {
        return Result<NpyArray>::error(Code::Io, path.filename().string() + ": " + ex.what());
    }
}

// ---------------------------------------------------------- [SECTION] npy / zip writing

Result<std::vector<uint8_t>> writeNpy(const NpyArray& a) {
    using R = Result<std::vector<uint8_t>>;
    if (!a.unreadable.empty()) return R::error(Code::InvalidArgument, label(a.name) + " cannot be written: " + a.unreadable);
    bool okKind = ((a.kind == 'f') && (a.itemSize == 2 || a.itemSize == 4 || a.itemSize == 8)) ||
                  ((a.kind == 'i' || a.kind == 'u') && (a.itemSize == 1 || a.itemSize == 2 || a.itemSize == 4 || a.itemSize == 8)) ||
                  (a.kind == 'b' && a.itemSize == 1) || (a.kind == 'U' && a.itemSize % 4 == 0) || a.kind == 'S';
    if (!okKind) return R::error(Code::InvalidArgument, label(a.name) + " has an invalid dtype for writing");
    uint64_t count = 1, need = 0;
    for (size_t d : a.shape)
        if (mulOverflow(count, d, count)) return R::error(Code::InvalidArgument, label(a.name) + " shape overflows");
    if (mulOverflow(count, a.itemSize, need) || need != a.data.size())
        return R::error(Code::InvalidArgument, label(a.name) + " holds " + std::to_string(a.data.size()) + " bytes but shape " + a.shapeString() + " needs " +
                        std::to_string(need));
    std::string descr;
    bool little = std::endian::native == std::endian::little;
    switch (a.kind) {
        case 'U': descr = std::string(little ? "<" : ">") + "U" + std::to_string(a.itemSize / 4); break;
        case 'S': descr = "|S" + std::to_string(a.itemSize); break;
        case 'b': descr = "|b1"; break;
        default: descr = std::string(a.itemSize == 1 ? "|" : little ? "<" : ">") + a.kind + std::to_string(a.itemSize);
    }
    std::string h = "{'descr': '" + descr + "', 'fortran_order': " + (a.fortranOrder ? "True" : "False") + ", 'shape': " + a.shapeString() + ", }";
    size_t prefix = h.size() + 1 < 65536 - 10 - 64 ? 10 : 12;
    size_t total = prefix + h.size() + 1;
    h.append((64 - total % 64) % 64, ' ');
    h += '\n';
    std::vector<uint8_t> out(prefix + h.size() + a.data.size());
    const uint8_t magic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
    std::memcpy(out.data(), magic, 6);
    out[6] = prefix == 10 ? 1 : 2;
    out[7] = 0;
    for (size_t i = 0; i + 8 < prefix; ++i) out[8 + i] = static_cast<uint8_t>(h.size() >> (8 * i));
    std::memcpy(out.data() + prefix, h.data(), h.size());
    if (!a.data.empty()) std::memcpy(out.data() + prefix + h.size(), a.data.data(), a.data.size());
    return out;
}

namespace {

Result<std::vector<uint8_t>> deflateRaw(const std::vector<uint8_t>& in) {
    z_stream zs{};
    if (deflateInit2(&zs, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        return Result<std::vector<uint8_t>>::error(Code::Internal, "cannot initialise zlib");
    std::vector<uint8_t> out(deflateBound(&zs, static_cast<uLong>(in.size())) + 64);
    const uInt kChunk = 1u << 30;
    zs.next_in = const_cast<Bytef*>(in.data());
    zs.next_out = out.data();
    uint64_t inLeft = in.size(), outLeft = out.size();
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
        if (zs.avail_in == 0 && inLeft) zs.avail_in = static_cast<uInt>(std::min<uint64_t>(inLeft, kChunk)), inLeft -= zs.avail_in;
        if (zs.avail_out == 0 && outLeft) zs.avail_out = static_cast<uInt>(std::min<uint64_t>(outLeft, kChunk)), outLeft -= zs.avail_out;
        rc = deflate(&zs, inLeft == 0 ? Z_FINISH : Z_NO_FLUSH);
        if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) break;
        if (rc == Z_BUF_ERROR && zs.avail_out == 0 && outLeft == 0) break;
    }
    uint64_t produced = zs.total_out;
    deflateEnd(&zs);
    if (rc != Z_STREAM_END) return Result<std::vector<uint8_t>>::error(Code::Internal, "zlib deflate failed");
    out.resize(produced);
    return out;
}

}  // namespace

Result<std::vector<uint8_t>> writeNpzToMemory(const NpzArchive& arrays, bool compress, bool forceZip64) {
    using R = Result<std::vector<uint8_t>>;
    try {
        std::vector<uint8_t> zip, cd;
        uint64_t count = 0;
        bool anyZip64 = forceZip64;
        for (const auto& [key, arr] : arrays) {
            if (key.empty() || key.size() > 60000) return R::error(Code::InvalidArgument, "npz member names must be 1 to 60000 bytes");
            NpyArray named = arr;  // only for error messages
            named.name = key;
            auto npy = writeNpy(named);
            if (!npy) return npy.status();
            std::string name = key + ".npy";
            uint32_t crc = crc32Of(npy->data(), npy->size());
            std::vector<uint8_t> packed;
            if (compress) {
                auto d = deflateRaw(*npy);
                if (!d) return d.status();
                packed = std::move(*d);
            }
            const std::vector<uint8_t>& body = compress ? packed : *npy;
            uint64_t usize = npy->size(), csize = body.size(), offset = zip.size();
            bool z64 = forceZip64 || usize >= 0xFFFFFFFFu || csize >= 0xFFFFFFFFu || offset >= 0xFFFFFFFFu;
            anyZip64 |= z64;
            bool utf8 = std::any_of(name.begin(), name.end(), [](char ch) { return static_cast<unsigned char>(ch) >= 0x80; });
            uint32_t flags = utf8 ? 0x800u : 0u, method = compress ? 8u : 0u, need = z64 ? 45u : 20u;
            // Local header; zip64 members carry both sizes in the extra field, as numpy writes.
            wr32(zip, kSigLocal);
            wr16(zip, need);
            wr16(zip, flags);
            wr16(zip, method);
            wr16(zip, 0);      // time 00:00
            wr16(zip, 0x21);   // date 1980-01-01: fixed for reproducible files
            wr32(zip, crc);
            wr32(zip, z64 ? 0xFFFFFFFFu : static_cast<uint32_t>(csize));
            wr32(zip, z64 ? 0xFFFFFFFFu : static_cast<uint32_t>(usize));
            wr16(zip, static_cast<uint32_t>(name.size()));
            wr16(zip, z64 ? 20u : 0u);
            zip.insert(zip.end(), name.begin(), name.end());
            if (z64) {
                wr16(zip, 1);
                wr16(zip, 16);
                wr64(zip, usize);
                wr64(zip, csize);
            }
            zip.insert(zip.end(), body.begin(), body.end());
            // Central directory entry.
            wr32(cd, kSigCentral);
            wr16(cd, (3u << 8) | need);  // made by Unix
            wr16(cd, need);
            wr16(cd, flags);
            wr16(cd, method);
            wr16(cd, 0);
            wr16(cd, 0x21);
            wr32(cd, crc);
            wr32(cd, z64 ? 0xFFFFFFFFu : static_cast<uint32_t>(csize));
            wr32(cd, z64 ? 0xFFFFFFFFu : static_cast<uint32_t>(usize));
            wr16(cd, static_cast<uint32_t>(name.size()));
            wr16(cd, z64 ? 28u : 0u);
            wr16(cd, 0);                // comment
            wr16(cd, 0);                // disk
            wr16(cd, 0);                // internal attributes
            wr32(cd, 0644u << 16);      // rw-r--r--
            wr32(cd, z64 ? 0xFFFFFFFFu : static_cast<uint32_t>(offset));
            cd.insert(cd.end(), name.begin(), name.end());
            if (z64) {
                wr16(cd, 1);
                wr16(cd, 24);
                wr64(cd, usize);
                wr64(cd, csize);
                wr64(cd, offset);
            }
            ++count;
        }
        uint64_t cdOffset = zip.size(), cdSize = cd.size();
        zip.insert(zip.end(), cd.begin(), cd.end());
        bool z64 = anyZip64 || count >= 0xFFFF || cdOffset >= 0xFFFFFFFFu || cdSize >= 0xFFFFFFFFu;
        if (z64) {
            uint64_t z = zip.size();
            wr32(zip, kSigZip64Eocd);
            wr64(zip, 44);  // size of the rest of this record
            wr16(zip, (3u << 8) | 45u);
            wr16(zip, 45);
            wr32(zip, 0);
            wr32(zip, 0);
            wr64(zip, count);
            wr64(zip, count);
            wr64(zip, cdSize);
            wr64(zip, cdOffset);
            wr32(zip, kSigZip64Locator);
            wr32(zip, 0);
            wr64(zip, z);
            wr32(zip, 1);
        }
        wr32(zip, kSigEocd);
        wr16(zip, 0);
        wr16(zip, 0);
        wr16(zip, z64 ? 0xFFFFu : static_cast<uint32_t>(count));
        wr16(zip, z64 ? 0xFFFFu : static_cast<uint32_t>(count));
        wr32(zip, z64 ? 0xFFFFFFFFu : static_cast<uint32_t>(cdSize));
        wr32(zip, z64 ? 0xFFFFFFFFu : static_cast<uint32_t>(cdOffset));
        wr16(zip, 0);
        return zip;
    } catch (const std::exception& ex) {
        return R::error(Code::Internal, std::string("cannot build npz: ") + ex.what());
    }
}

Status writeNpz(const std::filesystem::path& path, const NpzArchive& arrays, bool compress, bool forceZip64) {
    auto bytes = writeNpzToMemory(arrays, compress, forceZip64);
    if (!bytes) return bytes.status();
    try {
        std::filesystem::path tmp = path;
        tmp += ".tmp";
        {
            std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
            if (!f) return Status::error(Code::Io, "cannot write '" + path.string() + "'");
            f.write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
            f.close();
            if (!f) {
                std::error_code ec;
                std::filesystem::remove(tmp, ec);
                return Status::error(Code::Io, "cannot write '" + path.string() + "' (disk full?)");
            }
        }
        std::error_code ec;
        std::filesystem::rename(tmp, path, ec);
        if (ec) {
            std::filesystem::remove(tmp, ec);
            return Status::error(Code::Io, "cannot write '" + path.string() + "': " + ec.message());
        }
        return Status::ok();
    } catch (const std::exception& ex) {
        return Status::error(Code::Io, "cannot write '" + path.string() + "': " + ex.what());
    }
}

}  // namespace mar
