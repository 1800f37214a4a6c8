#include "infer/urdf_export.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/text_file.h"
#include "infer/mesh_properties.h"
#include "infer/part_color.h"

namespace sfa::infer {
namespace {

namespace fs = std::filesystem;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x + 0.0);  // + 0.0: no "-0"
  return buf;
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

[[noreturn]] void bad_part(const ModelPart& part, const std::string& what) {
  throw std::invalid_argument("urdf export: part '" + part.name + "': " + what);
}

bool safe_name(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

void validate(const ArticulatedModel& model) {
  if (model.parts.empty()) throw std::invalid_argument("urdf export: the model has no parts");
  if (model.parts[0].has_joint) bad_part(model.parts[0], "the base (parts[0]) cannot have a joint");
  if (!(std::isfinite(model.scale) && model.scale > 0) || !model.offset.allFinite())
    throw std::invalid_argument("urdf export: the normalisation (scale " + num(model.scale) + ") is not valid");
  std::set<std::string> names;
  for (const ModelPart& part : model.parts) {
    if (!safe_name(part.name)) bad_part(part, "a part name must be letters, digits, '_', '-' or '.'");
    if (!names.insert(part.name).second) bad_part(part, "the name is used by two parts");
    for (const auto& p : part.mesh.vertices)
      if (!p.allFinite()) bad_part(part, "the mesh has a non-finite vertex");
    for (const auto& t : part.mesh.triangles)
      if (t.minCoeff() < 0 || t.maxCoeff() >= static_cast<int>(part.mesh.vertices.size()))
        bad_part(part, "a mesh triangle indexes past the vertices");
    if (!part.has_joint) continue;
    const PartJoint& j = part.joint;
    if (j.type != kRevolute && j.type != kPrismatic) bad_part(part, "unknown joint type " + std::to_string(j.type));
    if (!j.axis.allFinite() || !j.pivot.allFinite() || !std::isfinite(j.observed_lower) ||
        !std::isfinite(j.observed_upper))
      bad_part(part, "non-finite joint values (axis, pivot or observed range)");
    if (!(j.axis.norm() > 1e-9)) bad_part(part, "zero joint axis");
  }
}

Eigen::Vector3d bbox_centre(const TriangleMesh& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& p : mesh.vertices) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  return 0.5 * (lo + hi);
}

// The link frame of a part in the world (= base) frame: a pure translation.
Eigen::Vector3d link_origin(const ModelPart& part) {
  if (!part.has_joint) return Eigen::Vector3d::Zero();
  if (part.joint.type == kRevolute || part.mesh.vertices.empty()) return part.joint.pivot;
  return bbox_centre(part.mesh);
}

// OBJ text: vertices as the shortest decimal that reads back to the same float (std::to_chars), 1-based faces.
// Paper-preset meshes have ~10^5..10^6 triangles, so this avoids streams and printf.
std::string obj_text(const TriangleMesh& mesh, const Eigen::Vector3d& origin, const std::string& header) {
  std::string out = "# " + header + "\n";
  out.reserve(out.size() + mesh.vertices.size() * 40 + mesh.triangles.size() * 24);
  char buf[64];
  auto append = [&](char* end) { out.append(buf, end); };
  for (const auto& p : mesh.vertices) {
    const Eigen::Vector3f local = (p.cast<double>() - origin).cast<float>();
    char* at = buf;
    *at++ = 'v';
    for (int c = 0; c < 3; ++c) {
      *at++ = ' ';
      at = std::to_chars(at, buf + sizeof buf, local[c] + 0.0f).ptr;  // + 0: no "-0"
    }
    *at++ = '\n';
    append(at);
  }
  for (const auto& t : mesh.triangles) {
    char* at = buf;
    *at++ = 'f';
    for (int c = 0; c < 3; ++c) {
      *at++ = ' ';
      at = std::to_chars(at, buf + sizeof buf, t[c] + 1).ptr;
    }
    *at++ = '\n';
    append(at);
  }
  return out;
}

std::string inertial_xml(const MassProperties& m) {
  const Eigen::Matrix3d& i = m.inertia;
  return "    <inertial>\n      <origin xyz=\"" + vec(m.center_of_mass) + "\" rpy=\"0 0 0\"/>\n      <mass value=\"" +
         num(m.mass) + "\"/>\n      <inertia ixx=\"" + num(i(0, 0)) + "\" ixy=\"" + num(i(0, 1)) + "\" ixz=\"" +
         num(i(0, 2)) + "\" iyy=\"" + num(i(1, 1)) + "\" iyz=\"" + num(i(1, 2)) + "\" izz=\"" + num(i(2, 2)) +
         "\"/>\n    </inertial>\n";
}

}  // namespace

