#include "models/point_input.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tensor/ops.h"

namespace sfa::models {

namespace {

std::string describe(const Tensor& t) { return t.defined() ? t.str() : std::string("undefined"); }

void check_grid(const char* op, const VoxelGrid& grid) {
  if (grid.resolution < 1 || !(grid.extent > 0))
    throw std::invalid_argument(std::string(op) + ": bad voxel grid (resolution " + std::to_string(grid.resolution) +
                                ", extent " + std::to_string(grid.extent) + ")");
}

}  // namespace

Tensor point_voxel_index(const Tensor& xyz, const VoxelGrid& grid) {
  check_grid("point_voxel_index", grid);
  if (!xyz.defined() || xyz.dim() != 2 || xyz.size(1) < 3 || !xyz.is_floating())
    throw std::invalid_argument("point_voxel_index: expected float points [n, >= 3], got " + describe(xyz));
  const int64_t n = xyz.size(0), stride = xyz.size(1), v = grid.resolution;
  const float size = grid.voxel_size();
  Tensor out = Tensor::empty({n}, DType::I64);
  int64_t* idx = out.data<int64_t>();
  dispatch_float(xyz.dtype(), "point_voxel_index", [&](auto tag) {
    using T = decltype(tag);
    const T* p = xyz.data<T>();
    for (int64_t r = 0; r < n; ++r) {
      int64_t linear = 0;
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        const float c = static_cast<float>(p[r * stride + a]);
        if (!std::isfinite(c))
          throw std::invalid_argument("point_voxel_index: point " + std::to_string(r) + " has a non-finite coordinate");
        const float t = std::floor((c - grid.min[a]) / size);
        if (!(t >= 0 && t < static_cast<float>(v))) inside = false;
        linear = linear * v + static_cast<int64_t>(t);
      }
      idx[r] = inside ? linear : -1;
    }
  });
  return out;
}

Tensor sample_history(const Tensor& history, const Tensor& points, const VoxelGrid& grid) {
  const int64_t v = grid.resolution;
  const Tensor idx = point_voxel_index(points, grid);
  const int64_t n = idx.numel();
  const int64_t* id = idx.data<int64_t>();
  if (history.defined() && history.dtype() == DType::I64) {
    if (history.shape() != Shape{v, v, v})
      throw std::invalid_argument("sample_history: label volume must be int64 [" + std::to_string(v) + ", " +
                                  std::to_string(v) + ", " + std::to_string(v) + "], got " + history.str());
    const int64_t* lab = history.data<int64_t>();
    Tensor out = Tensor::zeros({n, kHistoryChannels});
    float* o = out.data<float>();
    for (int64_t r = 0; r < n; ++r) {
      const int64_t label = id[r] < 0 ? 0 : lab[id[r]];
      if (label < 0 || label >= kHistoryChannels)
        throw std::invalid_argument("sample_history: label " + std::to_string(label) + " at voxel " +
                                    std::to_string(id[r]) + " is outside [0, " + std::to_string(kHistoryChannels) + ")");
      o[r * kHistoryChannels + label] = 1.0f;
    }
    return out;
  }
  if (!history.defined() || history.dim() != 4 || history.size(1) != v || history.size(2) != v ||
      history.size(3) != v)
    throw std::invalid_argument("sample_history: history must be float [C, " + std::to_string(v) + ", " +
                                std::to_string(v) + ", " + std::to_string(v) + "] or int64 labels [v, v, v], got " +
                                describe(history));
  const int64_t C = history.size(0);
  Tensor safe = Tensor::empty({n}, DType::I64), outside = Tensor::zeros({n, 1}, DType::I64);
  bool any_outside = false;
  for (int64_t r = 0; r < n; ++r) {
    safe.data<int64_t>()[r] = id[r] < 0 ? 0 : id[r];
    if (id[r] < 0) {
      outside.data<int64_t>()[r] = 1;
      any_outside = true;
    }
  }
  // [C, v^3] → the points' columns → [n, C]; differentiable through index_select.
  Tensor out = transpose(index_select(reshape(history, {C, v * v * v}), 1, safe), 0, 1);
  if (!any_outside) return out;
  Tensor free_space = Tensor::zeros({1, C}, history.dtype());
  dispatch_float(history.dtype(), "sample_history", [&](auto tag) { free_space.data<decltype(tag)>()[0] = 1; });
  return where(outside, free_space, out);
}

