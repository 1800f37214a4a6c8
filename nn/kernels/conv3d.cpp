#include "nn/kernels/conv3d.h"

#include "nn/kernels/conv3d_direct.h"
#include "nn/kernels/conv3d_winograd.h"
#include "nn/kernels/pad3d.h"
#include "nn/kernels/scratch.h"

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sfa::nn::kernels {

namespace {

template <typename T>
using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;  // column-major
using Outer = Eigen::OuterStride<>;

// Eigen single-threaded for the lifetime of the guard. Inside our OpenMP teams Eigen stays serial by itself, but a
// small problem runs without a team (conv3d_runs_parallel) and Eigen would then thread its GEMM with a different
// blocking, giving results that depend on the thread count. Restores "unset" (0: follow OpenMP) when Eigen had no
// explicit setting, else the previous value.
class EigenSerial {
 public:
  EigenSerial() : prev_(Eigen::nbThreads()) {
#ifdef _OPENMP
    if (prev_ == omp_get_max_threads()) prev_ = 0;
#endif
    Eigen::setNbThreads(1);
  }
  ~EigenSerial() { Eigen::setNbThreads(prev_); }
  EigenSerial(const EigenSerial&) = delete;
  EigenSerial& operator=(const EigenSerial&) = delete;

 private:
  int prev_;
};

// Column buffers of about this many bytes (float) stay in the per-core L2 together with the GEMM's packed panels.
constexpr int64_t kTileBytes = 1 << 20;

// Fills col, row-major [Cin*k^3][cols], with the input values that output positions [p0, p0+cols) of one image
// read (zero where they read padding). Row r = (ci, kd, kh, kw). Walks the tile as runs along the output width.
template <typename T>
void im2col_tile(const Conv3dGeometry& g, const T* x, int64_t p0, int64_t cols, T* col) {
  const int64_t k = g.kernel, s = g.stride, pad = g.padding;
  const int64_t W = g.in_w, H = g.in_h, D = g.in_d, HW = H * W, DHW = g.in_spatial();
  const int64_t OW = g.out_w, OHW = g.out_h * g.out_w;
  int64_t t = 0, p = p0;
  while (t < cols) {
    const int64_t od = p / OHW, oh = (p % OHW) / OW, ow0 = p % OW;
    const int64_t run = std::min(OW - ow0, cols - t);
    for (int64_t ci = 0; ci < g.in_channels; ++ci) {
      for (int64_t kd = 0; kd < k; ++kd) {
        const int64_t id = od * s - pad + kd;
        for (int64_t kh = 0; kh < k; ++kh) {
          const int64_t ih = oh * s - pad + kh;
          const bool row_inside = id >= 0 && id < D && ih >= 0 && ih < H;
          const T* src = row_inside ? x + ci * DHW + id * HW + ih * W : nullptr;
          for (int64_t kw = 0; kw < k; ++kw) {
            T* dst = col + (((ci * k + kd) * k + kh) * k + kw) * cols + t;
            if (!row_inside) {
              std::fill(dst, dst + run, T(0));
            } else if (s == 1) {
              // iw = ow0 + j - pad + kw is contiguous: zeros, a copy, zeros.
              const int64_t off = ow0 - pad + kw;
              const int64_t lo = std::clamp<int64_t>(-off, 0, run), hi = std::clamp<int64_t>(W - off, lo, run);
              std::fill(dst, dst + lo, T(0));
              std::copy(src + off + lo, src + off + hi, dst + lo);
              std::fill(dst + hi, dst + run, T(0));
            } else {
              for (int64_t j = 0; j < run; ++j) {
                const int64_t iw = (ow0 + j) * s - pad + kw;
                dst[j] = (iw >= 0 && iw < W) ? src[iw] : T(0);
              }
            }
          }
        }
      }
    }
    t += run;
    p += run;
  }
}

// Transposed gather: fills col, row-major [Cout*k^3][cols], for input positions [q0, q0+cols) of one image with the
// output gradients each input voxel fed: row r = (co, kd, kh, kw) holds gy[co, od, oh, ow] where
// id = od*s - pad + kd (and likewise h, w), zero where no such output exists.
template <typename T>
void col_gather_tile(const Conv3dGeometry& g, const T* gy, int64_t q0, int64_t cols, T* col) {
  const int64_t k = g.kernel, s = g.stride, pad = g.padding;
  const int64_t W = g.in_w, HW = g.in_h * g.in_w;
  const int64_t OD = g.out_d, OH = g.out_h, OW = g.out_w, OHW = OH * OW, ODHW = g.out_spatial();
  // Output index along one axis fed by input index i through kernel tap kk, or -1.
  auto source = [&](int64_t i, int64_t kk, int64_t n_out) -> int64_t {
    const int64_t a = i + pad - kk;
    if (a < 0 || a % s != 0) return -1;
    return a / s < n_out ? a / s : -1;
  };
  int64_t t = 0, q = q0;
  while (t < cols) {
    const int64_t id = q / HW, ih = (q % HW) / W, iw0 = q % W;
    const int64_t run = std::min(W - iw0, cols - t);
    for (int64_t co = 0; co < g.out_channels; ++co) {
      for (int64_t kd = 0; kd < k; ++kd) {
        const int64_t od = source(id, kd, OD);
        for (int64_t kh = 0; kh < k; ++kh) {
          const int64_t oh = source(ih, kh, OH);
          const T* src = (od >= 0 && oh >= 0) ? gy + co * ODHW + od * OHW + oh * OW : nullptr;
          for (int64_t kw = 0; kw < k; ++kw) {
            T* dst = col + (((co * k + kd) * k + kh) * k + kw) * cols + t;
            if (od < 0 || oh < 0) {
              std::fill(dst, dst + run, T(0));
            } else if (s == 1) {
              const int64_t off = iw0 + pad - kw;  // ow = iw0 + j + pad - kw
              const int64_t lo = std::clamp<int64_t>(-off, 0, run), hi = std::clamp<int64_t>(OW - off, lo, run);
              std::fill(dst, dst + lo, T(0));
              std::copy(src + off + lo, src + off + hi, dst + lo);
              std::fill(dst + hi, dst + run, T(0));
            } else {
              for (int64_t j = 0; j < run; ++j) {
                const int64_t ow = source(iw0 + j, kw, OW);
                dst[j] = ow >= 0 ? src[ow] : T(0);
              }
            }
          }
        }
      }
    }
    t += run;
    q += run;
  }
}

// Scratch kept per calling thread (scratch.h). Slots: 0 = im2col / GEMM tile (per OpenMP thread), 1 = padded
// input, 2 = extended gy (at 96^3 x 32 channels about 120 MB each for slots 1 and 2).
struct Conv3dScratch;
template <typename T>
T* thread_scratch(size_t n, int slot = 0) {
  return thread_buffer<Conv3dScratch, T, 3>(n, slot);
}

}  // namespace

int64_t conv3d_tile_columns(int64_t rows) {
  const int64_t cols = kTileBytes / (static_cast<int64_t>(sizeof(float)) * std::max<int64_t>(rows, 1));
  return std::clamp<int64_t>(cols / 16 * 16, 64, 8192);
}

Conv3dGeometry Conv3dGeometry::make(const std::string& who, int64_t batch, int64_t in_channels,
                                    int64_t out_channels, int64_t in_d, int64_t in_h, int64_t in_w, int64_t kernel,
                                    int64_t stride, int64_t padding) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(who + ": " + what); };
  if (batch < 1 || in_channels < 1 || out_channels < 1) fail("batch and channel counts must be positive");
  if (kernel < 1 || stride < 1 || padding < 0) fail("kernel and stride must be >= 1 and padding >= 0");
  Conv3dGeometry g;
  g.batch = batch;
  g.in_channels = in_channels;
  g.out_channels = out_channels;
  g.in_d = in_d;
  g.in_h = in_h;
  g.in_w = in_w;
  g.kernel = kernel;
  g.stride = stride;
  g.padding = padding;
  auto out = [&](int64_t n) { return (n + 2 * padding - kernel) / stride + 1; };
  if (in_d + 2 * padding < kernel || in_h + 2 * padding < kernel || in_w + 2 * padding < kernel)
    fail("input " + std::to_string(in_d) + "x" + std::to_string(in_h) + "x" + std::to_string(in_w) +
         " (padded by " + std::to_string(padding) + ") is smaller than the kernel " + std::to_string(kernel));
  g.out_d = out(in_d);
  g.out_h = out(in_h);
  g.out_w = out(in_w);
  return g;
}

