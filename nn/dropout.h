// Dropout (inverted, as PyTorch: kept elements are scaled by 1/(1 − p) in training, identity in eval).
// The mask comes from the module's own seeded Rng, so a run with the same seed drops the same elements; the Rng
// state is not part of a checkpoint (a resumed run draws a fresh, still deterministic, sequence).
#pragma once
#include <cstdint>

#include "nn/init.h"
#include "nn/module.h"

namespace sfa::nn {

class Dropout : public Module {
 public:
  explicit Dropout(double p = 0.5, uint64_t seed = 0);
  Tensor forward(const Tensor& x);  // not const: draws from the Rng in training mode
  double p;

 private:
  Rng rng_;
};

}  // namespace sfa::nn
