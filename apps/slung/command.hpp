#pragma once
// Sub-command registry of the `slung` program. Each cmd_*.cpp registers one command at static
// initialisation, so a new command is one new file and main.cpp never changes.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace slung::app {

/// What runs a parsed sub-command; returns the process exit code.
using RunFn = std::function<int()>;

struct CommandSpec {
  std::string name;     ///< sub-command name, e.g. "sim"
  std::string summary;  ///< one line for --help
  /// Adds the command's options to `sub` and returns the function that runs it with them.
  std::function<RunFn(CLI::App& sub)> configure;
  /// ≥ 0: candidate for `slung` with no arguments (highest wins), run with its default options.
  int default_priority = -1;
};

/// Registers a command; returns true so it can initialise a namespace-scope constant.
bool registerCommand(CommandSpec spec);

/// All registered commands, in registration order.
std::vector<CommandSpec>& commands();

/// Path of this executable ("" if unknown), to find the shipped files of a build or install tree.
std::string executablePath();

}  // namespace slung::app
