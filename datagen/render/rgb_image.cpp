// The translation unit of the datagen libraries that compiles stb_image_write (static, so no symbol clash).
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC  // private to this file: other modules may compile their own copy
#include <stb_image_write.h>

#include "datagen/render/rgb_image.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sfa::datagen {

RgbImage::RgbImage(int w, int h, const Eigen::Vector3f& fill) : width(w), height(h) {
  if (w <= 0 || h <= 0) throw std::invalid_argument("RgbImage: size must be positive");
  pixels.resize(static_cast<size_t>(w) * h * 3);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) set(u, v, fill);
}

void RgbImage::set(int u, int v, const Eigen::Vector3f& colour) {
  uint8_t* p = pixels.data() + (static_cast<size_t>(v) * width + u) * 3;
  for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::lround(std::clamp(colour[c], 0.0f, 1.0f) * 255.0f));
}

Eigen::Vector3f RgbImage::get(int u, int v) const {
  const uint8_t* p = pixels.data() + (static_cast<size_t>(v) * width + u) * 3;
  return Eigen::Vector3f(p[0], p[1], p[2]) / 255.0f;
}

void RgbImage::paste(const RgbImage& tile, int u0, int v0) {
  for (int v = 0; v < tile.height; ++v)
    for (int u = 0; u < tile.width; ++u) {
      const int x = u0 + u, y = v0 + v;
      if (x < 0 || y < 0 || x >= width || y >= height) continue;
      std::copy_n(tile.pixels.data() + (static_cast<size_t>(v) * tile.width + u) * 3, 3,
                  pixels.data() + (static_cast<size_t>(y) * width + x) * 3);
    }
}

void write_png(const RgbImage& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0) throw std::runtime_error("write_png " + path.string() + ": empty image");
  if (!stbi_write_png(path.string().c_str(), image.width, image.height, 3, image.pixels.data(), image.width * 3))
    throw std::runtime_error("write_png: cannot write " + path.string());
}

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
