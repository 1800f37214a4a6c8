#include "infer/part_matching.h"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

namespace sfa::infer {

namespace {

// Hungarian method with row/column potentials for n <= m (n rows, m columns), 1-based internally: adds one row
// at a time and grows an alternating tree by Dijkstra-like steps over the reduced costs.
std::vector<int> assign_rows(const std::vector<double>& a, int n, int m) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);  // p[j]: row matched to column j (0 = none)
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a[(i0 - 1) * m + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) u[p[j]] += delta, v[j] -= delta;
        else minv[j] -= delta;
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
  return row_to_col;
}

}  // namespace

std::vector<int> hungarian_min_cost(const std::vector<double>& cost, int rows, int cols) {
  if (rows < 0 || cols < 0 || cost.size() != static_cast<size_t>(rows) * static_cast<size_t>(cols))
    throw std::invalid_argument("hungarian_min_cost: cost matrix size does not match rows x cols");
  if (rows == 0 || cols == 0) return std::vector<int>(rows, -1);
  if (rows <= cols) return assign_rows(cost, rows, cols);
  std::vector<double> transposed(cost.size());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) transposed[c * rows + r] = cost[r * cols + c];
  const std::vector<int> col_to_row = assign_rows(transposed, cols, rows);
  std::vector<int> row_to_col(rows, -1);
  for (int c = 0; c < cols; ++c) row_to_col[col_to_row[c]] = c;
  return row_to_col;
}

std::vector<PartMatch> match_parts(const std::vector<int32_t>& predicted, const std::vector<int32_t>& truth) {
  if (predicted.size() != truth.size())
    throw std::invalid_argument("match_parts: predicted (" + std::to_string(predicted.size()) + ") and truth (" +
                                std::to_string(truth.size()) + ") label volumes differ in size");
  std::map<int, int64_t> truth_count, pred_count;
  std::map<std::pair<int, int>, int64_t> both;  // (truth id, predicted label) -> intersection
  for (size_t i = 0; i < truth.size(); ++i) {
    const int t = truth[i], p = predicted[i];
    if (t >= 1) ++truth_count[t];
    if (p >= 1) ++pred_count[p];
    if (t >= 1 && p >= 1) ++both[{t, p}];
  }
  std::vector<int> truth_ids, pred_labels;
  for (const auto& [id, n] : truth_count) truth_ids.push_back(id);
  for (const auto& [label, n] : pred_count) pred_labels.push_back(label);
  const int rows = static_cast<int>(truth_ids.size()), cols = static_cast<int>(pred_labels.size());
  std::vector<double> iou(static_cast<size_t>(rows) * cols, 0.0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const auto it = both.find({truth_ids[r], pred_labels[c]});
      if (it == both.end()) continue;
      const double inter = static_cast<double>(it->second);
      iou[r * cols + c] = inter / (truth_count[truth_ids[r]] + pred_count[pred_labels[c]] - inter);
    }
  std::vector<double> cost(iou.size());
  std::transform(iou.begin(), iou.end(), cost.begin(), [](double x) { return -x; });
  const std::vector<int> assignment = hungarian_min_cost(cost, rows, cols);
  std::vector<PartMatch> out(rows);
  for (int r = 0; r < rows; ++r) {
    out[r].truth_id = truth_ids[r];
    out[r].truth_voxels = truth_count[truth_ids[r]];
    const int c = assignment[r];
    if (c >= 0 && iou[r * cols + c] > 0) {
      out[r].predicted_label = pred_labels[c];
      out[r].iou = iou[r * cols + c];
    }
  }
  return out;
}

}  // namespace sfa::infer
