// The single translation unit that compiles stb_image's implementation.
#define STB_IMAGE_IMPLEMENTATION
#define STBI_FAILURE_USERMSG
#include <stb_image.h>

#include <stdexcept>

#include "datagen/objects/bounded_file.h"
#include "datagen/objects/obj_mesh.h"

namespace sfa::datagen {

Eigen::Vector3f texture_mean_color(const std::filesystem::path& path) {
  check_file_size(path, kMaxTextureBytes, "texture image");
  int w = 0, h = 0, channels = 0;
  // A small file can declare a huge image: check the header's size before decoding.
  if (stbi_info(path.string().c_str(), &w, &h, &channels) && (long long)w * h > kMaxTexturePixels)
    throw std::runtime_error(path.string() + ": texture image is " + std::to_string(w) + "x" + std::to_string(h) +
                             " pixels, over the limit of " + std::to_string(kMaxTexturePixels));
  // Ask for 3 channels: grey and RGBA images are expanded/dropped to RGB by stb.
  unsigned char* pixels = stbi_load(path.string().c_str(), &w, &h, &channels, 3);
  if (!pixels) {
    const char* why = stbi_failure_reason();
    throw std::runtime_error(path.string() + ": cannot decode texture image (" + (why ? why : "unknown") + ")");
  }
  const size_t n = size_t(w) * size_t(h);
  double sum[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) sum[c] += pixels[3 * i + c];
  stbi_image_free(pixels);
  if (n == 0) throw std::runtime_error(path.string() + ": texture image has no pixels");
  return Eigen::Vector3f(float(sum[0] / (255.0 * n)), float(sum[1] / (255.0 * n)), float(sum[2] / (255.0 * n)));
}

}  // namespace sfa::datagen
