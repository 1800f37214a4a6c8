#include "datagen/objects/load_object.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "datagen/objects/bounded_file.h"
#include "datagen/objects/contained_path.h"
#include "datagen/objects/normalize.h"
#include "datagen/objects/obj_mesh.h"
#include "datagen/objects/object_meta.h"
#include "datagen/objects/primitive_mesh.h"
#include "datagen/objects/urdf_checks.h"

namespace sfa::datagen {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": " + what);
}

// urdfdom reports why parsing failed only through console_bridge; collect its error lines while parsing.
class CollectingOutput : public console_bridge::OutputHandler {
 public:
  std::string errors;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors += (errors.empty() ? "" : "; ") + text;
  }
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, const fs::path& file) {
  static std::mutex console_mutex;  // console_bridge's handler is process-global
  std::lock_guard<std::mutex> lock(console_mutex);
  CollectingOutput out;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&out);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::useOutputHandler(previous);
  if (!model) fail(file, "invalid URDF: " + (out.errors.empty() ? std::string("urdfdom rejected it") : out.errors));
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

// Loads meshes once per file per object (PartNet uses the same OBJ for <visual> and <collision>).
struct MeshLoader {
  fs::path urdf_file, dir;
  ContainedPaths paths;
  TextureMeanCache textures;
  std::map<fs::path, Mesh> loaded;

  // The geometry in its own frame: an OBJ file, or a tessellated primitive (primitive_mesh.h) in `color`.
  Mesh geometry_mesh(const urdf::Geometry& geometry, const Eigen::Vector3f& color, const std::string& link,
                     const char* element) {
    switch (geometry.type) {
      case urdf::Geometry::BOX: {
        const auto& d = static_cast<const urdf::Box&>(geometry).dim;
        return box_mesh(Eigen::Vector3d(d.x, d.y, d.z), color);
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(geometry);
        return cylinder_mesh(c.radius, c.length, color);
      }
      case urdf::Geometry::SPHERE: return sphere_mesh(static_cast<const urdf::Sphere&>(geometry).radius, color);
      case urdf::Geometry::MESH: break;
      default: fail(urdf_file, "link '" + link + "' <" + element + ">: unsupported geometry type");
    }
    const auto& m = static_cast<const urdf::Mesh&>(geometry);
    const std::string what = "link '" + link + "' <" + element + "> mesh";
    const fs::path path = paths.resolve(dir, m.filename, urdf_file, what);
    if (!fs::is_regular_file(path)) fail(urdf_file, what + " '" + m.filename + "' not found (" + path.string() + ")");
    auto it = loaded.find(path);
    if (it == loaded.end()) it = loaded.emplace(path, load_obj_mesh(path, textures, paths)).first;
    Mesh mesh = it->second;
    const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
    for (auto& v : mesh.vertices) v = scale.cwiseProduct(v.cast<double>()).cast<float>();
    return mesh;
  }

  // The mesh of one <visual>/<collision> element in its link's frame (origin and mesh scale applied).
  Mesh element_mesh(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin, const Eigen::Vector3f& color,
                    const std::string& link, const char* element) {
    if (!geometry) fail(urdf_file, "link '" + link + "' has a <" + element + "> without geometry");
    const Eigen::Isometry3d t = to_isometry(origin);
    if (!t.matrix().allFinite())
      fail(urdf_file, "link '" + link + "' <" + element + "> has a non-finite <origin>");
    Mesh mesh = geometry_mesh(*geometry, color, link, element);
    for (auto& v : mesh.vertices) v = (t * v.cast<double>()).cast<float>();
    return mesh;
  }
};

// A primitive's colour: its visual's URDF <material> colour when there is one (OBJ meshes take theirs from the MTL).
Eigen::Vector3f visual_color(const urdf::Visual& v) {
  if (v.material && (v.material->color.r > 0 || v.material->color.g > 0 || v.material->color.b > 0))
    return Eigen::Vector3f(v.material->color.r, v.material->color.g, v.material->color.b);
  return kDefaultMeshColor;
}

void append(Mesh& into, const Mesh& piece) {
  const int base = int(into.vertices.size());
  into.vertices.insert(into.vertices.end(), piece.vertices.begin(), piece.vertices.end());
  for (const auto& f : piece.faces) into.faces.push_back(f + Eigen::Vector3i::Constant(base));
  into.face_colors.insert(into.face_colors.end(), piece.face_colors.begin(), piece.face_colors.end());
}

