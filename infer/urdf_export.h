// URDF export of an ArticulatedModel (SPEC §5): out_dir/model.urdf plus out_dir/meshes/<part>.obj, referenced by
// relative path. One link per part (parts[0] = the base, its frame = the normalised world frame), one joint per
// other part to the base: revolute / prismatic with the estimated axis, the joint origin on the pivot (revolute) or
// at the part mesh's bounding-box centre (prismatic), identity rotation, mesh vertices in the link frame; a part
// without an estimate (has_joint false) is attached with a fixed joint. Zero of every joint = the final observed
// state; <limit> = the observed range (widened to contain 0) plus a margin on each side. <inertial> from the closed mesh (mesh_properties.h).
// Units are the normalised cube's; the scale back to the object's own units is stated in an XML comment
// `<!-- sfa:normalization scale="s" offset="x y z" -->` (p_object = (p - offset) / scale). infer/README.md has
// the full layout.
#pragma once
#include <filesystem>

#include "infer/articulated_model.h"

namespace sfa::infer {

struct UrdfExportConfig {
  double density = 1.0;           // mass per normalised volume (datagen's SimConfig::density)
  double min_box_side = 0.02;     // bounding-box fallback inertia: sides raised to at least this
  double revolute_margin = 0.1;   // rad added below observed_lower and above observed_upper
  double prismatic_margin = 0.05; // normalised units, likewise
  double effort = 10.0;           // <limit effort>: required by urdfdom, meaningless for a kinematic model
  double velocity = 1.0;          // <limit velocity>, rad/s or units/s
};

// Writes the files atomically (each one as a temp file, then renamed; the URDF last, after its meshes), creating
// out_dir and out_dir/meshes. An empty part mesh gives a link without geometry but with a small valid inertial and a
// warning on stderr. Throws std::invalid_argument naming the part for a model that cannot be exported (no parts, a
// base with a joint, an unsafe or repeated part name, a zero axis, non-finite joint values or vertices) and std::runtime_error naming the file when writing fails.
void write_urdf(const ArticulatedModel& model, const std::filesystem::path& out_dir,
                const UrdfExportConfig& config = {});

}  // namespace sfa::infer
