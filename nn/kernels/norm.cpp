#include "nn/kernels/norm.h"

#include <cmath>
#include <vector>

namespace sfa::nn::kernels {

namespace {
// Below this many values a pass is cheaper than waking the OpenMP team.
constexpr int64_t kParallelMin = 1 << 15;
}  // namespace

template <typename T>
void batch_norm_stats(int64_t N, int64_t C, int64_t S, const T* x, T* mean, T* var) {
  const double count = static_cast<double>(N * S);
#pragma omp parallel for schedule(static) if (N * C * S > kParallelMin)
  for (int64_t c = 0; c < C; ++c) {
    double sum = 0;
    for (int64_t n = 0; n < N; ++n) {
      const T* src = x + (n * C + c) * S;
      for (int64_t p = 0; p < S; ++p) sum += src[p];
    }
    const double m = sum / count;
    double sq = 0;  // two passes: no cancellation when |mean| >> std
    for (int64_t n = 0; n < N; ++n) {
      const T* src = x + (n * C + c) * S;
      for (int64_t p = 0; p < S; ++p) {
        const double d = src[p] - m;
        sq += d * d;
      }
    }
    mean[c] = static_cast<T>(m);
    var[c] = static_cast<T>(sq / count);
  }
}

template <typename T>
void batch_norm_apply(int64_t N, int64_t C, int64_t S, const T* x, const T* mean, const T* invstd, const T* gamma,
                      const T* beta, T* y) {
#pragma omp parallel for schedule(static) if (N * C * S > kParallelMin)
  for (int64_t nc = 0; nc < N * C; ++nc) {
    const int64_t c = nc % C;
    const T m = mean[c], scale = invstd[c] * (gamma ? gamma[c] : T(1)), shift = beta ? beta[c] : T(0);
    const T* src = x + nc * S;
    T* dst = y + nc * S;
    for (int64_t p = 0; p < S; ++p) dst[p] = (src[p] - m) * scale + shift;
  }
}

template <typename T>
void batch_norm_backward(int64_t N, int64_t C, int64_t S, const T* x, const T* gy, const T* mean, const T* invstd,
                         const T* gamma, bool batch_stats, T* gx, T* ggamma, T* gbeta) {
  const double count = static_cast<double>(N * S);
#pragma omp parallel for schedule(static) if (N * C * S > kParallelMin)
  for (int64_t c = 0; c < C; ++c) {
    const double m = mean[c], is = invstd[c];
    double sum_gy = 0, sum_gy_xhat = 0;
    for (int64_t n = 0; n < N; ++n) {
      const T* xs = x + (n * C + c) * S;
      const T* gs = gy + (n * C + c) * S;
      for (int64_t p = 0; p < S; ++p) {
        sum_gy += gs[p];
        sum_gy_xhat += gs[p] * (xs[p] - m) * is;
      }
    }
    if (gamma && ggamma) ggamma[c] = static_cast<T>(sum_gy_xhat);
    if (gbeta) gbeta[c] = static_cast<T>(sum_gy);
    const double scale = (gamma ? gamma[c] : 1.0) * is;
    const double mean_gy = batch_stats ? sum_gy / count : 0.0, mean_gy_xhat = batch_stats ? sum_gy_xhat / count : 0.0;
    for (int64_t n = 0; n < N; ++n) {
      const T* xs = x + (n * C + c) * S;
      const T* gs = gy + (n * C + c) * S;
      T* out = gx + (n * C + c) * S;
      for (int64_t p = 0; p < S; ++p)
        out[p] = static_cast<T>(scale * (gs[p] - mean_gy - (xs[p] - m) * is * mean_gy_xhat));
    }
  }
}

template <typename T>
void batch_norm_update_running(int64_t C, int64_t count, const T* mean, const T* var, double momentum,
                               T* running_mean, T* running_var) {
  const double unbias = count > 1 ? static_cast<double>(count) / static_cast<double>(count - 1) : 1.0;
  for (int64_t c = 0; c < C; ++c) {
    running_mean[c] = static_cast<T>((1 - momentum) * running_mean[c] + momentum * mean[c]);
    running_var[c] = static_cast<T>((1 - momentum) * running_var[c] + momentum * var[c] * unbias);
  }
}

template <typename T>
void layer_norm_forward(int64_t M, int64_t D, const T* x, const T* gamma, const T* beta, double eps, T* y, T* mean,
                        T* invstd) {
#pragma omp parallel for schedule(static) if (M * D > kParallelMin)
  for (int64_t r = 0; r < M; ++r) {
    const T* src = x + r * D;
    double sum = 0;
    for (int64_t d = 0; d < D; ++d) sum += src[d];
    const double m = sum / D;
    double sq = 0;
    for (int64_t d = 0; d < D; ++d) sq += (src[d] - m) * (src[d] - m);
    const double is = 1.0 / std::sqrt(sq / D + eps);
    T* dst = y + r * D;
    for (int64_t d = 0; d < D; ++d)
      dst[d] = static_cast<T>((src[d] - m) * is * (gamma ? gamma[d] : 1.0) + (beta ? beta[d] : 0.0));
    mean[r] = static_cast<T>(m);
    invstd[r] = static_cast<T>(is);
  }
}

template <typename T>
void layer_norm_backward(int64_t M, int64_t D, const T* x, const T* gy, const T* mean, const T* invstd,
                         const T* gamma, T* gx, T* ggamma, T* gbeta) {
#pragma omp parallel for schedule(static) if (M * D > kParallelMin)
  for (int64_t r = 0; r < M; ++r) {
    const T* xs = x + r * D;
    const T* gs = gy + r * D;
    const double m = mean[r], is = invstd[r];
    double a = 0, b = 0;
    for (int64_t d = 0; d < D; ++d) {
      const double dxhat = gs[d] * (gamma ? gamma[d] : 1.0);
      a += dxhat;
      b += dxhat * (xs[d] - m) * is;
    }
    a /= D;
    b /= D;
    T* out = gx + r * D;
    for (int64_t d = 0; d < D; ++d) {
      const double dxhat = gs[d] * (gamma ? gamma[d] : 1.0);
      out[d] = static_cast<T>(is * (dxhat - a - (xs[d] - m) * is * b));
    }
  }
  if (!gamma) return;
  // Parameter gradients: rows in ascending order, vectorised over d.
  std::vector<double> sg(D, 0.0), sb(D, 0.0);
  for (int64_t r = 0; r < M; ++r) {
    const T* xs = x + r * D;
    const T* gs = gy + r * D;
    const double m = mean[r], is = invstd[r];
    for (int64_t d = 0; d < D; ++d) {
      sg[d] += gs[d] * (xs[d] - m) * is;
      sb[d] += gs[d];
    }
  }
  for (int64_t d = 0; d < D; ++d) {
    if (ggamma) ggamma[d] = static_cast<T>(sg[d]);
    if (gbeta) gbeta[d] = static_cast<T>(sb[d]);
  }
}

template <typename T>
void group_norm_forward(int64_t N, int64_t C, int64_t S, int64_t G, const T* x, const T* gamma, const T* beta,
                        double eps, T* y, T* mean, T* invstd) {
  const int64_t Cg = C / G, block = Cg * S;
#pragma omp parallel for schedule(static) if (N * C * S > kParallelMin)
  for (int64_t ng = 0; ng < N * G; ++ng) {
    const T* src = x + ng * block;  // the group's channels are contiguous in NC(S) layout
    double sum = 0;
    for (int64_t i = 0; i < block; ++i) sum += src[i];
    const double m = sum / block;
    double sq = 0;
    for (int64_t i = 0; i < block; ++i) sq += (src[i] - m) * (src[i] - m);
    const double is = 1.0 / std::sqrt(sq / block + eps);
    T* dst = y + ng * block;
    const int64_t c0 = (ng % G) * Cg;
    for (int64_t cc = 0; cc < Cg; ++cc) {
      const double gm = gamma ? gamma[c0 + cc] : 1.0, bt = beta ? beta[c0 + cc] : 0.0;
      for (int64_t p = 0; p < S; ++p) dst[cc * S + p] = static_cast<T>((src[cc * S + p] - m) * is * gm + bt);
    }
    mean[ng] = static_cast<T>(m);
    invstd[ng] = static_cast<T>(is);
  }
}

template <typename T>
void group_norm_backward(int64_t N, int64_t C, int64_t S, int64_t G, const T* x, const T* gy, const T* mean,
                         const T* invstd, const T* gamma, T* gx, T* ggamma, T* gbeta) {
  const int64_t Cg = C / G, block = Cg * S;
#pragma omp parallel for schedule(static) if (N * C * S > kParallelMin)
  for (int64_t ng = 0; ng < N * G; ++ng) {
    const T* xs = x + ng * block;
    const T* gs = gy + ng * block;
    const double m = mean[ng], is = invstd[ng];
    const int64_t c0 = (ng % G) * Cg;
    double a = 0, b = 0;
    for (int64_t cc = 0; cc < Cg; ++cc) {
      const double gm = gamma ? gamma[c0 + cc] : 1.0;
      for (int64_t p = 0; p < S; ++p) {
        const double dxhat = gs[cc * S + p] * gm;
        a += dxhat;
        b += dxhat * (xs[cc * S + p] - m) * is;
      }
    }
    a /= block;
    b /= block;
    T* out = gx + ng * block;
    for (int64_t cc = 0; cc < Cg; ++cc) {
      const double gm = gamma ? gamma[c0 + cc] : 1.0;
      for (int64_t p = 0; p < S; ++p)
        out[cc * S + p] = static_cast<T>(is * (gs[cc * S + p] * gm - a - (xs[cc * S + p] - m) * is * b));
    }
  }
  if (!gamma) return;
#pragma omp parallel for schedule(static) if (N * C * S > kParallelMin)
  for (int64_t c = 0; c < C; ++c) {
    double sg = 0, sb = 0;
    for (int64_t n = 0; n < N; ++n) {
      const int64_t ng = n * G + c / Cg;
      const double m = mean[ng], is = invstd[ng];
      const T* xs = x + (n * C + c) * S;
      const T* gs = gy + (n * C + c) * S;
      for (int64_t p = 0; p < S; ++p) {
        sg += gs[p] * (xs[p] - m) * is;
        sb += gs[p];
      }
    }
    if (ggamma) ggamma[c] = static_cast<T>(sg);
    if (gbeta) gbeta[c] = static_cast<T>(sb);
  }
}

#define SFA_NORM_INSTANTIATE(T)                                                                                 \
  template void batch_norm_stats<T>(int64_t, int64_t, int64_t, const T*, T*, T*);                              \
  template void batch_norm_apply<T>(int64_t, int64_t, int64_t, const T*, const T*, const T*, const T*,          \
                                    const T*, T*);                                                              \
  template void batch_norm_backward<T>(int64_t, int64_t, int64_t, const T*, const T*, const T*, const T*,       \
                                       const T*, bool, T*, T*, T*);                                             \
  template void batch_norm_update_running<T>(int64_t, int64_t, const T*, const T*, double, T*, T*);            \
  template void layer_norm_forward<T>(int64_t, int64_t, const T*, const T*, const T*, double, T*, T*, T*);     \
  template void layer_norm_backward<T>(int64_t, int64_t, const T*, const T*, const T*, const T*, const T*, T*, \
                                       T*, T*);                                                                 \
  template void group_norm_forward<T>(int64_t, int64_t, int64_t, int64_t, const T*, const T*, const T*, double, \
                                      T*, T*, T*);                                                              \
  template void group_norm_backward<T>(int64_t, int64_t, int64_t, int64_t, const T*, const T*, const T*,       \
                                       const T*, const T*, T*, T*, T*);
SFA_NORM_INSTANTIATE(float)
SFA_NORM_INSTANTIATE(double)
#undef SFA_NORM_INSTANTIATE

}  // namespace sfa::nn::kernels
