// The strict YAML reader of every config (datagen, models, train): parse_yaml / load_yaml_file reject what
// yaml-cpp would accept silently (an empty document, a duplicated key), and YamlSection's typed getters record
// which keys were read so that `finish` rejects every other key — a typo is an error, not an ignored setting.
// Every error is "<source>: key '<dotted.key>' (line N): <what>" (or "<source>: <what>" for the whole file).
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace sfa::core {

// Parses `text`; throws on invalid YAML, an empty document (nothing but comments counts as empty) and a key
// given twice in one mapping. `source` starts every message (a file name, "<file>: config attribute", ...).
YAML::Node parse_yaml(const std::string& text, const std::string& source);
// Reads and parses a file: a missing file, a directory or an unreadable file is an error naming the path.
YAML::Node load_yaml_file(const std::filesystem::path& path);

[[noreturn]] void yaml_fail(const std::string& source, const std::string& key, const YAML::Node& at,
                            const std::string& what);

class YamlSection {
 public:
  // `node` must be a mapping, null or undefined (an absent section: every getter keeps its default).
  YamlSection(const YAML::Node& node, std::string prefix, std::string source);

  bool has(const std::string& key) const;
  YAML::Node at(const std::string& key) const;  // the key's node, or this mapping's when absent (for lines)
  // Each getter leaves `value` unchanged when the key is absent. T: bool, int, int64_t, float, double,
  // std::string; numbers must be finite, integers must fit T.
  template <class T>
  void get(const std::string& key, T& value);
  // A non-empty list (of exactly `exact_size` values when non-zero).
  template <class T>
  void get_list(const std::string& key, std::vector<T>& value, size_t exact_size = 0);
  YamlSection child(const std::string& key);  // an absent key gives an empty section
  void require(const std::string& key) const;  // "missing" unless present
  void check(bool ok, const std::string& key, const std::string& what) const;  // fails at `key` unless ok
  void finish() const;                          // throws on the first key no getter asked for

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string path(const std::string& key) const;
  const std::string& source() const { return source_; }

 private:
  YAML::Node node_;
  std::string prefix_, source_;
  std::set<std::string> used_;
};

}  // namespace sfa::core
