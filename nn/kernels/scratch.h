// Scratch buffers that survive between calls, one per (calling thread, owner, slot): a fresh multi-MB vector per
// call would page-fault and be zero-filled on one thread. Each buffer is sized by the largest request seen on
// that thread and never shrinks (documented per kernel in nn/README.md). Owner is a tag type private to the
// calling file, so two files never share (and overwrite) a slot.
#pragma once
#include <cstddef>
#include <vector>

namespace sfa::nn::kernels {

template <typename Owner, typename T, int Slots>
T* thread_buffer(size_t n, int slot) {
  thread_local std::vector<T> buffers[Slots];
  std::vector<T>& b = buffers[slot];
  if (b.size() < n) {
    b = std::vector<T>();  // drop the old one first: no two copies alive
    b.resize(n);
  }
  return b.data();
}

}  // namespace sfa::nn::kernels
