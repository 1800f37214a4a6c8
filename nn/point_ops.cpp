#include "nn/point_ops.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nn/kernels/point_attention.h"
#include "nn/kernels/point_bn_relu.h"
#include "nn/kernels/point_bn_relu_linear.h"
#include "nn/kernels/point_posenc.h"
#include "nn/kernels/point_interp.h"
#include "nn/kernels/point_knn.h"
#include "tensor/autograd.h"

namespace sfa::nn {

namespace {

[[noreturn]] void fail(const char* op, const std::string& what) {
  throw std::invalid_argument(std::string(op) + ": " + what);
}

void check_xyz(const char* op, const char* name, const Tensor& xyz) {
  check_defined(op, xyz);
  if (xyz.dim() != 2 || xyz.size(1) != 3) fail(op, std::string(name) + " must be [N, 3], got " + xyz.str());
  dispatch_float(xyz.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    const T* p = xyz.data<T>();
    for (int64_t i = 0; i < xyz.numel(); ++i)
      if (!std::isfinite(p[i]))
        fail(op, std::string(name) + " has a non-finite coordinate in row " + std::to_string(i / 3));
  });
}

void check_features(const char* op, const char* name, const Tensor& t, int dims) {
  check_defined(op, t);
  if (t.dim() != dims || !t.is_floating())
    fail(op, std::string(name) + " must be a " + std::to_string(dims) + "-d float tensor, got " + t.str());
}

const kernels::ReverseIndex kNoReverse;  // stands in where a backward needs no scatter

void check_neighbourhood(const char* op, const Neighbourhood& nb) {
  if (!nb.idx().defined()) fail(op, "empty neighbourhood");
}

}  // namespace

// --- offsets --------------------------------------------------------------------------------------------------

void check_offsets(const char* op, const Offsets& offsets, int64_t rows) {
  if (offsets.empty()) fail(op, "offsets are empty (one cloud of N points is {N})");
  int64_t prev = 0;
  for (size_t b = 0; b < offsets.size(); ++b) {
    if (offsets[b] <= prev)
      fail(op, "offsets must increase strictly (cloud " + std::to_string(b) + " ends at " +
                   std::to_string(offsets[b]) + " after " + std::to_string(prev) + ")");
    prev = offsets[b];
  }
  if (prev != rows)
    fail(op, "offsets end at " + std::to_string(prev) + " but the tensor has " + std::to_string(rows) + " rows");
}

Offsets downsample_offsets(const Offsets& offsets, int64_t stride) {
  if (stride < 1) throw std::invalid_argument("downsample_offsets: stride must be >= 1");
  Offsets out;
  int64_t prev = 0, total = 0;
  for (int64_t end : offsets) {
    total += std::max<int64_t>(1, (end - prev) / stride);
    out.push_back(total);
    prev = end;
  }
  return out;
}

int64_t neighbour_count(int64_t k, const Offsets& offsets) {
  int64_t smallest = k, prev = 0;
  for (int64_t end : offsets) {
    smallest = std::min(smallest, end - prev);
    prev = end;
  }
  return smallest;
}

// --- neighbourhoods -------------------------------------------------------------------------------------------

Neighbourhood::Neighbourhood(Tensor idx, Tensor dist, int64_t source_rows)
    : idx_(std::move(idx)), dist_(std::move(dist)), source_rows_(source_rows) {
  if (!idx_.defined() || idx_.dtype() != DType::I64 || idx_.dim() != 2)
    throw std::invalid_argument("Neighbourhood: index must be an int64 [n, k] tensor");
}

const kernels::ReverseIndex& Neighbourhood::reverse() const {
  if (reverse_->offsets.empty())
    *reverse_ = kernels::build_reverse_index(idx_.data<int64_t>(), rows(), k(), source_rows_);
  return *reverse_;
}

