// The zero-padded copy of a convolution input that the stride-1 kernels read (no inner loop tests a border).
#pragma once
#include <algorithm>
#include <cstdint>

#include "nn/kernels/conv3d.h"
#include "nn/kernels/conv3d_direct.h"  // conv3d_runs_parallel

namespace sfa::nn::kernels {

// Copies the N*C volumes of x [N*C][D][H][W] into dst, volume i at dst + i * plane, as a [dp][rows][cols] grid
// with g.padding zeros before the data on every axis and zeros after it up to the grid's size; the elements of a
// volume past dp*rows*cols and `tail` elements after the last volume are zero too. Every element is written once
// (no memset followed by a copy).
template <typename T>
void pad_volumes(const Conv3dGeometry& g, int64_t dp, int64_t rows, int64_t cols, int64_t plane, int64_t tail,
                 const T* x, T* dst) {
  const int64_t n_planes = g.batch * g.in_channels, p = g.padding, slice_n = rows * cols;
  std::fill(dst + n_planes * plane, dst + n_planes * plane + tail, T(0));
#pragma omp parallel for schedule(static) if (conv3d_runs_parallel(g))
  for (int64_t nc = 0; nc < n_planes; ++nc) {
    T* vol = dst + nc * plane;
    for (int64_t d = 0; d < dp; ++d) {
      T* slice = vol + d * slice_n;
      if (d < p || d >= p + g.in_d) {
        std::fill(slice, slice + slice_n, T(0));
        continue;
      }
      std::fill(slice, slice + p * cols, T(0));
      for (int64_t h = 0; h < g.in_h; ++h) {
        T* row = slice + (h + p) * cols;
        const T* src = x + ((nc * g.in_d + d - p) * g.in_h + h) * g.in_w;
        std::fill(row, row + p, T(0));
        std::copy(src, src + g.in_w, row + p);
        std::fill(row + p + g.in_w, row + cols, T(0));
      }
      std::fill(slice + (p + g.in_h) * cols, slice + slice_n, T(0));
    }
    std::fill(vol + dp * slice_n, vol + plane, T(0));
  }
}

}  // namespace sfa::nn::kernels
