// The per-object result files (infer/score_json.h) and the report (infer/eval_report.h) on hand-made results.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/text_file.h"
#include "infer/eval_job.h"
#include "infer/eval_report.h"
#include "infer/iou_curve_plot.h"
#include "infer/score_json.h"

using namespace sfa::infer;
namespace fs = std::filesystem;

namespace {

// One Safe, scored by two methods: sfa (ratio 0.8, IoU 0.75, door axis 2°) and heuristic (0.4, 0.5, 30°).
std::string result_json(const char* method, double ratio, double iou, double axis_deg, double position) {
  std::ostringstream s;
  s << R"({"version": 2, "object_id": "Safe_0", "category": "Safe", "method": ")" << method
    << R"(", "seed": 5, "steps": 5, "optimal_steps": )" << static_cast<int>(std::lround(ratio * 5))
    << R"(, "movable_joints": 1, "optimal_action_ratio": )" << ratio << R"(, "push_on_target_ratio": 0.6, "hold_on_base_ratio": 1.0, "push_direction_error_deg": 12.5)"
    << R"(, "mean_part_iou": )" << iou
    << R"(, "seconds_total": 12.5, "iou_after_step": [0.2, 0.4, 0.5, 0.6, )" << iou << R"(],
      "parts": [
        {"truth_id": 1, "predicted_label": 1, "iou": 0.9, "chamfer": null, "truth_type": -1, "predicted_type": -1,
         "joint_found": false, "type_correct": false, "axis_angle_deg": null, "axis_position_error": null,
         "state_error": null},
        {"truth_id": 2, "predicted_label": 2, "iou": 0.6, "chamfer": 3.5, "truth_type": 0, "predicted_type": 0,
         "joint_found": true, "type_correct": true, "axis_angle_deg": )"
    << axis_deg << R"(, "axis_position_error": )" << position << R"(, "state_error": 4.0}]})";
  return s.str();
}

fs::path temp_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("sfa_test_eval_report_") + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The markdown row of `category` in the section whose heading starts with `title`.
std::string table_row(const std::string& md, const std::string& title, const std::string& category) {
  const size_t section = md.find("## " + title);
  if (section == std::string::npos) return "";
  const size_t row = md.find("| " + category + " |", section);
  if (row == std::string::npos) return "";
  const size_t line = md.rfind('\n', row) + 1;
  return md.substr(line, md.find('\n', row) - line);
}

}  // namespace

TEST(ScoreJson, RoundTripsEveryFieldAndNaN) {
  EpisodeScore s;
  s.object_id = "Box_3", s.category = "Box", s.method = "gt-act", s.seed = 18446744073709551615ull;
  s.steps = 5, s.optimal_steps = 3, s.movable_joints = 2, s.optimal_action_ratio = 0.6;
  s.mean_part_iou = 0.1 + 0.2, s.seconds_total = 3.25, s.iou_after_step = {0.1, NAN, 1.0 / 3.0};
  PartScore p;
  p.truth_id = 2, p.predicted_label = 4, p.iou = 2.0 / 3.0, p.chamfer = NAN, p.truth_type = 1, p.predicted_type = 0;
  p.joint_found = true, p.axis_angle_deg = 12.5, p.axis_position_error = NAN, p.state_error = 0.125;
  s.parts = {p};
  const EpisodeScore r = score_from_json(score_to_json(s), "x.json");
  EXPECT_EQ(r.object_id, "Box_3");
  EXPECT_EQ(r.seed, s.seed);
  EXPECT_EQ(r.mean_part_iou, s.mean_part_iou);  // bit-exact: 17 digits
  ASSERT_EQ(r.iou_after_step.size(), 3u);
  EXPECT_TRUE(std::isnan(r.iou_after_step[1]));
  EXPECT_EQ(r.iou_after_step[2], 1.0 / 3.0);
  ASSERT_EQ(r.parts.size(), 1u);
  EXPECT_EQ(r.parts[0].predicted_label, 4);
  EXPECT_EQ(r.parts[0].iou, 2.0 / 3.0);
  EXPECT_TRUE(std::isnan(r.parts[0].chamfer));
  EXPECT_TRUE(std::isnan(r.parts[0].axis_position_error));
  EXPECT_TRUE(r.parts[0].joint_found);
  EXPECT_FALSE(r.parts[0].type_correct);
  EXPECT_EQ(r.parts[0].state_error, 0.125);
}

