// PyTorch-style parameter initialisation from the seeded core::Rng (SplitMix64 + explicit transforms), so the
// same seed gives the same weights with any compiler or standard library.
#pragma once
#include <cstdint>

#include "core/random.h"
#include "tensor/tensor.h"

namespace sfa::nn {

using core::Rng;

void uniform_(Tensor& t, double lo, double hi, Rng& rng);  // in place, float tensors
void normal_(Tensor& t, double mean, double std, Rng& rng);

// PyTorch's defaults: kaiming_uniform_(a = sqrt(5)) for Linear/Conv weights gives bound 1/sqrt(fan_in);
// the bias is U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
void kaiming_uniform_(Tensor& t, int64_t fan_in, double a, Rng& rng);
void xavier_uniform_(Tensor& t, int64_t fan_in, int64_t fan_out, Rng& rng);

}  // namespace sfa::nn
