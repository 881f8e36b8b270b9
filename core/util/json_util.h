// Small helpers shared by the JSON readers (motion JSON, project files).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace mar {

// What a value is, for messages: "null", "a string", "a boolean", "a number", "an array", "an object".
inline std::string jsonTypeName(const nlohmann::json& j) {
    if (j.is_null()) return "null";
    if (j.is_string()) return "a string";
    if (j.is_boolean()) return "a boolean";
    if (j.is_number()) return "a number";
    if (j.is_array()) return "an array";
    return "an object";
}

// nlohmann's exception text without its "[json.exception.parse_error.101] " prefix.
inline std::string cleanJsonError(const char* what) {
    std::string s = what;
    if (!s.empty() && s[0] == '[') {
        size_t close = s.find("] ");
        if (close != std::string::npos) s = s.substr(close + 2);
    }
    return s;
}

}  // namespace mar
