#include "nn/kernels/point_knn.h"
#include "nn/kernels/point_parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfa::nn::kernels {

template <typename T>
void knn_query(const T* ref, int64_t n_ref, const T* query, int64_t n_query, int k, int64_t* idx, T* dist) {
  if (k < 1 || k > n_ref)
    throw std::invalid_argument("knn_query: k = " + std::to_string(k) + " must be in [1, n_ref = " +
                                std::to_string(n_ref) + "]");
  // Structure-of-arrays copy of the reference cloud so the distance loop vectorises.
  std::vector<T> xs(n_ref), ys(n_ref), zs(n_ref);
  for (int64_t r = 0; r < n_ref; ++r) {
    xs[r] = ref[3 * r];
    ys[r] = ref[3 * r + 1];
    zs[r] = ref[3 * r + 2];
  }
  constexpr int64_t kBlock = 256;
#pragma omp parallel if (n_query * n_ref >= kParallelWork)
  {
    std::vector<T> d2(kBlock), best_d(k);
    std::vector<int64_t> best_i(k);
#pragma omp for schedule(static)
    for (int64_t q = 0; q < n_query; ++q) {
      const T qx = query[3 * q], qy = query[3 * q + 1], qz = query[3 * q + 2];
      std::fill(best_d.begin(), best_d.end(), std::numeric_limits<T>::infinity());
      std::fill(best_i.begin(), best_i.end(), int64_t(-1));
      T worst = std::numeric_limits<T>::infinity();
      for (int64_t r0 = 0; r0 < n_ref; r0 += kBlock) {
        const int64_t len = std::min(kBlock, n_ref - r0);
        for (int64_t r = 0; r < len; ++r) {
          const T dx = xs[r0 + r] - qx, dy = ys[r0 + r] - qy, dz = zs[r0 + r] - qz;
          d2[r] = dx * dx + dy * dy + dz * dz;
        }
        for (int64_t r = 0; r < len; ++r) {
          const T d = d2[r];
          if (!(d < worst)) continue;  // equal distance keeps the earlier (lower) index
          int pos = k - 1;
          while (pos > 0 && d < best_d[pos - 1]) {
            best_d[pos] = best_d[pos - 1];
            best_i[pos] = best_i[pos - 1];
            --pos;
          }
          best_d[pos] = d;
          best_i[pos] = r0 + r;
          worst = best_d[k - 1];
        }
      }
      for (int j = 0; j < k; ++j) {
        idx[q * k + j] = best_i[j];
        if (dist) dist[q * k + j] = std::sqrt(best_d[j]);
      }
    }
  }
}

template <typename T>
void farthest_point_sampling(const T* xyz, int64_t n, int64_t m, int64_t* idx) {
  if (m < 1 || m > n)
    throw std::invalid_argument("farthest_point_sampling: m = " + std::to_string(m) + " must be in [1, n = " +
                                std::to_string(n) + "]");
  std::vector<T> min_d2(n, T(1e10));  // pointops initialises its distance buffer to 1e10
  int64_t last = 0;
  idx[0] = 0;
  for (int64_t s = 1; s < m; ++s) {
    const T lx = xyz[3 * last], ly = xyz[3 * last + 1], lz = xyz[3 * last + 2];
    T best = T(-1);
    int64_t best_i = 0;
    for (int64_t i = 0; i < n; ++i) {
      const T dx = xyz[3 * i] - lx, dy = xyz[3 * i + 1] - ly, dz = xyz[3 * i + 2] - lz;
      const T d = std::min(min_d2[i], dx * dx + dy * dy + dz * dz);
      min_d2[i] = d;
      if (d > best) {  // strict: ties keep the lower index
        best = d;
        best_i = i;
      }
    }
    idx[s] = best_i;
    last = best_i;
  }
}

template void knn_query<float>(const float*, int64_t, const float*, int64_t, int, int64_t*, float*);
template void knn_query<double>(const double*, int64_t, const double*, int64_t, int, int64_t*, double*);
template void farthest_point_sampling<float>(const float*, int64_t, int64_t, int64_t*);
template void farthest_point_sampling<double>(const double*, int64_t, int64_t, int64_t*);

}  // namespace sfa::nn::kernels
