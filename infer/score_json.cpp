#include "infer/score_json.h"

#include <json/json.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/text_file.h"

namespace sfa::infer {

namespace {

// JSON has no NaN: a metric that does not apply is null.
Json::Value number(double x) { return std::isfinite(x) ? Json::Value(x) : Json::Value(Json::nullValue); }

struct Reader {
  const std::string& file;
  const Json::Value& get(const Json::Value& obj, const char* key) const {
    if (!obj.isObject() || !obj.isMember(key)) throw std::runtime_error(file + ": missing field '" + key + "'");
    return obj[key];
  }
  double real(const Json::Value& obj, const char* key) const {
    const Json::Value& v = get(obj, key);
    if (v.isNull()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.isNumeric()) throw std::runtime_error(file + ": field '" + key + "' is not a number");
    return v.asDouble();
  }
  int integer(const Json::Value& obj, const char* key) const {
    const Json::Value& v = get(obj, key);
    if (!v.isInt()) throw std::runtime_error(file + ": field '" + key + "' is not an integer");
    return v.asInt();
  }
  bool boolean(const Json::Value& obj, const char* key) const {
    const Json::Value& v = get(obj, key);
    if (!v.isBool()) throw std::runtime_error(file + ": field '" + key + "' is not true/false");
    return v.asBool();
  }
  std::string text(const Json::Value& obj, const char* key) const {
    const Json::Value& v = get(obj, key);
    if (!v.isString()) throw std::runtime_error(file + ": field '" + key + "' is not a string");
    return v.asString();
  }
};

}  // namespace

std::string score_to_json(const EpisodeScore& s) {
  Json::Value root(Json::objectValue);
  root["version"] = kScoreJsonVersion;
  root["object_id"] = s.object_id;
  root["category"] = s.category;
  root["method"] = s.method;
  root["seed"] = Json::UInt64(s.seed);
  root["steps"] = s.steps;
  root["optimal_steps"] = s.optimal_steps;
  root["movable_joints"] = s.movable_joints;
  root["optimal_action_ratio"] = number(s.optimal_action_ratio);
  root["mean_part_iou"] = number(s.mean_part_iou);
  root["seconds_total"] = number(s.seconds_total);
  Json::Value curve(Json::arrayValue);
  for (double x : s.iou_after_step) curve.append(number(x));
  root["iou_after_step"] = curve;
  Json::Value parts(Json::arrayValue);
  for (const PartScore& p : s.parts) {
    Json::Value j(Json::objectValue);
    j["truth_id"] = p.truth_id;
    j["predicted_label"] = p.predicted_label;
    j["iou"] = number(p.iou);
    j["chamfer"] = number(p.chamfer);
    j["truth_type"] = p.truth_type;
    j["predicted_type"] = p.predicted_type;
    j["joint_found"] = p.joint_found;
    j["type_correct"] = p.type_correct;
    j["axis_angle_deg"] = number(p.axis_angle_deg);
    j["axis_position_error"] = number(p.axis_position_error);
    j["state_error"] = number(p.state_error);
    parts.append(j);
  }
  root["parts"] = parts;
  Json::StreamWriterBuilder builder;
  builder["indentation"] = "  ";
  builder["precision"] = 17;  // doubles round-trip exactly: a resumed report equals an uninterrupted one
  return Json::writeString(builder, root) + "\n";
}

EpisodeScore score_from_json(const std::string& text, const std::string& file) {
  Json::CharReaderBuilder builder;
  builder["collectComments"] = false;
  Json::Value root;
  std::string errors;
  std::istringstream in(text);
  if (!Json::parseFromStream(builder, in, &root, &errors))
    throw std::runtime_error(file + ": not valid JSON: " + errors.substr(0, errors.find('\n')));
  const Reader r{file};
  if (!root.isObject()) throw std::runtime_error(file + ": not a JSON object");
  const int version = r.integer(root, "version");
  if (version != kScoreJsonVersion)
    throw std::runtime_error(file + ": result version " + std::to_string(version) + ", this sfa reads version " +
                             std::to_string(kScoreJsonVersion));
  EpisodeScore s;
  s.object_id = r.text(root, "object_id");
  s.category = r.text(root, "category");
  s.method = r.text(root, "method");
  const Json::Value& seed = r.get(root, "seed");
  if (!seed.isUInt64()) throw std::runtime_error(file + ": field 'seed' is not an unsigned integer");
  s.seed = seed.asUInt64();
  s.steps = r.integer(root, "steps");
  s.optimal_steps = r.integer(root, "optimal_steps");
  s.movable_joints = r.integer(root, "movable_joints");
  s.optimal_action_ratio = r.real(root, "optimal_action_ratio");
  s.mean_part_iou = r.real(root, "mean_part_iou");
  s.seconds_total = r.real(root, "seconds_total");
  const Json::Value& curve = r.get(root, "iou_after_step");
  if (!curve.isArray()) throw std::runtime_error(file + ": field 'iou_after_step' is not an array");
  for (const Json::Value& x : curve) {
    if (!x.isNumeric() && !x.isNull()) throw std::runtime_error(file + ": 'iou_after_step' holds a non-number");
    s.iou_after_step.push_back(x.isNull() ? std::numeric_limits<double>::quiet_NaN() : x.asDouble());
  }
  const Json::Value& parts = r.get(root, "parts");
  if (!parts.isArray()) throw std::runtime_error(file + ": field 'parts' is not an array");
  for (const Json::Value& j : parts) {
    PartScore p;
    p.truth_id = r.integer(j, "truth_id");
    p.predicted_label = r.integer(j, "predicted_label");
    p.iou = r.real(j, "iou");
    p.chamfer = r.real(j, "chamfer");
    p.truth_type = r.integer(j, "truth_type");
    p.predicted_type = r.integer(j, "predicted_type");
    p.joint_found = r.boolean(j, "joint_found");
    p.type_correct = r.boolean(j, "type_correct");
    p.axis_angle_deg = r.real(j, "axis_angle_deg");
    p.axis_position_error = r.real(j, "axis_position_error");
    p.state_error = r.real(j, "state_error");
    s.parts.push_back(p);
  }
  return s;
}

void write_score_json(const std::filesystem::path& file, const EpisodeScore& score) {
  core::write_text_atomic(file, score_to_json(score));
}

EpisodeScore read_score_json(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  std::ostringstream buf;
  buf << in.rdbuf();
  return score_from_json(buf.str(), file.string());
}

}  // namespace sfa::infer
