#include "infer/score_json.h"

#include <json/json.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/text_file.h"

namespace sfa::infer {

namespace {

// JSON has no NaN: a metric that does not apply is null.
Json::Value number(double x) { return std::isfinite(x) ? Json::Value(x) : Json::Value(Json::nullValue); }

// The one list of an episode's fields and of a part's: Writer and Reader below both walk it, so a field added here
// is written and read back. (`Score`/`Part` are const for the Writer.)
template <class Score, class Fields>
void episode_fields(Score& s, Fields& f) {
  f.field("object_id", s.object_id);
  f.field("category", s.category);
  f.field("method", s.method);
  f.field("seed", s.seed);
  f.field("steps", s.steps);
  f.field("optimal_steps", s.optimal_steps);
  f.field("movable_joints", s.movable_joints);
  f.field("optimal_action_ratio", s.optimal_action_ratio);
  f.field("push_on_target_ratio", s.push_on_target_ratio);
  f.field("hold_on_base_ratio", s.hold_on_base_ratio);
  f.field("push_direction_error_deg", s.push_direction_error_deg);
  f.field("mean_part_iou", s.mean_part_iou);
  f.field("seconds_total", s.seconds_total);
  f.field("iou_after_step", s.iou_after_step);
}

template <class Part, class Fields>
void part_fields(Part& p, Fields& f) {
  f.field("truth_id", p.truth_id);
  f.field("predicted_label", p.predicted_label);
  f.field("iou", p.iou);
  f.field("chamfer", p.chamfer);
  f.field("truth_type", p.truth_type);
  f.field("predicted_type", p.predicted_type);
  f.field("joint_found", p.joint_found);
  f.field("type_correct", p.type_correct);
  f.field("axis_angle_deg", p.axis_angle_deg);
  f.field("axis_position_error", p.axis_position_error);
  f.field("state_error", p.state_error);
}

struct Writer {
  Json::Value& obj;
  void field(const char* key, const std::string& x) { obj[key] = x; }
  void field(const char* key, uint64_t x) { obj[key] = Json::UInt64(x); }
  void field(const char* key, int x) { obj[key] = x; }
  void field(const char* key, bool x) { obj[key] = x; }
  void field(const char* key, double x) { obj[key] = number(x); }
  void field(const char* key, const std::vector<double>& xs) {
    Json::Value array(Json::arrayValue);
    for (double x : xs) array.append(number(x));
    obj[key] = array;
  }
};

// Reads the fields of one JSON object; every error names the file and the field.
struct Reader {
  const std::string& file;
  const Json::Value& obj;
  const Json::Value& get(const char* key) const {
    if (!obj.isObject() || !obj.isMember(key)) throw std::runtime_error(file + ": missing field '" + key + "'");
    return obj[key];
  }
  [[noreturn]] void wrong(const char* key, const char* what) const {
    throw std::runtime_error(file + ": field '" + key + "' is not " + what);
  }
  // x = v.as(), after v.is() said the value has that type.
  template <class T, class U>
  void typed(const char* key, T& x, bool (Json::Value::*is)() const, U (Json::Value::*as)() const,
             const char* what) const {
    const Json::Value& v = get(key);
    if (!(v.*is)()) wrong(key, what);
    x = static_cast<T>((v.*as)());
  }
  void field(const char* key, std::string& x) const {
    typed(key, x, &Json::Value::isString, &Json::Value::asString, "a string");
  }
  void field(const char* key, uint64_t& x) const {
    typed(key, x, &Json::Value::isUInt64, &Json::Value::asUInt64, "an unsigned integer");
  }
  void field(const char* key, int& x) const { typed(key, x, &Json::Value::isInt, &Json::Value::asInt, "an integer"); }
  void field(const char* key, bool& x) const {
    typed(key, x, &Json::Value::isBool, &Json::Value::asBool, "true/false");
  }
  void field(const char* key, double& x) const {
    const Json::Value& v = get(key);
    if (v.isNull()) {
      x = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    if (!v.isNumeric()) wrong(key, "a number");
    x = v.asDouble();
  }
  void field(const char* key, std::vector<double>& xs) const {
    const Json::Value& v = get(key);
    if (!v.isArray()) wrong(key, "an array");
    for (const Json::Value& x : v) {
      if (!x.isNumeric() && !x.isNull())
        throw std::runtime_error(file + ": '" + key + "' holds a non-number");
      xs.push_back(x.isNull() ? std::numeric_limits<double>::quiet_NaN() : x.asDouble());
    }
  }
};

}  // namespace

std::string score_to_json(const EpisodeScore& s) {
  Json::Value root(Json::objectValue);
  root["version"] = kScoreJsonVersion;
  Writer episode{root};
  episode_fields(s, episode);
  Json::Value parts(Json::arrayValue);
  for (const PartScore& p : s.parts) {
    Json::Value j(Json::objectValue);
    Writer part{j};
    part_fields(p, part);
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
  if (!root.isObject()) throw std::runtime_error(file + ": not a JSON object");
  const Reader episode{file, root};
  int version = 0;
  episode.field("version", version);
  if (version != kScoreJsonVersion)
    throw std::runtime_error(file + ": result version " + std::to_string(version) + ", this sfa reads version " +
                             std::to_string(kScoreJsonVersion));
  EpisodeScore s;
  episode_fields(s, episode);
  const Json::Value& parts = episode.get("parts");
  if (!parts.isArray()) episode.wrong("parts", "an array");
  for (const Json::Value& j : parts) {
    const Reader part{file, j};
    PartScore p;
    part_fields(p, part);
    s.parts.push_back(p);
  }
  return s;
}

void write_score_json(const std::filesystem::path& file, const EpisodeScore& score) {
  core::write_text_atomic(file, score_to_json(score));
}

EpisodeScore read_score_json(const std::filesystem::path& file) {
  return score_from_json(core::read_text(file), file.string());
}

}  // namespace sfa::infer
