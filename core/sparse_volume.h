// A sparse voxel volume in COO form, as a dataset record holds V_t and H_t^gt (docs/dataset.md): datagen writes
// it, train augments it and models turns it into a net input, so it sits below all three. Coordinates follow
// core/voxel_grid.h: (i, j, k) per listed voxel, i along x, k along z, lexicographic order.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sfa::core {

// Either features (V_t, 7 per voxel: occupancy, mean normal, mean rgb) or one label per voxel (H_t^gt).
struct SparseVolume {
  int resolution = 0;
  std::vector<uint16_t> ijk;     // [m, 3]
  std::vector<float> features;   // [m, 7] for V_t; empty for labels
  std::vector<uint8_t> labels;   // [m] for H_t^gt; empty for V_t

  size_t size() const { return ijk.size() / 3; }
};

}  // namespace sfa::core
