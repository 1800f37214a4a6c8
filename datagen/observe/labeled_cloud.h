// A world-frame point cloud with what the simulator knows about each point: colour, the ground-truth link and
// the camera that saw it (normals are oriented towards that camera). Normals are empty until estimated.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sfa::datagen {

struct LabeledCloud {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<Eigen::Vector3f> rgb;     // [0,1]
  std::vector<Eigen::Vector3f> normal;  // unit, empty until estimate_normals()
  std::vector<int32_t> link;            // ground-truth link index
  std::vector<int32_t> camera;          // index of the camera whose pixel produced the point

  size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  void reserve(size_t n);
  void push_back(const Eigen::Vector3f& p, const Eigen::Vector3f& colour, int32_t link_id, int32_t camera_id);
  // Throws std::invalid_argument "<what>: ..." when the cloud is empty, the arrays differ in size, or a
  // coordinate / colour / normal is not finite.
  void validate(const char* what) const;
};

}  // namespace sfa::datagen
