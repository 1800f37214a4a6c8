#include "infer/eval_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "datagen/procedural/categories.h"
#include "core/image.h"
#include "infer/iou_curve_plot.h"
#include "infer/paper_figures.h"
#include "core/text_file.h"

namespace sfa::infer {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The paper's column order; categories sfa does not know follow, sorted by name.
int category_rank(const std::string& category) {
  const auto& all = datagen::procedural::categories();
  for (size_t i = 0; i < all.size(); ++i)
    if (all[i].name == category) return static_cast<int>(i);
  return static_cast<int>(all.size());
}

// What one table averages: per object (`object`) or per GT part (`part`); NaN = this item is not counted.
// A `median` table gives per category the median of its items, and per split the median of all the split's items
// pooled (row label "median"), not a mean of category medians.
struct TableSpec {
  const char* id;
  const char* title;
  const char* unit;
  bool higher_is_better;
  int decimals;
  std::function<double(const EpisodeScore&)> object;
  std::function<double(const PartScore&)> part;
  bool median = false;
};

bool movable(const PartScore& p) { return p.truth_type >= 0; }
double finite_or_nan(bool use, double x) { return use && std::isfinite(x) ? x : kNaN; }

const std::vector<TableSpec>& table_specs() {
  static const std::vector<TableSpec> specs = {
      {"optimal_action_ratio", "Optimal action ratio", "%", true, 1,
       [](const EpisodeScore& s) { return s.steps > 0 ? 100.0 * s.optimal_action_ratio : kNaN; }, nullptr},
      {"part_iou", "Part IoU (mean over GT parts, base included)", "%", true, 1,
       [](const EpisodeScore& s) { return s.parts.empty() ? kNaN : 100.0 * s.mean_part_iou; }, nullptr},
      {"joint_type_accuracy", "Joint type accuracy (a missed joint counts as wrong)", "%", true, 1, nullptr,
       [](const PartScore& p) { return movable(p) ? (p.type_correct ? 100.0 : 0.0) : kNaN; }},
      {"joints_found", "Joints found (GT joints whose matched part has a joint)", "%", true, 1, nullptr,
       [](const PartScore& p) { return movable(p) ? (p.joint_found ? 100.0 : 0.0) : kNaN; }},
      {"revolute_axis_angle", "Revolute axis angle error", "°", false, 2, nullptr,
       [](const PartScore& p) { return finite_or_nan(p.truth_type == kRevolute, p.axis_angle_deg); }},
      {"revolute_axis_position", "Revolute axis position error (normalised unit)", "", false, 3, nullptr,
       [](const PartScore& p) { return finite_or_nan(p.truth_type == kRevolute, p.axis_position_error); }},
      {"prismatic_axis_angle", "Prismatic axis angle error", "°", false, 2, nullptr,
       [](const PartScore& p) { return finite_or_nan(p.truth_type == kPrismatic, p.axis_angle_deg); }},
      // Issue 15's goal is a median axis error: a few joints read 90° off dominate the means above.
      {"revolute_axis_angle_median", "Revolute axis angle error, median", "°", false, 2, nullptr,
       [](const PartScore& p) { return finite_or_nan(p.truth_type == kRevolute, p.axis_angle_deg); }, true},
      {"prismatic_axis_angle_median", "Prismatic axis angle error, median", "°", false, 2, nullptr,
       [](const PartScore& p) { return finite_or_nan(p.truth_type == kPrismatic, p.axis_angle_deg); }, true},
      {"revolute_state_error", "Revolute joint state error", "°", false, 2, nullptr,
       [](const PartScore& p) { return finite_or_nan(p.truth_type == kRevolute, p.state_error); }},
      {"prismatic_state_error", "Prismatic joint state error (normalised unit)", "", false, 3, nullptr,
       [](const PartScore& p) { return finite_or_nan(p.truth_type == kPrismatic, p.state_error); }},
      {"push_on_target", "Push on a part worth moving: undiscovered, any once all are (action diagnosis)", "%", true, 1,
       [](const EpisodeScore& s) { return s.steps > 0 ? 100.0 * s.push_on_target_ratio : kNaN; }, nullptr},
      {"hold_on_base", "Hold on the base (action diagnosis)", "%", true, 1,
       [](const EpisodeScore& s) { return s.steps > 0 ? 100.0 * s.hold_on_base_ratio : kNaN; }, nullptr},
      {"push_direction_error", "Push direction error on a movable part (action diagnosis)", "°", false, 1,
       [](const EpisodeScore& s) { return s.push_direction_error_deg; }, nullptr},
      {"chamfer_distance", "Chamfer distance ×1000 (squared L2, 10k samples per mesh, both directions summed)", "",
       false, 2, nullptr, [](const PartScore& p) { return p.chamfer; }},
  };
  return specs;
}

struct Accumulator {
  std::vector<double> values;  // the finite ones added
  void add(double x) {
    if (std::isfinite(x)) values.push_back(x);
  }
  int count() const { return static_cast<int>(values.size()); }
  double mean() const {
    double sum = 0;
    for (double x : values) sum += x;
    return values.empty() ? kNaN : sum / static_cast<double>(values.size());
  }
  double median() const {  // the mean of the two middle values for an even count
    if (values.empty()) return kNaN;
    std::vector<double> v = values;
    const size_t h = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + h, v.end());
    const double upper = v[h];
    if (v.size() % 2) return upper;
    return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + h));
  }
  double value(bool median_table) const { return median_table ? median() : mean(); }
};

