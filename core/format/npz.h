// NumPy .npy arrays and .npz archives (zip of .npy members), read and written without Python.
//
// Reading accepts what numpy writes: npy format 1.0/2.0/3.0, little- or big-endian dtypes,
// C or Fortran order, zip members stored (method 0) or deflated (method 8, np.savez_compressed),
// and the ZIP64 records numpy emits (zip64 EOCD + locator, zip64 extended-information extra
// field). Input is treated as hostile: every size is checked before it is used, CRC32 is
// verified, and any inconsistency becomes a one-line error, never a crash or a huge allocation.
//
// Object arrays (dtype 'O', pickled Python objects), structured, complex and datetime dtypes
// cannot be decoded. Such a member does not fail the whole archive (real SMPL files converted
// from .pkl carry pickled extras nobody needs): it is returned with `unreadable` set, and every
// accessor on it returns that message, naming the member.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "core/util/result.h"

namespace mar {

struct NpyArray {
    // Member name without ".npy" (empty for a lone .npy); used in error messages.
    std::string name;
    // Normalised dtype: kind letter + numpy's size: "f2" "f4" "f8", "i1".."i8", "u1".."u8", "b1",
    // "U<n>" (n UTF-32 characters per element), "S<n>" (n bytes per element); "O" etc. when
    // `unreadable` is set.
    std::string dtype;
    char kind = 0;            // 'f', 'i', 'u', 'b', 'U', 'S'
    size_t itemSize = 0;      // bytes per element (U<n>: 4n)
    std::vector<size_t> shape;  // empty = 0-d scalar
    bool fortranOrder = false;  // layout of `data`
    // Element bytes in the host's byte order (big-endian input is swapped on read), laid out as
    // `fortranOrder` says. size() * itemSize bytes.
    std::vector<uint8_t> data;
    // Non-empty when the member exists but its dtype cannot be decoded ("is a pickled Python
    // object array ..."; accessors prefix the member name); data is then empty.
    std::string unreadable;

    size_t size() const;  // product of shape (1 for 0-d)
    size_t ndim() const { return shape.size(); }
    bool isNumeric() const { return kind == 'f' || kind == 'i' || kind == 'u' || kind == 'b'; }
    std::string shapeString() const;  // "(3, 4)", "()", "(5,)"

    // Element values in C (row-major) order whatever the layout, converted from any numeric
    // dtype. toInts rejects non-integral floats; u8 values above INT64_MAX wrap (UINT64_MAX
    // reads as -1, as an SMPL root parent should).
    Result<std::vector<float>> toFloats() const;
    Result<std::vector<double>> toDoubles() const;
    Result<std::vector<int64_t>> toInts() const;
    // The one string of a U (decoded to UTF-8) or S array with a single element (0-d or any
    // shape of size 1); an array of single characters (U1/S1) is joined. Trailing NULs dropped.
    Result<std::string> asString() const;
    // Every element of a U or S array, C order.
    Result<std::vector<std::string>> asStrings() const;
    // A copy of `data` in C order (identity when already C order).
    std::vector<uint8_t> cOrderData() const;

    // Builders for writing (C order). Shape product must equal the value count.
    static NpyArray fromFloats(std::vector<size_t> shape, const std::vector<float>& v);
    static NpyArray fromDoubles(std::vector<size_t> shape, const std::vector<double>& v);
    static NpyArray fromInt32(std::vector<size_t> shape, const std::vector<int32_t>& v);
    static NpyArray fromInt64(std::vector<size_t> shape, const std::vector<int64_t>& v);
    static NpyArray fromUInt8(std::vector<size_t> shape, const std::vector<uint8_t>& v);
    static NpyArray fromUInt32(std::vector<size_t> shape, const std::vector<uint32_t>& v);
    // 0-d string scalars: U (UTF-8 in, stored as UTF-32) and S (raw bytes).
    static NpyArray fromString(const std::string& utf8);
    static NpyArray fromBytes(const std::string& bytes);
};

using NpzArchive = std::map<std::string, NpyArray>;

// Limits applied to untrusted input.
constexpr uint64_t kNpyMaxBytes = 2ull << 30;      // one array's data, and one member's size
constexpr uint64_t kNpzMaxFileBytes = 8ull << 30;  // whole archive read from disk
constexpr uint64_t kNpzMaxTotalBytes = 4ull << 30; // all members' uncompressed sizes together
constexpr uint64_t kDeflateMaxRatio = 1100;        // deflate cannot exceed ~1032:1

// Parses one .npy byte stream (header + data). Errors say what is wrong.
Result<NpyArray> parseNpy(std::span<const uint8_t> bytes);
// Serialises an array as npy (version 1.0 unless the header needs 2.0), little-endian.
Result<std::vector<uint8_t>> writeNpy(const NpyArray& a);

// Reads every member of an archive. Keys are member names without the ".npy" suffix;
// directory entries and macOS "__MACOSX/" resource forks are skipped.
Result<NpzArchive> readNpz(const std::filesystem::path& path);
Result<NpzArchive> readNpzFromMemory(std::span<const uint8_t> bytes);
// A lone .npy file.
Result<NpyArray> readNpy(const std::filesystem::path& path);

// Writes an archive numpy's np.load reads (".npy" appended to each key). `compress` deflates
// every member (np.savez_compressed); `forceZip64` adds ZIP64 records as numpy does (also used
// automatically when a size or offset needs it). The file is written to a temporary sibling and
// renamed, so a failed write leaves no half file.
Status writeNpz(const std::filesystem::path& path, const NpzArchive& arrays, bool compress,
                bool forceZip64 = false);
Result<std::vector<uint8_t>> writeNpzToMemory(const NpzArchive& arrays, bool compress,
                                              bool forceZip64 = false);

}  // namespace mar