Neighbourhood knn(const Tensor& ref, const Offsets& ref_offsets, const Tensor& query, const Offsets& query_offsets,
                  int64_t k) {
  const char* op = "knn";
  check_xyz(op, "reference points", ref);
  check_xyz(op, "query points", query);
  check_same_dtype(op, ref, query);
  check_offsets(op, ref_offsets, ref.size(0));
  check_offsets(op, query_offsets, query.size(0));
  if (ref_offsets.size() != query_offsets.size())
    fail(op, std::to_string(ref_offsets.size()) + " reference clouds but " + std::to_string(query_offsets.size()) +
                 " query clouds");
  if (k < 1) fail(op, "k must be >= 1, got " + std::to_string(k));
  const int64_t n = query.size(0);
  Tensor idx = Tensor::empty({n, k}, DType::I64);
  Tensor dist = Tensor::empty({n, k}, ref.dtype());
  dispatch_float(ref.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    int64_t r0 = 0, q0 = 0;
    for (size_t b = 0; b < ref_offsets.size(); ++b) {
      const int64_t nr = ref_offsets[b] - r0, nq = query_offsets[b] - q0;
      if (k > nr)
        fail(op, "k = " + std::to_string(k) + " exceeds the " + std::to_string(nr) + " points of cloud " +
                     std::to_string(b) + " (use neighbour_count)");
      int64_t* ib = idx.data<int64_t>() + q0 * k;
      kernels::knn_query<T>(ref.data<T>() + 3 * r0, nr, query.data<T>() + 3 * q0, nq, int(k), ib,
                            dist.data<T>() + q0 * k);
      for (int64_t e = 0; e < nq * k; ++e) ib[e] += r0;  // cloud-local -> global rows
      r0 = ref_offsets[b];
      q0 = query_offsets[b];
    }
  });
  return Neighbourhood(idx, dist, ref.size(0));
}

Tensor farthest_point_sample(const Tensor& xyz, const Offsets& offsets, const Offsets& new_offsets) {
  const char* op = "farthest_point_sample";
  check_xyz(op, "points", xyz);
  check_offsets(op, offsets, xyz.size(0));
  if (new_offsets.size() != offsets.size()) fail(op, "new offsets name a different number of clouds");
  check_offsets(op, new_offsets, new_offsets.back());
  Tensor idx = Tensor::empty({new_offsets.back()}, DType::I64);
  dispatch_float(xyz.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    int64_t s0 = 0, m0 = 0;
    for (size_t b = 0; b < offsets.size(); ++b) {
      const int64_t n = offsets[b] - s0, m = new_offsets[b] - m0;
      if (m > n)
        fail(op, "cannot sample " + std::to_string(m) + " of the " + std::to_string(n) + " points of cloud " +
                     std::to_string(b));
      int64_t* ib = idx.data<int64_t>() + m0;
      kernels::farthest_point_sampling<T>(xyz.data<T>() + 3 * s0, n, m, ib);
      for (int64_t e = 0; e < m; ++e) ib[e] += s0;
      s0 = offsets[b];
      m0 = new_offsets[b];
    }
  });
  return idx;
}

// --- grouping -------------------------------------------------------------------------------------------------

Tensor group(const Tensor& feat, const Neighbourhood& nb) {
  const char* op = "group";
  check_features(op, "features", feat, 2);
  check_neighbourhood(op, nb);
  if (feat.size(0) != nb.source_rows())
    fail(op, "features " + feat.str() + " but the neighbourhood indexes " + std::to_string(nb.source_rows()) + " rows");
  const int64_t n = nb.rows(), k = nb.k(), C = feat.size(1);
  Tensor out = Tensor::empty({n, k, C}, feat.dtype());
  dispatch_float(feat.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    kernels::group_forward<T>(feat.data<T>(), C, nb.idx().data<int64_t>(), n, k, out.data<T>());
  });
  return record_op(op, out, {feat}, [nb, C](const Tensor& g) -> std::vector<Tensor> {
    Tensor gf = Tensor::empty({nb.source_rows(), C}, g.dtype());
    dispatch_float(g.dtype(), "group backward", [&](auto tag) {
      using T = decltype(tag);
      kernels::group_backward<T>(g.data<T>(), C, nb.reverse(), nb.source_rows(), gf.data<T>());
    });
    return {gf};
  });
}

Tensor relative_xyz(const Tensor& xyz, const Tensor& centre, const Neighbourhood& nb) {
  const char* op = "relative_xyz";
  check_xyz(op, "points", xyz);
  check_xyz(op, "centres", centre);
  check_same_dtype(op, xyz, centre);
  check_neighbourhood(op, nb);
  if (xyz.size(0) != nb.source_rows() || centre.size(0) != nb.rows())
    fail(op, "points " + xyz.str() + " / centres " + centre.str() + " do not match the neighbourhood [" +
                 std::to_string(nb.rows()) + ", " + std::to_string(nb.k()) + "] into " +
                 std::to_string(nb.source_rows()) + " rows");
  Tensor out = Tensor::empty({nb.rows(), nb.k(), 3}, xyz.dtype());
  dispatch_float(xyz.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    kernels::relative_xyz_forward<T>(xyz.data<T>(), centre.data<T>(), nb.idx().data<int64_t>(), nb.rows(), nb.k(),
                                     out.data<T>());
  });
  return out;
}

