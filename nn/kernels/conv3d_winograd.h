// Winograd F(2x2, 3x3) forward for stride-1 3x3x3 convolutions in float on AVX-512: the (h, w) plane runs
// through Winograd's minimal filtering (16 products per 2x2 outputs instead of 36), the depth axis stays direct.
// 2.25x fewer multiply-adds than the direct kernels; used for the forward and for grad input (the forward of the
// flipped kernel), which at 48^3 would otherwise need more than 90 % of the cores' peak to stay 2x ahead of
// PyTorch's oneDNN.
//
// Per image, a block of whole tile rows (about 48 tiles of 2x2 outputs) and a run of output planes:
//   1. input transform V = B^T d B of each 4x4 input patch, 16 tiles per vector (even/odd columns split with
//      two-source permutes), kept for the 3 input planes an output plane reads (a ring of 3);
//   2. for each of the 16 transform positions, a GEMM M[co][tile] = sum_(ci, kd) U[co][ci][kd] V[ci][tile]
//      (register tile: 8 output channels broadcast x 48 tiles);
//   3. output transform Y = A^T M A, interleaved back into output rows (masked at odd sizes).
// Each output is computed by one fixed sequence of operations whatever the thread count.
#pragma once

#include "nn/kernels/conv3d.h"

namespace sfa::nn::kernels {

// Stride 1, kernel 3 (any padding), and a build with AVX-512.
bool conv3d_winograd_applicable(const Conv3dGeometry& g);

// y = conv(x, w) + bias (bias may be null); requires conv3d_winograd_applicable(g).
void conv3d_winograd_forward(const Conv3dGeometry& g, const float* x, const float* w, const float* bias, float* y);

}  // namespace sfa::nn::kernels
