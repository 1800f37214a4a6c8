#include "datagen/render/link_color.h"

#include <cmath>

namespace sfa::datagen {

Eigen::Vector3f link_color(int link) {
  // Hand-picked first colours (base grey-blue, then strong hues), golden-ratio hues after that.
  static const float table[][3] = {{0.55f, 0.60f, 0.70f}, {0.90f, 0.25f, 0.20f}, {0.20f, 0.70f, 0.25f},
                                   {0.95f, 0.75f, 0.10f}, {0.60f, 0.30f, 0.85f}, {0.10f, 0.75f, 0.85f},
                                   {0.95f, 0.45f, 0.75f}, {0.55f, 0.35f, 0.15f}};
  constexpr int kTable = sizeof(table) / sizeof(table[0]);
  if (link < 0) return Eigen::Vector3f::Zero();
  if (link < kTable) return {table[link][0], table[link][1], table[link][2]};
  const float hue = std::fmod(link * 0.618034f, 1.0f) * 6.0f;
  const float x = 1.0f - std::abs(std::fmod(hue, 2.0f) - 1.0f);
  const int sector = static_cast<int>(hue);
  const Eigen::Vector3f rgb[6] = {{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}};
  return (0.15f + 0.8f * rgb[sector % 6].array()).matrix();
}

}  // namespace sfa::datagen
