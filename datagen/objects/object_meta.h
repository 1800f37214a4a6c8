// meta.json of a PartNet-Mobility-layout folder. Only two string keys are read: "model_cat" (category) and the
// optional "source" ("procedural" for folders written by sfa's generator; absent in PartNet-Mobility files).
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace sfa::datagen {

struct ObjectMeta {
  std::string category;                  // "" when meta.json or model_cat is absent
  std::string source = "partnet-mobility";
};

// A missing meta.json gives the defaults; a meta.json that is not a JSON object, or whose model_cat/source value is
// not a string, throws std::runtime_error naming the file.
ObjectMeta read_object_meta(const std::filesystem::path& meta_json);

// The value of a top-level string key in a flat JSON object, or nullopt when the key is absent. A small scanner
// (no JSON library): it skips nested values and unescapes \" \\ \/ \b \f \n \r \t. Throws on malformed input.
std::optional<std::string> json_string_value(const std::string& json, const std::string& key,
                                             const std::string& file_for_errors);

}  // namespace sfa::datagen
