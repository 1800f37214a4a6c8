// The four trained nets the loop runs (SPEC §4), loaded from a weights folder as `sfa train --export` writes it:
// hold.h5, push.h5, aggregation.h5, joint.h5 (models/model_io.h checkpoints). All four must share one voxel
// grid; the loop observes on that grid.
#pragma once
#include <filesystem>
#include <memory>

#include "models/action_nets.h"
#include "models/volume_nets.h"

namespace sfa::infer {

struct InferenceNets {
  std::shared_ptr<models::HoldNet> hold;
  std::shared_ptr<models::PushNet> push;
  std::shared_ptr<models::AggregationNet> aggregation;
  std::shared_ptr<models::JointNet> joint;
  const models::VoxelGrid& grid() const { return aggregation->config().grid; }
};

// Loads dir/{hold,push,aggregation,joint}.h5 in eval mode. Throws std::runtime_error naming the file when one is
// missing, is not a checkpoint of that net, or its grid differs from the others'.
InferenceNets load_inference_nets(const std::filesystem::path& dir);

}  // namespace sfa::infer
