#include "train/loader.h"

#include <algorithm>

namespace sfa::train {

BatchLoader::BatchLoader(const datagen::dataset::DatasetReader& reader, BatchSpec spec, std::vector<SampleRef> order,
                         int64_t batch_size, int64_t first_batch, int64_t prefetch)
    : reader_(reader),
      spec_(spec),
      order_(std::move(order)),
      batch_size_(batch_size),
      next_batch_(first_batch),
      end_batch_(batch_count(order_.size(), batch_size)),
      prefetch_(static_cast<size_t>(std::max<int64_t>(1, prefetch))) {
  thread_ = std::thread([this] { run(); });
}

BatchLoader::~BatchLoader() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void BatchLoader::run() {
  try {
    for (int64_t b = next_batch_; b < end_batch_; ++b) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || ready_.size() < prefetch_; });
        if (stop_) break;
      }
      const size_t first = static_cast<size_t>(b * batch_size_);
      const size_t last = std::min(order_.size(), first + static_cast<size_t>(batch_size_));
      std::vector<SampleRef> refs(order_.begin() + first, order_.begin() + last);
      std::unique_ptr<Batch> batch = build_batch(reader_, spec_, refs, static_cast<int64_t>(first));
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ready_.push_back(std::move(batch));
      }
      cv_.notify_all();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  cv_.notify_all();
}

std::unique_ptr<Batch> BatchLoader::next() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return !ready_.empty() || done_; });
  if (!ready_.empty()) {
    std::unique_ptr<Batch> b = std::move(ready_.front());
    ready_.pop_front();
    lock.unlock();
    cv_.notify_all();
    return b;
  }
  if (error_) std::rethrow_exception(error_);
  return nullptr;
}

}  // namespace sfa::train
