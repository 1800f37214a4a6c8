#include "train/yaml_section.h"

#include <cmath>
#include <stdexcept>

namespace sfa::train {

void yaml_fail(const std::string& source, const std::string& key, const YAML::Node& at, const std::string& what) {
  std::string line;
  if (at && at.Mark().line >= 0) line = " (line " + std::to_string(at.Mark().line + 1) + ")";
  throw std::runtime_error(source + ": key '" + key + "'" + line + ": " + what);
}

YamlSection::YamlSection(const YAML::Node& node, std::string prefix, std::string source)
    : node_(node), prefix_(std::move(prefix)), source_(std::move(source)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    yaml_fail(source_, prefix_.empty() ? "<root>" : prefix_, node_, "must be a mapping");
}

bool YamlSection::has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

std::string YamlSection::path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

void YamlSection::fail(const std::string& key, const std::string& what) const {
  yaml_fail(source_, path(key), has(key) ? node_[key] : node_, what);
}

bool YamlSection::scalar_node(const std::string& key, const char* type, YAML::Node& out) {
  used_.insert(key);
  if (!has(key)) return false;  // (a default YAML::Node is a defined null, so absence needs its own flag)
  out = node_[key];
  if (!out.IsScalar()) fail(key, std::string("expected ") + type + ", got a list or mapping");
  return true;
}

void YamlSection::get(const std::string& key, double& value) {
  YAML::Node v;
  if (!scalar_node(key, "a number", v)) return;
  double d = 0;
  if (!YAML::convert<double>::decode(v, d) || !std::isfinite(d))
    fail(key, "expected a finite number, got '" + v.Scalar() + "'");
  value = d;
}

void YamlSection::get(const std::string& key, int64_t& value) {
  YAML::Node v;
  if (!scalar_node(key, "an integer", v)) return;
  long long i = 0;
  if (!YAML::convert<long long>::decode(v, i)) fail(key, "expected an integer, got '" + v.Scalar() + "'");
  value = i;
}

void YamlSection::get(const std::string& key, bool& value) {
  YAML::Node v;
  if (!scalar_node(key, "true or false", v)) return;
  bool b = false;
  if (!YAML::convert<bool>::decode(v, b)) fail(key, "expected true or false, got '" + v.Scalar() + "'");
  value = b;
}

void YamlSection::get(const std::string& key, std::string& value) {
  YAML::Node v;
  if (scalar_node(key, "a string", v)) value = v.Scalar();
}

void YamlSection::get_list(const std::string& key, std::vector<double>& value, size_t exact_size) {
  used_.insert(key);
  if (!has(key)) return;
  const YAML::Node v = node_[key];
  if (!v.IsSequence() || v.size() != exact_size)
    fail(key, "expected a list of " + std::to_string(exact_size) + " numbers");
  std::vector<double> out;
  for (const YAML::Node& x : v) {
    double d = 0;
    if (!x.IsScalar() || !YAML::convert<double>::decode(x, d) || !std::isfinite(d))
      yaml_fail(source_, path(key), x, "expected a list of " + std::to_string(exact_size) + " finite numbers");
    out.push_back(d);
  }
  value = std::move(out);
}

YamlSection YamlSection::child(const std::string& key) {
  used_.insert(key);
  return YamlSection(has(key) ? node_[key] : YAML::Node(), path(key), source_);
}

void YamlSection::require(const std::string& key) const {
  if (!has(key)) yaml_fail(source_, path(key), node_, "missing");
}

void YamlSection::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_.count(key)) yaml_fail(source_, path(key), kv.first, "unknown key");
  }
}

}  // namespace sfa::train
