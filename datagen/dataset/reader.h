// Random-access reader of a dataset file (docs/dataset.md). Opening validates the format version and the root
// attributes; every read validates shapes against them, so a file from another version or a damaged file gives
// one clear std::runtime_error naming the file and the object. Volumes can be downsampled by an integer factor
// at read time (v = 96 on disk -> 48 for the cpu-small nets), see downsample.h.
// Not thread-safe (HDF5 is built without thread safety): one reader per thread of a loader, or a lock.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/h5_file.h"
#include "datagen/dataset/schema.h"

namespace sfa::datagen::dataset {

class DatasetReader {
 public:
  // `downsample`: integer factor applied to V_t and H_t^gt; must divide the stored resolution.
  explicit DatasetReader(const std::filesystem::path& path, int downsample = 1);

  const DatasetHeader& header() const { return header_; }      // as stored
  int resolution() const { return header_.resolution / downsample_; }  // of the volumes read_step returns
  size_t num_episodes() const { return names_.size(); }
  const std::string& episode_name(size_t e) const { return names_.at(e); }
  // Episode metadata and joint table, without steps (steps.empty()).
  EpisodeRecord read_episode_info(size_t e) const;
  StepRecord read_step(size_t e, int t) const;
  // Metadata plus every step.
  EpisodeRecord read_episode(size_t e) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int downsample_ = 1;
  DatasetHeader header_;
  core::h5::Handle file_, episodes_;
  std::vector<std::string> names_;
};

}  // namespace sfa::datagen::dataset
