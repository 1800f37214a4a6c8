#include "train/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sfa::train {

double topk_hold_precision(const float* scores, const float* labels, int64_t n, int64_t k) {
  k = std::min(k, n);
  if (k <= 0) return 0;
  std::vector<int64_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  // Ties by index, so the metric does not depend on the sort implementation.
  std::partial_sort(idx.begin(), idx.begin() + k, idx.end(), [&](int64_t a, int64_t b) {
    return scores[a] > scores[b] || (scores[a] == scores[b] && a < b);
  });
  int64_t hits = 0;
  for (int64_t i = 0; i < k; ++i) hits += labels[idx[i]] > 0.5f;
  return static_cast<double>(hits) / static_cast<double>(k);
}

PushOutcome best_push(const float* flow, const float* gt, int64_t n, double still, const float* reversible,
                      const double* scores) {
  PushOutcome out;
  int64_t best = -1;
  double best_score = -1;
  for (int64_t i = 0; i < n; ++i) {
    const double m = scores ? scores[i] : std::hypot(flow[3 * i], flow[3 * i + 1], flow[3 * i + 2]);
    if (m > best_score) best_score = m, best = i;
  }
  if (best < 0) return out;
  const float* f = flow + 3 * best;
  const double best_mag = std::hypot(f[0], f[1], f[2]);
  const float* g = gt + 3 * best;
  const double gm = std::hypot(g[0], g[1], g[2]);
  if (gm < still || best_mag <= 0) return out;
  out.on_moving_point = true;
  const double c = (f[0] * g[0] + f[1] * g[1] + f[2] * g[2]) / (best_mag * gm);
  out.angle_deg = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
  if (reversible && reversible[best] != 0) out.angle_deg = std::min(out.angle_deg, 180.0 - out.angle_deg);
  return out;
}

std::map<int, double> part_ious(const int64_t* predicted, const int64_t* truth, int64_t voxels) {
  int64_t inter[7] = {0}, pred[7] = {0}, gt[7] = {0};
  for (int64_t x = 0; x < voxels; ++x) {
    const int64_t p = predicted[x], t = truth[x];
    if (p >= 0 && p < 7) ++pred[p];
    if (t >= 0 && t < 7) ++gt[t];
    if (p == t && p >= 0 && p < 7) ++inter[p];
  }
  std::map<int, double> out;
  for (int l = 1; l < 7; ++l)
    if (gt[l] > 0) out[l] = static_cast<double>(inter[l]) / static_cast<double>(gt[l] + pred[l] - inter[l]);
  return out;
}

void MetricTable::add(const std::string& name, double value) {
  auto it = sums_.find(name);
  if (it == sums_.end()) {
    order_.push_back(name);
    it = sums_.emplace(name, std::make_pair(0.0, int64_t{0})).first;
  }
  it->second.first += value;
  it->second.second += 1;
}

std::vector<std::pair<std::string, double>> MetricTable::means() const {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& n : order_) {
    const auto& s = sums_.at(n);
    out.emplace_back(n, s.first / static_cast<double>(s.second));
  }
  return out;
}

}  // namespace sfa::train
