// Tiny nets for the infer tests that run the whole loop (test_loop, test_eval_job).
#pragma once
#include <filesystem>
#include <string>

#include "models/model_config.h"
#include "models/model_io.h"

namespace sfa::infer::testing {

// Tiny nets on the cpu-small grid (random weights): the loop runs, and its files are written, with any weights.
inline std::filesystem::path write_tiny_weights(const std::filesystem::path& dir) {
  const char* preset = R"(grid:
  resolution: 48
  min: [-1.5, -1.5, -1.5]
  extent: 3.0
hold:
  point_transformer: {planes: [8, 16], blocks: [0, 1], strides: [1, 4], nsample: [8, 8], share_planes: 4}
push:
  point_transformer: {planes: [8, 16], blocks: [0, 1], strides: [1, 4], nsample: [8, 8], share_planes: 4}
aggregation:
  unet: {widths: [4, 8], norm: none}
joint:
  unet: {widths: [4, 8], norm: none}
)";
  const models::ModelPreset p = models::parse_model_preset(preset, "tiny preset");
  nn::Rng rng(5);
  std::filesystem::create_directories(dir);
  for (const models::ModelConfig* c : {&p.hold, &p.push, &p.aggregation, &p.joint}) {
    auto net = models::build_model(*c, rng);
    models::save_model((dir / (std::string(models::net_kind_name(c->kind)) + ".h5")).string(), *net);
  }
  return dir;
}

}  // namespace sfa::infer::testing
