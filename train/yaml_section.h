// Strict reading of one YAML mapping for the training config: typed getters record which keys were read and
// `finish` rejects every other key, so a typo is an error, not a silently ignored setting. Every error is
// "<source>: key '<dotted.key>' (line N): <what>".
#pragma once
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

namespace sfa::train {

[[noreturn]] void yaml_fail(const std::string& source, const std::string& key, const YAML::Node& at,
                            const std::string& what);

class YamlSection {
 public:
  YamlSection(const YAML::Node& node, std::string prefix, std::string source);

  bool has(const std::string& key) const;
  // Each getter leaves `value` unchanged when the key is absent.
  void get(const std::string& key, double& value);
  void get(const std::string& key, int64_t& value);
  void get(const std::string& key, bool& value);
  void get(const std::string& key, std::string& value);
  void get_list(const std::string& key, std::vector<double>& value, size_t exact_size);
  YamlSection child(const std::string& key);  // an absent key gives an empty section
  void require(const std::string& key) const;
  void finish() const;  // throws on the first key no getter asked for

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string path(const std::string& key) const;

 private:
  bool scalar_node(const std::string& key, const char* type, YAML::Node& out);
  YAML::Node node_;
  std::string prefix_, source_;
  std::set<std::string> used_;
};

}  // namespace sfa::train
