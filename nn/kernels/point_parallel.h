// Below this much work (elements touched) a point kernel runs on the calling thread: waking OpenMP threads costs
// more than it saves for the small coarse levels of the network (and a lot when other processes load the cores).
#pragma once
#include <cstdint>

namespace sfa::nn::kernels {

constexpr int64_t kParallelWork = int64_t(1) << 15;

}  // namespace sfa::nn::kernels
