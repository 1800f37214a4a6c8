// Integer-factor downsampling of sparse volumes (one v = 96 dataset serves the v = 48 preset too). Coarse voxel
// (I, J, K) covers the fine voxels f*I .. f*I + f - 1 on each axis.
//   V_t: a coarse voxel is occupied (1) when any fine voxel is; normal and colour are the mean over the occupied
//        fine voxels (the mean of means, like a box filter restricted to the surface).
//   H^gt: the label held by most fine voxels; ties go to the higher label, so a thin discovered part is not
//        swallowed by the base around it.
#pragma once
#include "datagen/dataset/schema.h"

namespace sfa::datagen::dataset {

// Throws std::invalid_argument when factor < 1 or does not divide the resolution. factor 1 returns a copy.
SparseVolume downsample_volume(const SparseVolume& volume, int factor);

}  // namespace sfa::datagen::dataset
