// Background batch loading: one thread reads and assembles the batches of an epoch (HDF5 reads, decompression,
// augmentation, densifying volumes) while the caller's threads compute on the previous ones. At most `prefetch`
// batches wait in the queue. The thread is the only user of its DatasetReader while it runs, and its reads hold
// core::h5::hdf5_mutex() so checkpoint writes of the main thread never overlap them (HDF5 is built
// without thread safety), and it is joined before the object goes away; an exception in the thread is rethrown
// by next().
#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "train/batches.h"

namespace sfa::train {

class BatchLoader {
 public:
  // Batches b = first_batch, first_batch + 1, ... of `order`, each of batch_size samples (the last may be smaller).
  BatchLoader(const datagen::dataset::DatasetReader& reader, BatchSpec spec, std::vector<SampleRef> order,
              int64_t batch_size, int64_t first_batch, int64_t prefetch);
  ~BatchLoader();
  BatchLoader(const BatchLoader&) = delete;
  BatchLoader& operator=(const BatchLoader&) = delete;

  static int64_t batch_count(size_t samples, int64_t batch_size) {
    return static_cast<int64_t>((samples + batch_size - 1) / batch_size);
  }
  // The next batch, or nullptr after the last one.
  std::unique_ptr<Batch> next();

 private:
  void run();
  const datagen::dataset::DatasetReader& reader_;
  BatchSpec spec_;
  std::vector<SampleRef> order_;
  int64_t batch_size_, next_batch_, end_batch_;
  size_t prefetch_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::unique_ptr<Batch>> ready_;
  bool done_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace sfa::train
