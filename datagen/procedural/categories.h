// The registry of the 17 procedural categories of SPEC §3 (10 training, 7 unseen) and the entry points that turn
// (category, seed) into a normalised Blueprint or an object folder on disk.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "datagen/procedural/blueprint.h"
#include "core/random.h"

namespace sfa::datagen::procedural {

enum class Split { Train, Unseen };

struct PartKind {
  std::string semantic;  // semantics.txt label of the movable link
  JointType joint;
};

struct CategoryInfo {
  std::string name;        // PartNet-Mobility model_cat
  Split split;
  std::vector<PartKind> parts;   // every movable part this category can have
  int min_parts, max_parts;      // movable parts per object
  std::string structure;         // one line for `sfa objects categories`
  Blueprint (*build)(core::Mt19937Rng&);
};

const std::vector<CategoryInfo>& categories();
// Throws std::invalid_argument listing the known names when `name` is not one of them.
const CategoryInfo& find_category(const std::string& name);
// "train", "unseen" or "all"; throws std::invalid_argument otherwise.
std::vector<const CategoryInfo*> categories_of_split(const std::string& split);
const char* split_name(Split s);

// Default grid half-size of SPEC §2 minus a margin: parts stay inside [-kReach, kReach]^3 at every joint state.
constexpr double kReach = 1.45;

// Builds, normalises into [-1,1]^3 and fits joint limits into the grid box. Deterministic in (category, seed).
Blueprint generate_blueprint(const std::string& category, uint64_t seed);
// generate_blueprint + write_object_folder; returns the folder.
std::filesystem::path generate_object(const std::string& category, uint64_t seed, const std::filesystem::path& out,
                                      bool overwrite);

}  // namespace sfa::datagen::procedural
