#include "datagen/observe/labeled_cloud.h"

#include <stdexcept>
#include <string>

namespace sfa::datagen {

void LabeledCloud::reserve(size_t n) {
  xyz.reserve(n);
  rgb.reserve(n);
  link.reserve(n);
  camera.reserve(n);
}

void LabeledCloud::push_back(const Eigen::Vector3f& p, const Eigen::Vector3f& colour, int32_t link_id,
                             int32_t camera_id) {
  xyz.push_back(p);
  rgb.push_back(colour);
  link.push_back(link_id);
  camera.push_back(camera_id);
}

void LabeledCloud::validate(const char* what) const {
  const std::string prefix = std::string(what) + ": ";
  if (xyz.empty()) throw std::invalid_argument(prefix + "the point cloud is empty (no camera saw the object)");
  if (rgb.size() != xyz.size() || link.size() != xyz.size() || camera.size() != xyz.size() ||
      (!normal.empty() && normal.size() != xyz.size()))
    throw std::invalid_argument(prefix + "point cloud arrays differ in size");
  for (size_t i = 0; i < xyz.size(); ++i) {
    if (!xyz[i].allFinite())
      throw std::invalid_argument(prefix + "point " + std::to_string(i) + " has a non-finite coordinate");
    if (!rgb[i].allFinite())
      throw std::invalid_argument(prefix + "point " + std::to_string(i) + " has a non-finite colour");
    if (!normal.empty() && !normal[i].allFinite())
      throw std::invalid_argument(prefix + "point " + std::to_string(i) + " has a non-finite normal");
  }
}

}  // namespace sfa::datagen