Tensor grouped_subtract(const Tensor& key, const Tensor& query, const Tensor& pos, const Neighbourhood& nb) {
  const char* op = "grouped_subtract";
  check_features(op, "key", key, 2);
  check_features(op, "query", query, 2);
  check_features(op, "pos", pos, 3);
  check_same_dtype(op, key, query);
  check_same_dtype(op, key, pos);
  check_neighbourhood(op, nb);
  const int64_t n = nb.rows(), k = nb.k(), C = key.size(1);
  if (key.size(0) != nb.source_rows() || query.shape() != Shape{n, C} || pos.shape() != Shape{n, k, C})
    fail(op, "key " + key.str() + ", query " + query.str() + ", pos " + pos.str() + " do not fit the neighbourhood [" +
                 std::to_string(n) + ", " + std::to_string(k) + "] into " + std::to_string(nb.source_rows()) + " rows");
  Tensor out = Tensor::empty({n, k, C}, key.dtype());
  dispatch_float(key.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    kernels::grouped_subtract_forward<T>(key.data<T>(), query.data<T>(), pos.data<T>(), C, nb.idx().data<int64_t>(), n,
                                         k, out.data<T>());
  });
  const bool need_key = key.requires_grad(), need_query = query.requires_grad(), need_pos = pos.requires_grad();
  return record_op(op, out, {key, query, pos},
                   [nb, n, k, C, need_key, need_query, need_pos](const Tensor& g) -> std::vector<Tensor> {
                     Tensor gk, gq;
                     if (need_key) gk = Tensor::empty({nb.source_rows(), C}, g.dtype());
                     if (need_query) gq = Tensor::empty({n, C}, g.dtype());
                     dispatch_float(g.dtype(), "grouped_subtract backward", [&](auto tag) {
                       using T = decltype(tag);
                       kernels::grouped_subtract_backward<T>(
                           g.data<T>(), C, need_key ? nb.reverse() : kNoReverse, n, k, nb.source_rows(),
                           need_key ? gk.data<T>() : nullptr, need_query ? gq.data<T>() : nullptr);
                     });
                     return {gk, gq, need_pos ? g : Tensor()};
                   });
}

Tensor attention_aggregate(const Tensor& value, const Tensor& pos, const Tensor& logits, const Neighbourhood& nb) {
  const char* op = "attention_aggregate";
  check_features(op, "value", value, 2);
  check_features(op, "pos", pos, 3);
  check_features(op, "logits", logits, 3);
  check_same_dtype(op, value, pos);
  check_same_dtype(op, value, logits);
  check_neighbourhood(op, nb);
  const int64_t n = nb.rows(), k = nb.k(), C = value.size(1), Cw = logits.size(2);
  if (value.size(0) != nb.source_rows() || pos.shape() != Shape{n, k, C} || logits.size(0) != n ||
      logits.size(1) != k || Cw < 1 || C % Cw != 0)
    fail(op, "value " + value.str() + ", pos " + pos.str() + ", logits " + logits.str() +
                 " do not fit the neighbourhood [" + std::to_string(n) + ", " + std::to_string(k) + "] into " +
                 std::to_string(nb.source_rows()) + " rows with C a multiple of the weight channels");
  Tensor out = Tensor::empty({n, C}, value.dtype());
  Tensor attention = Tensor::empty({n, k, Cw}, value.dtype());
  dispatch_float(value.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    kernels::attention_aggregate_forward<T>(value.data<T>(), pos.data<T>(), logits.data<T>(), nb.idx().data<int64_t>(),
                                            n, k, C, Cw, out.data<T>(), attention.data<T>());
  });
  if (!needs_graph({&value, &pos, &logits})) return out;
  const bool need_value = value.requires_grad(), need_pos = pos.requires_grad(), need_logits = logits.requires_grad();
  // The backward needs value and pos only for the logits' gradient; detach so the capture keeps no graph alive.
  Tensor value_d = need_logits ? value.detach() : Tensor(), pos_d = need_logits ? pos.detach() : Tensor();
  return record_op(op, out, {value, pos, logits},
                   [nb, n, k, C, Cw, attention, value_d, pos_d, need_value, need_pos,
                    need_logits](const Tensor& g) -> std::vector<Tensor> {
                     Tensor gv, gp, gl;
                     if (need_value || need_pos) gp = Tensor::empty({n, k, C}, g.dtype());
                     if (need_value) gv = Tensor::empty({nb.source_rows(), C}, g.dtype());
                     if (need_logits) gl = Tensor::empty({n, k, Cw}, g.dtype());
                     dispatch_float(g.dtype(), "attention_aggregate backward", [&](auto tag) {
                       using T = decltype(tag);
                       kernels::attention_aggregate_backward<T>(
                           g.data<T>(), need_logits ? value_d.data<T>() : nullptr,
                           need_logits ? pos_d.data<T>() : nullptr, attention.data<T>(), nb.idx().data<int64_t>(),
                           need_value ? nb.reverse() : kNoReverse, n, k, C, Cw, nb.source_rows(),
                           need_value ? gv.data<T>() : nullptr, gp.defined() ? gp.data<T>() : nullptr,
                           need_logits ? gl.data<T>() : nullptr);
                     });
                     return {gv, need_pos ? gp : Tensor(), gl};
                   });
}