void write_urdf(const ArticulatedModel& model, const fs::path& out_dir, const UrdfExportConfig& config) {
  validate(model);
  if (!(config.density > 0) || !(config.min_box_side > 0) || !(config.revolute_margin >= 0) ||
      !(config.prismatic_margin >= 0))
    throw std::invalid_argument("urdf export: density and min_box_side must be positive, margins non-negative");
  std::error_code ec;
  fs::create_directories(out_dir / "meshes", ec);
  if (ec) throw std::runtime_error((out_dir / "meshes").string() + ": cannot create: " + ec.message());

  std::ostringstream urdf;
  urdf << "<?xml version=\"1.0\"?>\n"
       << "<!-- The articulated model of object '" << xml_escape(model.object_id)
       << "' written by sfa (Structure from Action). Lengths are in sfa's normalised unit (the object's rest state"
       << " fits [-1, 1]^3); in the object's own units p_object = (p - offset) / scale. Every joint's zero is the"
       << " final observed state. -->\n"
       << "<!-- sfa:normalization scale=\"" << num(model.scale) << "\" offset=\"" << vec(model.offset) << "\" -->\n"
       << "<robot name=\"" << xml_escape(model.object_id.empty() ? "sfa_model" : model.object_id) << "\">\n";
  for (const ModelPart& part : model.parts) {
    const Eigen::Vector3d origin = link_origin(part);
    TriangleMesh local = part.mesh;
    for (auto& p : local.vertices) p = (p.cast<double>() - origin).cast<float>();
    const MassProperties mass = mass_properties(local, config.density, config.min_box_side);
    urdf << "  <link name=\"" << part.name << "\">\n" << inertial_xml(mass);
    if (part.mesh.empty()) {
      std::cerr << "sfa: warning: " << (out_dir / "model.urdf").string() << ": part '" << part.name
                << "' has an empty mesh; its link has no geometry\n";
    } else {
      const std::string file = "meshes/" + part.name + ".obj";
      core::write_text_atomic(out_dir / file, obj_text(part.mesh, origin, "sfa part '" + part.name + "' of '" +
                                                                       model.object_id + "', link frame"));
      const Eigen::Vector3f c = part_color(part.label);
      const std::string geometry = "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><mesh filename=\"" +
                                   file + "\"/></geometry>\n";
      urdf << "    <visual>\n" << geometry << "      <material name=\"" << part.name << "_color\"><color rgba=\""
           << num(c.x()) << " " << num(c.y()) << " " << num(c.z()) << " 1\"/></material>\n    </visual>\n"
           << "    <collision>\n" << geometry << "    </collision>\n";
    }
    urdf << "  </link>\n";
  }
  const std::string& base = model.parts[0].name;
  for (size_t p = 1; p < model.parts.size(); ++p) {
    const ModelPart& part = model.parts[p];
    const PartJoint& j = part.joint;
    const char* type = !part.has_joint ? "fixed" : j.type == kRevolute ? "revolute" : "prismatic";
    urdf << "  <joint name=\"" << part.name << "_joint\" type=\"" << type << "\">\n    <parent link=\"" << base
         << "\"/>\n    <child link=\"" << part.name << "\"/>\n    <origin xyz=\"" << vec(link_origin(part))
         << "\" rpy=\"0 0 0\"/>\n";
    if (part.has_joint) {
      const double margin = j.type == kRevolute ? config.revolute_margin : config.prismatic_margin;
      const double lower = std::min(j.observed_lower, 0.0) - margin, upper = std::max(j.observed_upper, 0.0) + margin;
      urdf << "    <axis xyz=\"" << vec(j.axis.normalized()) << "\"/>\n    <limit lower=\"" << num(lower)
           << "\" upper=\"" << num(upper) << "\" effort=\"" << num(config.effort) << "\" velocity=\""
           << num(config.velocity) << "\"/>\n";
    }
    urdf << "  </joint>\n";
  }
  urdf << "</robot>\n";
  core::write_text_atomic(out_dir / "model.urdf", urdf.str());
}

}  // namespace sfa::infer
