// Small AVX-512 helpers shared by the conv kernels (include only under __AVX512F__).
#pragma once
#include <immintrin.h>

#include <algorithm>
#include <cstdint>

namespace sfa::nn::kernels::simd {

constexpr int64_t kLanes = 16;  // floats per zmm register

// The first n lanes (n clamped to 0..16).
inline __mmask16 lanes_mask(int64_t n) {
  return static_cast<__mmask16>((1u << std::clamp<int64_t>(n, 0, kLanes)) - 1u);
}

// r[i][j] <- r[j][i] for a 16 x 16 block of floats (unpack, then 128-bit lane shuffles).
inline void transpose16(__m512 (&r)[kLanes]) {
  __m512 t[kLanes];
  for (int i = 0; i < 8; ++i) {
    t[2 * i] = _mm512_unpacklo_ps(r[2 * i], r[2 * i + 1]);
    t[2 * i + 1] = _mm512_unpackhi_ps(r[2 * i], r[2 * i + 1]);
  }
  for (int i = 0; i < 4; ++i) {
    r[4 * i + 0] = _mm512_shuffle_ps(t[4 * i + 0], t[4 * i + 2], _MM_SHUFFLE(1, 0, 1, 0));
    r[4 * i + 1] = _mm512_shuffle_ps(t[4 * i + 0], t[4 * i + 2], _MM_SHUFFLE(3, 2, 3, 2));
    r[4 * i + 2] = _mm512_shuffle_ps(t[4 * i + 1], t[4 * i + 3], _MM_SHUFFLE(1, 0, 1, 0));
    r[4 * i + 3] = _mm512_shuffle_ps(t[4 * i + 1], t[4 * i + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int h = 0; h < 2; ++h)
    for (int i = 0; i < 4; ++i) {
      t[8 * h + i] = _mm512_shuffle_f32x4(r[8 * h + i], r[8 * h + i + 4], 0x88);
      t[8 * h + i + 4] = _mm512_shuffle_f32x4(r[8 * h + i], r[8 * h + i + 4], 0xdd);
    }
  for (int i = 0; i < 8; ++i) {
    r[i] = _mm512_shuffle_f32x4(t[i], t[i + 8], 0x88);
    r[i + 8] = _mm512_shuffle_f32x4(t[i], t[i + 8], 0xdd);
  }
}

// The register-tile step of the conv kernels: acc[m][v] += w[m] * x[16v .. 16v + 15] for MR broadcast weights and
// NV loaded vectors (NV loads and MR broadcasts feed MR x NV FMAs).
template <int MR, int NV>
inline void broadcast_fma(__m512 (&acc)[MR][NV], const float* x, const float* w) {
  __m512 xv[NV];
#pragma GCC unroll 3
  for (int v = 0; v < NV; ++v) xv[v] = _mm512_loadu_ps(x + kLanes * v);
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m) {
    const __m512 wv = _mm512_set1_ps(w[m]);
#pragma GCC unroll 3
    for (int v = 0; v < NV; ++v) acc[m][v] = _mm512_fmadd_ps(wv, xv[v], acc[m][v]);
  }
}

// acc[m][*] -> y + m * stride, the last vector masked by `last`.
template <int MR, int NV>
inline void store_tile(const __m512 (&acc)[MR][NV], float* y, int64_t stride, __mmask16 last) {
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m) {
#pragma GCC unroll 3
    for (int v = 0; v + 1 < NV; ++v) _mm512_storeu_ps(y + m * stride + kLanes * v, acc[m][v]);
    _mm512_mask_storeu_ps(y + m * stride + kLanes * (NV - 1), last, acc[m][NV - 1]);
  }
}

}  // namespace sfa::nn::kernels::simd
