// Command-line parsing shared by the subcommands: options declared up front, unknown options
// and malformed numbers rejected with a one-line reason.
#pragma once
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/util/result.h"

namespace mar::app {

struct OptionSpec {
    std::string name;        // "--size"
    bool takesValue = true;
    std::string help;        // one line for --help
};

struct Args {
    std::vector<std::string> positional;
    std::map<std::string, std::string> values;   // options with values
    std::set<std::string> flags;                  // options without values
    bool has(const std::string& n) const { return values.count(n) || flags.count(n); }
    std::optional<std::string> get(const std::string& n) const;
};

Result<Args> parseArgs(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs);
std::string formatOptions(const std::vector<OptionSpec>& specs);

// Strict number parsing: the whole string, finite, within [lo, hi].
Result<double> parseNumber(const std::string& s, const std::string& what, double lo, double hi);
Result<int> parseInt(const std::string& s, const std::string& what, long lo, long hi);
// "WxH" with both in [1, 8192].
Result<std::pair<int, int>> parseSize(const std::string& s);

}  // namespace mar::app
