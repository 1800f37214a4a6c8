// `sfa dataset info FILE` and `sfa dataset check FILE`: summary and consistency checks of a datagen dataset.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>

#include "datagen/cli/commands.h"
#include "datagen/dataset/inspect.h"

namespace sfa {

void add_dataset_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("dataset", "Inspect datagen HDF5 datasets");
  cmd->require_subcommand(1);
  static std::string info_file, check_file;
  static double tolerance = 1e-4;
  auto* info = cmd->add_subcommand("info", "Counts per category, split and joint type; file size");
  info->add_option("FILE", info_file, "Dataset .h5")->required();
  info->callback([] {
    std::printf("%s\n%s", info_file.c_str(), datagen::dataset::format_summary(datagen::dataset::summarize_dataset(info_file)).c_str());
  });
  auto* check = cmd->add_subcommand("check", "Arrays finite, labels in range, flow consistent with the stored joint motion");
  check->add_option("FILE", check_file, "Dataset .h5")->required();
  check->add_option("--flow-tolerance", tolerance, "Max |flow - rigid joint motion| per point, 0..1")
      ->default_val(1e-4)
      ->check(CLI::Range(0.0, 1.0));
  check->callback([] {
    const datagen::dataset::CheckReport r = datagen::dataset::check_dataset(check_file, tolerance);
    for (const std::string& p : r.problems) std::printf("problem: %s\n", p.c_str());
    if (!r.ok())
      throw std::runtime_error(check_file + ": " + std::to_string(r.problem_count) + " problems in " +
                               std::to_string(r.episodes) + " episodes");
    std::printf("%s: ok (%zu episodes, %zu steps, %zu points checked)\n", check_file.c_str(), r.episodes, r.steps,
                r.points);
  });
}

}  // namespace sfa
