#include "nn/kernels/conv3d_winograd.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "nn/kernels/conv3d_direct.h"  // conv3d_runs_parallel
#include "nn/kernels/pad3d.h"
#include "nn/kernels/scratch.h"

#if defined(__AVX512F__)
#include "nn/kernels/simd.h"
#endif

namespace sfa::nn::kernels {

#if defined(__AVX512F__)

bool conv3d_winograd_applicable(const Conv3dGeometry& g) { return g.stride == 1 && g.kernel == 3; }

namespace {

using simd::kLanes;
using simd::lanes_mask;
constexpr int64_t kPanel = 8;      // output channels per GEMM register tile (broadcast)
constexpr int64_t kVectors = 3;    // tile vectors per GEMM register tile
constexpr int64_t kBlockTiles = 48;
constexpr int64_t kSlack = 64;     // floats after every buffer that whole-vector loads may read


// Geometry of the tiling: TH x TW tiles of 2x2 outputs per plane; the padded input Xq [N][C][Dp][Hq][Wq] covers
// every tile's 4x4 patch (one zero row / column more than the padding when an output size is odd).
struct Tiling {
  int64_t th, tw, dp, hq, wq, plane;  // plane = Dp * Hq * Wq
  int64_t rows_per_block, n_blocks, od_chunk, n_od_chunks;
};

Tiling make_tiling(const Conv3dGeometry& g) {
  Tiling t;
  t.th = (g.out_h + 1) / 2;
  t.tw = (g.out_w + 1) / 2;
  t.dp = g.in_d + 2 * g.padding;
  t.hq = 2 * t.th + 2;
  t.wq = 2 * t.tw + 2;
  t.plane = t.dp * t.hq * t.wq;
  t.rows_per_block = std::max<int64_t>(1, kBlockTiles / t.tw);
  t.n_blocks = (t.th + t.rows_per_block - 1) / t.rows_per_block;
  // Enough work items for the threads even on small grids (from the shape only: results never depend on it).
  t.n_od_chunks = std::clamp<int64_t>((8 + g.batch * t.n_blocks - 1) / (g.batch * t.n_blocks), 1, g.out_d);
  t.od_chunk = (g.out_d + t.n_od_chunks - 1) / t.n_od_chunks;
  t.n_od_chunks = (g.out_d + t.od_chunk - 1) / t.od_chunk;
  return t;
}

// Buffers kept by the calling thread between calls (scratch.h). Slot 0: the padded input (caller's thread);
// slots 1, 2: the per-worker transformed input ring and GEMM output.
struct WinogradScratch;
float* kept(size_t n, int slot) { return thread_buffer<WinogradScratch, float, 3>(n, slot); }

const float* pad_input(const Conv3dGeometry& g, const Tiling& t, const float* x) {
  float* xq = kept(static_cast<size_t>(g.batch * g.in_channels * t.plane + kSlack), 0);
  pad_volumes(g, t.dp, t.hq, t.wq, t.plane, kSlack, x, xq);
  return xq;
}

// U[j = 4a + b] = (G g G^T)[a][b] for every 3x3 (kh, kw) slice g of the kernel, packed per output-channel panel
// as [j][ci][kd][mr] at panel offset c0 * 16 * Cin * 3.
std::vector<float> transform_weights(const Conv3dGeometry& g, const float* w, const std::vector<int64_t>& c0) {
  static const float G[4][3] = {{1, 0, 0}, {0.5f, 0.5f, 0.5f}, {0.5f, -0.5f, 0.5f}, {0, 0, 1}};
  const int64_t cin = g.in_channels, n_panels = static_cast<int64_t>(c0.size()) - 1;
  std::vector<float> u(static_cast<size_t>(g.out_channels * 16 * cin * 3));
  for (int64_t p = 0; p < n_panels; ++p) {
    const int64_t mr = c0[p + 1] - c0[p];
    float* dst = u.data() + c0[p] * 16 * cin * 3;
    for (int64_t m = 0; m < mr; ++m)
      for (int64_t ci = 0; ci < cin; ++ci)
        for (int64_t kd = 0; kd < 3; ++kd) {
          const float* k = w + (((c0[p] + m) * cin + ci) * 3 + kd) * 9;  // k[kh * 3 + kw]
          float gk[4][3];  // G g
          for (int a = 0; a < 4; ++a)
            for (int j = 0; j < 3; ++j) gk[a][j] = G[a][0] * k[j] + G[a][1] * k[3 + j] + G[a][2] * k[6 + j];
          for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b)
              dst[(((a * 4 + b) * cin + ci) * 3 + kd) * mr + m] =
                  gk[a][0] * G[b][0] + gk[a][1] * G[b][1] + gk[a][2] * G[b][2];
        }
  }
  return u;
}

// The 16 transformed values of one input plane for tile rows [th0, th1) into v[j][ci][q] (q = tile index within
// the block, ci stride `q_stride`, j stride `j_stride`). xc: the plane of channel 0 in Xq.
void transform_input_plane(const Tiling& t, int64_t cin, const float* xc, int64_t th0, int64_t th1, float* v,
                           int64_t q_stride, int64_t j_stride) {
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  for (int64_t ci = 0; ci < cin; ++ci) {
    const float* plane = xc + ci * t.plane;
    for (int64_t th = th0; th < th1; ++th)
      for (int64_t tw0 = 0; tw0 < t.tw; tw0 += kLanes) {
        const __mmask16 mask = lanes_mask(t.tw - tw0);
        __m512 d[4][4];  // rows y, transformed columns b
        for (int y = 0; y < 4; ++y) {
          const float* r = plane + (2 * th + y) * t.wq + 2 * tw0;
          const __m512 l0 = _mm512_loadu_ps(r), l1 = _mm512_loadu_ps(r + 16);
          const __m512 s0 = _mm512_loadu_ps(r + 2), s1 = _mm512_loadu_ps(r + 18);
          const __m512 c0 = _mm512_permutex2var_ps(l0, even, l1), c1 = _mm512_permutex2var_ps(l0, odd, l1);
          const __m512 c2 = _mm512_permutex2var_ps(s0, even, s1), c3 = _mm512_permutex2var_ps(s0, odd, s1);
          d[y][0] = _mm512_sub_ps(c0, c2);
          d[y][1] = _mm512_add_ps(c1, c2);
          d[y][2] = _mm512_sub_ps(c2, c1);
          d[y][3] = _mm512_sub_ps(c1, c3);
        }
        float* dst = v + ci * q_stride + (th - th0) * t.tw + tw0;
        for (int b = 0; b < 4; ++b) {
          _mm512_mask_storeu_ps(dst + (0 * 4 + b) * j_stride, mask, _mm512_sub_ps(d[0][b], d[2][b]));
          _mm512_mask_storeu_ps(dst + (1 * 4 + b) * j_stride, mask, _mm512_add_ps(d[1][b], d[2][b]));
          _mm512_mask_storeu_ps(dst + (2 * 4 + b) * j_stride, mask, _mm512_sub_ps(d[2][b], d[1][b]));
          _mm512_mask_storeu_ps(dst + (3 * 4 + b) * j_stride, mask, _mm512_sub_ps(d[1][b], d[3][b]));
        }
      }
  }
}

// m[c][q] = sum over ci, kd of u[ci][kd][c] * v_kd[ci][q] for MR channels x NV tile vectors (masked store of the
// last vector); v_kd = the ring slot of input plane od + kd.
template <int MR, int NV>
void gemm_tile(int64_t cin, const float* const* vk, int64_t q_stride, const float* u, float* m, int64_t m_stride,
               __mmask16 last) {
  __m512 acc[MR][NV];
#pragma GCC unroll 8
  for (int c = 0; c < MR; ++c)
#pragma GCC unroll 3
    for (int j = 0; j < NV; ++j) acc[c][j] = _mm512_setzero_ps();
  for (int64_t ci = 0; ci < cin; ++ci) {
#pragma GCC unroll 3
    for (int kd = 0; kd < 3; ++kd, u += MR) simd::broadcast_fma(acc, vk[kd] + ci * q_stride, u);
  }
  simd::store_tile(acc, m, m_stride, last);
}

using GemmTile = void (*)(int64_t, const float* const*, int64_t, const float*, float*, int64_t, __mmask16);
#define SFA_TILES(MR) {&gemm_tile<MR, 1>, &gemm_tile<MR, 2>, &gemm_tile<MR, 3>}
const GemmTile kGemmTiles[kPanel][kVectors] = {SFA_TILES(1), SFA_TILES(2), SFA_TILES(3), SFA_TILES(4),
                                               SFA_TILES(5), SFA_TILES(6), SFA_TILES(7), SFA_TILES(8)};
#undef SFA_TILES

// Y = A^T M A for every tile of rows [th0, th1) and every output channel, plus bias, into output plane od.
// m[j][co][q] (co stride m_stride, j stride j_stride); y_plane: output channel 0 at plane od.
void transform_output_plane(const Conv3dGeometry& g, const Tiling& t, int64_t th0, int64_t th1, const float* m,
                            int64_t m_stride, int64_t j_stride, const float* bias, float* y_plane) {
  const __m512i lo_idx = _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const __m512i hi_idx = _mm512_setr_epi32(8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31);
  const int64_t OS = g.out_spatial();
  for (int64_t co = 0; co < g.out_channels; ++co) {
    const __m512 b = _mm512_set1_ps(bias ? bias[co] : 0.f);
    for (int64_t th = th0; th < th1; ++th)
      for (int64_t tw0 = 0; tw0 < t.tw; tw0 += kLanes) {
        const float* src = m + co * m_stride + (th - th0) * t.tw + tw0;
        __m512 r[4][2];  // A^T along b for each a
        for (int a = 0; a < 4; ++a) {
          const __m512 m0 = _mm512_loadu_ps(src + (a * 4 + 0) * j_stride);
          const __m512 m1 = _mm512_loadu_ps(src + (a * 4 + 1) * j_stride);
          const __m512 m2 = _mm512_loadu_ps(src + (a * 4 + 2) * j_stride);
          const __m512 m3 = _mm512_loadu_ps(src + (a * 4 + 3) * j_stride);
          r[a][0] = _mm512_add_ps(_mm512_add_ps(m0, m1), m2);
          r[a][1] = _mm512_sub_ps(_mm512_sub_ps(m1, m2), m3);
        }
        const int64_t ow0 = 2 * tw0, cols = std::min<int64_t>(2 * std::min(kLanes, t.tw - tw0), g.out_w - ow0);
        for (int rr = 0; rr < 2; ++rr) {
          const int64_t oh = 2 * th + rr;
          if (oh >= g.out_h) continue;
          __m512 ys[2];
          for (int s = 0; s < 2; ++s)
            ys[s] = rr == 0 ? _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(r[0][s], r[1][s]), r[2][s]), b)
                            : _mm512_add_ps(_mm512_sub_ps(_mm512_sub_ps(r[1][s], r[2][s]), r[3][s]), b);
          float* dst = y_plane + co * OS + oh * g.out_w + ow0;
          _mm512_mask_storeu_ps(dst, lanes_mask(cols), _mm512_permutex2var_ps(ys[0], lo_idx, ys[1]));
          if (cols > kLanes)
            _mm512_mask_storeu_ps(dst + kLanes, lanes_mask(cols - kLanes),
                                  _mm512_permutex2var_ps(ys[0], hi_idx, ys[1]));
        }
      }
  }
}

}  // namespace

