// The translation unit that compiles stb_image_write (static: no symbol clash with any other copy).
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb_image_write.h>

#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "core/error.h"

namespace sfa::core {

Rgb8 to_rgb8(const Eigen::Vector3f& colour) {
  Rgb8 out;
  for (int c = 0; c < 3; ++c) out[c] = static_cast<uint8_t>(std::lround(std::clamp(colour[c], 0.0f, 1.0f) * 255.0f));
  return out;
}

Image::Image(int w, int h, const Rgb8& fill) : width(w), height(h) {
  if (w <= 0 || h <= 0) throw std::invalid_argument("Image: size must be positive");
  pixels.resize(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < pixels.size(); i += 3) std::copy(fill.begin(), fill.end(), pixels.begin() + i);
}

void Image::set(int x, int y, const Rgb8& c) {
  if (!contains(x, y)) return;
  std::copy(c.begin(), c.end(), pixels.begin() + (static_cast<size_t>(y) * width + x) * 3);
}

Rgb8 Image::get(int x, int y) const {
  const uint8_t* p = pixels.data() + (static_cast<size_t>(y) * width + x) * 3;
  return {p[0], p[1], p[2]};
}

Eigen::Vector3f Image::colour(int x, int y) const {
  const Rgb8 p = get(x, y);
  return Eigen::Vector3f(p[0], p[1], p[2]) / 255.0f;
}

void Image::paste(const Image& tile, int x0, int y0) {
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) set(x0 + x, y0 + y, tile.get(x, y));
}

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0) fail(path.string(), "cannot write an empty image");
  std::filesystem::path tmp = path;
  tmp += ".tmp.png";
  if (!stbi_write_png(tmp.string().c_str(), image.width, image.height, 3, image.pixels.data(), image.width * 3))
    fail(path.string(), "cannot write the PNG");
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(path.string(), "cannot rename the PNG into place: " + ec.message());
}

}  // namespace sfa::core
