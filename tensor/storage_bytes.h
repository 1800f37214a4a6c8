// Bytes held by live tensor Storage buffers, counted by tensor.cpp's allocator. One relaxed atomic add per buffer:
// cheap enough to stay on. Used to check that a training step gives back everything it allocates
// (tests/tensor/test_storage_bytes.cpp) and by `SFA_MEM_TRACE=1 sfa train` (train/README.md).
#pragma once
#include <cstdint>

namespace sfa {

struct StorageBytes {
  int64_t live = 0;    // held by live Storage buffers (tensor data)
  int64_t peak = 0;    // the most `live` since the last reset_storage_peak()
  int64_t cached = 0;  // freed large buffers the caching allocator keeps for reuse (bounded by SFA_ALLOC_CACHE_MB)
};
StorageBytes storage_bytes();
void reset_storage_peak();  // peak = live

}  // namespace sfa
