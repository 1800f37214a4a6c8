// URDF primitive geometry (<box>, <cylinder>, <sphere>, as other tools write for handles and knobs) tessellated
// into triangle meshes in the geometry's own frame (URDF: centred at the origin, cylinder axis along z).
// Triangles wind counter-clockwise seen from outside, so face normals point outward.
#pragma once
#include <Eigen/Core>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

inline constexpr int kCylinderSegments = 32;  // vertices per cap circle
inline constexpr int kSphereSlices = 32;      // around z
inline constexpr int kSphereStacks = 16;      // pole to pole (kSphereStacks - 1 rings of vertices)

// 8 vertices, 12 triangles; `size` = full edge lengths.
Mesh box_mesh(const Eigen::Vector3d& size, const Eigen::Vector3f& color);
// 2 * segments rim vertices + 2 cap centres; 4 * segments triangles (2 per side quad, 1 per cap wedge).
Mesh cylinder_mesh(double radius, double length, const Eigen::Vector3f& color, int segments = kCylinderSegments);
// UV sphere: slices * (stacks - 1) + 2 vertices, all at `radius`; 2 * slices * (stacks - 1) triangles.
Mesh sphere_mesh(double radius, const Eigen::Vector3f& color, int slices = kSphereSlices, int stacks = kSphereStacks);

}  // namespace sfa::datagen
