// A tiny synthetic dataset in the real on-disk schema (datagen/dataset/writer.h) for the trainer tests: a flat
// base plate and a "door" slab hinged on a vertical axis (revolute) or a "drawer" slab sliding along x
// (prismatic), observed as n points, voxelised on a v^3 grid, with exact flow, hold labels and history.
#pragma once
#include <string>

namespace sfa::train::synthetic {

struct SyntheticSpec {
  int episodes = 4;
  int num_points = 256;
  int resolution = 16;
  int num_steps = 2;
  unsigned seed = 1;
};

// Writes the dataset to `path` (overwriting). Episode e is revolute for even e, prismatic for odd e.
void write_synthetic_dataset(const std::string& path, const SyntheticSpec& spec);

// A model preset YAML small enough for tests (v = `resolution`, Point Transformer [16, 32], U-Net [8, 16]).
std::string tiny_model_preset(int resolution);

}  // namespace sfa::train::synthetic
