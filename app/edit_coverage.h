// `marionette bench --edits FILE`: how many real edit instructions the edit grammar maps to at
// least one operator, which words it leaves unused, and how long parsing takes (median).
#pragma once
#include <string>

namespace mar::app {
// Prints the figures; returns 0, or non-zero with a one-line reason when FILE cannot be read
// or holds no edits.
int runEditCoverage(const std::string& path);
}  // namespace mar::app
