// What the rasteriser draws: world-frame triangles, each with a flat colour and the id of the link it belongs
// to. Built from an ArticulatedObject at joint state q (posed_soup), or by hand in tests.
#pragma once
#include <Eigen/Geometry>
#include <vector>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

struct TriangleSoup {
  std::vector<Eigen::Vector3f> vertices;     // world frame
  std::vector<Eigen::Vector3i> faces;        // indices into vertices
  std::vector<Eigen::Vector3f> face_colors;  // rgb in [0,1], one per face
  std::vector<int> face_links;               // link index (>= 0), one per face

  // Appends `mesh` moved by `pose` (link frame -> world), every face labelled `link`.
  void append(const Mesh& mesh, const Eigen::Isometry3d& pose, int link);
  // Throws std::invalid_argument naming the problem (size mismatch, index out of range, negative link, NaN).
  void validate() const;
};

// Every link's visual mesh at joint state q (one entry per joint, see kinematics.h), labelled by link index.
TriangleSoup posed_soup(const ArticulatedObject& obj, const std::vector<double>& q);

}  // namespace sfa::datagen
