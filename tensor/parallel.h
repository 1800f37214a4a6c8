// parallel_for: split [0, n) into contiguous chunks over OpenMP threads when n is above a grain size.
// Each index is handled by exactly one thread and kernels never reduce across chunks, so results are
// bit-identical for any thread count.
#pragma once
#include <cstdint>
#include <omp.h>

namespace sfa {

constexpr int64_t kGrainSize = 32768;  // below this, threading costs more than it saves

template <class F>
void parallel_for(int64_t n, int64_t grain, F&& body) {
  if (n <= 0) return;
  if (n < grain || omp_get_max_threads() == 1 || omp_in_parallel()) {
    body(int64_t(0), n);
    return;
  }
#pragma omp parallel
  {
    const int64_t nt = omp_get_num_threads(), t = omp_get_thread_num();
    const int64_t chunk = (n + nt - 1) / nt;
    const int64_t b = t * chunk, e = b + chunk < n ? b + chunk : n;
    if (b < e) body(b, e);
  }
}

}  // namespace sfa
