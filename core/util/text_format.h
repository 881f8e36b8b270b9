// Number formatting for messages and reports, one copy for every module that prints numbers.
#pragma once
#include <cstdio>
#include <string>

namespace mar {

// One double through a printf conversion: formatNumber(1.5) == "1.5",
// formatNumber(1.5, "%.2f s") == "1.50 s". `spec` must hold exactly one double conversion.
inline std::string formatNumber(double v, const char* spec = "%g") {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, v);
    return buf;
}

}  // namespace mar
