#include "core/yaml_section.h"

#include <cmath>
#include <limits>
#include <type_traits>

#include "core/error.h"
#include "core/text_file.h"

namespace sfa::core {
namespace {

std::string line_of(const YAML::Node& at) {
  return at && at.Mark().line >= 0 ? " (line " + std::to_string(at.Mark().line + 1) + ")" : "";
}

// yaml-cpp keeps both entries of a duplicated key and answers node[key] with the first: reject them.
void reject_duplicate_keys(const YAML::Node& node, const std::string& source, const std::string& prefix) {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i)
      reject_duplicate_keys(node[i], source, prefix + "[" + std::to_string(i) + "]");
  } else if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "<non-scalar key>";
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (!seen.insert(key).second) yaml_fail(source, path, kv.first, "duplicated key");
      reject_duplicate_keys(kv.second, source, path);
    }
  }
}

template <class T>
const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a finite number";
  else return "a string";
}
template <class T>
const char* plural_name() {
  if constexpr (std::is_same_v<T, bool>) return "booleans";
  else if constexpr (std::is_integral_v<T>) return "integers";
  else if constexpr (std::is_floating_point_v<T>) return "numbers";
  else return "strings";
}

// The scalar `v` as T; false when it does not convert (or is not finite / does not fit).
template <class T>
bool decode(const YAML::Node& v, T& out) {
  if constexpr (std::is_same_v<T, std::string>) {
    out = v.Scalar();
    return true;
  } else if constexpr (std::is_same_v<T, bool>) {
    return YAML::convert<bool>::decode(v, out);
  } else if constexpr (std::is_integral_v<T>) {
    long long i = 0;
    if (!YAML::convert<long long>::decode(v, i)) return false;
    if (i < static_cast<long long>(std::numeric_limits<T>::min()) ||
        i > static_cast<long long>(std::numeric_limits<T>::max()))
      return false;
    out = static_cast<T>(i);
    return true;
  } else {
    double d = 0;
    if (!YAML::convert<double>::decode(v, d) || !std::isfinite(d)) return false;
    out = static_cast<T>(d);
    return std::isfinite(static_cast<double>(out));
  }
}

}  // namespace

YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(source, std::string("not valid YAML: ") + e.what());
  }
  if (!root || root.IsNull()) fail(source, "empty (no settings in the file)");
  reject_duplicate_keys(root, source, "");
  return root;
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  return parse_yaml(read_text(path), path.string());
}

void yaml_fail(const std::string& source, const std::string& key, const YAML::Node& at, const std::string& what) {
  throw std::runtime_error(source + ": key '" + key + "'" + line_of(at) + ": " + what);
}

YamlSection::YamlSection(const YAML::Node& node, std::string prefix, std::string source)
    : node_(node), prefix_(std::move(prefix)), source_(std::move(source)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    yaml_fail(source_, prefix_.empty() ? "<root>" : prefix_, node_, "must be a mapping");
}

bool YamlSection::has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

YAML::Node YamlSection::at(const std::string& key) const { return has(key) ? node_[key] : node_; }

std::string YamlSection::path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

void YamlSection::fail(const std::string& key, const std::string& what) const {
  yaml_fail(source_, path(key), at(key), what);
}

template <class T>
void YamlSection::get(const std::string& key, T& value) {
  used_.insert(key);
  if (!has(key)) return;  // (a default YAML::Node is a defined null, so absence needs its own test)
  const YAML::Node v = node_[key];
  if (!v.IsScalar()) fail(key, std::string("expected ") + type_name<T>() + ", got a list or mapping");
  if (!decode(v, value)) fail(key, std::string("expected ") + type_name<T>() + ", got '" + v.Scalar() + "'");
}

template <class T>
void YamlSection::get_list(const std::string& key, std::vector<T>& value, size_t exact_size) {
  used_.insert(key);
  if (!has(key)) return;
  const YAML::Node v = node_[key];
  const std::string want = std::string("expected a non-empty list of ") + plural_name<T>();
  if (!v.IsSequence() || v.size() == 0) fail(key, want);
  if (exact_size && v.size() != exact_size)
    fail(key, "expected " + std::to_string(exact_size) + " values, got " + std::to_string(v.size()));
  std::vector<T> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    T x{};
    if (!v[i].IsScalar() || !decode(v[i], x))
      yaml_fail(source_, path(key), v[i], want + ", got '" + (v[i].IsScalar() ? v[i].Scalar() : "a list or mapping") + "'");
    out[i] = x;
  }
  value = std::move(out);
}

#define SFA_YAML_GETTERS(T)                                          \
  template void YamlSection::get<T>(const std::string&, T&);         \
  template void YamlSection::get_list<T>(const std::string&, std::vector<T>&, size_t);
SFA_YAML_GETTERS(bool)
SFA_YAML_GETTERS(int)
SFA_YAML_GETTERS(int64_t)
SFA_YAML_GETTERS(float)
SFA_YAML_GETTERS(double)
SFA_YAML_GETTERS(std::string)
#undef SFA_YAML_GETTERS

YamlSection YamlSection::child(const std::string& key) {
  used_.insert(key);
  return YamlSection(has(key) ? node_[key] : YAML::Node(), path(key), source_);
}

void YamlSection::require(const std::string& key) const {
  if (!has(key)) yaml_fail(source_, path(key), node_, "missing");
}

void YamlSection::check(bool ok, const std::string& key, const std::string& what) const {
  if (!ok) fail(key, what);
}

void YamlSection::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_.count(key)) yaml_fail(source_, path(key), kv.first, "unknown key");
  }
}

}  // namespace sfa::core
