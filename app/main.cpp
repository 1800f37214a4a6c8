// sfa: one executable, git-style subcommands (`sfa <cmd> --help`).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"sfa — Structure from Action: interact with an articulated object, infer its parts and joints, "
               "write a URDF"};
  app.set_version_flag("--version", std::string("sfa ") + SFA_VERSION + " (git " + SFA_GIT_REV + ")");
  // At most one subcommand; an unknown word is then reported by name ("not expected: frobnicate") instead of
  // CLI11's generic "a subcommand is required", and no word at all prints the help with a non-zero exit.
  app.require_subcommand(0, 1);
  sfa::add_info_command(app);
  sfa::add_objects_command(app);
  sfa::add_inspect_command(app);
  sfa::add_datagen_command(app);
  sfa::add_dataset_command(app);
  sfa::add_train_command(app);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      std::fprintf(stderr, "%s\nsfa: error: no command given (see the list above)\n", app.help().c_str());
      return 1;
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sfa: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
