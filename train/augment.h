// Label-consistent augmentation (train/README.md "Augmentation"). Everything a sample carries is transformed
// together, so inputs and targets stay consistent:
//  * points: a per-axis scale and a mirror y -> -y (optional) act on xyz and flow, and by the inverse on normals;
//    a rotation about Z by any angle turns xyz, normals and flow; jitter moves xyz only (the flow target is
//    the motion, which jitter does not change); colour jitter changes rgb;
//  * volumes: a mirror y -> -y and a rotation about Z by a multiple of 90 degrees permute voxels exactly (on a grid centred on the Z
//    axis) and turns the mean normals; axis and pivot of the move turn with it; colour jitter as for points.
// The draws come from an nn::Rng seeded per sample (train/sample_order.h), so augmentation is reproducible.
#pragma once
#include <array>
#include <vector>

#include "datagen/dataset/schema.h"
#include "nn/init.h"
#include "tensor/tensor.h"
#include "train/train_config.h"

namespace sfa::train {

struct ColorJitter {
  std::array<float, 3> scale{1, 1, 1}, shift{0, 0, 0};  // rgb' = clamp(rgb * scale + shift, 0, 1)
  float apply(float value, int channel) const;
};

struct PointAugment {
  std::array<double, 3> scale{1, 1, 1};  // per axis, applied first (with the mirror), then the turn
  bool mirror_y = false;
  double angle = 0;   // radians about Z
  double jitter = 0;  // xyz noise std
  ColorJitter color;
};

struct VolumeAugment {
  bool mirror_y = false;  // voxel (i, j, k) -> (i, v-1-j, k), applied before the turns
  int quarter_turns = 0;  // 0..3, counter-clockwise about Z seen from +Z
  ColorJitter color;
};

// Identity when `enabled` is false (validation).
PointAugment draw_point_augment(const AugmentConfig& config, bool enabled, nn::Rng& rng);
VolumeAugment draw_volume_augment(const AugmentConfig& config, bool enabled, nn::Rng& rng);

// Rotation of a vector about Z.
std::array<float, 3> rotate_z(const std::array<float, 3>& v, double angle);

// points [n, 9] (xyz, normal, rgb) and flows [n, 3] (each may be null) in place; jitter noise drawn from `rng`.
void augment_points(const PointAugment& aug, std::vector<float>& points, std::vector<float*> flows, size_t n,
                    nn::Rng& rng);

// A volume of resolution v turned by quarter_turns * 90 degrees about Z: voxel (i, j, k) -> (v-1-j, i, k) per
// turn, mean normals (feature channels 1..3) turned, colours (4..6) jittered. Label volumes just move.
datagen::dataset::SparseVolume augment_volume(const VolumeAugment& aug, const datagen::dataset::SparseVolume& volume);

// The aggregation input's history H_{t-1} (channels 0..6 of a built [21, v, v, v] input, one-hot from the record)
// in place: (1 - e) one-hot + e r, r a random distribution per voxel and e ~ U(0, noise) per sample, so the net
// also sees inputs like its own soft predictions, not only certain ones. e is drawn even when disabled (a
// validation batch draws as a training batch does); nothing changes then.
void soften_history(Tensor& aggregation_input, double noise, bool enabled, nn::Rng& rng);

}  // namespace sfa::train
