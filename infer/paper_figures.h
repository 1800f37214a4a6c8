// The figures the paper reports (../shared/paper/structure_from_action.tex), for the report to set beside ours.
// Only what the paper's tables give: per category, per method where the paper ran that method.
#pragma once
#include <optional>
#include <string>

namespace sfa::infer {

// `table`: a report table id (docs/eval.md): optimal_action_ratio, part_iou, joint_type_accuracy,
// revolute_axis_angle, revolute_axis_position, prismatic_axis_angle. `method`: sfa, gt-act, no-history,
// heuristic. `category`: a category name, or "all" for the paper's overall figure (type mAcc). Percentages as in
// the paper (0-100). nullopt where the paper gives no figure.
std::optional<double> paper_figure(const std::string& table, const std::string& method, const std::string& category);

}  // namespace sfa::infer
