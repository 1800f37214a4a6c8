#include "nn/point_transformer.h"

#include <stdexcept>
#include <string>

#include "tensor/ops.h"

namespace sfa::nn {

namespace {

// Linear/BN over the channel axis of [n, k, C]: the reference's BatchNorm1d on [n, C, k] has the statistics of
// the n * k rows, so the grouped tensors are processed as [n * k, C] row blocks. Every BN (-> ReLU) pair runs as
// the one fused op batch_norm_relu (nn/point_ops.h) with the BatchNorm1d module's parameters and buffers.
Tensor rows(const Tensor& t) { return reshape(t, {-1, t.size(-1)}); }

}  // namespace

// --- PointTransformerLayer ------------------------------------------------------------------------------------

PointTransformerLayer::PointTransformerLayer(int64_t planes_, int64_t share_planes_, int64_t nsample_, Rng& rng)
    : planes(planes_), share_planes(share_planes_), nsample(nsample_) {
  if (planes < 1 || share_planes < 1 || planes % share_planes != 0 || nsample < 1)
    throw std::invalid_argument("PointTransformerLayer: planes " + std::to_string(planes) +
                                " must be a positive multiple of share_planes " + std::to_string(share_planes) +
                                " and nsample (" + std::to_string(nsample) + ") >= 1");
  const int64_t w = planes / share_planes;
  linear_q = register_module("linear_q", std::make_shared<Linear>(planes, planes, true, rng));
  linear_k = register_module("linear_k", std::make_shared<Linear>(planes, planes, true, rng));
  linear_v = register_module("linear_v", std::make_shared<Linear>(planes, planes, true, rng));
  auto lp = register_module("linear_p", std::make_shared<ModuleGroup>());
  linear_p0 = lp->add("0", std::make_shared<Linear>(3, 3, true, rng));
  linear_p1 = lp->add("1", std::make_shared<BatchNorm1d>(3));
  linear_p3 = lp->add("3", std::make_shared<Linear>(3, planes, true, rng));
  auto lw = register_module("linear_w", std::make_shared<ModuleGroup>());
  linear_w0 = lw->add("0", std::make_shared<BatchNorm1d>(planes));
  linear_w2 = lw->add("2", std::make_shared<Linear>(planes, w, true, rng));
  linear_w3 = lw->add("3", std::make_shared<BatchNorm1d>(w));
  linear_w5 = lw->add("5", std::make_shared<Linear>(w, w, true, rng));
}

Neighbourhood PointTransformerLayer::neighbours(const Tensor& p, const Offsets& o) const {
  return knn(p, o, p, o, neighbour_count(nsample, o));
}

Tensor PointTransformerLayer::forward(const Tensor& p, const Tensor& x, const Offsets& o) const {
  return forward(p, x, neighbours(p, o));
}

Tensor PointTransformerLayer::forward(const Tensor& p, const Tensor& x, const Neighbourhood& nb) const {
  if (x.dim() != 2 || x.size(1) != planes || x.size(0) != nb.rows() || p.size(0) != nb.rows())
    throw std::invalid_argument("PointTransformerLayer(" + std::to_string(planes) + "): features " + x.str() +
                                " / points " + p.str() + " do not match the neighbourhood of " +
                                std::to_string(nb.rows()) + " points");
  const int64_t n = nb.rows(), k = nb.k();
  const Tensor q = linear_q->forward(x), key = linear_k->forward(x), value = linear_v->forward(x);
  // delta = theta(p_j - p_i), [n, k, C]
  Tensor delta = rows(relative_xyz(p, p, nb));
  delta = narrow_linear(batch_norm_relu(narrow_linear(delta, *linear_p0), *linear_p1), *linear_p3);
  delta = reshape(delta, {n, k, planes});
  // attention logits gamma(k_j - q_i + delta), [n, k, C / s]
  Tensor w = rows(grouped_subtract(key, q, delta, nb));
  w = batch_norm_relu_linear(w, *linear_w0, *linear_w2);  // [n * k, C] rectified rows never stored
  w = linear_w5->forward(batch_norm_relu(w, *linear_w3));
  w = reshape(w, {n, k, planes / share_planes});
  return attention_aggregate(value, delta, w, nb);
}

// --- PointTransformerBlock ------------------------------------------------------------------------------------

PointTransformerBlock::PointTransformerBlock(int64_t planes, int64_t share_planes, int64_t nsample, Rng& rng) {
  linear1 = register_module("linear1", std::make_shared<Linear>(planes, planes, false, rng));
  bn1 = register_module("bn1", std::make_shared<BatchNorm1d>(planes));
  transformer2 = register_module("transformer2",
                                 std::make_shared<PointTransformerLayer>(planes, share_planes, nsample, rng));
  bn2 = register_module("bn2", std::make_shared<BatchNorm1d>(planes));
  linear3 = register_module("linear3", std::make_shared<Linear>(planes, planes, false, rng));
  bn3 = register_module("bn3", std::make_shared<BatchNorm1d>(planes));
}

Tensor PointTransformerBlock::forward(const Tensor& p, const Tensor& x, const Offsets& o) const {
  return forward(p, x, transformer2->neighbours(p, o));
}

Tensor PointTransformerBlock::forward(const Tensor& p, const Tensor& x, const Neighbourhood& nb) const {
  Tensor h = batch_norm_relu(linear1->forward(x), *bn1);
  h = batch_norm_relu(transformer2->forward(p, h, nb), *bn2);
  h = batch_norm_relu(linear3->forward(h), *bn3, false);
  return relu(h + x);
}

// --- TransitionDown -------------------------------------------------------------------------------------------

TransitionDown::TransitionDown(int64_t in_planes, int64_t out_planes, int64_t stride_, int64_t nsample_, Rng& rng)
    : stride(stride_), nsample(nsample_) {
  if (stride < 1 || nsample < 1)
    throw std::invalid_argument("TransitionDown: stride and nsample must be >= 1");
  linear = register_module("linear",
                           std::make_shared<Linear>(in_planes + (stride != 1 ? 3 : 0), out_planes, false, rng));
  bn = register_module("bn", std::make_shared<BatchNorm1d>(out_planes));
}

PointLevel TransitionDown::forward(const PointLevel& in) const {
  if (stride == 1) return {in.p, batch_norm_relu(linear->forward(in.x), *bn), in.o};
  PointLevel out;
  out.o = downsample_offsets(in.o, stride);
  out.p = index_select(in.p.detach(), 0, farthest_point_sample(in.p, in.o, out.o));
  const Neighbourhood nb = knn(in.p, in.o, out.p, out.o, neighbour_count(nsample, in.o));
  const int64_t m = nb.rows(), k = nb.k();
  Tensor g = concat({relative_xyz(in.p, out.p, nb), group(in.x, nb)}, 2);  // [m, k, 3 + C]
  g = batch_norm_relu(linear->forward(rows(g)), *bn);
  out.x = neighbour_max(reshape(g, {m, k, g.size(1)}));
  return out;
}

// --- TransitionUp ---------------------------------------------------------------------------------------------

TransitionUp::TransitionUp(int64_t in_planes, int64_t out_planes, Rng& rng) : head(out_planes == 0) {
  auto l1 = register_module("linear1", std::make_shared<ModuleGroup>());
  auto l2 = register_module("linear2", std::make_shared<ModuleGroup>());
  if (head) {
    linear1_0 = l1->add("0", std::make_shared<Linear>(2 * in_planes, in_planes, true, rng));
    linear1_1 = l1->add("1", std::make_shared<BatchNorm1d>(in_planes));
    linear2_0 = l2->add("0", std::make_shared<Linear>(in_planes, in_planes, true, rng));
  } else {
    linear1_0 = l1->add("0", std::make_shared<Linear>(out_planes, out_planes, true, rng));
    linear1_1 = l1->add("1", std::make_shared<BatchNorm1d>(out_planes));
    linear2_0 = l2->add("0", std::make_shared<Linear>(in_planes, out_planes, true, rng));
    linear2_1 = l2->add("1", std::make_shared<BatchNorm1d>(out_planes));
  }
}

Tensor TransitionUp::forward_head(const PointLevel& level) const {
  if (!head) throw std::logic_error("TransitionUp::forward_head on a non-head TransitionUp");
  std::vector<Tensor> parts;
  int64_t start = 0;
  for (int64_t end : level.o) {
    const Tensor xb = narrow(level.x, 0, start, end - start);
    const Tensor g = relu(linear2_0->forward(mean(xb, {0}, true)));  // [1, C]: the cloud's global feature
    parts.push_back(concat({xb, expand(g, {end - start, g.size(1)})}, 1));
    start = end;
  }
  const Tensor x = parts.size() == 1 ? parts[0] : concat(parts, 0);
  return batch_norm_relu(linear1_0->forward(x), *linear1_1);
}

Tensor TransitionUp::forward(const PointLevel& fine, const PointLevel& coarse) const {
  if (head) throw std::logic_error("TransitionUp: the head takes one level (forward_head)");
  const Tensor skip = batch_norm_relu(linear1_0->forward(fine.x), *linear1_1);
  const Tensor up = batch_norm_relu(linear2_0->forward(coarse.x), *linear2_1);
  return skip + interpolate(coarse.p, coarse.o, fine.p, fine.o, up);
}

// --- PointTransformerSeg --------------------------------------------------------------------------------------

void PointTransformerConfig::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("PointTransformerConfig: " + what); };
  const size_t L = planes.size();
  if (L == 0) bad("planes is empty");
  if (blocks.size() != L || strides.size() != L || nsample.size() != L)
    bad("planes, blocks, strides and nsample must have the same length (" + std::to_string(L) + ")");
  if (in_channels < 3) bad("in_channels counts xyz and must be >= 3, got " + std::to_string(in_channels));
  if (out_channels < 1) bad("out_channels must be >= 1");
  for (size_t i = 0; i < L; ++i) {
    if (planes[i] < 1 || planes[i] % share_planes != 0)
      bad("planes[" + std::to_string(i) + "] = " + std::to_string(planes[i]) + " is not a positive multiple of "
          "share_planes = " + std::to_string(share_planes));
    if (blocks[i] < 0) bad("blocks[" + std::to_string(i) + "] < 0");
    if (strides[i] < 1) bad("strides[" + std::to_string(i) + "] < 1");
    if (nsample[i] < 1) bad("nsample[" + std::to_string(i) + "] < 1");
  }
}

