// Low-level binary FBX encoder (DESIGN §4.7): a tree of node records with typed properties,
// written in the documented 7.4 layout (32-bit offsets, 13-byte null records, the fixed footer).
// It knows nothing of scenes; fbx_writer.cpp builds the tree.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/util/result.h"

namespace mar::fbx {

// One typed property: its type code ('C','Y','I','L','F','D','S','R','f','d','l','i','b') and
// the bytes that follow the code in the file (arrays already carry length/encoding/size).
struct Property {
    char type = 0;
    std::vector<uint8_t> payload;
};

Property boolProp(bool v);                          // 'C'
Property i16(int16_t v);                            // 'Y'
Property i32(int32_t v);                            // 'I'
Property i64(int64_t v);                            // 'L'
Property f32(float v);                              // 'F'
Property f64(double v);                             // 'D'
Property str(std::string_view s);                   // 'S' (may hold "\0\1" name/class separators)
Property raw(const std::vector<uint8_t>& bytes);    // 'R'
// Arrays: zlib-compressed (encoding 1) when that makes them smaller, else stored raw (encoding 0).
Property f32Array(const std::vector<float>& v);     // 'f'
Property f64Array(const std::vector<double>& v);    // 'd'
Property i64Array(const std::vector<int64_t>& v);   // 'l'
Property i32Array(const std::vector<int32_t>& v);   // 'i'
Property boolArray(const std::vector<uint8_t>& v);  // 'b' (0 or 1 per entry)

struct Node {
    std::string name;                               // at most 255 bytes
    std::vector<Property> props;
    std::vector<Node> children;

    Node() = default;
    explicit Node(std::string n) : name(std::move(n)) {}
    Node& prop(Property p) { props.push_back(std::move(p)); return *this; }
    // Appends a child and returns it (reference valid until the next add on this node).
    Node& add(std::string childName) { children.emplace_back(std::move(childName)); return children.back(); }
};

// "Name\0\1Class": how binary FBX spells an object's name with its class.
std::string objectName(std::string_view name, std::string_view cls);

// The whole file: magic, version, top-level records, the terminating null record and footer.
// Fails (one-line message) on names over 255 bytes or files past the 4 GiB offset limit.
Result<std::vector<uint8_t>> encode(const std::vector<Node>& topLevel, uint32_t version = 7400);

}  // namespace mar::fbx
