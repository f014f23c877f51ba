// The graspmap command line as one App: main.cpp parses argv with it and the option parser's
// fuzz target (tests/fuzz) parses hostile argument lists with the very same App.
#include "cli_common.hpp"
#include "graspmap/core/version.hpp"

namespace graspmap::cli {

void configure_app(CLI::App& app) {
  app.set_version_flag("--version", graspmap::version());
  app.require_subcommand(1);
  app.fallthrough(false);

  register_object_commands(app);
  register_quality_command(app);
  register_plan_command(app);
  register_bench_commands(app);
  register_capmap_commands(app);
  register_map_commands(app);
  register_arm_commands(app);
  register_hand_commands(app);
  register_view_command(app);
  refuse_negative_unsigned_values(app);
}

}  // namespace graspmap::cli
