#include "models/voxel_volume.h"

#include <stdexcept>
#include <string>

#include "tensor/ops.h"

namespace sfa::models {

namespace {

void check_v(const char* op, int64_t v) {
  if (v < 1 || v > 4096) throw std::invalid_argument(std::string(op) + ": bad resolution v = " + std::to_string(v));
}

// Scatters `channels` values per voxel into a channel-first volume; linear(m) gives the voxel of entry m.
template <class LinearOf>
Tensor scatter_features(const char* op, size_t m, const std::vector<float>& features, int64_t channels, int64_t v,
                        LinearOf linear) {
  check_v(op, v);
  if (channels < 1 || features.size() != m * static_cast<size_t>(channels))
    throw std::invalid_argument(std::string(op) + ": " + std::to_string(features.size()) + " feature values for " +
                                std::to_string(m) + " voxels of " + std::to_string(channels) + " channels");
  const int64_t vol = v * v * v;
  Tensor out = Tensor::zeros({channels, v, v, v});
  float* o = out.data<float>();
  for (size_t e = 0; e < m; ++e) {
    const int64_t at = linear(e);
    for (int64_t c = 0; c < channels; ++c) o[c * vol + at] = features[e * channels + c];
  }
  return out;
}

int64_t ijk_linear(const char* op, const std::vector<uint16_t>& ijk, size_t e, int64_t v) {
  const int64_t i = ijk[3 * e], j = ijk[3 * e + 1], k = ijk[3 * e + 2];
  if (i >= v || j >= v || k >= v)
    throw std::invalid_argument(std::string(op) + ": voxel " + std::to_string(e) + " (" + std::to_string(i) + ", " +
                                std::to_string(j) + ", " + std::to_string(k) + ") is outside a grid of " +
                                std::to_string(v) + "^3");
  return (i * v + j) * v + k;
}

void check_ijk(const char* op, const std::vector<uint16_t>& ijk) {
  if (ijk.size() % 3 != 0)
    throw std::invalid_argument(std::string(op) + ": ijk has " + std::to_string(ijk.size()) +
                                " values, not a multiple of 3");
}

}  // namespace

Tensor densify_features_ijk(const std::vector<uint16_t>& ijk, const std::vector<float>& features, int64_t channels,
                            int64_t v) {
  const char* op = "densify_features_ijk";
  check_ijk(op, ijk);
  return scatter_features(op, ijk.size() / 3, features, channels, v,
                          [&](size_t e) { return ijk_linear(op, ijk, e, v); });
}

Tensor densify_features_linear(const std::vector<int64_t>& index, const std::vector<float>& features,
                               int64_t channels, int64_t v) {
  const char* op = "densify_features_linear";
  const int64_t vol = v * v * v;
  return scatter_features(op, index.size(), features, channels, v, [&](size_t e) {
    if (index[e] < 0 || index[e] >= vol)
      throw std::invalid_argument(std::string(op) + ": voxel index " + std::to_string(index[e]) + " (entry " +
                                  std::to_string(e) + ") is outside a grid of " + std::to_string(v) + "^3");
    return index[e];
  });
}

Tensor densify_labels_ijk(const std::vector<uint16_t>& ijk, const std::vector<uint8_t>& labels, int64_t v) {
  const char* op = "densify_labels_ijk";
  check_ijk(op, ijk);
  check_v(op, v);
  const size_t m = ijk.size() / 3;
  if (labels.size() != m)
    throw std::invalid_argument(std::string(op) + ": " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(m) + " voxels");
  Tensor out = Tensor::zeros({v, v, v}, DType::I64);
  int64_t* o = out.data<int64_t>();
  for (size_t e = 0; e < m; ++e) {
    if (labels[e] >= kHistoryChannels)
      throw std::invalid_argument(std::string(op) + ": label " + std::to_string(labels[e]) + " of voxel " +
                                  std::to_string(e) + " is outside [0, " + std::to_string(kHistoryChannels) + ")");
    o[ijk_linear(op, ijk, e, v)] = labels[e];
  }
  return out;
}

Tensor one_hot_labels(const Tensor& labels, int64_t classes) {
  if (!labels.defined() || labels.dtype() != DType::I64 || (labels.dim() != 3 && labels.dim() != 4) || classes < 1)
    throw std::invalid_argument("one_hot_labels: expected int64 labels [v, v, v] or [N, v, v, v], got " +
                                (labels.defined() ? labels.str() : std::string("undefined")));
  const bool batched = labels.dim() == 4;
  const int64_t N = batched ? labels.size(0) : 1;
  const int64_t vol = labels.numel() / N;
  Shape shape = labels.shape();
  shape.insert(shape.begin() + (batched ? 1 : 0), classes);
  Tensor out = Tensor::zeros(shape);
  float* o = out.data<float>();
  const int64_t* l = labels.data<int64_t>();
  for (int64_t b = 0; b < N; ++b)
    for (int64_t e = 0; e < vol; ++e) {
      const int64_t c = l[b * vol + e];
      if (c < 0 || c >= classes)
        throw std::invalid_argument("one_hot_labels: label " + std::to_string(c) + " outside [0, " +
                                    std::to_string(classes) + ")");
      o[(b * classes + c) * vol + e] = 1.0f;
    }
  return out;
}

Tensor initial_history(const Tensor& voxels) {
  if (!voxels.defined() || voxels.dim() != 4 || voxels.size(0) != kVoxelChannels || voxels.dtype() != DType::F32)
    throw std::invalid_argument("initial_history: expected float32 V_0 [7, v, v, v], got " +
                                (voxels.defined() ? voxels.str() : std::string("undefined")));
  const int64_t vol = voxels.numel() / kVoxelChannels;
  Shape shape = voxels.shape();
  shape[0] = kHistoryChannels;
  Tensor out = Tensor::zeros(shape);
  float* h = out.data<float>();
  const float* occ = voxels.data<float>();  // channel 0 = occupancy
  for (int64_t e = 0; e < vol; ++e) h[(occ[e] > 0 ? 1 : 0) * vol + e] = 1.0f;
  return out;
}

namespace {

Tensor concat_channels(const char* op, const std::vector<Tensor>& parts, const std::vector<int64_t>& channels) {
  const int rank = parts[0].defined() ? parts[0].dim() : 0;
  if (rank != 4 && rank != 5)
    throw std::invalid_argument(std::string(op) + ": inputs must be [C, v, v, v] or [N, C, v, v, v]");
  const int cdim = rank == 5 ? 1 : 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Tensor& t = parts[i];
    if (!t.defined() || t.dim() != rank || t.size(cdim) != channels[i] || t.dtype() != parts[0].dtype())
      throw std::invalid_argument(std::string(op) + ": input " + std::to_string(i) + " must have " +
                                  std::to_string(channels[i]) + " channels, rank " + std::to_string(rank) +
                                  " and dtype " + dtype_name(parts[0].dtype()) + ", got " +
                                  (t.defined() ? t.str() : std::string("undefined")));
    for (int d = cdim + 1; d < rank; ++d)
      if (t.size(d) != parts[0].size(d))
        throw std::invalid_argument(std::string(op) + ": grids differ: " + shape_str(t.shape()) + " vs " +
                                    shape_str(parts[0].shape()));
  }
  return concat(parts, cdim);
}

}  // namespace

Tensor make_aggregation_input(const Tensor& history_prev, const Tensor& voxels_prev, const Tensor& voxels) {
  return concat_channels("make_aggregation_input", {history_prev, voxels_prev, voxels},
                         {kHistoryChannels, kVoxelChannels, kVoxelChannels});
}

Tensor make_joint_input(const Tensor& voxels_prev, const Tensor& voxels) {
  return concat_channels("make_joint_input", {voxels_prev, voxels}, {kVoxelChannels, kVoxelChannels});
}

}  // namespace sfa::models