PointInput make_hold_input(const Tensor& points, const Tensor& history_at_points) {
  if (!points.defined() || points.dim() != 2 || points.size(1) != kPointChannels || points.dtype() != DType::F32)
    throw std::invalid_argument("make_hold_input: points must be float32 [n, 9] (xyz, normal, rgb), got " +
                                describe(points));
  const int64_t n = points.size(0);
  if (n == 0) throw std::invalid_argument("make_hold_input: empty point cloud");
  const float* pt = points.data<float>();
  for (int64_t i = 0; i < n * kPointChannels; ++i)
    if (!std::isfinite(pt[i]))
      throw std::invalid_argument("make_hold_input: point " + std::to_string(i / kPointChannels) + ", channel " +
                                  std::to_string(i % kPointChannels) + " is not finite");
  if (!history_at_points.defined() || history_at_points.shape() != Shape{n, kHistoryChannels} ||
      history_at_points.dtype() != DType::F32)
    throw std::invalid_argument("make_hold_input: history at points must be float32 [" + std::to_string(n) + ", " +
                                std::to_string(kHistoryChannels) + "], got " + describe(history_at_points));
  PointInput in;
  in.p = narrow(points, 1, 0, 3).detach();
  in.x = concat({narrow(points, 1, 3, kPointChannels - 3), history_at_points}, 1);
  return in;
}

PointInput make_push_input(const Tensor& points, const Tensor& history_at_points,
                           const std::array<float, 3>& hold_point) {
  PointInput in = make_hold_input(points, history_at_points);
  for (float c : hold_point)
    if (!std::isfinite(c)) throw std::invalid_argument("make_push_input: hold point is not finite");
  const int64_t n = in.p.size(0);
  Tensor dist = Tensor::empty({n, 1});
  const float* p = in.p.data<float>();
  float* d = dist.data<float>();
  for (int64_t r = 0; r < n; ++r) {
    const float dx = p[3 * r] - hold_point[0], dy = p[3 * r + 1] - hold_point[1], dz = p[3 * r + 2] - hold_point[2];
    d[r] = std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  in.x = concat({in.x, dist}, 1);
  return in;
}

PointBatch batch_points(const std::vector<PointInput>& clouds) {
  if (clouds.empty()) throw std::invalid_argument("batch_points: no clouds");
  PointBatch b;
  std::vector<Tensor> ps, xs;
  int64_t total = 0;
  for (size_t c = 0; c < clouds.size(); ++c) {
    const PointInput& in = clouds[c];
    if (!in.p.defined() || in.p.dim() != 2 || in.p.size(1) != 3 || in.p.size(0) == 0 || !in.x.defined() ||
        in.x.dim() != 2 || in.x.size(0) != in.p.size(0) || in.channels() != clouds[0].channels())
      throw std::invalid_argument("batch_points: cloud " + std::to_string(c) + " (p " + describe(in.p) + ", x " +
                                  describe(in.x) + ") does not match cloud 0 with " +
                                  std::to_string(clouds[0].channels()) + " channels");
    total += in.p.size(0);
    b.offsets.push_back(total);
    ps.push_back(in.p);
    xs.push_back(in.x);
  }
  b.p = ps.size() == 1 ? ps[0] : concat(ps, 0);
  b.x = xs.size() == 1 ? xs[0] : concat(xs, 0);
  return b;
}

}  // namespace sfa::models
