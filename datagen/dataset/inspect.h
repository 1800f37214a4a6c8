// What `sfa dataset info` and `sfa dataset check` report about a dataset file.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "datagen/dataset/reader.h"

namespace sfa::datagen::dataset {

struct DatasetSummary {
  DatasetHeader header;
  size_t episodes = 0, steps = 0;
  uintmax_t file_bytes = 0;
  std::map<std::string, size_t> episodes_per_category, episodes_per_split, episodes_per_source;
  std::map<int, size_t> joints_per_type;  // movable joints of the objects: 0 revolute, 1 prismatic
  std::map<int, size_t> moves_per_type;   // executed moves
  double mean_voxels = 0, mean_history_voxels = 0;  // per step
};

// Reads every episode's metadata and step; throws like DatasetReader on a damaged file.
DatasetSummary summarize_dataset(const std::filesystem::path& path);
std::string format_summary(const DatasetSummary& summary);

struct CheckReport {
  size_t episodes = 0, steps = 0, points = 0;
  std::vector<std::string> problems;  // first `max_problems` found
  size_t problem_count = 0;
  bool ok() const { return problem_count == 0; }
};

// Every array finite; links, labels and voxel indices in range; hold == (|flow| < epsilon); the joint table's q
// changes only in the moved joint, by the stored amount; on the moved subtree the flow equals the rigid motion
// given by the stored type, axis, pivot and amount (within `flow_tolerance`), and is exactly 0 elsewhere.
CheckReport check_dataset(const std::filesystem::path& path, double flow_tolerance = 1e-4, size_t max_problems = 20);

}  // namespace sfa::datagen::dataset
