// Test-only helper: run a module in float64 against the float64 PyTorch references.
#pragma once
#include "nn/module.h"

namespace sfa::testing {

// Turns every float32 parameter and buffer of `m` into float64 in place. Modules keep their tensors as members and
// registered handles to the same TensorImpl, so swapping the impl's storage converts both.
inline void module_to_double(const nn::Module& m) {
  auto all = m.named_parameters();
  for (auto& nb : m.named_buffers()) all.push_back(nb);
  for (auto& [name, t] : all) {
    if (t.dtype() != DType::F32) continue;
    const Tensor d = t.detach().to(DType::F64);
    TensorImpl* impl = t.impl();
    impl->storage = d.impl()->storage;
    impl->offset = d.impl()->offset;
    impl->dtype = DType::F64;
  }
}

}  // namespace sfa::testing
