// 8-bit RGB images for human-readable output (sfa inspect, training curves, inference pictures) and their PNG
// writer (stb_image_write).
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace sfa::core {

using Rgb8 = std::array<uint8_t, 3>;

Rgb8 to_rgb8(const Eigen::Vector3f& colour);  // [0, 1] per channel, clamped, rounded to the nearest byte

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // row-major, 3 bytes per pixel

  Image() = default;
  // Throws std::invalid_argument unless both sizes are positive.
  Image(int w, int h, const Rgb8& fill = {255, 255, 255});
  Image(int w, int h, const Eigen::Vector3f& fill) : Image(w, h, to_rgb8(fill)) {}

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  // Pixels outside the image are ignored, so drawing clips.
  void set(int x, int y, const Rgb8& c);
  void set(int x, int y, const Eigen::Vector3f& colour) { set(x, y, to_rgb8(colour)); }
  Rgb8 get(int x, int y) const;              // (x, y) inside
  Eigen::Vector3f colour(int x, int y) const;  // in [0, 1]
  // Copies `tile` with its top-left corner at (x0, y0); parts outside this image are cut off.
  void paste(const Image& tile, int x0, int y0);
};

// Writes atomically (temp file + rename); throws "<path>: ..." on an empty image or when it cannot be written.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace sfa::core
