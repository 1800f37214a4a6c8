#include "models/volume_nets.h"

#include <limits>
#include <stdexcept>
#include <string>

#include "models/sparse_sites.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"

namespace sfa::models {

namespace {

UNet3dConfig unet_config(const ModelConfig& c, int64_t in, int64_t out) {
  UNet3dConfig u;
  u.in_channels = in;
  u.out_channels = out;
  u.backbone = c.unet;
  return u;
}

void check_grid_input(const char* net, const Tensor& x, int64_t channels, int64_t v) {
  if (!x.defined() || x.dim() != 5 || x.size(1) != channels || x.size(2) != v || x.size(3) != v || x.size(4) != v)
    throw std::invalid_argument(std::string(net) + ": expected input [N, " + std::to_string(channels) + ", " +
                                std::to_string(v) + ", " + std::to_string(v) + ", " + std::to_string(v) +
                                "] (the config's grid), got " +
                                (x.defined() ? shape_str(x.shape()) : std::string("undefined")));
}

// Registers the backbone of the configured backend under "unet".
void build_unet(const ModelConfig& c, int64_t in, int64_t out, nn::Rng& rng,
                std::shared_ptr<UNet3d>& dense, std::shared_ptr<SparseUNet3d>& sparse) {
  if (c.unet.backend == Backend::Sparse)
    sparse = std::make_shared<SparseUNet3d>(unet_config(c, in, out), rng);
  else
    dense = std::make_shared<UNet3d>(unet_config(c, in, out), rng);
}

// Sorted keys (linear indices of [N, v, v, v]) of the labels' non-free voxels.
std::vector<int64_t> non_free_keys(const Tensor& labels) {
  if (!labels.defined() || labels.dtype() != DType::I64)
    throw std::invalid_argument("AggregationNet: the target must be int64 labels [N, v, v, v]");
  std::vector<int64_t> keys;
  const int64_t* p = labels.data<int64_t>();
  for (int64_t k = 0; k < labels.numel(); ++k)
    if (p[k] != 0) keys.push_back(k);
  return keys;
}

// The sparse path behind the dense interface: gather at the sites, run, scatter back (+ `fill` off the output's
// sites). `occupied`, `teacher`, `aux`: the generative decoder's (SparseUNet3d::forward).
Tensor run_sparse(const SparseUNet3d& u, const Tensor& x, const SiteRule& rule, const std::vector<double>& fill,
                  const std::vector<int64_t>* occupied = nullptr, bool teacher = false,
                  SparseDecoderAux* aux = nullptr, std::shared_ptr<const nn::SparseLevel>* sites = nullptr) {
  const auto level = active_sites(x, rule);
  const int64_t N = x.size(0), D = x.size(2), H = x.size(3), W = x.size(4), C = u.config.out_channels;
  Tensor y;
  std::shared_ptr<const nn::SparseLevel> out_level = level;
  if (level->rows() == 0) {
    y = Tensor::zeros({N, C, D, H, W}, x.dtype());
  } else {
    const nn::SparseTensor out = u.forward(nn::to_sparse(x, level), occupied, teacher, aux);
    out_level = out.level;
    y = nn::to_dense(out);
  }
  if (sites) *sites = out_level;
  bool any_fill = false;
  for (double f : fill) any_fill |= f != 0.0;
  if (!any_fill) return y;
  Tensor inactive = Tensor::ones({N, 1, D, H, W}, x.dtype());  // fill[c] where inactive, 0 on the sites
  dispatch_float(x.dtype(), "run_sparse", [&](auto tag) {
    using T = decltype(tag);
    T* p = inactive.data<T>();
    for (int64_t k : out_level->keys()) p[k] = T(0);
  });
  Tensor f = Tensor::empty({1, C, 1, 1, 1}, DType::F64);
  for (int64_t c = 0; c < C; ++c) f.data<double>()[c] = fill[static_cast<size_t>(c)];
  return add(y, mul(inactive, f.to(x.dtype())));
}

}  // namespace

AggregationNet::AggregationNet(const ModelConfig& config, nn::Rng& rng) : Net(config, NetKind::Aggregation) {
  build_unet(config, kAggregationInputChannels, kHistoryChannels, rng, unet, sparse_unet);
  if (unet) register_module("unet", unet);
  if (sparse_unet) register_module("unet", sparse_unet);
}

Tensor AggregationNet::forward(const Tensor& x) const { return forward(x, Tensor(), nullptr); }

Tensor AggregationNet::forward(const Tensor& x, const Tensor& target, SparseDecoderAux* aux,
                               std::shared_ptr<const nn::SparseLevel>* sites) const {
  check_grid_input("AggregationNet", x, kAggregationInputChannels, config().grid.resolution);
  if (unet) return unet->forward(x);
  // Sites: H_{t-1} not free (channel 0 = P(free)), V_{t-1} or V_t occupied.
  const SiteRule rule{{kHistoryChannels, kHistoryChannels + kVoxelChannels}, 0, config().unet.site_margin};
  std::vector<double> fill(kHistoryChannels, 0.0);
  fill[0] = kInactiveFreeLogit;
  std::vector<int64_t> occupied;
  const bool with_target = target.defined() && generative();
  if (with_target) {
    if (target.numel() != x.size(0) * x.size(2) * x.size(3) * x.size(4))
      throw std::invalid_argument("AggregationNet: target " + shape_str(target.shape()) + " does not match input " +
                                  shape_str(x.shape()));
    occupied = non_free_keys(target);
  }
  return run_sparse(*sparse_unet, x, rule, fill, with_target ? &occupied : nullptr, with_target && is_training(), aux,
                    sites);
}

JointNet::JointNet(const ModelConfig& config, nn::Rng& rng) : Net(config, NetKind::Joint) {
  build_unet(config, kJointInputChannels, kJointOutputChannels, rng, unet, sparse_unet);
  if (unet) register_module("unet", unet);
  if (sparse_unet) register_module("unet", sparse_unet);
}

Tensor JointNet::forward(const Tensor& x) const {
  check_grid_input("JointNet", x, kJointInputChannels, config().grid.resolution);
  if (unet) return unet->forward(x);
  const SiteRule rule{{0, kVoxelChannels}, -1, config().unet.site_margin};  // V_{t-1} ∪ V_t occupied
  return run_sparse(*sparse_unet, x, rule, std::vector<double>(kJointOutputChannels, 0.0));
}

Tensor unit_vectors(const Tensor& v, int dim, double eps) {
  const Tensor sq = sum(v * v, {dim}, true);
  return v / sqrt(clamp(sq, eps * eps, std::numeric_limits<double>::infinity()));
}

JointPrediction split_joint_output(const Tensor& out) {
  if (!out.defined() || out.dim() < 2 || (out.dim() != 4 && out.dim() != 5))
    throw std::invalid_argument("split_joint_output: expected [N, 5, v, v, v] or [5, v, v, v], got " +
                                (out.defined() ? out.str() : std::string("undefined")));
  const int cdim = out.dim() == 5 ? 1 : 0;
  if (out.size(cdim) != kJointOutputChannels)
    throw std::invalid_argument("split_joint_output: expected " + std::to_string(kJointOutputChannels) +
                                " channels, got " + shape_str(out.shape()));
  JointPrediction p;
  p.type_logit = narrow(out, cdim, 0, 1);
  p.axis = unit_vectors(narrow(out, cdim, 1, 3), cdim);
  p.pivot_distance = narrow(out, cdim, 4, 1);
  return p;
}

}  // namespace sfa::models
