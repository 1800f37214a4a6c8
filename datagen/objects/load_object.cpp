#include "datagen/objects/load_object.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "datagen/objects/normalize.h"
#include "datagen/objects/obj_mesh.h"
#include "datagen/objects/object_meta.h"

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

struct RawUrdf {
  std::vector<std::string> joint_order;  // joint names in file order (used to keep a stable joint order)
  std::string xml_for_urdfdom;           // the document with <limit> completed (see below)
};

// Checks done on the raw XML before urdfdom sees it:
// - urdfdom silently defaults a missing <axis> to (1,0,0); a movable joint without one is a broken file.
// - urdfdom 3 rejects a <limit> without effort/velocity, which PartNet-Mobility files never write; they mean
//   nothing for a kinematic model, so they are filled in as 0.
RawUrdf check_raw_xml(const std::string& xml, const fs::path& file) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    fail(file, std::string("malformed XML: ") + doc.ErrorDesc() + " (line " + std::to_string(doc.ErrorRow()) +
                   ", column " + std::to_string(doc.ErrorCol()) + ")");
  TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot") fail(file, "root element is not <robot>");
  RawUrdf raw;
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    const std::string n = name ? name : "?", t = type ? type : "";
    if (t == "floating" || t == "planar") fail(file, "joint '" + n + "' has unsupported type '" + t + "'");
    if (t == "revolute" || t == "continuous" || t == "prismatic") {
      const TiXmlElement* axis = j->FirstChildElement("axis");
      if (!axis || !axis->Attribute("xyz")) fail(file, "movable joint '" + n + "' (" + t + ") has no <axis xyz>");
    }
    for (TiXmlElement* limit = j->FirstChildElement("limit"); limit; limit = limit->NextSiblingElement("limit")) {
      if (!limit->Attribute("effort")) limit->SetAttribute("effort", "0");
      if (!limit->Attribute("velocity")) limit->SetAttribute("velocity", "0");
    }
    raw.joint_order.push_back(n);
  }
  TiXmlPrinter printer;
  doc.Accept(&printer);
  raw.xml_for_urdfdom = printer.CStr();
  return raw;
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
  TextureMeanCache textures;
  std::map<fs::path, Mesh> loaded;

  // The mesh of one <visual>/<collision> element in its link's frame (origin and mesh scale applied).
  Mesh element_mesh(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin, const std::string& link,
                    const char* element) {
    if (!geometry) fail(urdf_file, "link '" + link + "' has a <" + element + "> without geometry");
    if (geometry->type != urdf::Geometry::MESH)
      fail(urdf_file, "link '" + link + "' <" + element + ">: only <mesh> geometry is supported");
    const auto& m = static_cast<const urdf::Mesh&>(*geometry);
    std::string name = m.filename;
    if (name.rfind("file://", 0) == 0) name = name.substr(7);
    const fs::path path = (fs::path(name).is_absolute() ? fs::path(name) : dir / name).lexically_normal();
    if (!fs::is_regular_file(path))
      fail(urdf_file, "link '" + link + "' <" + element + "> mesh '" + m.filename + "' not found (" +
                          path.string() + ")");
    auto it = loaded.find(path);
    if (it == loaded.end()) it = loaded.emplace(path, load_obj_mesh(path, textures)).first;
    Mesh mesh = it->second;
    const Eigen::Isometry3d t = to_isometry(origin);
    if (!t.matrix().allFinite())
      fail(urdf_file, "link '" + link + "' <" + element + "> has a non-finite <origin>");
    const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
    for (auto& v : mesh.vertices) v = (t * scale.cwiseProduct(v.cast<double>())).cast<float>();
    return mesh;
  }
};

void append(Mesh& into, const Mesh& piece) {
  const int base = int(into.vertices.size());
  into.vertices.insert(into.vertices.end(), piece.vertices.begin(), piece.vertices.end());
  for (const auto& f : piece.faces) into.faces.push_back(f + Eigen::Vector3i::Constant(base));
  into.face_colors.insert(into.face_colors.end(), piece.face_colors.begin(), piece.face_colors.end());
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot read");
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// The URDF at `urdf_file` with meshes relative to `dir`, not yet normalised.
ArticulatedObject read_urdf(const fs::path& urdf_file, const fs::path& dir) {
  const std::string xml = read_text(urdf_file);
  const RawUrdf raw = check_raw_xml(xml, urdf_file);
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

  MeshLoader meshes{urdf_file, dir, {}, {}};
  obj.root_link = 0;
  for (const auto& name : link_names) {
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    Link out;
    out.name = name;
    for (const auto& v : link->visual_array) append(out.visual, meshes.element_mesh(v->geometry, v->origin, name, "visual"));
    for (const auto& c : link->collision_array)
      out.collision.push_back(meshes.element_mesh(c->geometry, c->origin, name, "collision"));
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
