#include "datagen/procedural/writer.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace sfa::datagen::procedural {
namespace fs = std::filesystem;
namespace {

std::string num(double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string vec(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

// URDF link index of blueprint link i: movable parts are link_0..link_{k-1}, the body is link_k (last, as in
// PartNet-Mobility files, where the body is usually the last link).
int urdf_index(const Blueprint& bp, size_t i) { return i == 0 ? bp.movable_count() : (int)i - 1; }

std::string mesh_name(int urdf_link, size_t piece) {
  return "link_" + std::to_string(urdf_link) + "_" + std::to_string(piece) + ".obj";
}

std::string obj_text(const Blueprint& bp, const Piece& p, const std::string& object_name) {
  std::ostringstream o;
  o << "# sfa procedural " << bp.category << " seed " << bp.seed << "\nmtllib materials.mtl\no " << object_name
    << "\n";
  for (const Vec3& v : p.vertices) o << "v " << vec(v) << "\n";
  o << "usemtl " << bp.materials.at(p.material).name << "\n";
  for (const auto& f : p.faces) o << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
  return o.str();
}

std::string mtl_text(const Blueprint& bp) {
  std::ostringstream o;
  for (const Material& m : bp.materials)
    o << "newmtl " << m.name << "\nKd " << vec(m.rgb) << "\nKa 0 0 0\nKs 0.05 0.05 0.05\nNs 10\nd 1\nillum 2\n\n";
  return o.str();
}

std::string urdf_text(const Blueprint& bp) {
  const std::string name = object_folder_name(bp.category, bp.seed);
  std::ostringstream o;
  o << "<?xml version=\"1.0\" ?>\n<robot name=\"" << name << "\">\n\t<link name=\"base\"/>\n";
  // Links in URDF index order; each link frame sits at its pivot with identity rotation, so a mesh written in
  // the object frame gets origin = -pivot and a joint origin = pivot (the body frame is the object frame).
  std::vector<size_t> order(bp.links.size());
  for (size_t i = 0; i < bp.links.size(); ++i) order[urdf_index(bp, i)] = i;
  for (size_t i : order) {
    const BlueprintLink& l = bp.links[i];
    const int li = urdf_index(bp, i);
    const Vec3 frame = i == 0 ? Vec3::Zero() : l.pivot;
    o << "\t<link name=\"link_" << li << "\">\n";
    for (const char* element : {"visual", "collision"})
      for (size_t k = 0; k < l.pieces.size(); ++k) {
        o << "\t\t<" << element;
        if (element[0] == 'v') o << " name=\"" << l.semantic << "-" << k << "\"";
        o << ">\n\t\t\t<origin xyz=\"" << vec(-frame) << "\"/>\n\t\t\t<geometry>\n\t\t\t\t<mesh filename=\"textured_objs/"
          << mesh_name(li, k) << "\"/>\n\t\t\t</geometry>\n\t\t</" << element << ">\n";
      }
    o << "\t</link>\n";
    const char* type = l.joint == JointType::Revolute ? "revolute" : l.joint == JointType::Prismatic ? "prismatic"
                                                                                                     : "fixed";
    o << "\t<joint name=\"joint_" << li << "\" type=\"" << type << "\">\n";
    // The body joint is the identity: these meshes are Z-up already (real files rotate Y-up meshes here).
    o << "\t\t<origin rpy=\"0 0 0\" xyz=\"" << vec(frame) << "\"/>\n";
    if (i != 0) o << "\t\t<axis xyz=\"" << vec(l.axis) << "\"/>\n";
    o << "\t\t<child link=\"link_" << li << "\"/>\n\t\t<parent link=\""
      << (i == 0 ? std::string("base") : "link_" + std::to_string(urdf_index(bp, 0))) << "\"/>\n";
    // effort/velocity are required by the URDF spec (urdfdom's check_urdf rejects a limit without effort); real
    // PartNet-Mobility files omit them. sfa's simulator uses its own force and damping settings, not these.
    if (i != 0)
      o << "\t\t<limit lower=\"" << num(l.lower) << "\" upper=\"" << num(l.upper) << "\" effort=\"100\" velocity=\"1\"/>\n";
    o << "\t</joint>\n";
  }
  o << "</robot>\n";
  return o.str();
}

std::string semantics_text(const Blueprint& bp) {
  std::ostringstream o;
  for (size_t li = 0; li < bp.links.size(); ++li) {
    const size_t i = li == (size_t)bp.movable_count() ? 0 : li + 1;
    const BlueprintLink& l = bp.links[i];
    const char* kind = i == 0 ? bp.body_kind.c_str() : l.joint == JointType::Revolute ? "hinge" : "slider";
    o << "link_" << li << " " << kind << " " << (i == 0 ? bp.body_semantic : l.semantic) << "\n";
  }
  return o.str();
}

std::string meta_text(const Blueprint& bp) {
  std::ostringstream o;
  o << "{\"model_cat\": \"" << bp.category << "\", \"model_id\": \"" << object_folder_name(bp.category, bp.seed)
    << "\", \"source\": \"procedural\", \"seed\": " << bp.seed << ", \"generator\": \"sfa procedural v1\"}\n";
  return o.str();
}

}  // namespace

std::string object_folder_name(const std::string& category, uint64_t seed) {
  return category + "_" + std::to_string(seed);
}

fs::path write_object_folder(const Blueprint& bp, const fs::path& root, bool overwrite) {
  const fs::path final_dir = root / object_folder_name(bp.category, bp.seed);
  if (fs::exists(final_dir) && !overwrite) return final_dir;
  fs::path tmp = final_dir;
  tmp += ".tmp";
  std::error_code ec;
  fs::remove_all(tmp, ec);  // left over from an interrupted run
  fs::create_directories(tmp / "textured_objs", ec);
  if (ec) throw std::runtime_error("cannot create " + (tmp / "textured_objs").string() + ": " + ec.message());
  for (size_t i = 0; i < bp.links.size(); ++i) {
    const int li = urdf_index(bp, i);
    for (size_t k = 0; k < bp.links[i].pieces.size(); ++k) {
      const std::string mesh = mesh_name(li, k);
      write_text(tmp / "textured_objs" / mesh, obj_text(bp, bp.links[i].pieces[k], mesh.substr(0, mesh.size() - 4)));
    }
  }
  write_text(tmp / "textured_objs" / "materials.mtl", mtl_text(bp));
  write_text(tmp / "mobility.urdf", urdf_text(bp));
  write_text(tmp / "semantics.txt", semantics_text(bp));
  write_text(tmp / "meta.json", meta_text(bp));
  if (fs::exists(final_dir)) fs::remove_all(final_dir);
  fs::rename(tmp, final_dir, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + final_dir.string() + ": " + ec.message());
  return final_dir;
}

}  // namespace sfa::datagen::procedural
