// The product of inference (paper §III-D, SPEC §5): the articulated model of one object in the normalised frame
// of SPEC §2 — a base part, one part per discovered movable part with its mesh, and the joint that connects each
// discovered part to the base. Everything that writes or scores a result (URDF export, result.png, metrics)
// reads this struct; the loop (infer/pipeline.h) fills it.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace sfa::infer {

// A closed triangle mesh in the normalised world frame (the final observed state), counter-clockwise faces
// seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  bool empty() const { return triangles.empty(); }
};

// Joint types of SPEC §2.
inline constexpr int kRevolute = 0;
inline constexpr int kPrismatic = 1;

// One joint connecting a discovered part to the base. Zero of the joint = the final observed state.
struct PartJoint {
  int type = kRevolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, world frame
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  // a point on the axis (revolute; prismatic: the part's centre)
  // Range of the joint coordinate observed over the episode relative to the final state (lower <= 0 <= upper),
  // in rad (revolute) or normalised units (prismatic), before any export margin.
  double observed_lower = 0.0, observed_upper = 0.0;
  // Signed joint motion from the first observed state to the final one (along / about `axis`).
  double motion = 0;
  int num_estimates = 0;  // step estimates fused into this joint
};

struct ModelPart {
  int label = 1;        // history label (SPEC §2): 1 = base, 2..6 discovered parts in order of discovery
  std::string name;     // "base", "part_2", ...
  TriangleMesh mesh;    // may be empty when nothing of the part was reconstructed
  bool has_joint = false;
  PartJoint joint;      // valid when has_joint (every part but the base)
};

struct ArticulatedModel {
  std::string object_id;            // the object's name, or the observations folder's
  std::vector<ModelPart> parts;     // parts[0] is the base (label 1)
  // Normalisation back to the object's own units: p_object = (p_normalised - offset) / scale (SPEC §2; the
  // object loader's ArticulatedObject::scale / offset). scale = 1, offset = 0 when unknown (recorded clouds).
  double scale = 1.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

}  // namespace sfa::infer
