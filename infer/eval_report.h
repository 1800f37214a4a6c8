// The report of `sfa eval` (docs/eval.md "Report"): from the per-object scores of every method, the paper's
// tables — optimal action ratio, part IoU, joints — plus the Chamfer distance and joint state error, per
// category, split into training-category instances and unseen categories, one column per method (best per row
// in bold) and the paper's figures beside them; as report.md and report.csv, and the "IoU w.r.t. steps" curve.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "infer/metrics.h"

namespace sfa::infer {

struct ReportRow {
  std::string split;                 // "train", "unseen", "other" (a category sfa does not know), "all"
  std::string label;                 // a category, or "mean" (mean over the split's categories), or "median"
                                     // (median of the split's items pooled, in a median table)
  std::vector<double> values;        // per method; NaN = nothing to score
  std::vector<int> counts;           // per method: objects (object-level tables) or parts/joints scored
  std::vector<double> paper;         // per paper column
};

struct ReportTable {
  std::string id, title, unit;
  bool higher_is_better = true;
  int decimals = 1;
  std::vector<std::string> methods;        // our columns
  std::vector<std::string> paper_methods;  // methods the paper gives figures for in this table
  std::vector<ReportRow> rows;
};

// Training-category, unseen or other ("train" / "unseen" / "other"), from the procedural registry.
std::string category_split(const std::string& category);

// Every table; `methods` fixes the column order (methods without scores get empty columns).
std::vector<ReportTable> build_report_tables(const std::vector<EpisodeScore>& scores,
                                             const std::vector<std::string>& methods);
// Mean over a method's objects of the part IoU after step t (index t - 1); NaN where no object has step t.
std::vector<double> iou_curve(const std::vector<EpisodeScore>& scores, const std::string& method);

struct ReportContext {
  std::string command_line;
  std::vector<std::string> methods;
  std::vector<std::string> failed;  // "<method> <object>: <error>" of the pairs without a result
};

std::string report_markdown(const std::vector<ReportTable>& tables, const std::vector<EpisodeScore>& scores,
                            const ReportContext& context);
// Long form: table,split,category,column,value,count (column = a method, or paper:<method>).
std::string report_csv(const std::vector<ReportTable>& tables);

// report.md, report.csv and iou_steps.png into `dir`, each written atomically.
void write_report(const std::filesystem::path& dir, const std::vector<EpisodeScore>& scores,
                  const ReportContext& context);

}  // namespace sfa::infer