Tensor neighbour_max(const Tensor& x) {
  const char* op = "neighbour_max";
  check_features(op, "x", x, 3);
  const int64_t n = x.size(0), k = x.size(1), C = x.size(2);
  if (k < 1) fail(op, "no neighbours in " + x.str());
  Tensor out = Tensor::empty({n, C}, x.dtype());
  auto argmax = std::make_shared<std::vector<int32_t>>(n * C);
  dispatch_float(x.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    kernels::neighbour_max_forward<T>(x.data<T>(), n, k, C, out.data<T>(), argmax->data());
  });
  return record_op(op, out, {x}, [argmax, n, k, C](const Tensor& g) -> std::vector<Tensor> {
    Tensor gx = Tensor::empty({n, k, C}, g.dtype());
    dispatch_float(g.dtype(), "neighbour_max backward", [&](auto tag) {
      using T = decltype(tag);
      kernels::neighbour_max_backward<T>(g.data<T>(), argmax->data(), n, k, C, gx.data<T>());
    });
    return {gx};
  });
}

// --- normalisation ------------------------------------------------------------------------------------------

namespace {

// The statistics a BatchNorm1d normalises rows x [N, C] with: batch mean / 1/sqrt(var + eps) in training (and
// the running statistics updated in place, unbiased variance), the running ones in eval.
void row_norm_statistics(const char* op, const Tensor& x, const BatchNorm1d& bn, Tensor& mean, Tensor& invstd) {
  check_features(op, "x", x, 2);
  const int64_t N = x.size(0), C = x.size(1);
  if (C != bn.num_features)
    fail(op, "x " + x.str() + " has " + std::to_string(C) + " channels, the BatchNorm1d " +
                 std::to_string(bn.num_features));
  check_same_dtype(op, x, bn.weight);
  const bool training = bn.is_training();
  if (training && N < 2) fail(op, "training BatchNorm needs more than one row per channel, got " + x.str());
  mean = Tensor::empty({C}, x.dtype());
  invstd = Tensor::empty({C}, x.dtype());
  dispatch_float(x.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    T* m = mean.data<T>();
    T* is = invstd.data<T>();
    Tensor running_mean = bn.running_mean, running_var = bn.running_var;  // handles: updated in place
    T* rm = running_mean.data<T>();
    T* rv = running_var.data<T>();
    if (training) {
      std::vector<T> var(C);
      kernels::row_batch_stats<T>(x.data<T>(), N, C, m, var.data());
      const double mom = bn.momentum, unbias = double(N) / double(N - 1);
      for (int64_t c = 0; c < C; ++c) {
        is[c] = T(1.0 / std::sqrt(double(var[c]) + bn.eps));
        rm[c] = T((1 - mom) * rm[c] + mom * m[c]);
        rv[c] = T((1 - mom) * rv[c] + mom * var[c] * unbias);
      }
    } else {
      for (int64_t c = 0; c < C; ++c) {
        m[c] = rm[c];
        is[c] = T(1.0 / std::sqrt(double(rv[c]) + bn.eps));
      }
    }
  });
}

}  // namespace