PointTransformerSeg::PointTransformerSeg(const PointTransformerConfig& cfg, Rng& rng) : config(cfg) {
  config.validate();
  const size_t L = config.planes.size();
  auto enc_group = register_module("enc", std::make_shared<ModuleGroup>());
  int64_t in_planes = config.in_channels;
  for (size_t i = 0; i < L; ++i) {
    auto stage = enc_group->add(std::to_string(i), std::make_shared<ModuleGroup>());
    EncoderStage s;
    s.down = stage->add("0", std::make_shared<TransitionDown>(in_planes, config.planes[i], config.strides[i],
                                                              config.nsample[i], rng));
    for (int64_t b = 0; b < config.blocks[i]; ++b)
      s.blocks.push_back(stage->add(std::to_string(b + 1),
                                    std::make_shared<PointTransformerBlock>(config.planes[i], config.share_planes,
                                                                            config.nsample[i], rng)));
    enc.push_back(std::move(s));
    in_planes = config.planes[i];
  }
  auto dec_group = register_module("dec", std::make_shared<ModuleGroup>());
  for (size_t d = 0; d < L; ++d) {
    const size_t i = L - 1 - d;
    auto stage = dec_group->add(std::to_string(d), std::make_shared<ModuleGroup>());
    DecoderStage s;
    s.up = stage->add("0", std::make_shared<TransitionUp>(in_planes, d == 0 ? 0 : config.planes[i], rng));
    s.block = stage->add("1", std::make_shared<PointTransformerBlock>(config.planes[i], config.share_planes,
                                                                      config.nsample[i], rng));
    dec.push_back(std::move(s));
    in_planes = config.planes[i];
  }
  auto cls = register_module("cls", std::make_shared<ModuleGroup>());
  cls0 = cls->add("0", std::make_shared<Linear>(config.planes[0], config.planes[0], true, rng));
  cls1 = cls->add("1", std::make_shared<BatchNorm1d>(config.planes[0]));
  cls3 = cls->add("3", std::make_shared<Linear>(config.planes[0], config.out_channels, true, rng));
}

