// `sfa weights check [DIR]`: the shipped inference checkpoints (hold.h5, push.h5, aggregation.h5, joint.h5,
// written by `sfa train ... --export DIR`), each loaded in full and described: its net, the model preset its config
// matches, grid, parameter count, size and SHA-256. A missing or unreadable file, a file that does not load, a file
// holding another net than its name says, or grids that differ between the nets is one error naming the file.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "models/model_config.h"

namespace sfa::models {

struct CheckpointSummary {
  std::string path;
  NetKind kind = NetKind::Hold;
  ModelConfig config;
  std::string preset;  // name of the preset in presets_dir whose section equals config, or "custom"
  int64_t parameters = 0;
  int64_t bytes = 0;
  std::string sha256;
};

// The four files in net order. `presets_dir` holds preset YAMLs (configs/models); an absent folder names none.
std::vector<CheckpointSummary> check_weights(const std::string& dir, const std::string& presets_dir);

// One line per checkpoint, aligned (what the command prints).
std::string format_weights_table(const std::vector<CheckpointSummary>& rows);

}  // namespace sfa::models
