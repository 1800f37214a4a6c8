// Writes the schema of docs/dataset.md. A DatasetWriter creates a file with the root attributes and appends
// episodes, either from memory or by copying an episode group out of another dataset file (the per-episode
// shards of `sfa datagen`, merged in episode order). HDF5 is built without thread safety: use one writer at a
// time per process (callers serialise).
#pragma once
#include <filesystem>
#include <string>

#include "core/h5_file.h"
#include "datagen/dataset/schema.h"

namespace sfa::datagen::dataset {

// Group name of episode `index` under /episodes: zero-padded so that name order is index order.
std::string episode_group_name(size_t index);

class DatasetWriter {
 public:
  // Creates (truncates) `path`. Throws std::runtime_error naming the file on failure or an invalid header.
  DatasetWriter(const std::filesystem::path& path, const DatasetHeader& header);
  // Validates shapes against the header (n, v, T) and writes /episodes/<name>.
  void add_episode(const std::string& name, const EpisodeRecord& episode);
  // Copies /episodes/<name> of another file (written with the same header) into this one, compressed chunks as
  // they are.
  void copy_episode(const std::filesystem::path& source, const std::string& name);
  // Flushes and closes; the destructor closes too, but cannot report errors.
  void close();

 private:
  std::string path_;
  DatasetHeader header_;
  core::h5::Handle file_, episodes_;
};

// Throws std::invalid_argument "<where>: ..." when an episode does not match the header's shapes and ranges.
void validate_episode(const EpisodeRecord& episode, const DatasetHeader& header, const std::string& where);

}  // namespace sfa::datagen::dataset
