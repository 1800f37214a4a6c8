// Which (episode, step) pairs a task trains on, the order of an epoch, and the per-sample random streams.
// Everything is a pure function of (seed, epoch, position), so a resumed run sees exactly the batches an
// uninterrupted one would, without saving any generator state.
#pragma once
#include <cstdint>
#include <vector>

#include "core/random.h"
#include "datagen/dataset/reader.h"
#include "train/train_config.h"

namespace sfa::train {

// action: observation t of a move t -> t+1 (t = 0..T-1); aggregation / joint: the pair (t-1, t), t = 1..T,
// named by t (the move is step t-1's).
struct SampleRef {
  int32_t episode = 0;
  int32_t step = 0;
  bool operator==(const SampleRef& o) const { return episode == o.episode && step == o.step; }
};

std::vector<SampleRef> list_samples(const datagen::dataset::DatasetReader& reader, Task task, int64_t max_samples);

// Purposes of the streams core::combine_seed(seed, purpose, epoch, index) derives.
enum StreamId : uint64_t { kShuffleStream = 1, kTrainSampleStream = 2, kValSampleStream = 3, kInitStream = 4 };

// The samples of one epoch, a Fisher–Yates shuffle seeded by (seed, epoch).
std::vector<SampleRef> epoch_order(const std::vector<SampleRef>& samples, uint64_t seed, int64_t epoch);

}  // namespace sfa::train
