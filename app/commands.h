// Subcommands of the `marionette` binary. Each returns the process exit code and prints a
// one-line reason on failure.
#pragma once
#include <string>
#include <vector>

namespace mar::app {

using ArgList = std::vector<std::string>;

int cmdRender(const ArgList& args);
int cmdGenerate(const ArgList& args);
int cmdExport(const ArgList& args);
int cmdImport(const ArgList& args);
int cmdMain(const ArgList& args);     // no subcommand: the editor, or the headless demo
int cmdBench(const ArgList& args);    // bench/bench.cpp

// Prints "marionette: <msg>" to stderr and returns 1.
int fail(const std::string& msg);

}  // namespace mar::app
