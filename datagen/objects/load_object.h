// Load a PartNet-Mobility-layout folder (mobility.urdf, textured_objs/*.obj + .mtl, meta.json) into an
// ArticulatedObject normalised into [-1,1]^3 at its rest state. Throws std::runtime_error naming the file and the
// problem (malformed XML, missing mesh, joint without axis, empty mesh, ...).
#pragma once
#include <filesystem>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {
ArticulatedObject load_object(const std::filesystem::path& dir);
}  // namespace sfa::datagen
