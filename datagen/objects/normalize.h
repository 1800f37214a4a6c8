// Normalisation of an ArticulatedObject into the [-1,1]^3 cube (SPEC §2) at its rest state.
#pragma once
#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

// Axis-aligned bounding box (world frame) of all visual vertices at joint state q (collision vertices when the
// object has no visual geometry). Throws std::runtime_error when the object has no vertices at all.
Eigen::AlignedBox3d object_bounds(const ArticulatedObject& obj, const std::vector<double>& q);

// Scales and shifts the object so that its rest-state bounding box is centred at the origin and its longest side
// spans [-1,1] (times 1 - 1e-6, so float rounding never leaves the cube). Baked into every vertex, every joint
// origin translation and the prismatic limits; obj.scale/offset are composed so that p_norm = scale*p_file+offset
// still holds. Link frames keep their orientation; joint axes and revolute limits are unchanged.
void normalize_into_unit_cube(ArticulatedObject& obj);

}  // namespace sfa::datagen
