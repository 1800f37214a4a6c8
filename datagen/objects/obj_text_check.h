// Validation of OBJ / MTL text before tinyobjloader parses it. tinyobjloader reads "v nan nan nan", "v inf 0 0"
// and "v 1" (missing coordinates) as zeros, and keeps face / texture / normal indices it cannot resolve; its
// polygon triangulation would even read such vertices. These checks turn all of that into one error naming the
// file and the line.
#pragma once
#include <filesystem>
#include <string>

namespace sfa::datagen {

// Largest accepted |coordinate| of an OBJ vertex (file units): beyond it, the bounding box of a mesh overflows
// float arithmetic long before anything is rendered.
inline constexpr double kMaxObjCoordinate = 1e9;

// `v` lines: 3, 4, 6 or 7 finite numbers, |x| <= kMaxObjCoordinate; `vt`: 1-3 finite numbers; `vn`: 3;
// `f` (>= 3 corners), `l` (>= 2), `p` (>= 1): corners v, v/vt, v//vn or v/vt/vn with integer indices that resolve
// (1..count of the file, or negative relative to the elements defined so far; 0 is invalid).
void check_obj_text(const std::string& text, const std::filesystem::path& file);

// `Kd`/`Ka`/`Ks`/`Ke`/`Tf` lines: 1 or 3 finite numbers; `d`/`Tr`/`Ns`/`Ni`: one finite number.
void check_mtl_text(const std::string& text, const std::filesystem::path& file);

}  // namespace sfa::datagen
