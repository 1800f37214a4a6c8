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

// The sparse path behind the dense interface: gather at the sites, run, scatter back (+ `fill` off the sites).
Tensor run_sparse(const SparseUNet3d& u, const Tensor& x, const SiteRule& rule, const std::vector<double>& fill) {
  const auto level = active_sites(x, rule);
  const int64_t N = x.size(0), D = x.size(2), H = x.size(3), W = x.size(4), C = u.config.out_channels;
  Tensor off;  // fill[c] where inactive, 0 on the sites
  bool any_fill = false;
  for (double f : fill) any_fill |= f != 0.0;
  if (any_fill) {
    Tensor inactive = Tensor::ones({N, 1, D, H, W}, x.dtype());
    dispatch_float(x.dtype(), "run_sparse", [&](auto tag) {
      using T = decltype(tag);
      T* p = inactive.data<T>();
      for (int64_t k : level->keys()) p[k] = T(0);
    });
    Tensor f = Tensor::empty({1, C, 1, 1, 1}, DType::F64);
    for (int64_t c = 0; c < C; ++c) f.data<double>()[c] = fill[static_cast<size_t>(c)];
    off = mul(inactive, f.to(x.dtype()));
  }
  Tensor y;
  if (level->rows() == 0) {
    y = Tensor::zeros({N, C, D, H, W}, x.dtype());
  } else {
    y = nn::to_dense(u.forward(nn::to_sparse(x, level)));
  }
  return off.defined() ? add(y, off) : y;
}

}  // namespace

AggregationNet::AggregationNet(const ModelConfig& config, nn::Rng& rng) : Net(config, NetKind::Aggregation) {
  build_unet(config, kAggregationInputChannels, kHistoryChannels, rng, unet, sparse_unet);
  if (unet) register_module("unet", unet);
  if (sparse_unet) register_module("unet", sparse_unet);
}

Tensor AggregationNet::forward(const Tensor& x) const {
  check_grid_input("AggregationNet", x, kAggregationInputChannels, config().grid.resolution);
  if (unet) return unet->forward(x);
  // Sites: H_{t-1} not free (channel 0 = P(free)), V_{t-1} or V_t occupied.
  const SiteRule rule{{kHistoryChannels, kHistoryChannels + kVoxelChannels}, 0, config().unet.site_margin};
  std::vector<double> fill(kHistoryChannels, 0.0);
  fill[0] = kInactiveFreeLogit;
  return run_sparse(*sparse_unet, x, rule, fill);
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
