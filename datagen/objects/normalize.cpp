#include "datagen/objects/normalize.h"

#include <stdexcept>

#include "datagen/objects/kinematics.h"

namespace sfa::datagen {

namespace {
constexpr double kCubeMargin = 1e-6;  // relative shrink so that float vertices stay inside [-1,1]

void scale_mesh(Mesh& mesh, double s, const Eigen::Vector3d& shift) {
  for (auto& v : mesh.vertices) v = (s * v.cast<double>() + shift).cast<float>();
}
}  // namespace

Eigen::AlignedBox3d object_bounds(const ArticulatedObject& obj, const std::vector<double>& q) {
  const auto poses = link_poses(obj, q);
  Eigen::AlignedBox3d box, collision_box;
  for (size_t l = 0; l < obj.links.size(); ++l) {
    for (const auto& v : obj.links[l].visual.vertices) box.extend(poses[l] * v.cast<double>());
    for (const auto& piece : obj.links[l].collision)
      for (const auto& v : piece.vertices) collision_box.extend(poses[l] * v.cast<double>());
  }
  if (box.isEmpty()) box = collision_box;
  if (box.isEmpty()) throw std::runtime_error(obj.dir.string() + ": object '" + obj.id + "' has no mesh vertices");
  return box;
}

void normalize_into_unit_cube(ArticulatedObject& obj) {
  const Eigen::AlignedBox3d box = object_bounds(obj, rest_state(obj));
  const double extent = box.sizes().maxCoeff();
  if (!(extent > 0.0))
    throw std::runtime_error(obj.dir.string() + ": object '" + obj.id + "' has zero size at its rest state");
  const double s = 2.0 / extent * (1.0 - kCubeMargin);
  const Eigen::Vector3d shift = -s * box.center();  // applied in the root frame (= world frame at every state)

  for (size_t l = 0; l < obj.links.size(); ++l) {
    const Eigen::Vector3d link_shift = int(l) == obj.root_link ? shift : Eigen::Vector3d::Zero();
    scale_mesh(obj.links[l].visual, s, link_shift);
    for (auto& piece : obj.links[l].collision) scale_mesh(piece, s, link_shift);
  }
  for (auto& joint : obj.joints) {
    joint.origin.translation() *= s;
    if (joint.parent_link == obj.root_link) joint.origin.pretranslate(shift);
    if (joint.type == JointType::Prismatic) { joint.lower *= s; joint.upper *= s; }
  }
  obj.scale *= s;
  obj.offset = s * obj.offset + shift;
}

}  // namespace sfa::datagen
