#pragma once
// Subcommand registry of reebtool. Each cmd_<name>.cpp defines one static
//   REEBTOOL_COMMAND(name, "summary", [](CLI::App& sub) { ...options...; return [=] { ...; return 0; }; });
// The setup function declares the options on `sub` and returns the runner,
// which main() calls when that subcommand is chosen. Runners throw
// reeb::Error for bad input (main prints one line and exits 1).

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace reebtool {

using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App&)>;

struct CommandSpec {
  std::string name;
  std::string summary;
  Setup setup;
};

std::vector<CommandSpec>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string summary, Setup setup) {
    command_registry().push_back({std::move(name), std::move(summary), std::move(setup)});
  }
};

/// Options every subcommand shares (set in main, read by runners).
struct GlobalOptions {
  bool quiet = false;
};
GlobalOptions& global_options();

}  // namespace reebtool

#define REEBTOOL_CONCAT_(a, b) a##b
#define REEBTOOL_CONCAT(a, b) REEBTOOL_CONCAT_(a, b)
#define REEBTOOL_COMMAND(name, summary, setup) \
  static ::reebtool::CommandRegistrar REEBTOOL_CONCAT(reebtool_command_, __LINE__)(name, summary, setup)