namespace {

// ---- im2col path (any stride) ----

template <typename T>
void im2col_forward(const Conv3dGeometry& g, const T* x, const T* w, const T* bias, T* y) {
  const int64_t rows = g.in_channels * g.kernel_volume(), OS = g.out_spatial();
  const int64_t tile = conv3d_tile_columns(rows);
  const int64_t tiles_per_image = (OS + tile - 1) / tile, n_tiles = g.batch * tiles_per_image;
  const Eigen::Map<const ColMat<T>> wt(w, rows, g.out_channels);  // w[co][r] read as column-major rows x Cout
#pragma omp parallel if (conv3d_runs_parallel(g))
  {
    T* col = thread_scratch<T>(static_cast<size_t>(rows * tile));
#pragma omp for schedule(dynamic, 1)
    for (int64_t it = 0; it < n_tiles; ++it) {
      const int64_t n = it / tiles_per_image, p0 = (it % tiles_per_image) * tile, cols = std::min(tile, OS - p0);
      im2col_tile(g, x + n * g.in_channels * g.in_spatial(), p0, cols, col);
      // y^T[cols x Cout] (leading dim OS) = col^T[cols x rows] * w^T[rows x Cout]. Eigen runs single-threaded
      // here: it does not nest inside an active OpenMP team, and the tile never depends on the thread count.
      Eigen::Map<ColMat<T>, 0, Outer> yt(y + n * g.out_channels * OS + p0, cols, g.out_channels, Outer(OS));
      const Eigen::Map<const ColMat<T>> colt(col, cols, rows);
      yt.noalias() = colt * wt;
      if (bias)
        for (int64_t co = 0; co < g.out_channels; ++co) yt.col(co).array() += bias[co];
    }
  }
}

template <typename T>
void gather_backward_input(const Conv3dGeometry& g, const T* gy, const T* w, T* gx) {
  const int64_t kv = g.kernel_volume(), rows = g.out_channels * kv, IS = g.in_spatial();
  // wg[ci][co*kv + k] = w[co][ci][k]: read as column-major rows x Cin.
  std::vector<T> wg(static_cast<size_t>(g.weight_numel()));
  for (int64_t co = 0; co < g.out_channels; ++co)
    for (int64_t ci = 0; ci < g.in_channels; ++ci)
      for (int64_t k = 0; k < kv; ++k) wg[(ci * g.out_channels + co) * kv + k] = w[(co * g.in_channels + ci) * kv + k];
  const Eigen::Map<const ColMat<T>> wgm(wg.data(), rows, g.in_channels);
  const int64_t tile = conv3d_tile_columns(rows);
  const int64_t tiles_per_image = (IS + tile - 1) / tile, n_tiles = g.batch * tiles_per_image;
#pragma omp parallel if (conv3d_runs_parallel(g))
  {
    T* col = thread_scratch<T>(static_cast<size_t>(rows * tile));
#pragma omp for schedule(dynamic, 1)
    for (int64_t it = 0; it < n_tiles; ++it) {
      const int64_t n = it / tiles_per_image, q0 = (it % tiles_per_image) * tile, cols = std::min(tile, IS - q0);
      col_gather_tile(g, gy + n * g.out_channels * g.out_spatial(), q0, cols, col);
      Eigen::Map<ColMat<T>, 0, Outer> gxt(gx + n * g.in_channels * IS + q0, cols, g.in_channels, Outer(IS));
      const Eigen::Map<const ColMat<T>> colt(col, cols, rows);
      gxt.noalias() = colt * wgm;
    }
  }
}

// Non-overlapping windows (kernel == stride, no padding: the adjoint of ConvTranspose3d(k 2, s 2)): every input
// voxel is read by at most one output voxel and one tap, so the input gradient is one GEMM per tile of outputs,
// G[(ci, tap)][o] = sum_co w[co][(ci, tap)] gy[co][o], scattered to gx[ci][o*s + tap] (each voxel written once).
// The general gather path would multiply k^3 - 1 zero columns for every useful one here. Voxels past the last
// window (input sizes not divisible by s) get zero.
template <typename T>
void patch_backward_input(const Conv3dGeometry& g, const T* gy, const T* w, T* gx) {
  const int64_t k = g.kernel, kv = g.kernel_volume(), rows = g.in_channels * kv, OS = g.out_spatial();
  const int64_t IS = g.in_spatial(), HW = g.in_h * g.in_w, OHW = g.out_h * g.out_w;
  if (g.out_d * k != g.in_d || g.out_h * k != g.in_h || g.out_w * k != g.in_w)
    std::fill(gx, gx + g.batch * g.in_channels * IS, T(0));
  const Eigen::Map<const ColMat<T>> wm(w, rows, g.out_channels);  // w[co][r] read as column-major rows x Cout
  const int64_t tile = conv3d_tile_columns(rows);
  const int64_t tiles_per_image = (OS + tile - 1) / tile, n_tiles = g.batch * tiles_per_image;
#pragma omp parallel if (conv3d_runs_parallel(g))
  {
    T* col = thread_scratch<T>(static_cast<size_t>(rows * tile));
#pragma omp for schedule(static)
    for (int64_t it = 0; it < n_tiles; ++it) {
      const int64_t n = it / tiles_per_image, o0 = (it % tiles_per_image) * tile, cols = std::min(tile, OS - o0);
      // col^T [cols x rows] = gy_tile^T [cols x Cout] * w [Cout x rows]: col is row-major [rows][cols].
      const Eigen::Map<const ColMat<T>, 0, Outer> gyt(gy + n * g.out_channels * OS + o0, cols, g.out_channels,
                                                      Outer(OS));
      Eigen::Map<ColMat<T>> colt(col, cols, rows);
      colt.noalias() = gyt * wm.transpose();
      T* gxn = gx + n * g.in_channels * IS;
      for (int64_t r = 0; r < rows; ++r) {
        const int64_t ci = r / kv, kd = (r % kv) / (k * k), kh = (r % (k * k)) / k, kw = r % k;
        const T* src = col + r * cols;
        for (int64_t t = 0; t < cols;) {  // runs along an output row: gx[.., (ow0 + j) * k + kw] = src[t + j]
          const int64_t o = o0 + t, od = o / OHW, oh = (o % OHW) / g.out_w, ow0 = o % g.out_w;
          const int64_t run = std::min(g.out_w - ow0, cols - t);
          T* dst = gxn + ci * IS + (od * k + kd) * HW + (oh * k + kh) * g.in_w + ow0 * k + kw;
          for (int64_t j = 0; j < run; ++j) dst[j * k] = src[t + j];
          t += run;
        }
      }
    }
  }
}

template <typename T>
void im2col_backward_weight(const Conv3dGeometry& g, const T* x, const T* gy, T* gw) {
  const int64_t rows = g.in_channels * g.kernel_volume(), OS = g.out_spatial(), wn = g.weight_numel();
  const int64_t tile = conv3d_tile_columns(rows);
  const int64_t tiles_per_image = (OS + tile - 1) / tile, n_tiles = g.batch * tiles_per_image;
  // A fixed number of chunks (from the shape only) bounds the partial buffers and fixes the summation order.
  const int64_t n_chunks = std::min<int64_t>(n_tiles, 32);
  std::vector<T> partial(static_cast<size_t>(n_chunks * wn));
#pragma omp parallel if (conv3d_runs_parallel(g))
  {
    T* col = thread_scratch<T>(static_cast<size_t>(rows * tile));
#pragma omp for schedule(dynamic, 1)
    for (int64_t c = 0; c < n_chunks; ++c) {
      Eigen::Map<ColMat<T>> acc(partial.data() + c * wn, rows, g.out_channels);  // gw^T, column-major
      acc.setZero();
      for (int64_t it = c * n_tiles / n_chunks; it < (c + 1) * n_tiles / n_chunks; ++it) {
        const int64_t n = it / tiles_per_image, p0 = (it % tiles_per_image) * tile, cols = std::min(tile, OS - p0);
        im2col_tile(g, x + n * g.in_channels * g.in_spatial(), p0, cols, col);
        const Eigen::Map<const ColMat<T>> colt(col, cols, rows);
        const Eigen::Map<const ColMat<T>, 0, Outer> gyt(gy + n * g.out_channels * OS + p0, cols, g.out_channels,
                                                        Outer(OS));
        acc.noalias() += colt.transpose() * gyt;
      }
    }
  }
  std::copy(partial.begin(), partial.begin() + wn, gw);
  for (int64_t c = 1; c < n_chunks; ++c) {
    const T* src = partial.data() + c * wn;
    for (int64_t i = 0; i < wn; ++i) gw[i] += src[i];
  }
}

// ---- implicit-GEMM path (stride 1) ----
// With the input zero-padded once into Xp [Cin][Dp][Hp][Wp] (+ slack), the output at "extended" index
// q = od*Hp*Wp + oh*Wp + ow reads Xp[ci][q + kd*Hp*Wp + kh*Wp + kw]: for one kernel tap the T x Cin block of
// inputs of a tile of q is a strided view of Xp, so y_tile += view_tap * w_tap is a plain GEMM with no column
// buffer at all. Positions with oh >= OH or ow >= OW are junk (computed, then dropped): (Hp*Wp)/(OH*OW) extra
// work, 4% at 96^3 and 9% at 48^3, against the im2col copy they save.

// Xp for all images: [N][C][plane] (pad3d.h), in slot 1 of the calling thread's scratch.
template <typename T>
const T* pad_input(const Conv3dGeometry& g, const PaddedLayout& l, const T* x) {
  T* xp = thread_scratch<T>(static_cast<size_t>(g.batch * g.in_channels * l.plane + kPaddedTail), 1);
  pad_volumes(g, l.dp, l.hp, l.wp, l.plane, kPaddedTail, x, xp);
  return xp;
}

// Positions per implicit-GEMM tile: keeps the T x Cout accumulator around 128 KB.
int64_t implicit_tile(int64_t out_channels) {
  return std::clamp<int64_t>(32768 / std::max<int64_t>(out_channels, 1) / 16 * 16, 256, 2048);
}

// w [Cout][Cin][taps] -> per tap a column-major Cin x Cout block: wk[(tap*Cout + co)*Cin + ci].
template <typename T>
std::vector<T> weight_per_tap(const Conv3dGeometry& g, const T* w) {
  const int64_t kv = g.kernel_volume(), cin = g.in_channels, cout = g.out_channels;
  std::vector<T> wk(static_cast<size_t>(g.weight_numel()));
  for (int64_t co = 0; co < cout; ++co)
    for (int64_t ci = 0; ci < cin; ++ci)
      for (int64_t t = 0; t < kv; ++t) wk[(t * cout + co) * cin + ci] = w[(co * cin + ci) * kv + t];
  return wk;
}

template <typename T>
void implicit_forward(const Conv3dGeometry& g, const T* x, const T* w, const T* bias, T* y) {
  if constexpr (std::is_same_v<T, float>) {
    if (conv3d_winograd_applicable(g)) return conv3d_winograd_forward(g, x, w, bias, y);
  }
  const PaddedLayout l = padded_layout(g);
  const T* xp = pad_input(g, l, x);
  if constexpr (std::is_same_v<T, float>) {
    if (conv3d_direct_available()) return conv3d_direct_forward(g, l, xp, w, bias, y);
  }
  const std::vector<T> wk = weight_per_tap(g, w);
  const int64_t k = g.kernel, cin = g.in_channels, cout = g.out_channels;
  const int64_t OHW = g.out_h * g.out_w, OS = g.out_spatial();
  const int64_t QS = g.out_d * l.hwp, tile = implicit_tile(cout);
  const int64_t tiles_per_image = (QS + tile - 1) / tile, n_tiles = g.batch * tiles_per_image;
#pragma omp parallel if (conv3d_runs_parallel(g))
  {
    T* acc = thread_scratch<T>(static_cast<size_t>(tile * cout));
#pragma omp for schedule(dynamic, 1)
    for (int64_t it = 0; it < n_tiles; ++it) {
      const int64_t n = it / tiles_per_image, q0 = (it % tiles_per_image) * tile, cols = std::min(tile, QS - q0);
      const T* xn = xp + n * cin * l.plane;
      Eigen::Map<ColMat<T>> yt(acc, cols, cout);
      for (int64_t kd = 0; kd < k; ++kd)
        for (int64_t kh = 0; kh < k; ++kh)
          for (int64_t kw = 0; kw < k; ++kw) {
            const int64_t tap = (kd * k + kh) * k + kw;
            const Eigen::Map<const ColMat<T>, 0, Outer> a(xn + kd * l.hwp + kh * l.wp + kw + q0, cols, cin,
                                                          Outer(l.plane));
            const Eigen::Map<const ColMat<T>> b(wk.data() + tap * cin * cout, cin, cout);
            if (tap == 0)
              yt.noalias() = a * b;
            else
              yt.noalias() += a * b;
          }
      // Keep the valid positions, run by run along the padded width.
      for (int64_t t = 0; t < cols;) {
        const int64_t q = q0 + t, od = q / l.hwp, oh = (q % l.hwp) / l.wp, ow = q % l.wp;
        const int64_t run = std::min(l.wp - ow, cols - t);
        if (oh < g.out_h && ow < g.out_w) {
          const int64_t m = std::min(run, g.out_w - ow);
          for (int64_t co = 0; co < cout; ++co) {
            T* dst = y + (n * cout + co) * OS + od * OHW + oh * g.out_w + ow;
            const T* src = acc + co * cols + t;
            const T b = bias ? bias[co] : T(0);
            for (int64_t j = 0; j < m; ++j) dst[j] = src[j] + b;
          }
        }
        t += run;
      }
    }
  }
}

// gw[co][ci][tap] = sum_q Xp[ci][q + off(tap)] * gy_ext[co][q], with gy_ext = gy on the extended grid (zero at the
// junk positions). Fixed chunks of tiles hold partial sums, added in chunk order.
template <typename T>
void implicit_backward_weight(const Conv3dGeometry& g, const T* x, const T* gy, T* gw) {
  const PaddedLayout l = padded_layout(g);
  const T* xp = pad_input(g, l, x);
  if constexpr (std::is_same_v<T, float>) {
    if (conv3d_direct_available() && g.kernel == 3) return conv3d_direct_backward_weight(g, l, xp, gy, gw);
  }
  const int64_t k = g.kernel, kv = g.kernel_volume(), cin = g.in_channels, cout = g.out_channels;
  const int64_t OHW = g.out_h * g.out_w, OS = g.out_spatial(), QS = g.out_d * l.hwp;
  T* gy_ext = thread_scratch<T>(static_cast<size_t>(g.batch * cout * QS), 2);
#pragma omp parallel for schedule(static) if (conv3d_runs_parallel(g))
  for (int64_t nc = 0; nc < g.batch * cout; ++nc)
    for (int64_t od = 0; od < g.out_d; ++od) {
      T* slice = gy_ext + nc * QS + od * l.hwp;
      for (int64_t oh = 0; oh < l.hp; ++oh) {
        T* row = slice + oh * l.wp;
        if (oh >= g.out_h) {
          std::fill(row, row + l.wp, T(0));
          continue;
        }
        const T* src = gy + nc * OS + od * OHW + oh * g.out_w;
        std::copy(src, src + g.out_w, row);
        std::fill(row + g.out_w, row + l.wp, T(0));
      }
    }
  const int64_t tile = implicit_tile(cout);
  const int64_t tiles_per_image = (QS + tile - 1) / tile, n_tiles = g.batch * tiles_per_image;
  const int64_t n_chunks = std::min<int64_t>(n_tiles, 32), wn = g.weight_numel();
  std::vector<T> partial(static_cast<size_t>(n_chunks * wn));  // per chunk: per tap a Cin x Cout block
#pragma omp parallel for schedule(dynamic, 1) if (conv3d_runs_parallel(g))
  for (int64_t c = 0; c < n_chunks; ++c) {
    T* part = partial.data() + c * wn;
    std::fill(part, part + wn, T(0));
    for (int64_t it = c * n_tiles / n_chunks; it < (c + 1) * n_tiles / n_chunks; ++it) {
      const int64_t n = it / tiles_per_image, q0 = (it % tiles_per_image) * tile, cols = std::min(tile, QS - q0);
      const T* xn = xp + n * cin * l.plane;
      const Eigen::Map<const ColMat<T>, 0, Outer> gyt(gy_ext + n * cout * QS + q0, cols, cout, Outer(QS));
      for (int64_t kd = 0; kd < k; ++kd)
        for (int64_t kh = 0; kh < k; ++kh)
          for (int64_t kw = 0; kw < k; ++kw) {
            const int64_t tap = (kd * k + kh) * k + kw;
            const Eigen::Map<const ColMat<T>, 0, Outer> a(xn + kd * l.hwp + kh * l.wp + kw + q0, cols, cin,
                                                          Outer(l.plane));
            Eigen::Map<ColMat<T>> acc(part + tap * cin * cout, cin, cout);
            acc.noalias() += a.transpose() * gyt;
          }
    }
  }
  for (int64_t co = 0; co < cout; ++co)
    for (int64_t ci = 0; ci < cin; ++ci)
      for (int64_t t = 0; t < kv; ++t) {
        T sum = T(0);
        for (int64_t c = 0; c < n_chunks; ++c) sum += partial[c * wn + (t * cout + co) * cin + ci];
        gw[(co * cin + ci) * kv + t] = sum;
      }
}

template <typename T>
void bias_gradient(const Conv3dGeometry& g, const T* gy, T* gb) {
  const int64_t OS = g.out_spatial();
#pragma omp parallel for schedule(static) if (conv3d_runs_parallel(g))
  for (int64_t co = 0; co < g.out_channels; ++co) {
    // double: a 96^3 sum in float would lose digits. Eight interleaved partial sums (p mod 8) break the add
    // latency chain, which made a single running sum as slow as the whole grad-weight product at 48^3.
    double lane[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int64_t n = 0; n < g.batch; ++n) {
      const T* src = gy + (n * g.out_channels + co) * OS;
      int64_t p = 0;
      for (; p + 8 <= OS; p += 8)
        for (int j = 0; j < 8; ++j) lane[j] += static_cast<double>(src[p + j]);
      for (; p < OS; ++p) lane[p % 8] += static_cast<double>(src[p]);
    }
    gb[co] = static_cast<T>(((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7])));
  }
}

}  // namespace

