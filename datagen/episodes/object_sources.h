// Which object each episode of a `sfa datagen` run uses (docs/dataset.md, "Objects and splits").
//   procedural:train   the 10 training categories      procedural:unseen  the 7 unseen categories
//   procedural:all     all 17 categories                DIR                PartNet-Mobility-layout folders
// Procedural episode i uses category i mod (number of categories) and a generator seed derived from the global
// seed, i and the split: split train / val / test use disjoint seed ranges (the split index is in the top bits),
// so "unseen instances of training categories" (val) never share an object with train. A DIR is one object
// folder (has mobility.urdf) or a folder of them (sorted by name); episode i uses object i mod N.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

struct EpisodeSource {
  size_t index = 0;
  bool procedural = false;
  std::string category;            // procedural
  uint64_t object_seed = 0;        // procedural generator seed
  std::filesystem::path dir;       // folder objects
  std::string split;               // train | val | test
  uint64_t episode_seed = 0;
};

// `split` "" picks the default: test for procedural:unseen, train otherwise. `count` 0 means one episode per
// object of a DIR (an error for procedural). Throws std::invalid_argument on a bad spec or an empty folder.
std::vector<EpisodeSource> plan_episode_sources(const std::string& objects, size_t count, uint64_t seed,
                                                const std::string& split);

// The object of one episode; procedural ones are generated into `cache_dir` first (kept when already there).
ArticulatedObject materialize_object(const EpisodeSource& source, const std::filesystem::path& cache_dir);

}  // namespace sfa::datagen
