// Which link's surface is closest to a world point, at given link poses: used to find the link under a hold or
// push point. Exact point-triangle distances over the visual meshes (collision pieces for links with no visual).
#pragma once
#include <vector>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

struct SurfacePoint {
  int link = -1;                                       // -1: the object has no triangles
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     // closest surface point, world frame
  double distance = 0.0;
};

SurfacePoint nearest_surface(const ArticulatedObject& obj, const std::vector<Eigen::Isometry3d>& link_poses,
                             const Eigen::Vector3d& world_point);

// Closest point to p on triangle (a, b, c) (Ericson, Real-Time Collision Detection §5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace sfa::datagen
