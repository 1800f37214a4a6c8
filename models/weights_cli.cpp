// `sfa weights check [DIR]`: see models/weights_check.h and models/README.md.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "models/weights_check.h"
#include "models/weights_cli.h"

namespace sfa {

void add_weights_command(CLI::App& app) {
  CLI::App* weights = app.add_subcommand("weights", "The inference checkpoints (hold, push, aggregation, joint)");
  weights->require_subcommand(1);
  CLI::App* check = weights->add_subcommand(
      "check", "Load every checkpoint of a weights folder; list its net, preset, grid, parameters, size, SHA-256");
  auto dir = std::make_shared<std::string>("weights");
  auto presets = std::make_shared<std::string>("configs/models");
  check->add_option("dir", *dir, "Weights folder (default weights/)");
  check->add_option("--presets", *presets, "Folder of model presets to name the configs by (default configs/models)");
  check->callback([dir, presets] {
    const std::vector<models::CheckpointSummary> rows = models::check_weights(*dir, *presets);
    std::fputs(models::format_weights_table(rows).c_str(), stdout);
    std::printf("ok: %zu checkpoints, one grid\n", rows.size());
  });
}

}  // namespace sfa
