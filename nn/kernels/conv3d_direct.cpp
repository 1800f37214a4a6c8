#include "nn/kernels/conv3d_direct.h"

#include "nn/kernels/scratch.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#if defined(__AVX512F__)
#include "nn/kernels/simd.h"
#endif

namespace sfa::nn::kernels {

PaddedLayout padded_layout(const Conv3dGeometry& g) {
  PaddedLayout l;
  l.dp = g.in_d + 2 * g.padding;
  l.hp = g.in_h + 2 * g.padding;
  l.wp = g.in_w + 2 * g.padding;
  l.hwp = l.hp * l.wp;
  l.plane = l.dp * l.hwp + (g.kernel - 1) * (l.wp + 1);
  return l;
}

#if defined(__AVX512F__)

bool conv3d_direct_available() { return true; }

namespace {

constexpr int kPanel = 8;    // output channels per forward register tile (broadcast weights)
constexpr int kVectors = 3;  // 16-voxel vectors per forward register tile: 8 x 3 = 24 accumulators
using simd::kLanes;
using simd::lanes_mask;
using simd::transpose16;

// ---- forward ----

// One register tile: MR output channels x NV vectors of consecutive output voxels on one output row.
// x: Xp of the image at channel 0, pointing at the tap-(0,0,0) input of the tile's first voxel; row_off[kd*k+kh]
// = kd*Hp*Wp + kh*Wp; wpk: the panel's weights packed [ci][tap][MR]. Lanes of the last vector beyond `last` are
// computed from whatever follows in Xp (the row's padding, the next row, the tail) and never stored.
template <int MR, int NV>
void forward_tile(int64_t cin, int64_t k, const int64_t* row_off, int64_t plane, const float* x, const float* wpk,
                  const float* bias, float* y, int64_t y_stride, __mmask16 last) {
  __m512 acc[MR][NV];
#pragma GCC unroll 8
  for (int m = 0; m < MR; ++m) {
    const __m512 b = _mm512_set1_ps(bias ? bias[m] : 0.f);
#pragma GCC unroll 3
    for (int v = 0; v < NV; ++v) acc[m][v] = b;
  }
  const int64_t rows = k * k;
  for (int64_t ci = 0; ci < cin; ++ci, x += plane) {
    for (int64_t r = 0; r < rows; ++r) {
      const float* row = x + row_off[r];
      for (int64_t kw = 0; kw < k; ++kw, wpk += MR) simd::broadcast_fma(acc, row + kw, wpk);
    }
  }
  simd::store_tile(acc, y, y_stride, last);
}

using ForwardTile = void (*)(int64_t, int64_t, const int64_t*, int64_t, const float*, const float*, const float*,
                             float*, int64_t, __mmask16);
#define SFA_TILES(MR) {&forward_tile<MR, 1>, &forward_tile<MR, 2>, &forward_tile<MR, 3>}
const ForwardTile kForwardTiles[kPanel][kVectors] = {SFA_TILES(1), SFA_TILES(2), SFA_TILES(3), SFA_TILES(4),
                                                     SFA_TILES(5), SFA_TILES(6), SFA_TILES(7), SFA_TILES(8)};
#undef SFA_TILES


// ---- grad weight ----

// gw as a product over output voxels with the input values as broadcasts (vector loads are the scarce resource
// here: a form with two vector loads per FMA pair ran at 40 % of peak):
//   acc[r][kw][v] += Xp[row_r][ow + kw] (broadcast) * gyT[ow][16v .. 16v + 15]
// for R rows (ci, kd, kh) of the padded input, their 3 kw taps and NV vectors of output channels, summed over the
// output voxels of planes [od0, od1). The loop runs over the input column i = ow + kw: each broadcast of
// Xp[row_r][i] meets the gradients of ow = i, i-1, i-2, kept as a sliding window in registers, so one broadcast
// feeds 3 NV FMAs. gyT is the output gradient channels-last, cp channels (zero past cout), each output row
// followed by 2 zero voxels (the window's tail). out[(r*3 + kw) * cp + 16v + lane] = the sums.
template <int R, int NV>
void weight_tile(const float* const* rows, const float* gyt, int64_t cp, int64_t od0, int64_t od1, int64_t oh_n,
                 int64_t ow_n, int64_t hwp, int64_t wp, float* out) {
  __m512 acc[R][3][NV];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 3
    for (int kw = 0; kw < 3; ++kw)
#pragma GCC unroll 3
      for (int v = 0; v < NV; ++v) acc[r][kw][v] = _mm512_setzero_ps();
  const int64_t row_len = (ow_n + 2) * cp;
  for (int64_t od = od0; od < od1; ++od)
    for (int64_t oh = 0; oh < oh_n; ++oh) {
      const float* p[R];
#pragma GCC unroll 8
      for (int r = 0; r < R; ++r) p[r] = rows[r] + od * hwp + oh * wp;
      const float* g = gyt + (od * oh_n + oh) * row_len;
      __m512 g0[NV], g1[NV], g2[NV];  // gradients of ow = i, i - 1, i - 2
#pragma GCC unroll 3
      for (int v = 0; v < NV; ++v) g1[v] = g2[v] = _mm512_setzero_ps();
      for (int64_t i = 0; i < ow_n + 2; ++i, g += cp) {
#pragma GCC unroll 3
        for (int v = 0; v < NV; ++v) g0[v] = _mm512_loadu_ps(g + kLanes * v);
#pragma GCC unroll 8
        for (int r = 0; r < R; ++r) {
          const __m512 b = _mm512_set1_ps(p[r][i]);
#pragma GCC unroll 3
          for (int v = 0; v < NV; ++v) {
            acc[r][0][v] = _mm512_fmadd_ps(b, g0[v], acc[r][0][v]);
            acc[r][1][v] = _mm512_fmadd_ps(b, g1[v], acc[r][1][v]);
            acc[r][2][v] = _mm512_fmadd_ps(b, g2[v], acc[r][2][v]);
          }
        }
#pragma GCC unroll 3
        for (int v = 0; v < NV; ++v) g2[v] = g1[v], g1[v] = g0[v];
      }
    }
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 3
    for (int kw = 0; kw < 3; ++kw)
#pragma GCC unroll 3
      for (int v = 0; v < NV; ++v) _mm512_storeu_ps(out + (r * 3 + kw) * cp + kLanes * v, acc[r][kw][v]);
}

// Rows per tile for NV output-channel vectors: 24, 24 and 18 accumulators.
constexpr int kWeightRows[kVectors] = {8, 4, 2};

using WeightTile = void (*)(const float* const*, const float*, int64_t, int64_t, int64_t, int64_t, int64_t,
                            int64_t, int64_t, float*);
const WeightTile kWeightTiles[kVectors][8] = {
    {&weight_tile<1, 1>, &weight_tile<2, 1>, &weight_tile<3, 1>, &weight_tile<4, 1>, &weight_tile<5, 1>,
     &weight_tile<6, 1>, &weight_tile<7, 1>, &weight_tile<8, 1>},
    {&weight_tile<1, 2>, &weight_tile<2, 2>, &weight_tile<3, 2>, &weight_tile<4, 2>},
    {&weight_tile<1, 3>, &weight_tile<2, 3>}};

// Buffers kept by the calling thread between calls (scratch.h). Slot 0: the channels-last gradient, slot 1: the
// chunk partial sums.
struct DirectScratch;
float* kept_buffer(size_t n, int slot) { return thread_buffer<DirectScratch, float, 2>(n, slot); }

}  // namespace

void conv3d_direct_forward(const Conv3dGeometry& g, const PaddedLayout& l, const float* xp, const float* w,
                           const float* bias, float* y) {
  const int64_t cin = g.in_channels, cout = g.out_channels, k = g.kernel, kv = g.kernel_volume();
  const int64_t OW = g.out_w, OHW = g.out_h * g.out_w, OS = g.out_spatial();
  // Output channels in near-equal panels of at most kPanel (21 -> 7, 7, 7), each packed [ci][tap][mr].
  const int64_t n_panels = (cout + kPanel - 1) / kPanel;
  std::vector<int64_t> c0(n_panels + 1);
  for (int64_t p = 0; p <= n_panels; ++p) c0[p] = p * cout / n_panels;
  std::vector<float> wpk(static_cast<size_t>(g.weight_numel()));
  for (int64_t p = 0; p < n_panels; ++p) {
    const int64_t mr = c0[p + 1] - c0[p];
    float* dst = wpk.data() + c0[p] * cin * kv;
    for (int64_t ci = 0; ci < cin; ++ci)
      for (int64_t t = 0; t < kv; ++t)
        for (int64_t m = 0; m < mr; ++m) dst[(ci * kv + t) * mr + m] = w[((c0[p] + m) * cin + ci) * kv + t];
  }
  std::vector<int64_t> row_off(static_cast<size_t>(k * k));
  for (int64_t kd = 0; kd < k; ++kd)
    for (int64_t kh = 0; kh < k; ++kh) row_off[kd * k + kh] = kd * l.hwp + kh * l.wp;
  const int64_t block = kLanes * kVectors;
#pragma omp parallel for schedule(static) if (conv3d_runs_parallel(g))
  for (int64_t item = 0; item < g.batch * g.out_d; ++item) {
    const int64_t n = item / g.out_d, od = item % g.out_d;
    const float* xn = xp + n * cin * l.plane + od * l.hwp;
    for (int64_t oh = 0; oh < g.out_h; ++oh)
      for (int64_t p = 0; p < n_panels; ++p) {
        const int64_t mr = c0[p + 1] - c0[p];
        for (int64_t ow0 = 0; ow0 < OW; ow0 += block) {
          const int64_t cols = std::min(block, OW - ow0), nv = (cols + kLanes - 1) / kLanes;
          kForwardTiles[mr - 1][nv - 1](cin, k, row_off.data(), l.plane, xn + oh * l.wp + ow0,
                                        wpk.data() + c0[p] * cin * kv, bias ? bias + c0[p] : nullptr,
                                        y + (n * cout + c0[p]) * OS + od * OHW + oh * OW + ow0, OS,
                                        lanes_mask(cols - kLanes * (nv - 1)));
        }
      }
  }
}

void conv3d_direct_backward_weight(const Conv3dGeometry& g, const PaddedLayout& l, const float* xp, const float* gy,
                                   float* gw) {
  const int64_t cin = g.in_channels, cout = g.out_channels, OS = g.out_spatial(), OHW = g.out_h * g.out_w;
  const int64_t cp = (cout + kLanes - 1) / kLanes * kLanes, n_vec = cp / kLanes, n_rows = cin * 9;
  // gyT [N][OD][OH][OW + 2][cp]: channels-last, zero channels past cout and 2 zero voxels after each row.
  const int64_t row_len = (g.out_w + 2) * cp, n_rows_out = g.batch * g.out_d * g.out_h;
  float* gyt = kept_buffer(static_cast<size_t>(n_rows_out * row_len), 0);
#pragma omp parallel for schedule(static) if (conv3d_runs_parallel(g))
  for (int64_t row = 0; row < n_rows_out; ++row) {
    const int64_t n = row / (g.out_d * g.out_h), q0 = (row % (g.out_d * g.out_h)) * g.out_w;
    float* dst = gyt + row * row_len;
    for (int64_t ow0 = 0; ow0 < g.out_w; ow0 += kLanes) {
      const int64_t m = std::min<int64_t>(kLanes, g.out_w - ow0);
      for (int64_t co0 = 0; co0 < cp; co0 += kLanes) {
        __m512 r[kLanes];
        for (int64_t c = 0; c < kLanes; ++c)
          r[c] = co0 + c < cout ? _mm512_maskz_loadu_ps(lanes_mask(m), gy + (n * cout + co0 + c) * OS + q0 + ow0)
                                : _mm512_setzero_ps();
        transpose16(r);
        for (int64_t j = 0; j < m; ++j) _mm512_storeu_ps(dst + (ow0 + j) * cp + co0, r[j]);
      }
    }
    std::fill(dst + g.out_w * cp, dst + row_len, 0.f);
  }
  // Output-channel groups of at most kVectors vectors; row blocks of near-equal size within a group.
  const int64_t n_groups = (n_vec + kVectors - 1) / kVectors;
  // Chunks: slabs of whole output planes of about 2048 voxels; the slab size depends only on the shapes, and the
  // chunk partial sums are added in chunk order, so the result does not depend on the thread count.
  const int64_t slab = std::clamp<int64_t>((2048 + OHW - 1) / OHW, 1, g.out_d);
  const int64_t per_image = (g.out_d + slab - 1) / slab, n_chunks = g.batch * per_image;
  const int64_t part_n = n_rows * 3 * cp;  // per chunk: [ci*27 + tap][cp]
  // Every element of every chunk's partial is written by exactly one tile, so the buffer needs no clearing.
  float* partial = kept_buffer(static_cast<size_t>(n_chunks * part_n), 1);
#pragma omp parallel for schedule(static) if (conv3d_runs_parallel(g))
  for (int64_t c = 0; c < n_chunks; ++c) {
    const int64_t n = c / per_image, od0 = (c % per_image) * slab, od1 = std::min(g.out_d, od0 + slab);
    float* part = partial + c * part_n;
    for (int64_t grp = 0; grp < n_groups; ++grp) {
      const int64_t v0 = grp * n_vec / n_groups, nv = (grp + 1) * n_vec / n_groups - v0;
      const int64_t max_rows = kWeightRows[nv - 1], n_blocks = (n_rows + max_rows - 1) / max_rows;
      for (int64_t blk = 0; blk < n_blocks; ++blk) {
        const int64_t r0 = blk * n_rows / n_blocks, r1 = (blk + 1) * n_rows / n_blocks;
        const float* rows[8];
        for (int64_t r = r0; r < r1; ++r) {  // row r = (ci, kd, kh)
          const int64_t ci = r / 9, kd = (r % 9) / 3, kh = r % 3;
          rows[r - r0] = xp + (n * cin + ci) * l.plane + kd * l.hwp + kh * l.wp;
        }
        kWeightTiles[nv - 1][r1 - r0 - 1](rows, gyt + n * g.out_d * g.out_h * row_len + v0 * kLanes, cp, od0, od1,
                                          g.out_h, g.out_w, l.hwp, l.wp, part + r0 * 3 * cp + v0 * kLanes);
      }
    }
  }
  // Chunk sums in chunk order for every element (threads split the elements, not the chunks), transposed into
  // gw [co][ci*27 + tap].
#pragma omp parallel for schedule(static) if (conv3d_runs_parallel(g))
  for (int64_t j = 0; j < cin * 27; ++j) {  // j = ci*27 + tap
    std::vector<float> sum(partial + j * cp, partial + j * cp + cp);
    for (int64_t c = 1; c < n_chunks; ++c) {
      const float* src = partial + c * part_n + j * cp;
      for (int64_t lane = 0; lane < cp; ++lane) sum[lane] += src[lane];
    }
    for (int64_t co = 0; co < cout; ++co) gw[co * cin * 27 + j] = sum[co];
  }
}

#else  // no AVX-512: conv3d.cpp keeps to its Eigen paths

bool conv3d_direct_available() { return false; }
void conv3d_direct_forward(const Conv3dGeometry&, const PaddedLayout&, const float*, const float*, const float*,
                           float*) {
  throw std::logic_error("conv3d_direct_forward: this build has no AVX-512 (check conv3d_direct_available)");
}
void conv3d_direct_backward_weight(const Conv3dGeometry&, const PaddedLayout&, const float*, const float*, float*) {
  throw std::logic_error("conv3d_direct_backward_weight: this build has no AVX-512 (check conv3d_direct_available)");
}

#endif

}  // namespace sfa::nn::kernels