TEST(ScoreJson, BadFilesNameTheFileAndTheProblem) {
  auto message = [](const std::string& text) {
    try {
      score_from_json(text, "eval/results/sfa/a.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{ not json").find("eval/results/sfa/a.json: not valid JSON"), std::string::npos);
  EXPECT_NE(message(R"({"version": 7})").find("result version 7"), std::string::npos);
  const std::string no_parts = result_json("sfa", 0.8, 0.75, 2, 0.05);
  std::string broken = no_parts;
  broken.replace(broken.find("\"mean_part_iou\""), 15, "\"mean_part_iox\"");
  EXPECT_NE(message(broken).find("missing field 'mean_part_iou'"), std::string::npos) << message(broken);
  EXPECT_THROW(read_score_json("/nonexistent/a.json"), std::runtime_error);
}

TEST(EvalReport, TablesFromTwoHandMadeResults) {
  const fs::path dir = temp_dir("tables");
  std::ofstream(dir / "sfa.json") << result_json("sfa", 0.8, 0.75, 2.0, 0.05);
  std::ofstream(dir / "heuristic.json") << result_json("heuristic", 0.4, 0.5, 30.0, 0.5);
  const std::vector<EpisodeScore> scores = {read_score_json(dir / "sfa.json"), read_score_json(dir / "heuristic.json")};
  ReportContext context{"sfa eval --objects procedural:train --count 1", {"sfa", "heuristic"}, {}};
  write_report(dir, scores, context);
  const std::string md = sfa::core::read_text(dir / "report.md"), csv = sfa::core::read_text(dir / "report.csv");
  EXPECT_NE(md.find("Command: `sfa eval --objects procedural:train --count 1`"), std::string::npos);
  // Higher is better: sfa's 80 % in bold; the paper's SfA figure for Safe (tab:action) beside it.
  EXPECT_EQ(table_row(md, "Optimal action ratio", "Safe"), "| train | Safe | **80.0** | 40.0 | 95.0 |");
  // Part IoU: the paper gives SfA and (since the heuristic ran) no heuristic column for this table.
  EXPECT_EQ(table_row(md, "Part IoU", "Safe"), "| train | Safe | **75.0** | 50.0 | 92.2 |");
  // Lower is better: 2° beats 30°; paper SfA 11.43°, paper Heuristic 75.1° for Safe (tab:join).
  EXPECT_EQ(table_row(md, "Revolute axis angle error", "Safe"), "| train | Safe | **2.00** | 30.00 | 11.43 | 75.10 |");
  EXPECT_EQ(table_row(md, "Revolute axis position error", "Safe"), "| train | Safe | **0.050** | 0.500 | 0.030 | 0.710 |");
  // Joint type accuracy: both found the revolute door; the paper's mAcc sits in the overall mean row.
  EXPECT_NE(md.find("| all | *mean* | **100.0** | **100.0** | 86.7 | 52.7 |"), std::string::npos);  // a tie: both bold
  EXPECT_NE(csv.find("optimal_action_ratio,train,Safe,sfa,80,1\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("optimal_action_ratio,train,Safe,paper:sfa,95,\n"), std::string::npos);
  EXPECT_NE(csv.find("revolute_axis_angle,train,Safe,heuristic,30,1\n"), std::string::npos);
  // IoU curve: the mean per step, one row per method.
  EXPECT_NE(md.find("| sfa | blue | 20.0 | 40.0 | 50.0 | 60.0 | 75.0 |"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(dir / "iou_steps.png"));
  EXPECT_GT(fs::file_size(dir / "iou_steps.png"), 500u);
  fs::remove_all(dir);
}

TEST(EvalReport, CategorySplits) {
  EXPECT_EQ(category_split("Safe"), "train");
  EXPECT_EQ(category_split("Microwave"), "unseen");
  EXPECT_EQ(category_split("Toaster"), "other");
}

// Median tables: per category the median of its joints, per split the median of the split's joints pooled (not a
// mean of category medians).
TEST(EvalReport, MedianAxisErrorPoolsTheSplit) {
  auto score = [](const char* object, const char* category, std::vector<double> axis_deg) {
    EpisodeScore s;
    s.object_id = object, s.category = category, s.method = "sfa", s.steps = 5;
    for (double a : axis_deg) {
      PartScore p;
      p.truth_type = 0, p.joint_found = true, p.axis_angle_deg = a;
      s.parts.push_back(p);
    }
    PartScore prismatic;  // not a revolute joint: in neither revolute table
    prismatic.truth_type = 1, prismatic.axis_angle_deg = 80.0;
    s.parts.push_back(prismatic);
    return s;
  };
  const std::vector<EpisodeScore> scores = {score("Safe_0", "Safe", {2.0}), score("Safe_1", "Safe", {30.0, 4.0}),
                                            score("Microwave_0", "Microwave", {10.0})};
  const std::vector<ReportTable> tables = build_report_tables(scores, {"sfa"});
  auto row = [&](const std::string& id, const std::string& split, const std::string& label) {
    for (const ReportTable& t : tables)
      if (t.id == id)
        for (const ReportRow& r : t.rows)
          if (r.split == split && r.label == label) return r;
    ADD_FAILURE() << "no row " << id << " " << split << " " << label;
    return ReportRow{};
  };
  EXPECT_DOUBLE_EQ(row("revolute_axis_angle_median", "train", "Safe").values[0], 4.0);  // {2, 4, 30}
  EXPECT_DOUBLE_EQ(row("revolute_axis_angle_median", "unseen", "Microwave").values[0], 10.0);
  EXPECT_DOUBLE_EQ(row("revolute_axis_angle_median", "all", "median").values[0], 7.0);  // {2, 4, 10, 30}
  EXPECT_EQ(row("revolute_axis_angle_median", "all", "median").counts[0], 4);
  EXPECT_DOUBLE_EQ(row("revolute_axis_angle", "all", "mean").values[0], (12.0 + 10.0) / 2);  // category means
  EXPECT_DOUBLE_EQ(row("prismatic_axis_angle_median", "all", "median").values[0], 80.0);
  const std::string md = report_markdown(tables, scores, ReportContext{"x", {"sfa"}, {}});
  EXPECT_NE(md.find("| all | *median* | 7.00 |"), std::string::npos) << md;
}

// report.md names each method's curve by its colour: no two methods of one run share one.
TEST(EvalReport, EveryMethodHasItsOwnCurveColour) {
  std::set<std::string> names;
  for (size_t k = 0; k < eval_method_names().size(); ++k) names.insert(curve_colour_name(static_cast<int>(k)));
  EXPECT_EQ(names.size(), eval_method_names().size());
}
