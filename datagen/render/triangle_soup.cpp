#include "datagen/render/triangle_soup.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "datagen/objects/kinematics.h"

namespace sfa::datagen {

void TriangleSoup::append(const Mesh& mesh, const Eigen::Isometry3d& pose, int link) {
  if (mesh.face_colors.size() != mesh.faces.size())
    throw std::invalid_argument("triangle soup: mesh has " + std::to_string(mesh.faces.size()) + " faces but " +
                                std::to_string(mesh.face_colors.size()) + " face colours");
  const Eigen::Isometry3f pose_f = pose.cast<float>();
  const int base = static_cast<int>(vertices.size());
  for (const auto& v : mesh.vertices) vertices.push_back(pose_f * v);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    faces.push_back(mesh.faces[f] + Eigen::Vector3i::Constant(base));
    face_colors.push_back(mesh.face_colors[f]);
    face_links.push_back(link);
  }
}

void TriangleSoup::validate() const {
  if (face_colors.size() != faces.size() || face_links.size() != faces.size())
    throw std::invalid_argument("triangle soup: " + std::to_string(faces.size()) + " faces but " +
                                std::to_string(face_colors.size()) + " colours and " +
                                std::to_string(face_links.size()) + " link ids");
  for (size_t v = 0; v < vertices.size(); ++v)
    if (!vertices[v].allFinite())
      throw std::invalid_argument("triangle soup: vertex " + std::to_string(v) + " is not finite");
  const int n = static_cast<int>(vertices.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    if ((faces[f].array() < 0).any() || (faces[f].array() >= n).any())
      throw std::invalid_argument("triangle soup: face " + std::to_string(f) + " indexes a vertex outside [0, " +
                                  std::to_string(n) + ")");
    if (face_links[f] < 0)
      throw std::invalid_argument("triangle soup: face " + std::to_string(f) + " has negative link id");
  }
}

TriangleSoup posed_soup(const ArticulatedObject& obj, const std::vector<double>& q) {
  const std::vector<Eigen::Isometry3d> poses = link_poses(obj, q);
  TriangleSoup soup;
  for (size_t l = 0; l < obj.links.size(); ++l) soup.append(obj.links[l].visual, poses[l], static_cast<int>(l));
  return soup;
}

}  // namespace sfa::datagen
