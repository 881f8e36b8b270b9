#include "app/cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace mar::app {

std::optional<std::string> Args::get(const std::string& n) const {
    auto it = values.find(n);
    if (it == values.end()) return std::nullopt;
    return it->second;
}

Result<Args> parseArgs(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs) {
    Args a;
    for (size_t i = 0; i < argv.size(); ++i) {
        const std::string& s = argv[i];
        if (s.size() > 1 && s[0] == '-' && !(s.size() > 1 && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.'))) {
            std::string name = s, inlineValue;
            bool hasInline = false;
            if (auto eq = s.find('='); eq != std::string::npos) {
                name = s.substr(0, eq);
                inlineValue = s.substr(eq + 1);
                hasInline = true;
            }
            const OptionSpec* spec = nullptr;
            for (const auto& o : specs)
                if (o.name == name) spec = &o;
            if (!spec) return Result<Args>::error(Code::InvalidArgument, "unknown option '" + name + "' (see --help)");
            if (!spec->takesValue) {
                if (hasInline) return Result<Args>::error(Code::InvalidArgument, "option " + name + " takes no value");
                a.flags.insert(name);
                continue;
            }
            if (hasInline) {
                a.values[name] = inlineValue;
            } else {
                if (i + 1 >= argv.size()) return Result<Args>::error(Code::InvalidArgument, "option " + name + " needs a value");
                a.values[name] = argv[++i];
            }
        } else {
            a.positional.push_back(s);
        }
    }
    return a;
}

std::string formatOptions(const std::vector<OptionSpec>& specs) {
    std::string out;
    for (const auto& o : specs) {
        std::string left = "  " + o.name + (o.takesValue ? " VALUE" : "");
        if (left.size() < 24) left.resize(24, ' ');
        else left += "  ";
        out += left + o.help + "\n";
    }
    return out;
}

Result<double> parseNumber(const std::string& s, const std::string& what, double lo, double hi) {
    if (s.empty()) return Result<double>::error(Code::InvalidArgument, what + " is empty");
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (!end || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        return Result<double>::error(Code::InvalidArgument, what + " must be a number, got '" + s + "'");
    if (v < lo || v > hi)
        return Result<double>::error(Code::OutOfRange, what + " must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + s);
    return v;
}

Result<int> parseInt(const std::string& s, const std::string& what, long lo, long hi) {
    if (s.empty()) return Result<int>::error(Code::InvalidArgument, what + " is empty");
    errno = 0;
    char* end = nullptr;
    long v = std::strtol(s.c_str(), &end, 10);
    if (!end || *end != '\0' || errno == ERANGE) return Result<int>::error(Code::InvalidArgument, what + " must be an integer, got '" + s + "'");
    if (v < lo || v > hi)
        return Result<int>::error(Code::OutOfRange, what + " must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + s);
    return static_cast<int>(v);
}

Result<std::pair<int, int>> parseSize(const std::string& s) {
    auto x = s.find_first_of("xX");
    if (x == std::string::npos) return Result<std::pair<int, int>>::error(Code::InvalidArgument, "size must look like 1280x720, got '" + s + "'");
    auto w = parseInt(s.substr(0, x), "width", 1, 8192);
    if (!w) return w.status();
    auto h = parseInt(s.substr(x + 1), "height", 1, 8192);
    if (!h) return h.status();
    return std::make_pair(*w, *h);
}

}  // namespace mar::app
