// Site creation for a generative sparse decoder (models/sparse_unet3d.h, `decoder: generative`), after generative
// sparse completion networks: each site of a coarse level predicts one occupancy logit per child octant; the finer
// level's sites are the children predicted occupied, the sites that must be there (the encoder's skip sites) and,
// in training, the children the ground truth occupies (teacher forcing: the decoder learns on the sites it should
// create, not only on those its untrained occupancy head picks). The finer level is built with
// SparseLevel::refine, so sparse_conv_transpose3d(coarse, fine) fills the created sites.
// Child octant o of a coarse site = ((i % 2)·2 + j % 2)·2 + k % 2 of the child's (i, j, k): the taps of
// downsample_map (nn/kernel_map.h).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "nn/sparse_tensor.h"

namespace sfa::nn {

// Keys of the parents (b, i/2, j/2, k/2) of `keys` on `grid`, on the coarser grid: sorted, unique.
std::vector<int64_t> parent_keys(const std::vector<int64_t>& keys, const SiteGrid& grid);

// The finer level under `coarse` on `fine_grid` (whose extents halve, rounding up, to coarse's): children with
// child_logits [coarse rows, 8] > 0, every site of `keep` (each must have its parent among coarse's sites) and,
// with `guide` (sorted keys on fine_grid), its sites whose parent is a coarse site. Values only: no gradient
// flows through the choice.
std::shared_ptr<const SparseLevel> grow_sites(const std::shared_ptr<const SparseLevel>& coarse,
                                              const Tensor& child_logits, const SparseLevel& keep,
                                              const std::vector<int64_t>* guide = nullptr);

// 0/1 targets [coarse rows, 8] of `dtype`: 1 where that child of the coarse site is in `occupied` (sorted keys on
// fine_grid).
Tensor child_occupancy(const SparseLevel& coarse, const SiteGrid& fine_grid, const std::vector<int64_t>& occupied,
                       DType dtype);

// 0/1 [coarse rows, 8] of `dtype`: 1 where the child lies inside keep's grid and is not a site of `keep` — the
// children whose creation the logits decide (the others are there anyway, or cannot be).
Tensor creatable_children(const SparseLevel& coarse, const SparseLevel& keep, DType dtype);

}  // namespace sfa::nn
