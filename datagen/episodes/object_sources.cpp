#include "datagen/episodes/object_sources.h"

#include <algorithm>
#include <stdexcept>

#include "core/random.h"
#include "datagen/episodes/episode.h"
#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"

namespace sfa::datagen {
namespace {

int split_index(const std::string& split) {
  if (split == "train") return 0;
  if (split == "val") return 1;
  if (split == "test") return 2;
  throw std::invalid_argument("--split must be train, val or test (got '" + split + "')");
}

}  // namespace

std::vector<EpisodeSource> plan_episode_sources(const std::string& objects, size_t count, uint64_t seed,
                                                const std::string& split_in) {
  const std::string prefix = "procedural:";
  std::vector<EpisodeSource> out;
  if (objects.rfind(prefix, 0) == 0) {
    const std::string which = objects.substr(prefix.size());
    if (which != "train" && which != "unseen" && which != "all")
      throw std::invalid_argument("--objects " + objects + ": expected procedural:train, procedural:unseen or procedural:all");
    const std::string split = split_in.empty() ? (which == "unseen" ? "test" : "train") : split_in;
    const uint64_t stream = static_cast<uint64_t>(split_index(split));
    if (count == 0) throw std::invalid_argument("--count must be >= 1 for procedural objects");
    const auto cats = procedural::categories_of_split(which);
    for (size_t i = 0; i < count; ++i) {
      EpisodeSource s;
      s.index = i;
      s.procedural = true;
      s.category = cats[i % cats.size()]->name;
      // Top 2 bits: the split; the rest: a hash of (seed, i). Disjoint across splits by construction.
      s.object_seed = (stream << 62) | (core::derive_seed(core::derive_seed(seed, 0x0B1EC7), i) >> 2);
      s.split = split;
      s.episode_seed = core::derive_seed(core::derive_seed(seed, 0xE9150DE + stream), i);
      out.push_back(s);
    }
    return out;
  }
  namespace fs = std::filesystem;
  const fs::path root(objects);
  if (!fs::is_directory(root))
    throw std::invalid_argument("--objects " + objects + ": not a folder and not procedural:train|unseen|all");
  std::vector<fs::path> dirs;
  if (fs::exists(root / "mobility.urdf")) {
    dirs.push_back(root);
  } else {
    for (const auto& entry : fs::directory_iterator(root))
      if (entry.is_directory() && fs::exists(entry.path() / "mobility.urdf")) dirs.push_back(entry.path());
    std::sort(dirs.begin(), dirs.end());
  }
  if (dirs.empty()) throw std::invalid_argument("--objects " + objects + ": no object folder (with mobility.urdf) inside");
  const std::string split = split_in.empty() ? "train" : split_in;
  const uint64_t stream = static_cast<uint64_t>(split_index(split));
  const size_t total = count == 0 ? dirs.size() : count;
  for (size_t i = 0; i < total; ++i) {
    EpisodeSource s;
    s.index = i;
    s.dir = dirs[i % dirs.size()];
    s.split = split;
    s.episode_seed = core::derive_seed(core::derive_seed(seed, 0xE9150DE + stream), i);
    out.push_back(s);
  }
  return out;
}

ArticulatedObject materialize_object(const EpisodeSource& s, const std::filesystem::path& cache_dir) {
  if (!s.procedural) return load_object(s.dir);
  std::filesystem::create_directories(cache_dir);
  const std::filesystem::path dir = procedural::generate_object(s.category, s.object_seed, cache_dir, false);
  return load_object(dir);
}

}  // namespace sfa::datagen