std::string format_value(double x, int decimals) {
  if (!std::isfinite(x)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

}  // namespace

std::string category_split(const std::string& category) {
  for (const auto& c : datagen::procedural::categories())
    if (c.name == category) return datagen::procedural::split_name(c.split);
  return "other";
}

std::vector<ReportTable> build_report_tables(const std::vector<EpisodeScore>& scores,
                                             const std::vector<std::string>& methods) {
  std::vector<std::string> categories;
  for (const EpisodeScore& s : scores)
    if (std::find(categories.begin(), categories.end(), s.category) == categories.end())
      categories.push_back(s.category);
  std::sort(categories.begin(), categories.end(), [](const std::string& a, const std::string& b) {
    const int ra = category_rank(a), rb = category_rank(b);
    return ra != rb ? ra < rb : a < b;
  });
  const size_t m = methods.size();
  auto method_index = [&](const std::string& name) {
    return static_cast<size_t>(std::find(methods.begin(), methods.end(), name) - methods.begin());
  };

  std::vector<ReportTable> tables;
  for (const TableSpec& spec : table_specs()) {
    ReportTable t;
    t.id = spec.id, t.title = spec.title, t.unit = spec.unit;
    t.higher_is_better = spec.higher_is_better, t.decimals = spec.decimals, t.methods = methods;
    // The paper's SfA figures always; its other methods' figures when that method ran.
    for (const char* pm : {"sfa", "gt-act", "no-history", "heuristic"}) {
      if (std::string(pm) != "sfa" && method_index(pm) == m) continue;
      bool any = false;
      for (const auto& c : datagen::procedural::categories()) any = any || paper_figure(spec.id, pm, c.name);
      if (any || paper_figure(spec.id, pm, "all")) t.paper_methods.push_back(pm);
    }
    // Per category and method: the pooled mean over its objects (or parts).
    std::map<std::string, std::vector<Accumulator>> per_category;
    for (const std::string& c : categories) per_category[c].resize(m);
    for (const EpisodeScore& s : scores) {
      const size_t k = method_index(s.method);
      if (k == m) continue;
      Accumulator& acc = per_category[s.category][k];
      if (spec.object) acc.add(spec.object(s));
      else
        for (const PartScore& p : s.parts) acc.add(spec.part(p));
    }
    auto paper_row = [&](const std::string& category) {
      std::vector<double> out;
      for (const std::string& pm : t.paper_methods) out.push_back(paper_figure(spec.id, pm, category).value_or(kNaN));
      return out;
    };
    auto mean_row = [&](const std::string& split, const std::vector<std::string>& cats) {
      ReportRow row{split, spec.median ? "median" : "mean", std::vector<double>(m, kNaN), std::vector<int>(m, 0),
                    paper_row(split == "all" ? "all" : "")};
      for (size_t k = 0; k < m; ++k) {
        Accumulator over_categories, pooled;
        for (const std::string& c : cats) {
          over_categories.add(per_category[c][k].mean());
          for (double x : per_category[c][k].values) pooled.add(x);
          row.counts[k] += per_category[c][k].count();
        }
        row.values[k] = spec.median ? pooled.median() : over_categories.mean();
      }
      return row;
    };
    std::vector<std::string> all_cats;
    for (const char* split : {"train", "unseen", "other"}) {
      std::vector<std::string> cats;
      for (const std::string& c : categories)
        if (category_split(c) == split) cats.push_back(c);
      if (cats.empty()) continue;
      for (const std::string& c : cats) {
        ReportRow row{split, c, std::vector<double>(m), std::vector<int>(m), paper_row(c)};
        for (size_t k = 0; k < m; ++k)
          row.values[k] = per_category[c][k].value(spec.median), row.counts[k] = per_category[c][k].count();
        t.rows.push_back(row);
      }
      t.rows.push_back(mean_row(split, cats));
      all_cats.insert(all_cats.end(), cats.begin(), cats.end());
    }
    if (!all_cats.empty()) t.rows.push_back(mean_row("all", all_cats));
    tables.push_back(std::move(t));
  }
  return tables;
}

std::vector<double> iou_curve(const std::vector<EpisodeScore>& scores, const std::string& method) {
  std::vector<Accumulator> acc;
  for (const EpisodeScore& s : scores) {
    if (s.method != method) continue;
    if (acc.size() < s.iou_after_step.size()) acc.resize(s.iou_after_step.size());
    for (size_t t = 0; t < s.iou_after_step.size(); ++t) acc[t].add(s.iou_after_step[t]);
  }
  std::vector<double> out;
  for (const Accumulator& a : acc) out.push_back(a.mean());
  return out;
}

std::string report_markdown(const std::vector<ReportTable>& tables, const std::vector<EpisodeScore>& scores,
                            const ReportContext& context) {
  std::ostringstream md;
  md << "# sfa eval report\n\n";
  md << "Command: `" << context.command_line << "`\n\n";
  md << "Metrics and methods: docs/eval.md. Per category the mean over its objects (optimal action ratio, part "
        "IoU) or over its GT parts / joints (the others); `mean` rows average the categories above them. Bold: the "
        "best of our methods in the row. `paper ...` columns: the figures of the paper's tables "
        "(../shared/paper/structure_from_action.tex); – where none.\n\n";
  md << "| method | objects | wall-clock per object (s, mean) | max (s) |\n|---|---:|---:|---:|\n";
  for (const std::string& method : context.methods) {
    Accumulator seconds;
    double max_s = 0;
    for (const EpisodeScore& s : scores)
      if (s.method == method) seconds.add(s.seconds_total), max_s = std::max(max_s, s.seconds_total);
    md << "| " << method << " | " << seconds.count() << " | " << format_value(seconds.mean(), 1) << " | "
       << format_value(seconds.count() ? max_s : kNaN, 1) << " |\n";
  }
  if (!context.failed.empty()) {
    md << "\nFailed (not in the tables):\n\n";
    for (const std::string& f : context.failed) md << "- " << f << "\n";
  }
  for (const ReportTable& t : tables) {
    md << "\n## " << t.title << (t.unit.empty() ? "" : " (" + t.unit + ")") << (t.higher_is_better ? " ↑" : " ↓")
       << "\n\n| split | category |";
    for (const std::string& method : t.methods) md << " " << method << " |";
    for (const std::string& pm : t.paper_methods) md << " paper " << pm << " |";
    md << "\n|---|---|";
    for (size_t k = 0; k < t.methods.size() + t.paper_methods.size(); ++k) md << "---:|";
    md << "\n";
    for (const ReportRow& row : t.rows) {
      double best = kNaN;
      int finite = 0;
      for (double v : row.values) {
        if (!std::isfinite(v)) continue;
        ++finite;
        if (!std::isfinite(best) || (t.higher_is_better ? v > best : v < best)) best = v;
      }
      const bool is_mean = row.label == "mean" || row.label == "median";
      md << "| " << row.split << " | " << (is_mean ? "*" + row.label + "*" : row.label) << " |";
      for (double v : row.values) {
        // Bold compares the printed values, so a tie in the table is a tie in bold.
        const bool bold = finite >= 2 && std::isfinite(v) && format_value(v, t.decimals) == format_value(best, t.decimals);
        md << " " << (bold ? "**" : "") << format_value(v, t.decimals) << (bold ? "**" : "") << " |";
      }
      for (double v : row.paper) md << " " << format_value(v, t.decimals) << " |";
      md << "\n";
    }
  }
  md << "\n## Part IoU w.r.t. steps (%)\n\n![IoU w.r.t. steps](iou_steps.png)\n\n| method | colour |";
  size_t steps = 0;
  for (const std::string& method : context.methods) steps = std::max(steps, iou_curve(scores, method).size());
  for (size_t t = 1; t <= steps; ++t) md << " t=" << t << " |";
  md << "\n|---|---|";
  for (size_t t = 0; t < steps; ++t) md << "---:|";
  md << "\n";
  for (size_t k = 0; k < context.methods.size(); ++k) {
    const std::vector<double> curve = iou_curve(scores, context.methods[k]);
    md << "| " << context.methods[k] << " | " << curve_colour_name(static_cast<int>(k)) << " |";
    for (size_t t = 0; t < steps; ++t) md << " " << format_value(t < curve.size() ? 100 * curve[t] : kNaN, 1) << " |";
    md << "\n";
  }
  return md.str();
}

std::string report_csv(const std::vector<ReportTable>& tables) {
  std::ostringstream csv;
  csv << "table,split,category,column,value,count\n";
  auto number = [](double x) {
    if (!std::isfinite(x)) return std::string();
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return std::string(buf);
  };
  for (const ReportTable& t : tables)
    for (const ReportRow& row : t.rows) {
      for (size_t k = 0; k < t.methods.size(); ++k)
        csv << t.id << "," << row.split << "," << row.label << "," << t.methods[k] << "," << number(row.values[k])
            << "," << row.counts[k] << "\n";
      for (size_t k = 0; k < t.paper_methods.size(); ++k)
        if (std::isfinite(row.paper[k]))
          csv << t.id << "," << row.split << "," << row.label << ",paper:" << t.paper_methods[k] << ","
              << number(row.paper[k]) << ",\n";
    }
  return csv.str();
}

void write_report(const std::filesystem::path& dir, const std::vector<EpisodeScore>& scores,
                  const ReportContext& context) {
  std::filesystem::create_directories(dir);
  const std::vector<ReportTable> tables = build_report_tables(scores, context.methods);
  core::write_text_atomic(dir / "report.md", report_markdown(tables, scores, context));
  core::write_text_atomic(dir / "report.csv", report_csv(tables));
  std::vector<std::vector<double>> curves;
  for (const std::string& method : context.methods) curves.push_back(iou_curve(scores, method));
  const std::filesystem::path png = dir / "iou_steps.png", tmp = dir / "iou_steps.tmp.png";
  core::write_png(tmp, plot_iou_curves(curves, 640, 400, context.methods));
  std::filesystem::rename(tmp, png);
}

}  // namespace sfa::infer
