#include "models/sparse_unet3d.h"

#include <stdexcept>
#include <string>

#include "models/unet3d_levels.h"
#include "nn/sparse_generative.h"

namespace sfa::models {

SparseConvNormBlock3d::SparseConvNormBlock3d(int64_t cin, int64_t cout, Norm norm_, nn::Rng& rng) : norm(norm_) {
  if (norm == Norm::Group)
    throw std::invalid_argument("SparseUNet3d: norm 'group' is not available with backend sparse (batch or none)");
  const bool bias = norm == Norm::None;
  conv1 = register_module("conv1", std::make_shared<nn::SparseConv3d>(cin, cout, 3, bias, rng));
  if (norm == Norm::Batch) bn1 = register_module("norm1", std::make_shared<nn::BatchNorm1d>(cout));
  conv2 = register_module("conv2", std::make_shared<nn::SparseConv3d>(cout, cout, 3, bias, rng));
  if (norm == Norm::Batch) bn2 = register_module("norm2", std::make_shared<nn::BatchNorm1d>(cout));
}

nn::SparseTensor SparseConvNormBlock3d::forward(const nn::SparseTensor& x) const {
  const auto norm_relu = [&](const nn::SparseTensor& h, const std::shared_ptr<nn::BatchNorm1d>& bn) {
    return norm == Norm::Batch ? nn::sparse_batch_norm_relu(h, *bn) : nn::sparse_relu(h);
  };
  return norm_relu(conv2->forward(norm_relu(conv1->forward(x), bn1)), bn2);
}

SparseUNet3d::SparseUNet3d(const UNet3dConfig& c, nn::Rng& rng) : config(c) {
  check_unet3d_config(c, "SparseUNet3d");
  const auto& b = c.backbone;
  auto enc_group = register_module("enc", std::make_shared<nn::ModuleGroup>());
  auto up_group = register_module("up", std::make_shared<nn::ModuleGroup>());
  auto dec_group = register_module("dec", std::make_shared<nn::ModuleGroup>());
  build_unet3d_levels(
      c, *enc_group, *up_group, *dec_group, enc, up, dec,
      [&](int64_t in, int64_t out) { return std::make_shared<SparseConvNormBlock3d>(in, out, b.norm, rng); },
      [&](int64_t in, int64_t out) { return std::make_shared<nn::SparseConvTranspose3d>(in, out, true, rng); });
  head = register_module("head", std::make_shared<nn::SparseConv3d>(b.widths[0], c.out_channels, 1, true, rng));
  if (b.decoder == Decoder::Generative) {  // after the head: the input_sites nets draw the same initial weights
    auto occ_group = register_module("occ", std::make_shared<nn::ModuleGroup>());
    for (size_t l = 0; l + 1 < b.widths.size(); ++l)
      occ.push_back(occ_group->add(std::to_string(l), std::make_shared<nn::SparseConv3d>(b.widths[l + 1], 8, 1, true, rng)));
  }
}

std::string SparseUNet3d::name() const { return unet3d_name("SparseUNet3d", config); }

nn::SparseTensor SparseUNet3d::forward(const nn::SparseTensor& x) const { return forward(x, nullptr, false, nullptr); }

nn::SparseTensor SparseUNet3d::forward(const nn::SparseTensor& x, const std::vector<int64_t>* occupied, bool teacher,
                                       SparseDecoderAux* aux) const {
  if (!x.level || !x.features.defined() || x.features.dim() != 2 || x.channels() != config.in_channels)
    throw std::invalid_argument(name() + ": expected sparse input with " + std::to_string(config.in_channels) +
                                " channels, got " + (x.features.defined() ? x.features.str() : std::string("none")));
  const size_t L = enc.size();
  const int64_t factor = int64_t{1} << (L - 1);
  const auto& g = x.level->grid();
  if (g.d % factor || g.h % factor || g.w % factor)
    throw std::invalid_argument(name() + ": grid must be a multiple of " + std::to_string(factor) +
                                " on every axis (" + std::to_string(L - 1) + " 2x pooling levels)");
  std::vector<nn::SparseTensor> skips;
  nn::SparseTensor h = x;
  for (size_t l = 0; l < L; ++l) {
    if (l > 0) h = nn::sparse_max_pool3d(h);
    h = enc[l]->forward(h);
    skips.push_back(h);
  }
  if (!generative()) {
    for (size_t l = L - 1; l-- > 0;)
      h = dec[l]->forward(nn::concat_channels(skips[l], up[l]->forward(h, skips[l].level)));
    return head->forward(h);
  }
  // The occupied voxels at every level (parents of the level below), for the targets and the teacher.
  std::vector<std::vector<int64_t>> occupied_at(occupied ? L : 0);
  if (occupied) {
    occupied_at[0] = *occupied;
    for (size_t l = 1; l < L; ++l) occupied_at[l] = nn::parent_keys(occupied_at[l - 1], skips[l - 1].level->grid());
  }
  for (size_t l = L - 1; l-- > 0;) {
    const Tensor logits = occ[l]->forward(h).features;
    const nn::SiteGrid& fine_grid = skips[l].level->grid();
    if (aux) {
      aux->child_logits.push_back(logits);
      if (occupied) {
        aux->child_targets.push_back(nn::child_occupancy(*h.level, fine_grid, occupied_at[l], logits.dtype()));
        aux->child_masks.push_back(nn::creatable_children(*h.level, *skips[l].level, logits.dtype()));
      }
    }
    const auto sites = nn::grow_sites(h.level, logits.detach(), *skips[l].level,
                                      occupied && teacher ? &occupied_at[l] : nullptr);
    h = dec[l]->forward(nn::sparse_union(skips[l], up[l]->forward(h, sites)));
  }
  return head->forward(h);
}

}  // namespace sfa::models
