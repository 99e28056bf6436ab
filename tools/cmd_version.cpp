// `capstep version`: prints the version and the build configuration.
#include "tools/command_registry.hpp"

#include <cstdio>

namespace {
const capstep::tools::CommandRegistration kVersion{[](CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print the capstep version and build settings");
  cmd->callback([] {
    std::printf("capstep 0.1.0 (C++%ld, %s)\n", __cplusplus / 100 % 100,
#ifdef NDEBUG
                "release"
#else
                "debug"
#endif
    );
  });
}};
}  // namespace
