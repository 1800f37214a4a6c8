// Writes a Blueprint as a PartNet-Mobility-layout folder (see README.md for the exact file formats):
//   <root>/<Category>_<seed>/mobility.urdf, semantics.txt, meta.json, textured_objs/<link>_<piece>.obj, materials.mtl
// The folder is written as <dir>.tmp and renamed into place, so a reader never sees a half-written object.
#pragma once
#include <filesystem>
#include <string>

#include "datagen/procedural/blueprint.h"

namespace sfa::datagen::procedural {

std::string object_folder_name(const std::string& category, uint64_t seed);

// Returns the final folder. An existing folder is replaced when `overwrite`, else left alone (and returned).
std::filesystem::path write_object_folder(const Blueprint& bp, const std::filesystem::path& root, bool overwrite);

}  // namespace sfa::datagen::procedural