void conv3d_winograd_forward(const Conv3dGeometry& g, const float* x, const float* w, const float* bias, float* y) {
  if (!conv3d_winograd_applicable(g))
    throw std::logic_error("conv3d_winograd_forward: needs stride 1 and kernel 3");
  const Tiling t = make_tiling(g);
  const float* xq = pad_input(g, t, x);
  const int64_t cin = g.in_channels, cout = g.out_channels, OS = g.out_spatial(), OHW = g.out_h * g.out_w;
  const int64_t n_panels = (cout + kPanel - 1) / kPanel;
  std::vector<int64_t> c0(n_panels + 1);
  for (int64_t p = 0; p <= n_panels; ++p) c0[p] = p * cout / n_panels;
  const std::vector<float> u = transform_weights(g, w, c0);
  const int64_t q_max = t.rows_per_block * t.tw;  // tiles per block
  const int64_t v_slot = 16 * cin * q_max;        // one ring slot: [j][ci][q]
  const int64_t n_items = g.batch * t.n_blocks * t.n_od_chunks;
#pragma omp parallel if (conv3d_runs_parallel(g))
  {
    float* ring = kept(static_cast<size_t>(3 * v_slot + kSlack), 1);
    float* m = kept(static_cast<size_t>(16 * cout * q_max + kSlack), 2);
#pragma omp for schedule(static)
    for (int64_t item = 0; item < n_items; ++item) {
      const int64_t n = item / (t.n_blocks * t.n_od_chunks), rest = item % (t.n_blocks * t.n_od_chunks);
      const int64_t blk = rest / t.n_od_chunks, chunk = rest % t.n_od_chunks;
      const int64_t th0 = blk * t.rows_per_block, th1 = std::min(t.th, th0 + t.rows_per_block);
      const int64_t q_n = (th1 - th0) * t.tw;
      const int64_t od0 = chunk * t.od_chunk, od1 = std::min(g.out_d, od0 + t.od_chunk);
      const float* xn = xq + n * cin * t.plane;
      auto slot = [&](int64_t z) { return ring + (z % 3) * v_slot; };
      auto transform = [&](int64_t z) {
        transform_input_plane(t, cin, xn + z * t.hq * t.wq, th0, th1, slot(z), q_max, cin * q_max);
      };
      transform(od0);
      transform(od0 + 1);
      for (int64_t od = od0; od < od1; ++od) {
        transform(od + 2);  // input planes od, od + 1 are in the ring already
        for (int64_t j = 0; j < 16; ++j) {
          const float* vk[3] = {slot(od) + j * cin * q_max, slot(od + 1) + j * cin * q_max,
                                slot(od + 2) + j * cin * q_max};
          for (int64_t p = 0; p < n_panels; ++p) {
            const int64_t mr = c0[p + 1] - c0[p];
            const float* up = u.data() + c0[p] * 16 * cin * 3 + j * cin * 3 * mr;
            for (int64_t q0 = 0; q0 < q_n; q0 += kLanes * kVectors) {
              const int64_t cols = std::min(kLanes * kVectors, q_n - q0), nv = (cols + kLanes - 1) / kLanes;
              const float* vq[3] = {vk[0] + q0, vk[1] + q0, vk[2] + q0};
              kGemmTiles[mr - 1][nv - 1](cin, vq, q_max, up, m + (j * cout + c0[p]) * q_max + q0, q_max,
                                         lanes_mask(cols - kLanes * (nv - 1)));
            }
          }
        }
        transform_output_plane(g, t, th0, th1, m, q_max, cout * q_max, bias, y + n * cout * OS + od * OHW);
      }
    }
  }
}

#else  // no AVX-512

bool conv3d_winograd_applicable(const Conv3dGeometry&) { return false; }
void conv3d_winograd_forward(const Conv3dGeometry&, const float*, const float*, const float*, float*) {
  throw std::logic_error("conv3d_winograd_forward: this build has no AVX-512 (check conv3d_winograd_applicable)");
}

#endif

}  // namespace sfa::nn::kernels
