// FNV-1a, 64 bit: content keys for caches and identities (not for security).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace mar {

struct Fnv1a {
    uint64_t h = 1469598103934665603ull;
    void bytes(const void* p, size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    }
    template <class T>
    void pod(const T& v) { bytes(&v, sizeof v); }
    void str(const std::string& s) {
        pod(s.size());
        bytes(s.data(), s.size());
    }
};

}  // namespace mar
