// Geometric and mass properties of a TriangleMesh: surface area, enclosed volume (divergence theorem), closedness,
// and the mass, centre of mass and inertia tensor of the solid it bounds at a density (signed tetrahedra against
// the origin). URDF export reads them for every link's <inertial>.
#pragma once
#include <Eigen/Core>

#include "infer/articulated_model.h"

namespace sfa::infer {

double surface_area(const TriangleMesh& mesh);
// Signed: positive for a closed mesh with counter-clockwise faces seen from outside.
double enclosed_volume(const TriangleMesh& mesh);
// Every undirected edge is used by exactly two faces, once in each direction (closed and consistently oriented).
bool is_closed(const TriangleMesh& mesh);

struct MassProperties {
  double mass = 0;
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, mesh axes
  bool from_mesh = false;  // false: the bounding-box fallback below was used
};

// The solid bounded by a closed mesh at `density` when the mesh is closed with positive volume and its inertia is
// positive definite. Otherwise (open, degenerate or empty mesh) a solid box: the mesh's bounding box (each side
// raised to at least min_box_side; an empty mesh gives a cube of that side at the origin) at the same density, so
// the mass is positive and the inertia positive definite in every case. Throws std::invalid_argument when
// density <= 0 or min_box_side <= 0.
MassProperties mass_properties(const TriangleMesh& mesh, double density, double min_box_side);

}  // namespace sfa::infer