Tensor batch_norm_relu(const Tensor& x, const BatchNorm1d& bn, bool relu) {
  const char* op = "batch_norm_relu";
  Tensor mean, invstd;
  row_norm_statistics(op, x, bn, mean, invstd);
  const int64_t N = x.size(0), C = x.size(1);
  const bool training = bn.is_training();
  Tensor out = Tensor::empty({N, C}, x.dtype());
  dispatch_float(x.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    const T* m = mean.data<T>();
    const T* is = invstd.data<T>();
    kernels::row_bn_apply<T>(x.data<T>(), N, C, m, is, bn.weight.data<T>(), bn.bias.data<T>(), relu, out.data<T>());
  });
  if (!needs_graph({&x, &bn.weight, &bn.bias})) return out;
  const Tensor xd = x.detach(), yd = out.detach(), gamma = bn.weight.detach();
  const bool need_x = x.requires_grad();
  return record_op(op, out, {x, bn.weight, bn.bias},
                   [xd, yd, gamma, mean, invstd, N, C, relu, training, need_x](const Tensor& g) -> std::vector<Tensor> {
                     Tensor gx = need_x ? Tensor::empty({N, C}, g.dtype()) : Tensor();
                     Tensor gw = Tensor::empty({C}, g.dtype()), gb = Tensor::empty({C}, g.dtype());
                     dispatch_float(g.dtype(), "batch_norm_relu backward", [&](auto tag) {
                       using T = decltype(tag);
                       kernels::row_bn_backward<T>(xd.data<T>(), yd.data<T>(), g.data<T>(), N, C, mean.data<T>(),
                                                   invstd.data<T>(), gamma.data<T>(), relu, training,
                                                   need_x ? gx.data<T>() : nullptr, gw.data<T>(), gb.data<T>());
                     });
                     return {gx, gw, gb};
                   });
}

Tensor batch_norm_relu_linear(const Tensor& x, const BatchNorm1d& bn, const Linear& lin) {
  const char* op = "batch_norm_relu_linear";
  if (lin.in_features != bn.num_features)
    fail(op, "Linear(" + std::to_string(lin.in_features) + " -> " + std::to_string(lin.out_features) +
                 ") does not follow BatchNorm1d(" + std::to_string(bn.num_features) + ")");
  Tensor mean, invstd;
  row_norm_statistics(op, x, bn, mean, invstd);
  check_same_dtype(op, x, lin.weight);
  const int64_t N = x.size(0), C = x.size(1), M = lin.out_features;
  const bool training = bn.is_training(), has_bias = lin.bias.defined();
  Tensor out = Tensor::empty({N, M}, x.dtype());
  dispatch_float(x.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    kernels::bn_relu_linear_forward<T>(x.data<T>(), N, C, mean.data<T>(), invstd.data<T>(), bn.weight.data<T>(),
                                       bn.bias.data<T>(), lin.weight.data<T>(),
                                       has_bias ? lin.bias.data<T>() : nullptr, M, out.data<T>());
  });
  std::vector<Tensor> inputs{x, bn.weight, bn.bias, lin.weight};
  if (has_bias) inputs.push_back(lin.bias);
  if (!needs_graph(inputs)) return out;
  const Tensor xd = x.detach(), gamma = bn.weight.detach(), beta = bn.bias.detach(), wd = lin.weight.detach();
  const bool need_x = x.requires_grad();
  return record_op(op, out, inputs,
                   [xd, gamma, beta, wd, mean, invstd, N, C, M, training, has_bias,
                    need_x](const Tensor& g) -> std::vector<Tensor> {
                     Tensor gx = need_x ? Tensor::empty({N, C}, g.dtype()) : Tensor();
                     Tensor gg = Tensor::empty({C}, g.dtype()), gb = Tensor::empty({C}, g.dtype());
                     Tensor gw = Tensor::empty({M, C}, g.dtype());
                     Tensor gbias = has_bias ? Tensor::empty({M}, g.dtype()) : Tensor();
                     dispatch_float(g.dtype(), "batch_norm_relu_linear backward", [&](auto tag) {
                       using T = decltype(tag);
                       kernels::bn_relu_linear_backward<T>(
                           xd.data<T>(), g.data<T>(), N, C, mean.data<T>(), invstd.data<T>(), gamma.data<T>(),
                           beta.data<T>(), wd.data<T>(), M, training, need_x ? gx.data<T>() : nullptr,
                           gg.data<T>(), gb.data<T>(), gw.data<T>(), has_bias ? gbias.data<T>() : nullptr);
                     });
                     std::vector<Tensor> grads{gx, gg, gb, gw};
                     if (has_bias) grads.push_back(gbias);
                     return grads;
                   });
}

