// Wavefront OBJ (+ MTL) → Mesh: triangulated faces, one diffuse colour per face (MTL Kd, times the mean colour of
// its map_Kd texture when there is one). Used by load_object for every <visual>/<collision> mesh.
#pragma once
#include <filesystem>
#include <map>
#include <string>

#include "datagen/objects/articulated_object.h"
#include "datagen/objects/contained_path.h"

namespace sfa::datagen {

// Mean RGB (in [0,1]) of decoded texture images, keyed by path, so a texture referenced by many materials of one
// object is decoded once per load. In memory only; nothing is cached on disk.
using TextureMeanCache = std::map<std::filesystem::path, Eigen::Vector3f>;

inline const Eigen::Vector3f kDefaultMeshColor(0.7f, 0.7f, 0.7f);  // faces without a material

// Loads `path`; only vertices used by a face are kept. The text is checked first (obj_text_check.h); `mtllib` and
// `map_Kd` files must resolve inside `paths`' folders. Throws std::runtime_error naming the file (and line) when
// it is missing, too large, malformed (non-finite or missing coordinates, unresolvable indices), has no faces or
// all vertices at one point (zero size), or when a referenced MTL / texture escapes the folder or cannot be read.
Mesh load_obj_mesh(const std::filesystem::path& path, TextureMeanCache& textures, const ContainedPaths& paths);

// Mean colour of an image file (jpg/png/... decoded with stb_image), RGB in [0,1]. Throws naming the file; files
// over kMaxTextureBytes or images over kMaxTexturePixels are refused before decoding.
inline constexpr long long kMaxTexturePixels = 1ll << 27;
Eigen::Vector3f texture_mean_color(const std::filesystem::path& path);

}  // namespace sfa::datagen
