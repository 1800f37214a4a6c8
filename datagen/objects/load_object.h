// Load a PartNet-Mobility-layout folder (mobility.urdf, textured_objs/*.obj + .mtl, meta.json) into an
// ArticulatedObject normalised into [-1,1]^3 at its rest state. Throws std::runtime_error naming the file and the
// problem (malformed XML, missing mesh, joint without axis, empty mesh, ...).
#pragma once
#include <filesystem>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {
ArticulatedObject load_object(const std::filesystem::path& dir);

// Any URDF file (e.g. one written by `sfa infer`), meshes relative to its folder, meta.json beside it optional.
// id = the file name without extension. With normalize = false the file's coordinates are kept as they are
// (scale 1, offset 0), e.g. for a model that was written in the normalised unit already.
ArticulatedObject load_urdf(const std::filesystem::path& urdf_file, bool normalize = true);
}  // namespace sfa::datagen