// --- narrow linear ------------------------------------------------------------------------------------------

Tensor narrow_linear(const Tensor& x, const Linear& lin) {
  const char* op = "narrow_linear";
  check_features(op, "x", x, 2);
  const int64_t N = x.size(0), in = lin.in_features, C = lin.out_features;
  if (x.size(1) != in || in > kernels::kMaxNarrowInputs)
    fail(op, "x " + x.str() + " for Linear(" + std::to_string(in) + " -> " + std::to_string(C) + "), which needs <= " +
                 std::to_string(kernels::kMaxNarrowInputs) + " inputs");
  check_same_dtype(op, x, lin.weight);
  const bool has_bias = lin.bias.defined();
  Tensor out = Tensor::empty({N, C}, x.dtype());
  dispatch_float(x.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    kernels::narrow_linear_forward<T>(x.data<T>(), N, in, lin.weight.data<T>(), has_bias ? lin.bias.data<T>() : nullptr,
                                      C, out.data<T>());
  });
  std::vector<Tensor> inputs{x, lin.weight};
  if (has_bias) inputs.push_back(lin.bias);
  if (!needs_graph(inputs)) return out;
  const Tensor xd = x.detach(), wd = lin.weight.detach();
  const bool need_x = x.requires_grad();
  return record_op(op, out, inputs, [xd, wd, N, in, C, has_bias, need_x](const Tensor& g) -> std::vector<Tensor> {
    Tensor gx = need_x ? Tensor::empty({N, in}, g.dtype()) : Tensor();
    Tensor gw = Tensor::empty({C, in}, g.dtype()), gb = has_bias ? Tensor::empty({C}, g.dtype()) : Tensor();
    dispatch_float(g.dtype(), "narrow_linear backward", [&](auto tag) {
      using T = decltype(tag);
      kernels::narrow_linear_backward<T>(xd.data<T>(), g.data<T>(), N, in, wd.data<T>(), C,
                                         need_x ? gx.data<T>() : nullptr, gw.data<T>(),
                                         has_bias ? gb.data<T>() : nullptr);
    });
    std::vector<Tensor> grads{gx, gw};
    if (has_bias) grads.push_back(gb);
    return grads;
  });
}

// --- interpolation --------------------------------------------------------------------------------------------

Tensor interpolate(const Tensor& coarse, const Offsets& coarse_offsets, const Tensor& fine,
                   const Offsets& fine_offsets, const Tensor& feat, int64_t k) {
  const char* op = "interpolate";
  check_features(op, "features", feat, 2);
  check_same_dtype(op, coarse, feat);
  if (feat.size(0) != coarse.size(0))
    fail(op, "features " + feat.str() + " do not match the coarse points " + coarse.str());
  const Neighbourhood nb = knn(coarse, coarse_offsets, fine, fine_offsets, neighbour_count(k, coarse_offsets));
  const int64_t n = nb.rows(), kk = nb.k(), C = feat.size(1);
  Tensor weight = Tensor::empty({n, kk}, feat.dtype());
  Tensor out = Tensor::empty({n, C}, feat.dtype());
  dispatch_float(feat.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    kernels::interpolation_weights<T>(nb.dist().data<T>(), n, kk, weight.data<T>());
    kernels::interpolate_forward<T>(feat.data<T>(), C, nb.idx().data<int64_t>(), weight.data<T>(), n, kk,
                                    out.data<T>());
  });
  return record_op(op, out, {feat}, [nb, weight, kk, C](const Tensor& g) -> std::vector<Tensor> {
    Tensor gf = Tensor::empty({nb.source_rows(), C}, g.dtype());
    dispatch_float(g.dtype(), "interpolate backward", [&](auto tag) {
      using T = decltype(tag);
      kernels::interpolate_backward<T>(g.data<T>(), C, weight.data<T>(), nb.reverse(), kk, nb.source_rows(),
                                       gf.data<T>());
    });
    return {gf};
  });
}

}  // namespace sfa::nn
