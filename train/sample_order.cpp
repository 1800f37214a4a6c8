#include "train/sample_order.h"

#include <stdexcept>
#include <utility>

#include "nn/init.h"

namespace sfa::train {

std::vector<SampleRef> list_samples(const datagen::dataset::DatasetReader& reader, Task task, int64_t max_samples) {
  const int T = reader.header().num_steps;
  std::vector<SampleRef> out;
  for (size_t e = 0; e < reader.num_episodes(); ++e) {
    if (task == Task::Action)
      for (int t = 0; t < T; ++t) out.push_back({static_cast<int32_t>(e), t});
    else
      for (int t = 1; t <= T; ++t) out.push_back({static_cast<int32_t>(e), t});
  }
  if (out.empty()) throw std::runtime_error(reader.path() + ": the dataset holds no episodes to train on");
  // A limit takes samples spread over the file (every k-th), not just the first episodes.
  if (max_samples > 0 && static_cast<size_t>(max_samples) < out.size()) {
    std::vector<SampleRef> picked;
    for (int64_t i = 0; i < max_samples; ++i) picked.push_back(out[i * out.size() / max_samples]);
    out = std::move(picked);
  }
  return out;
}

std::vector<SampleRef> epoch_order(const std::vector<SampleRef>& samples, uint64_t seed, int64_t epoch) {
  std::vector<SampleRef> order = samples;
  nn::Rng rng(core::combine_seed(seed, kShuffleStream, static_cast<uint64_t>(epoch)));
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.randint(static_cast<int64_t>(i))]);
  return order;
}

}  // namespace sfa::train
