#include "nn/linear.h"

#include <cmath>

#include "tensor/ops.h"

namespace sfa::nn {

Linear::Linear(int64_t in, int64_t out, bool with_bias, Rng& rng) : in_features(in), out_features(out) {
  weight = Tensor::empty({out, in});
  kaiming_uniform_(weight, in, std::sqrt(5.0), rng);
  register_parameter("weight", weight);
  if (with_bias) {
    bias = Tensor::empty({out});
    const double bound = 1.0 / std::sqrt((double)std::max<int64_t>(in, 1));
    uniform_(bias, -bound, bound, rng);
    register_parameter("bias", bias);
  }
}

Tensor Linear::forward(const Tensor& x) const {
  check_defined("Linear", x);
  if (x.dim() < 1 || x.size(-1) != in_features)
    throw std::invalid_argument("Linear(" + std::to_string(in_features) + " → " + std::to_string(out_features) +
                                "): input " + shape_str(x.shape()) + " does not end in " +
                                std::to_string(in_features));
  Tensor x2 = x.dim() == 1 ? unsqueeze(x, 0) : x;
  Tensor y = matmul(x2, transpose(weight, 0, 1));
  if (bias.defined()) y = y + bias;
  return x.dim() == 1 ? squeeze(y, 0) : y;
}

MLP::MLP(const std::vector<int64_t>& widths, Rng& rng) {
  if (widths.size() < 2) throw std::invalid_argument("MLP: needs at least input and output widths");
  for (size_t i = 0; i + 1 < widths.size(); ++i)
    layers.push_back(register_module(std::to_string(i), std::make_shared<Linear>(widths[i], widths[i + 1], true, rng)));
}

Tensor MLP::forward(const Tensor& x) const {
  Tensor h = x;
  for (size_t i = 0; i < layers.size(); ++i) {
    h = layers[i]->forward(h);
    if (i + 1 < layers.size()) h = relu(h);
  }
  return h;
}

}  // namespace sfa::nn
