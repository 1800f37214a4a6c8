#include "train/augment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "models/model_config.h"

namespace sfa::train {

namespace ds = datagen::dataset;

float ColorJitter::apply(float value, int c) const {
  return std::clamp(value * scale[c] + shift[c], 0.0f, 1.0f);
}

namespace {

ColorJitter draw_color(double amount, nn::Rng& rng) {
  ColorJitter j;
  for (int c = 0; c < 3; ++c) {
    j.scale[c] = static_cast<float>(1.0 + rng.uniform(-amount, amount));
    j.shift[c] = static_cast<float>(rng.uniform(-amount, amount));
  }
  return j;
}

}  // namespace

PointAugment draw_point_augment(const AugmentConfig& config, bool enabled, nn::Rng& rng) {
  PointAugment a;
  if (!enabled) return a;
  // Every draw happens whatever the settings, so turning one option off does not change the others' values.
  const double angle = rng.uniform(0.0, 2.0 * M_PI);
  const double max_rad = config.rotate_z_max_deg * M_PI / 180.0;
  // 180: the draw itself (the shipped weights' sequence); below, the same draw mapped onto [-max, max].
  a.angle = !config.rotate_z ? 0.0 : config.rotate_z_max_deg >= 180 ? angle : (angle / M_PI - 1.0) * max_rad;
  a.jitter = config.jitter;
  a.color = draw_color(config.color_jitter, rng);
  // Drawn only when on, after the others: the runs before these options keep their random sequence.
  if (config.scale_xyz > 0) {
    const double r = std::log1p(config.scale_xyz);
    for (double& s : a.scale) s = std::exp(rng.uniform(-r, r));
  }
  if (config.mirror_y) a.mirror_y = rng.uniform() < 0.5;
  return a;
}

VolumeAugment draw_volume_augment(const AugmentConfig& config, bool enabled, nn::Rng& rng) {
  VolumeAugment a;
  if (!enabled) return a;
  const int turns = static_cast<int>(rng.randint(4));
  // Turns 1 and 3 are +90 and -90 degrees, 2 is 180; those beyond the largest turn allowed become 0.
  const double turn_deg = turns == 3 ? 90.0 : 90.0 * turns;
  a.quarter_turns = config.rotate_z && turn_deg <= config.rotate_z_max_deg ? turns : 0;
  a.color = draw_color(config.color_jitter, rng);
  if (config.mirror_y) a.mirror_y = rng.uniform() < 0.5;  // drawn only when on, as for points
  return a;
}

std::array<float, 3> rotate_z(const std::array<float, 3>& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {static_cast<float>(c * v[0] - s * v[1]), static_cast<float>(s * v[0] + c * v[1]), v[2]};
}

void augment_points(const PointAugment& aug, std::vector<float>& points, std::vector<float*> flows, size_t n,
                    nn::Rng& rng) {
  const double c = std::cos(aug.angle), s = std::sin(aug.angle);
  auto turn = [&](float* v) {
    const double x = v[0], y = v[1];
    v[0] = static_cast<float>(c * x - s * y);
    v[1] = static_cast<float>(s * x + c * y);
  };
  std::array<double, 3> stretch = aug.scale;  // xyz and flow: diag(stretch); normals: its inverse, renormalised
  if (aug.mirror_y) stretch[1] = -stretch[1];
  const bool linear = stretch != std::array<double, 3>{1, 1, 1};
  auto stretch_vector = [&](float* v) {
    for (int a = 0; a < 3; ++a) v[a] = static_cast<float>(v[a] * stretch[a]);
  };
  for (size_t i = 0; i < n; ++i) {
    float* p = &points[i * ds::kPointChannels];
    if (linear) {
      stretch_vector(p);
      double m[3], norm = 0;
      for (int a = 0; a < 3; ++a) {
        m[a] = p[3 + a] / stretch[a];
        norm += m[a] * m[a];
      }
      norm = std::sqrt(norm);
      if (norm > 0)
        for (int a = 0; a < 3; ++a) p[3 + a] = static_cast<float>(m[a] / norm);
    }
    if (aug.angle != 0) {
      turn(p);
      turn(p + 3);
    }
    if (aug.jitter > 0)
      for (int a = 0; a < 3; ++a) p[a] += static_cast<float>(aug.jitter * rng.normal());
    for (int k = 0; k < 3; ++k) p[6 + k] = aug.color.apply(p[6 + k], k);
  }
  if (linear)
    for (float* f : flows)
      if (f)
        for (size_t i = 0; i < n; ++i) stretch_vector(f + 3 * i);
  if (aug.angle != 0)
    for (float* f : flows)
      if (f)
        for (size_t i = 0; i < n; ++i) turn(f + 3 * i);
}

ds::SparseVolume augment_volume(const VolumeAugment& aug, const ds::SparseVolume& in) {
  ds::SparseVolume out = in;
  const int v = in.resolution;
  const size_t m = in.size();
  const bool has_features = !in.features.empty();
  if (aug.mirror_y)
    for (size_t e = 0; e < m; ++e) {
      out.ijk[3 * e + 1] = static_cast<uint16_t>(v - 1 - out.ijk[3 * e + 1]);
      if (has_features) out.features[e * ds::kVoxelChannels + 2] = -out.features[e * ds::kVoxelChannels + 2];
    }
  for (int t = 0; t < aug.quarter_turns; ++t)
    for (size_t e = 0; e < m; ++e) {
      uint16_t* ijk = &out.ijk[3 * e];
      const uint16_t i = ijk[0], j = ijk[1];
      ijk[0] = static_cast<uint16_t>(v - 1 - j);  // x' = -y
      ijk[1] = i;                                 // y' = x
      if (has_features) {
        float* n = &out.features[e * ds::kVoxelChannels + 1];
        const float nx = n[0], ny = n[1];
        n[0] = -ny;
        n[1] = nx;
      }
    }
  if (has_features)
    for (size_t e = 0; e < m; ++e)
      for (int k = 0; k < 3; ++k) {
        float& c = out.features[e * ds::kVoxelChannels + 4 + k];
        c = aug.color.apply(c, k);
      }
  return out;
}

void soften_history(Tensor& input, double noise, bool enabled, nn::Rng& rng) {
  const int64_t C = models::kHistoryChannels;
  if (!input.defined() || input.dim() != 4 || input.size(0) != models::kAggregationInputChannels ||
      input.dtype() != DType::F32)
    throw std::invalid_argument("soften_history: expected a float32 aggregation input [21, v, v, v], got " +
                                (input.defined() ? input.str() : std::string("undefined")));
  const double e = rng.uniform(0.0, noise);
  if (!enabled || e <= 0) return;
  const int64_t vol = input.numel() / input.size(0);
  float* d = input.data<float>();
  for (int64_t x = 0; x < vol; ++x) {
    double r[models::kHistoryChannels], total = 0;
    for (int64_t c = 0; c < C; ++c) total += r[c] = rng.uniform();
    for (int64_t c = 0; c < C; ++c)
      d[c * vol + x] = static_cast<float>((1 - e) * d[c * vol + x] + e * r[c] / total);
  }
}

}  // namespace sfa::train
