// 8-bit RGB image for human-readable output (sfa inspect), written as PNG with stb_image_write.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace sfa::datagen {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // row-major, 3 bytes per pixel

  RgbImage() = default;
  RgbImage(int w, int h, const Eigen::Vector3f& fill = Eigen::Vector3f::Ones());
  // Colour in [0,1] (clamped).
  void set(int u, int v, const Eigen::Vector3f& colour);
  Eigen::Vector3f get(int u, int v) const;
  // Copies `tile` with its top-left corner at (u0, v0); parts outside this image are cut off.
  void paste(const RgbImage& tile, int u0, int v0);
};

// Throws std::runtime_error naming the path when the file cannot be written.
void write_png(const RgbImage& image, const std::filesystem::path& path);

// A distinct, saturated colour per link id (id >= 0); the same id always gets the same colour.
Eigen::Vector3f link_color(int link);

}  // namespace sfa::datagen
