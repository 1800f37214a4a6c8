#include "infer/steps_json.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace sfa::infer {
namespace {

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}
template <class V>
std::string vec3(const V& v) {
  return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]";
}
std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}
const char* type_name(int t) { return t == kPrismatic ? "prismatic" : t == kRevolute ? "revolute" : "none"; }

}  // namespace

std::string steps_json(const EpisodeResult& r) {
  std::ostringstream o;
  o << "{\n  \"object\": " << quoted(r.object_id) << ",\n  \"category\": " << quoted(r.category)
    << ",\n  \"policy\": " << quoted(r.policy) << ",\n  \"seed\": " << r.seed << ",\n  \"steps\": [";
  for (size_t i = 0; i < r.steps.size(); ++i) {
    const StepRecord& s = r.steps[i];
    o << (i ? "," : "") << "\n    {\"t\": " << s.t << ", \"hold\": " << vec3(s.hold_point) << ", \"push\": " << vec3(s.push_point)
      << ", \"push_direction\": " << vec3(s.push_direction) << ",\n     \"moved_joints\": [";
    for (size_t k = 0; k < s.moved_joints.size(); ++k) o << (k ? ", " : "") << s.moved_joints[k];
    o << "], \"moved_amounts\": [";
    for (size_t k = 0; k < s.moved_amounts.size(); ++k) o << (k ? ", " : "") << num(s.moved_amounts[k]);
    o << "], \"optimal\": " << (s.optimal ? "true" : "false") << ", \"motion_seen\": " << (s.perceived_motion ? "true" : "false")
      << ",\n     \"part\": " << s.part_label << ", \"joint\": ";
    if (s.joint_type < 0) {
      o << "null";
    } else {
      o << "{\"type\": \"" << type_name(s.joint_type) << "\", \"axis\": " << vec3(s.joint_axis) << ", \"pivot\": "
        << vec3(s.joint_pivot) << ", \"amount\": " << num(s.joint_amount) << "}";
    }
    o << ",\n     \"diagnosis\": {\"push_joint\": " << s.push_joint << ", \"hold_joint\": " << s.hold_joint
      << ", \"push_on_target\": " << (s.push_on_target ? "true" : "false")
      << ", \"push_direction_error_deg\": " << num(s.push_direction_error_deg) << "}";
    o << ",\n     \"seconds\": {\"policy\": " << num(s.seconds_policy) << ", \"simulation\": " << num(s.seconds_sim)
      << ", \"observation\": " << num(s.seconds_observe) << ", \"perception\": " << num(s.seconds_perception) << "}}";
  }
  o << "\n  ],\n  \"joints\": [";
  bool first = true;
  for (const ModelPart& p : r.model.parts) {
    if (!p.has_joint) continue;
    const PartJoint& j = p.joint;
    o << (first ? "" : ",") << "\n    {\"part\": " << quoted(p.name) << ", \"label\": " << p.label << ", \"type\": \""
      << type_name(j.type) << "\", \"axis\": " << vec3(j.axis) << ", \"pivot\": " << vec3(j.pivot)
      << ", \"observed_range\": [" << num(j.observed_lower) << ", " << num(j.observed_upper) << "], \"motion\": "
      << num(j.motion) << ", \"estimates\": " << j.num_estimates << "}";
    first = false;
  }
  o << "\n  ],\n  \"seconds_total\": " << num(r.seconds_total) << "\n}\n";
  return o.str();
}

}  // namespace sfa::infer