Tensor PointTransformerSeg::forward(const Tensor& p, const Tensor& x, const Offsets& o) const {
  if (!p.defined() || p.dim() != 2 || p.size(1) != 3)
    throw std::invalid_argument("PointTransformerSeg: positions must be [N, 3], got " +
                                (p.defined() ? p.str() : std::string("undefined")));
  check_offsets("PointTransformerSeg", o, p.size(0));
  const int64_t extra = config.in_channels - 3;
  if (extra > 0 && (!x.defined() || x.dim() != 2 || x.size(0) != p.size(0) || x.size(1) != extra))
    throw std::invalid_argument("PointTransformerSeg: features must be [" + std::to_string(p.size(0)) + ", " +
                                std::to_string(extra) + "] (in_channels " + std::to_string(config.in_channels) +
                                " counts xyz), got " + (x.defined() ? x.str() : std::string("undefined")));
  PointLevel level{p.detach(), extra > 0 ? concat({p.detach(), x}, 1) : p.detach(), o};
  const size_t L = enc.size();
  std::vector<PointLevel> levels;
  // One kNN per level, shared by its encoder and decoder blocks (same points, same nsample).
  std::vector<Neighbourhood> neighbours(L);
  auto level_neighbours = [&](size_t i) -> const Neighbourhood& {
    if (!neighbours[i].idx().defined())
      neighbours[i] = dec[L - 1 - i].block->transformer2->neighbours(levels[i].p, levels[i].o);
    return neighbours[i];
  };
  for (size_t i = 0; i < L; ++i) {
    levels.push_back(enc[i].down->forward(level));
    for (const auto& b : enc[i].blocks) levels[i].x = b->forward(levels[i].p, levels[i].x, level_neighbours(i));
    level = levels[i];
  }
  for (size_t d = 0; d < L; ++d) {
    const size_t i = L - 1 - d;
    PointLevel fine = levels[i];
    fine.x = d == 0 ? dec[d].up->forward_head(fine) : dec[d].up->forward(fine, levels[i + 1]);
    fine.x = dec[d].block->forward(fine.p, fine.x, level_neighbours(i));
    levels[i] = fine;
  }
  return cls3->forward(batch_norm_relu(cls0->forward(levels[0].x), *cls1));
}

Tensor PointTransformerSeg::forward(const std::vector<Tensor>& ps, const std::vector<Tensor>& xs) const {
  if (ps.empty()) throw std::invalid_argument("PointTransformerSeg: no clouds given");
  if (config.in_channels > 3 && xs.size() != ps.size())
    throw std::invalid_argument("PointTransformerSeg: " + std::to_string(ps.size()) + " clouds but " +
                                std::to_string(xs.size()) + " feature tensors");
  Offsets o;
  int64_t total = 0;
  for (const Tensor& p : ps) {
    if (!p.defined() || p.dim() != 2 || p.size(0) == 0)
      throw std::invalid_argument("PointTransformerSeg: every cloud must be a non-empty [N, 3] tensor");
    total += p.size(0);
    o.push_back(total);
  }
  const Tensor p = ps.size() == 1 ? ps[0] : concat(ps, 0);
  const Tensor x = config.in_channels == 3 ? Tensor() : (xs.size() == 1 ? xs[0] : concat(xs, 0));
  return forward(p, x, o);
}

}  // namespace sfa::nn
