// Optional sensor noise on rendered depth (sim-to-real): Gaussian with a standard deviation that grows with the
// square of the depth, the usual model of structured-light / stereo RGB-D cameras such as the RealSense.
#pragma once
#include <cstdint>

#include "datagen/render/rasterizer.h"

namespace sfa::datagen {

struct DepthNoiseConfig {
  double sigma_base = 0.0;       // world units, at any depth
  double sigma_per_depth2 = 0.0; // added sigma per (depth)^2
  bool enabled() const { return sigma_base > 0 || sigma_per_depth2 > 0; }
};

// Perturbs the depth of every hit pixel of `view` (background stays 0). The same seed gives the same noise;
// use a different seed per view. Depths that would become <= 0 are clamped to a small positive value.
void add_depth_noise(RenderedView& view, const DepthNoiseConfig& config, uint64_t seed);

}  // namespace sfa::datagen
