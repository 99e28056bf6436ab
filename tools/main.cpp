// The `capstep` command: subcommands register themselves (command_registry.hpp).
#include "tools/command_registry.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"capstep: hard-real-time humanoid control with capture steps and online learning"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  for (auto& add : capstep::tools::command_adders()) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const capstep::tools::ExitCode& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "capstep: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
