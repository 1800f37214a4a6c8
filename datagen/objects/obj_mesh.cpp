#include "datagen/objects/obj_mesh.h"

#include <tiny_obj_loader.h>

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace sfa::datagen {

namespace {

Eigen::Vector3f material_color(const tinyobj::material_t& m, const std::filesystem::path& mtl_dir,
                               TextureMeanCache& textures) {
  Eigen::Vector3f kd(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
  if (m.diffuse_texname.empty()) return kd;
  // map_Kd paths are relative to the MTL file's folder (PartNet: "../images/texture_0.jpg").
  std::filesystem::path tex = (mtl_dir / m.diffuse_texname).lexically_normal();
  auto it = textures.find(tex);
  if (it == textures.end()) it = textures.emplace(tex, texture_mean_color(tex)).first;
  return kd.cwiseProduct(it->second);  // MTL: the texture is modulated by Kd
}

}  // namespace

Mesh load_obj_mesh(const std::filesystem::path& path, TextureMeanCache& textures) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(file + ": mesh file not found");
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  const std::filesystem::path dir = path.parent_path();
  const std::string mtl_dir = dir.empty() ? std::string("./") : dir.string() + "/";
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, file.c_str(), mtl_dir.c_str(),
                        /*triangulate=*/true))
    throw std::runtime_error(file + ": cannot parse OBJ: " + err);

  std::vector<Eigen::Vector3f> material_colors;
  material_colors.reserve(materials.size());
  for (const auto& m : materials) material_colors.push_back(material_color(m, dir, textures));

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
