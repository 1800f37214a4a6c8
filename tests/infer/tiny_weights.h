// Tiny nets for the infer tests that run the whole loop (test_loop, test_eval_job) or the learned policy
// (test_push_memory, test_known_part_push).
#pragma once
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "models/model_config.h"
#include "infer/perception.h"
#include "models/model_io.h"
#include "nn/init.h"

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

// The tiny hold and push nets (loaded from a temporary folder, `tag` naming it) and a frame of 300 points drawn
// uniformly in [-1, 1]^3, normals +z, grey: what the policy tests act on.
struct TinyPolicy {
  std::shared_ptr<models::HoldNet> hold;
  std::shared_ptr<models::PushNet> push;
  Frame frame;
};

inline TinyPolicy tiny_policy(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("sfa_test_" + tag + "_" + std::to_string(::getpid()));
  write_tiny_weights(dir);
  TinyPolicy t;
  t.hold = models::load_model_as<models::HoldNet>((dir / "hold.h5").string());
  t.push = models::load_model_as<models::PushNet>((dir / "push.h5").string());
  std::filesystem::remove_all(dir);
  nn::Rng rng(11);
  const int n = 300;
  std::vector<float> p;
  for (int i = 0; i < n; ++i) {
    const float x = rng.uniform(-1, 1), y = rng.uniform(-1, 1), z = rng.uniform(-1, 1);
    p.insert(p.end(), {x, y, z, 0, 0, 1, 0.5f, 0.5f, 0.5f});
  }
  t.frame.points = Tensor::from_vector(p, {n, 9});
  return t;
}

}  // namespace sfa::infer::testing
