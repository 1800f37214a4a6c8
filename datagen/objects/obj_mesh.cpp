#include "datagen/objects/obj_mesh.h"

#include <tiny_obj_loader.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "datagen/objects/bounded_file.h"
#include "datagen/objects/obj_text_check.h"

namespace sfa::datagen {

namespace {

// map_Kd paths are relative to the MTL file's folder (PartNet: "../images/texture_0.jpg"); they must stay
// inside the object folder (contained_path.h).
Eigen::Vector3f material_color(const tinyobj::material_t& m, const std::filesystem::path& mtl_dir,
                               const std::filesystem::path& mtl_file, TextureMeanCache& textures,
                               const ContainedPaths& paths) {
  Eigen::Vector3f kd(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
  kd = kd.cwiseMax(0.0f).cwiseMin(1.0f);  // MTL allows Kd > 1; a face colour is in [0, 1]
  if (m.diffuse_texname.empty()) return kd;
  const std::filesystem::path tex = paths.resolve(mtl_dir, m.diffuse_texname, mtl_file, "map_Kd texture");
  auto it = textures.find(tex);
  if (it == textures.end()) it = textures.emplace(tex, texture_mean_color(tex)).first;
  return kd.cwiseProduct(it->second);  // MTL: the texture is modulated by Kd
}

// tinyobjloader's hook for `mtllib NAME`: resolves NAME inside the allowed folders, checks the text, parses it.
// A missing MTL keeps tinyobjloader's behaviour (default material, faces grey); a path that escapes the object
// folder or a malformed MTL is remembered and thrown after LoadObj returns (tinyobjloader is not exception-safe).
class ContainedMaterialReader : public tinyobj::MaterialReader {
 public:
  ContainedMaterialReader(const std::filesystem::path& obj_file, const ContainedPaths& paths)
      : obj_file_(obj_file), paths_(paths) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* material_map, std::string* warn, std::string* err) override {
    try {
      const std::filesystem::path mtl = paths_.resolve(obj_file_.parent_path(), name, obj_file_, "mtllib");
      if (!std::filesystem::exists(mtl)) return false;
      const std::string text = read_bounded_file(mtl, kMaxMtlBytes, "MTL file");
      check_mtl_text(text, mtl);
      std::istringstream in(text);
      tinyobj::LoadMtl(material_map, materials, &in, warn, err);
      mtl_files_.resize(materials->size(), mtl);
      return true;
    } catch (const std::exception& e) {
      if (error_.empty()) error_ = e.what();
      return false;
    }
  }
  const std::string& error() const { return error_; }
  // The MTL file that defined material i (for map_Kd paths relative to it).
  const std::vector<std::filesystem::path>& mtl_files() const { return mtl_files_; }

 private:
  std::filesystem::path obj_file_;
  const ContainedPaths& paths_;
  std::string error_;
  std::vector<std::filesystem::path> mtl_files_;
};

}  // namespace

Mesh load_obj_mesh(const std::filesystem::path& path, TextureMeanCache& textures, const ContainedPaths& paths) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(file + ": mesh file not found");
  const std::string text = read_bounded_file(path, kMaxObjBytes, "OBJ mesh");
  check_obj_text(text, path);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream in(text);
  ContainedMaterialReader mtl_reader(path, paths);
  const bool parsed =
      tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &mtl_reader, /*triangulate=*/true);
  if (!mtl_reader.error().empty()) throw std::runtime_error(mtl_reader.error());
  if (!parsed) throw std::runtime_error(file + ": cannot parse OBJ: " + err);

  std::vector<Eigen::Vector3f> material_colors;
  material_colors.reserve(materials.size());
  for (size_t i = 0; i < materials.size(); ++i) {
    const std::filesystem::path& mtl = i < mtl_reader.mtl_files().size() ? mtl_reader.mtl_files()[i] : path;
    material_colors.push_back(material_color(materials[i], mtl.parent_path(), mtl, textures, paths));
  }

  Mesh mesh;
  std::unordered_map<int, int> remap;  // OBJ vertex index -> index in mesh.vertices (only used vertices kept)
  const int n_obj_vertices = int(attrib.vertices.size() / 3);
  auto vertex = [&](int obj_index) {
    if (obj_index < 0 || obj_index >= n_obj_vertices)
      throw std::runtime_error(file + ": face references vertex " + std::to_string(obj_index + 1) +
                               " but the file has " + std::to_string(n_obj_vertices));
    auto [it, inserted] = remap.emplace(obj_index, int(mesh.vertices.size()));
    if (inserted) {
      Eigen::Vector3f v(attrib.vertices[3 * obj_index], attrib.vertices[3 * obj_index + 1],
                        attrib.vertices[3 * obj_index + 2]);
      if (!v.allFinite()) throw std::runtime_error(file + ": non-finite vertex coordinate");
      mesh.vertices.push_back(v);
    }
    return it->second;
  };
  for (const auto& shape : shapes) {
    const auto& idx = shape.mesh.indices;
    size_t offset = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const int nv = shape.mesh.num_face_vertices[f];
      if (nv == 3) {
        Eigen::Vector3i face;  // one call per statement: vertices are numbered in order of first use
        for (int k = 0; k < 3; ++k) face[k] = vertex(idx[offset + k].vertex_index);
        const int mat = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
        mesh.faces.push_back(face);
        mesh.face_colors.push_back(mat >= 0 && mat < int(material_colors.size()) ? material_colors[mat]
                                                                                 : kDefaultMeshColor);
      }
      offset += nv;
    }
  }
  if (mesh.faces.empty()) throw std::runtime_error(file + ": mesh has no faces (empty mesh)");
  Eigen::Vector3f lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) { lo = lo.cwiseMin(v); hi = hi.cwiseMax(v); }
  if ((hi - lo).maxCoeff() <= 0.0f)
    throw std::runtime_error(file + ": mesh has zero size (all vertices at one point)");
  return mesh;
}

}  // namespace sfa::datagen
