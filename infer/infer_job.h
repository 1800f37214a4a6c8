// What `sfa infer` and `sfa demo` do (docs/infer.md): load the nets and an object (a PartNet-Mobility-layout
// folder, or a procedural object generated on the spot), run the simulated episode (infer/episode.h), and write
// the articulated model into the output folder: model.urdf + meshes/ (infer/urdf_export.h), steps.json
// (infer/steps_json.h) and result.png (infer/result_image.h); or, from recorded clouds, perception only.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "infer/episode.h"

namespace sfa::infer {

struct InferJob {
  std::filesystem::path object_dir;        // a PartNet-Mobility-layout folder, or
  std::string procedural_category;         // a procedural object of this category (generated into out/object/)
  uint64_t object_seed = 0;                //   with this generator seed
  std::filesystem::path observations_dir;  // or recorded clouds (perception only, infer/recorded_clouds.h)
  std::filesystem::path weights_dir;       // hold.h5, push.h5, aggregation.h5, joint.h5
  std::filesystem::path datagen_config;    // observation settings; empty = the embedded cpu-small preset
  std::filesystem::path out_dir = "out";
  EpisodeOptions episode;
  bool quiet = false;
};

struct InferOutcome {
  EpisodeResult result;
  bool has_truth = false;  // simulated episodes know the ground truth
};

InferOutcome run_infer_job(const InferJob& job);

}  // namespace sfa::infer
