#include "infer/paper_figures.h"

#include <cmath>
#include <vector>

namespace sfa::infer {

namespace {

struct Row {
  const char* table;
  const char* method;
  const char* source;                 // the paper table the numbers are copied from
  std::vector<const char*> categories;
  std::vector<double> values;         // NAN = not given
};

// Column orders as in the paper. Table tab:action has no column icons in the source; its 17 columns are taken to
// be in the order of tab:part-discovery (same split sizes 10 + 7).
const std::vector<const char*> kTable12 = {"StorageFurniture", "Scissors", "FoldingChair", "KitchenPot",
                                           "Refrigerator", "Safe", "Knife", "TrashCan", "Laptop", "Box",
                                           "Dishwasher", "Kettle", "Eyeglasses", "Lighter", "Microwave", "Pliers",
                                           "Table"};
const std::vector<const char*> kRevolute = {"StorageFurniture", "Scissors", "Safe", "Knife", "Laptop", "Box",
                                            "Refrigerator", "FoldingChair", "TrashCan", "Microwave", "Dishwasher",
                                            "Lighter", "Eyeglasses", "Pliers", "Kettle"};
const std::vector<const char*> kPrismatic = {"StorageFurniture", "KitchenPot", "Dishwasher", "Table"};

const std::vector<Row>& rows() {
  static const std::vector<Row> r = {
      {"optimal_action_ratio", "sfa", "tab:action (SfA)", kTable12,
       {60.0, 61.6, 77.5, 100, 56.6, 95.0, 90.0, 66.6, 86.0, 73.3, 83.7, 51.6, 19.1, 65.4, 86.6, 70.0, 22.2}},
      {"part_iou", "sfa", "tab:part-discovery (SfA)", kTable12,
       {71.5, 70.1, 93.1, 87.0, 68.9, 92.2, 61.6, 85.2, 75.0, 95.7, 89.1, 78.8, 49.1, 58.6, 85.3, 67.0, 49.3}},
      {"part_iou", "gt-act", "tab:part-discovery (SfA-Percep + GT-Act)", kTable12,
       {79.5, 79.6, 92.5, 94.6, 91.2, 94.7, 82.3, 87.3, 73.4, 80.4, 71.5, 87.9, 92.2, 86.4, 92.9, 83.8, 78.7}},
      {"part_iou", "no-history", "tab:part-discovery (SfA-NoHistory)", kTable12,
       {48.8, 75.9, 86.1, 82.4, 66.1, 89.8, 68.4, 86.7, 64.6, 87.5, 95.6, 69.8, 49.6, 62.7, 83.9, 72.1, 43.6}},
      {"revolute_axis_angle", "sfa", "tab:join rotation error (SfA)", kRevolute,
       {0.39, 0.79, 11.43, 1.02, 5.42, 8.61, 0.44, 2.11, 3.72, 0.49, 3.74, 1.77, 7.52, 1.94, 35.3}},
      {"revolute_axis_angle", "heuristic", "tab:join rotation error (Heuristic)", kRevolute,
       {40.0, 89.8, 75.1, 89.2, 15.4, 10.4, 47.8, 59.64, 9.17, 81.7, 40.5, 88.3, 84.8, 89.2, 79.4}},
      {"prismatic_axis_angle", "sfa", "tab:join rotation error (SfA)", kPrismatic, {1.49, 0.27, 2.82, 3.34}},
      {"prismatic_axis_angle", "heuristic", "tab:join rotation error (Heuristic)", kPrismatic,
       {56.8, 85.9, 81.9, 69.7}},
      {"revolute_axis_position", "sfa", "tab:join position error (SfA)", kRevolute,
       {0.06, 0.12, 0.03, 0.26, 0.24, 0.07, 0.07, 0.01, 0.05, 0.04, 0.05, 0.17, 0.41, 0.13, 0.41}},
      {"revolute_axis_position", "heuristic", "tab:join position error (Heuristic)", kRevolute,
       {0.79, 0.76, 0.71, 0.51, 0.67, 0.46, 0.65, 0.57, 0.48, 0.82, 0.67, 0.76, 1.17, 0.73, 0.42}},
      {"joint_type_accuracy", "sfa", "tab:join Type mAcc (SfA)", {"all"}, {86.7}},
      {"joint_type_accuracy", "heuristic", "tab:join Type mAcc (Heuristic)", {"all"}, {52.7}},
  };
  return r;
}

}  // namespace

std::optional<double> paper_figure(const std::string& table, const std::string& method, const std::string& category) {
  for (const Row& row : rows()) {
    if (table != row.table || method != row.method) continue;
    for (size_t i = 0; i < row.categories.size(); ++i)
      if (category == row.categories[i] && std::isfinite(row.values[i])) return row.values[i];
  }
  return std::nullopt;
}

}  // namespace sfa::infer
