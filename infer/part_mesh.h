// Mesh of one part from its history channel (paper §III-D, SPEC §5): Ĥ = 1 − H[..., i], trilinear upsampling,
// marching cubes at 0.5 (VTK's vtkFlyingEdges3D), welded vertices, small islands dropped, faces oriented outward,
// vertices in the world frame. The history is a surface shell one or two voxels thick, so a part's mesh is a thin
// closed shell (an outer and an inner surface), as in the paper.
#pragma once
#include "infer/articulated_model.h"
#include "models/model_config.h"

namespace sfa::infer {

struct PartMeshConfig {
  int upsample = 3;          // trilinear upsampling factor per axis (paper: 96^3 -> 288^3)
  float iso_level = 0.5f;    // marching cubes level on Ĥ = 1 − H
  // A connected component whose surface area is below this fraction of the largest component's area is an island
  // (a few stray voxels) and is dropped. The inner surface of a shell is about as large as its outer one, so
  // it stays.
  double min_island_area_fraction = 0.02;
};

// part_probability: v^3 values of H[..., i] in [0, 1], linear index (i*v + j)*v + k with i along x (SPEC §2).
// Returns an empty mesh when no voxel reaches the iso level. Throws std::invalid_argument on a bad config
// (upsample < 1, iso level outside (0, 1), island fraction outside [0, 1]), an invalid grid, a null volume or a
// non-finite probability.
TriangleMesh extract_part_mesh(const float* part_probability, const models::VoxelGrid& grid,
                               const PartMeshConfig& config = {});

}  // namespace sfa::infer
