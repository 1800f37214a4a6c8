// The sparse twin of models/unet3d.h: the same U-Net on the active sites of a sparse voxel tensor (nn/sparse_conv.h).
//
//   x ─ enc.0 ─────────────────────────────────────────────── concat ─ dec.0 ─ head (1x1x1) → y
//          └ pool ─ enc.1 ─────────────────────── concat ─ dec.1 ─ up.0 ┘
//                      └ pool ─ ... ─ enc.L-1 ─ up.L-2 ┘
//
// enc.l / dec.l = (submanifold conv 3x3x3 → BatchNorm over rows → ReLU) × 2; pool = sparse 2×2×2 max pool onto the
// coarser level; up.l = sparse transposed conv k2 s2 back onto the sites of level l; head = submanifold 1x1x1 conv.
// Output sites = input sites. Parameter names equal UNet3d's (unet.enc.0.conv1.weight, ...); conv weights are
// [k³, in, out] (nn::to_sparse_weight maps a dense UNet3d's weights onto it, and a fully active input then gives the
// dense net's output). Norm: batch or none (GroupNorm over sparse rows is not built; the config rejects it).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "models/unet3d.h"
#include "nn/sparse_conv.h"

namespace sfa::models {

class SparseConvNormBlock3d : public nn::Module {
 public:
  SparseConvNormBlock3d(int64_t in_channels, int64_t out_channels, Norm norm, nn::Rng& rng);
  nn::SparseTensor forward(const nn::SparseTensor& x) const;

  Norm norm;
  std::shared_ptr<nn::SparseConv3d> conv1, conv2;
  std::shared_ptr<nn::BatchNorm1d> bn1, bn2;  // Norm::Batch
};

class SparseUNet3d : public nn::Module {
 public:
  SparseUNet3d(const UNet3dConfig& config, nn::Rng& rng);
  // x on any level whose grid is divisible by 2^(levels − 1) → the head's outputs on the same sites.
  nn::SparseTensor forward(const nn::SparseTensor& x) const;
  std::string name() const;  // "SparseUNet3d(14 -> 5, widths [16, 32, 64], batch)"

  UNet3dConfig config;
  std::vector<std::shared_ptr<SparseConvNormBlock3d>> enc, dec;
  std::vector<std::shared_ptr<nn::SparseConvTranspose3d>> up;
  std::shared_ptr<nn::SparseConv3d> head;
};

}  // namespace sfa::models
