// The active sites of the sparse volume nets (backend: sparse): voxels occupied in any of the input's occupancy
// channels (or, for a history input, not free space), grown by `margin` voxels (a cube, Chebyshev distance).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "nn/sparse_tensor.h"

namespace sfa::models {

struct SiteRule {
  std::vector<int64_t> occupancy_channels;  // active where the channel is > 0.5
  int64_t free_channel = -1;                // active where this channel (P(free space)) is < 0.5; -1 = none
  int64_t margin = 0;
};

// x [N, C, D, H, W] (values only; no gradient flows through the choice of sites).
std::shared_ptr<const nn::SparseLevel> active_sites(const Tensor& x, const SiteRule& rule);

}  // namespace sfa::models
