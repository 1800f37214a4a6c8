// Files an object folder references (URDF meshes, OBJ mtllib, MTL map_Kd textures) are untrusted paths: they
// must resolve, after symlinks, inside the object folder, or inside a shared mesh folder the user allowed
// explicitly with the environment variable SFA_MESH_DIRS (':'-separated folders). Anything else ("../../etc/passwd",
// an absolute path, a symlink pointing out) is refused with an error naming the referencing file.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace sfa::datagen {

inline constexpr const char* kMeshDirsVariable = "SFA_MESH_DIRS";

class ContainedPaths {
 public:
  // Allowed roots: `object_dir` and every folder listed in $SFA_MESH_DIRS (read now).
  explicit ContainedPaths(const std::filesystem::path& object_dir);

  // `reference` as written in `referencing_file` (relative to `base`, or absolute; a "file://" prefix is dropped),
  // resolved with symlinks. Throws std::runtime_error "<referencing_file>: <what> '<reference>' resolves to
  // <path>, outside the object folder <dir> ..." when it is inside no allowed root.
  std::filesystem::path resolve(const std::filesystem::path& base, const std::string& reference,
                                const std::filesystem::path& referencing_file, const std::string& what) const;

  const std::vector<std::filesystem::path>& roots() const { return roots_; }

 private:
  std::vector<std::filesystem::path> roots_;  // canonical; roots_[0] is the object folder
};

}  // namespace sfa::datagen
