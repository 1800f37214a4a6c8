// 3D max pooling on raw NCDHW buffers (no padding, floor mode as PyTorch's default). The forward records, per
// output, the flat index inside its (n, c) plane of the winning input (the first maximum in scan order, as
// PyTorch); the backward routes each gradient to that voxel. Parallel over (n, c) planes, so overlapping windows
// (kernel > stride) never race and the result does not depend on the thread count.
#pragma once
#include <cstdint>
#include <string>

namespace sfa::nn::kernels {

struct MaxPool3dGeometry {
  int64_t batch = 0, channels = 0;
  int64_t in_d = 0, in_h = 0, in_w = 0;
  int64_t kernel = 2, stride = 2;
  int64_t out_d = 0, out_h = 0, out_w = 0;  // floor((in - k) / s) + 1

  static MaxPool3dGeometry make(const std::string& who, int64_t batch, int64_t channels, int64_t in_d,
                                int64_t in_h, int64_t in_w, int64_t kernel, int64_t stride);
  int64_t in_spatial() const { return in_d * in_h * in_w; }
  int64_t out_spatial() const { return out_d * out_h * out_w; }
};

// argmax has batch*channels*out_spatial entries.
template <typename T>
void max_pool3d_forward(const MaxPool3dGeometry& g, const T* x, T* y, int64_t* argmax);
// Overwrites gx.
template <typename T>
void max_pool3d_backward(const MaxPool3dGeometry& g, const T* gy, const int64_t* argmax, T* gx);

}  // namespace sfa::nn::kernels
