#include "datagen/render/depth_noise.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace sfa::datagen {
namespace {

// Standard normal by Box–Muller from raw 64-bit draws: identical on every standard library, unlike
// std::normal_distribution whose algorithm is implementation-defined.
double standard_normal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);  // in (0, 1)
  const double u2 = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace

void add_depth_noise(RenderedView& view, const DepthNoiseConfig& config, uint64_t seed) {
  if (!config.enabled()) return;
  std::mt19937_64 rng(seed);
  for (size_t p = 0; p < view.depth.size(); ++p) {
    if (view.face[p] < 0) continue;
    const double z = view.depth[p];
    const double sigma = config.sigma_base + config.sigma_per_depth2 * z * z;
    view.depth[p] = static_cast<float>(std::max(1e-4, z + sigma * standard_normal(rng)));
  }
}

}  // namespace sfa::datagen