template <typename T>
void conv3d_forward(const Conv3dGeometry& g, const T* x, const T* w, const T* bias, T* y) {
  EigenSerial serial;
  if (g.stride == 1)
    implicit_forward(g, x, w, bias, y);
  else
    im2col_forward(g, x, w, bias, y);
}

template <typename T>
void conv3d_backward_input(const Conv3dGeometry& g, const T* gy, const T* w, T* gx) {
  EigenSerial serial;
  if (g.stride == 1 && g.padding <= g.kernel - 1) {
    // Stride 1: the input gradient is the convolution of gy, padded by k-1-p, with the kernel flipped on all
    // three axes and its channel dims swapped.
    const auto gt = Conv3dGeometry::make("conv3d backward", g.batch, g.out_channels, g.in_channels, g.out_d, g.out_h,
                                         g.out_w, g.kernel, 1, g.kernel - 1 - g.padding);
    const int64_t kv = g.kernel_volume();
    std::vector<T> wf(static_cast<size_t>(g.weight_numel()));
    for (int64_t co = 0; co < g.out_channels; ++co)
      for (int64_t ci = 0; ci < g.in_channels; ++ci)
        for (int64_t t = 0; t < kv; ++t)
          wf[(ci * g.out_channels + co) * kv + (kv - 1 - t)] = w[(co * g.in_channels + ci) * kv + t];
    implicit_forward<T>(gt, gy, wf.data(), nullptr, gx);
  } else if (g.kernel == g.stride && g.padding == 0) {
    patch_backward_input(g, gy, w, gx);
  } else {
    gather_backward_input(g, gy, w, gx);
  }
}

template <typename T>
void conv3d_backward_weight(const Conv3dGeometry& g, const T* x, const T* gy, T* gw, T* gb) {
  EigenSerial serial;
  if (g.stride == 1)
    implicit_backward_weight(g, x, gy, gw);
  else
    im2col_backward_weight(g, x, gy, gw);
  if (gb) bias_gradient(g, gy, gb);
}

#define SFA_CONV3D_INSTANTIATE(T)                                                                   \
  template void conv3d_forward<T>(const Conv3dGeometry&, const T*, const T*, const T*, T*);         \
  template void conv3d_backward_input<T>(const Conv3dGeometry&, const T*, const T*, T*);            \
  template void conv3d_backward_weight<T>(const Conv3dGeometry&, const T*, const T*, T*, T*);
SFA_CONV3D_INSTANTIATE(float)
SFA_CONV3D_INSTANTIATE(double)
#undef SFA_CONV3D_INSTANTIATE

}  // namespace sfa::nn::kernels
