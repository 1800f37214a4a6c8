// result.png of `sfa infer`: one panel per interaction step — the observed cloud P_{t-1} coloured by the part label
// each point has in the history after the step, the hold point (a black and white target) and the push arrow
// (ending at the push point, along the push direction) — and a last panel with the part meshes (flat shaded, one
// colour per part) and the joint axes drawn as lines through the pivot (revolute magenta, prismatic blue). Every
// panel is seen from the same fixed oblique camera (in front of the object's +X face, from the right and above) and
// carries a title and a legend. Panels are laid out three per row.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.h"
#include "infer/articulated_model.h"

namespace sfa::infer {

struct ResultPanelStep {
  std::vector<float> points;    // [n, 9] row-major: xyz, normal, rgb of P_{t-1} (normalised world frame)
  std::vector<int32_t> labels;  // [n] part label of each point in the history after the step (0 free, 1 base, 2..)
  Eigen::Vector3f hold_point = Eigen::Vector3f::Zero();
  Eigen::Vector3f push_point = Eigen::Vector3f::Zero();
  Eigen::Vector3f push_direction = Eigen::Vector3f::UnitX();  // normalised here; zero draws no arrow
  std::string title;            // e.g. "step 2: part 3 moved"
};

struct ResultImageConfig {
  int panel_size = 360;         // pixels of each panel's picture (square), title and legend rows come on top
};

// The picture in memory. Throws std::invalid_argument when points.size() != 9 * labels.size() for a step or
// panel_size < 64.
core::Image render_result_image(const std::vector<ResultPanelStep>& steps, const ArticulatedModel& model,
                                      const ResultImageConfig& config = {});

// render_result_image written as PNG atomically (temp file + rename); throws std::runtime_error naming the file
// when it cannot be written.
void write_result_png(const std::filesystem::path& file, const std::vector<ResultPanelStep>& steps,
                      const ArticulatedModel& model, const ResultImageConfig& config = {});

// Layout of the picture, so callers and tests know where each panel is: panel p (steps first, the model last)
// has its top-left corner at panel_origin(p) and covers panel_width() x panel_height() pixels.
struct ResultLayout {
  int panels = 1, columns = 1, rows = 1;
  int panel_size = 360, title_height = 30, legend_height = 40, gap = 6;  // legend: two lines
  int panel_width() const { return panel_size; }
  int panel_height() const { return title_height + panel_size + legend_height; }
  int width() const { return columns * panel_width() + (columns + 1) * gap; }
  int height() const { return rows * panel_height() + (rows + 1) * gap; }
  Eigen::Vector2i panel_origin(int p) const {
    return {gap + (p % columns) * (panel_width() + gap), gap + (p / columns) * (panel_height() + gap)};
  }
};
ResultLayout result_layout(int num_steps, const ResultImageConfig& config = {});

}  // namespace sfa::infer