// The URDF at `urdf_file` with meshes relative to `dir`, not yet normalised.
ArticulatedObject read_urdf(const fs::path& urdf_file, const fs::path& dir) {
  const std::string xml = read_bounded_file(urdf_file, kMaxUrdfBytes, "URDF");
  const RawUrdf raw = check_raw_urdf(xml, urdf_file);
  const std::vector<std::string>& joint_file_order = raw.joint_order;
  const urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(raw.xml_for_urdfdom, urdf_file);

  ArticulatedObject obj;
  obj.dir = dir;
  const ObjectMeta meta = read_object_meta(dir / "meta.json");
  obj.category = meta.category;
  obj.source = meta.source;

  // Topological order that stays as close to the file order as possible: repeatedly take, in file order, every
  // joint whose parent link is already reached (PartNet files list joints before the base joint they hang from).
  const std::string root_name = model->getRoot()->name;
  std::map<std::string, int> link_index{{root_name, 0}};
  std::vector<std::string> link_names{root_name};
  std::vector<urdf::JointConstSharedPtr> ordered;
  std::set<std::string> taken;
  while (ordered.size() < model->joints_.size()) {
    const size_t before = ordered.size();
    for (const auto& name : joint_file_order) {
      const auto it = model->joints_.find(name);
      if (it == model->joints_.end() || taken.count(name)) continue;
      const auto& joint = it->second;
      if (!link_index.count(joint->parent_link_name)) continue;
      taken.insert(name);
      ordered.push_back(joint);
      link_index.emplace(joint->child_link_name, int(link_names.size()));
      link_names.push_back(joint->child_link_name);
    }
    if (ordered.size() == before) fail(urdf_file, "joints do not form a tree below root link '" + root_name + "'");
  }

  MeshLoader meshes{urdf_file, dir, ContainedPaths(dir), {}, {}};
  obj.root_link = 0;
  for (const auto& name : link_names) {
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    Link out;
    out.name = name;
    for (const auto& v : link->visual_array)
      append(out.visual, meshes.element_mesh(v->geometry, v->origin, visual_color(*v), name, "visual"));
    for (const auto& c : link->collision_array)
      out.collision.push_back(meshes.element_mesh(c->geometry, c->origin, kDefaultMeshColor, name, "collision"));
    obj.links.push_back(std::move(out));
  }
  for (const auto& j : ordered) {
    Joint out;
    out.name = j->name;
    out.parent_link = link_index.at(j->parent_link_name);
    out.child_link = link_index.at(j->child_link_name);
    out.origin = to_isometry(j->parent_to_joint_origin_transform);
    if (!out.origin.matrix().allFinite()) fail(urdf_file, "joint '" + j->name + "' has a non-finite <origin>");
    const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
    switch (j->type) {
      case urdf::Joint::REVOLUTE: out.type = JointType::Revolute; break;
      case urdf::Joint::CONTINUOUS: out.type = JointType::Revolute; out.continuous = true; break;
      case urdf::Joint::PRISMATIC: out.type = JointType::Prismatic; break;
      case urdf::Joint::FIXED: out.type = JointType::Fixed; break;
      default: fail(urdf_file, "joint '" + j->name + "' has an unsupported type");
    }
    if (out.movable()) {
      if (!(axis.norm() > 1e-12) || !axis.allFinite()) fail(urdf_file, "joint '" + j->name + "' has a zero axis");
      out.axis = axis.normalized();
      if (out.continuous) {
        out.lower = -M_PI;
        out.upper = M_PI;
      } else {
        if (!j->limits) fail(urdf_file, "joint '" + j->name + "' has no <limit>");
        // "-0.0" parses to negative zero; adding 0.0 turns it into +0 so limits compare and print cleanly.
        out.lower = std::min(j->limits->lower, j->limits->upper) + 0.0;
        out.upper = std::max(j->limits->lower, j->limits->upper) + 0.0;
        if (!std::isfinite(out.lower) || !std::isfinite(out.upper))
          fail(urdf_file, "joint '" + j->name + "' has non-finite limits");
        if (j->limits->lower > j->limits->upper)  // a documented repair: some exporters write them reversed
          std::fprintf(stderr, "sfa: warning: %s: joint '%s' has lower limit %g > upper limit %g; using [%g, %g]\n",
                       urdf_file.c_str(), j->name.c_str(), j->limits->lower, j->limits->upper, out.lower, out.upper);
      }
    }
    obj.links[out.child_link].parent_joint = int(obj.joints.size());
    obj.joints.push_back(out);
  }
  return obj;
}

}  // namespace

ArticulatedObject load_object(const fs::path& dir) {
  if (!fs::is_directory(dir)) fail(dir, "object folder not found");
  const fs::path urdf_file = dir / "mobility.urdf";
  if (!fs::is_regular_file(urdf_file)) fail(dir, "no mobility.urdf in the object folder");
  ArticulatedObject obj = read_urdf(urdf_file, dir);
  obj.id = fs::path(dir).lexically_normal().filename().string();
  if (obj.id.empty() || obj.id == ".") obj.id = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  normalize_into_unit_cube(obj);
  return obj;
}

ArticulatedObject load_urdf(const fs::path& urdf_file, bool normalize) {
  if (!fs::is_regular_file(urdf_file)) fail(urdf_file, "URDF file not found");
  const fs::path dir = urdf_file.parent_path().empty() ? fs::path(".") : urdf_file.parent_path();
  ArticulatedObject obj = read_urdf(urdf_file, dir);
  obj.id = urdf_file.stem().string();
  if (normalize) normalize_into_unit_cube(obj);
  return obj;
}

}  // namespace sfa::datagen
