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
//
// `decoder: generative` (nn/sparse_generative.h) creates sites on the way up: before up.l, occ.l (1x1x1 conv,
// widths[l+1] → 8, bias) gives each site of the coarser decoder level one logit per child octant, and up.l writes
// onto the children with logit > 0 ∪ the encoder's sites of level l (∪, in training, the children holding a
// ground-truth occupied voxel); the skip is placed there with zeros on created sites. Output sites ⊇ input sites.
// With a 4-level U-Net a created site lies within the 8³ block of an input site's 12³ ancestor.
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

// What the generative decoder reports besides its output, per created level from coarse to fine.
struct SparseDecoderAux {
  std::vector<Tensor> child_logits;   // [coarse rows, 8] (with gradient)
  std::vector<Tensor> child_targets;  // the same shape, 0/1: the child holds an `occupied` voxel (given occupied)
  std::vector<Tensor> child_masks;    // the same shape, 0/1: the child is not an encoder site (creation decides it)
};

class SparseUNet3d : public nn::Module {
 public:
  SparseUNet3d(const UNet3dConfig& config, nn::Rng& rng);
  // x on any level whose grid is divisible by 2^(levels − 1) → the head's outputs on the same sites
  // (input_sites) or on the decoder's sites (generative).
  nn::SparseTensor forward(const nn::SparseTensor& x) const;
  // Generative decoder: `occupied` (sorted keys on x's grid, e.g. the target's non-free voxels) gives the targets
  // in `aux`; `teacher` also creates the children holding them.
  nn::SparseTensor forward(const nn::SparseTensor& x, const std::vector<int64_t>* occupied, bool teacher,
                           SparseDecoderAux* aux) const;
  bool generative() const { return config.backbone.decoder == Decoder::Generative; }
  std::string name() const;  // "SparseUNet3d(14 -> 5, widths [16, 32, 64], batch)"

  UNet3dConfig config;
  std::vector<std::shared_ptr<SparseConvNormBlock3d>> enc, dec;
  std::vector<std::shared_ptr<nn::SparseConvTranspose3d>> up;
  std::shared_ptr<nn::SparseConv3d> head;
  std::vector<std::shared_ptr<nn::SparseConv3d>> occ;  // generative: occ.l predicts level l's sites
};

}  // namespace sfa::models
