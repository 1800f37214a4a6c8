// Direct stride-1 3D convolution kernels for float on AVX-512, the fast path behind conv3d.h.
//
// Both kernels read a zero-padded copy Xp of the input (layout below), so the inner loops never test borders:
// - forward: one register tile = up to 8 output channels x up to 48 output voxels along one output row, summed
//   over every input channel and kernel tap in registers and written once (no column buffer, no per-tap
//   re-reading of a GEMM accumulator, which is what kept the im2col/GEMM path at a third of peak at 48^3);
// - grad weight (kernel 3): the output gradient is transposed once to channels-last; one register tile = up to 8
//   input rows (ci, kd, kh) x 3 kw taps x 16 output channels (or 4 x 3 x 32, 2 x 3 x 48), fed by broadcasts of
//   the input and a sliding window of gradient vectors, summed over a fixed slab of output planes.
// Every output element is summed in an order fixed by the shapes, so results do not depend on the thread count.
#pragma once
#include <cstdint>

#include "nn/kernels/conv3d.h"

namespace sfa::nn::kernels {

// Xp [N][C][plane]: each channel a Dp x Hp x Wp grid (the input with `padding` zeros on every side), then zeros.
struct PaddedLayout {
  int64_t dp, hp, wp, hwp, plane;  // plane: elements per channel, including the slack read by the last taps
};
PaddedLayout padded_layout(const Conv3dGeometry& g);

// Elements past the last channel of Xp that the direct kernels may read (whole vectors past a row's end).
constexpr int64_t kPaddedTail = 64;

// Below this many multiply-adds a convolution runs on the calling thread: waking the team costs more, badly so
// when other processes share the cores.
inline bool conv3d_runs_parallel(const Conv3dGeometry& g) {
  return g.batch * g.out_spatial() * g.out_channels * g.in_channels * g.kernel_volume() > (int64_t(1) << 22);
}

// Whether this build has the direct kernels (compiled with AVX-512F); without them conv3d.cpp uses Eigen GEMM.
bool conv3d_direct_available();

// y = conv(x, w) + bias for stride 1, any cubic kernel and padding; xp is the padded input (padded_layout(g)).
void conv3d_direct_forward(const Conv3dGeometry& g, const PaddedLayout& l, const float* xp, const float* w,
                           const float* bias, float* y);

// gw = d(loss)/dw for stride 1 and kernel 3 (any padding); overwrites gw.
void conv3d_direct_backward_weight(const Conv3dGeometry& g, const PaddedLayout& l, const float* xp, const float* gy,
                                   float* gw);

}  // namespace sfa::nn::kernels
