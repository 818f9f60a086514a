// reebtool: command-line front end of the reeb libraries. Exit codes:
// 0 success, 1 bad input or failed computation (one line on stderr),
// 2 usage error.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "command.h"
#include "common.h"
#include "reeb/mesh/errors.h"

namespace reebtool {

std::vector<CommandSpec>& command_registry() {
  static std::vector<CommandSpec> registry;
  return registry;
}

GlobalOptions& global_options() {
  static GlobalOptions options;
  return options;
}

}  // namespace reebtool

int main(int argc, char** argv) {
  CLI::App app{"reebtool: Reeb graph based shape analysis of triangle meshes (after J. Tierny, 2008)"};
  app.set_version_flag("--version", std::string("reebtool ") + REEB_VERSION);
  app.add_flag("-q,--quiet", reebtool::global_options().quiet, "No progress or notes on stderr");
  app.require_subcommand(1);

  auto& registry = reebtool::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  // Only the invoked subcommand declares its options: the top level has flags
  // only, so that is the first argument not starting with '-'. The others are
  // listed by name and summary (all `--help` shows of them), which saves the
  // CLI11 set-up of a dozen option lists in every cold process (~1 ms CPU).
  std::string invoked;
  for (int i = 1; i < argc; ++i)
    if (argv[i][0] != '-') {
      invoked = argv[i];
      break;
    }
  std::map<CLI::App*, reebtool::Runner> runners;
  for (auto& spec : registry) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
    if (spec.name == invoked) runners[sub] = spec.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  // CLI11's Range lets NaN through (every comparison with it is false) and reads "inf" or 1e999 as a number: no
  // option of any subcommand takes a non-finite number (positional arguments are paths and are not checked).
  for (auto& [sub, run] : runners) {
    if (!sub->parsed()) continue;
    for (const CLI::Option* opt : sub->get_options()) {
      if (!opt->nonpositional()) continue;
      for (const std::string& r : opt->results()) {
        char* end = nullptr;
        const double v = std::strtod(r.c_str(), &end);
        if (end != r.c_str() && *end == '\0' && !std::isfinite(v)) {
          std::cerr << "reebtool " << sub->get_name() << ": " << opt->get_name() << ": not a finite number: " << r << '\n';
          return 2;
        }
      }
    }
  }

  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) {
        int rc = run();
        reebtool::end_progress();
        return rc;
      }
  } catch (const reeb::Error& e) {
    reebtool::end_progress();
    std::cerr << "reebtool: " << e.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    reebtool::end_progress();
    std::cerr << "reebtool: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    reebtool::end_progress();
    std::cerr << "reebtool: internal error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
