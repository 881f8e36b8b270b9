// Output shared by the prompt and edit explanations (parse, parse --edit): the JSON text writer
// and the word table, so both commands print words the same way.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mar::text {

// Compact JSON; invalid UTF-8 is replaced, and a value that still cannot be written gives "{}".
std::string dumpJson(const nlohmann::json& j);

struct WordRow {
    std::string word, role, detail, corrected;
};
// One line per word: "  <word>  <role> <detail>  [read as '<corrected>']", the word column as
// wide as the longest word (at most 28, longer ones cut with "..."), the role 11 wide.
// `clean`, when given, is applied to the padded word (the edit explanation keeps it printable).
std::string formatWordRows(const std::vector<WordRow>& rows, std::string (*clean)(const std::string&) = nullptr);

}  // namespace mar::text
