#pragma once
/// Subcommand registry of the `capstep` command: each tools/cmd_<name>.cpp defines a static
/// `CommandRegistration` that adds its CLI11 subcommand, so main.cpp never lists them.
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace capstep::tools {

/// Adds one subcommand (with its options and callback) to the top-level app.
using CommandAdder = std::function<void(CLI::App& app)>;

inline std::vector<CommandAdder>& command_adders() {
  static std::vector<CommandAdder> adders;
  return adders;
}

struct CommandRegistration {
  explicit CommandRegistration(CommandAdder adder) { command_adders().push_back(std::move(adder)); }
};

/// Thrown by a subcommand to end the process with this exit code after printing its message.
struct ExitCode {
  int code;
};

}  // namespace capstep::tools
