// The "IoU w.r.t. steps" figure of the paper (Fig. results-miou-steps): one curve per method, part IoU (0..1,
// y) after each interaction step (x = 1..T), light grid lines at every 0.1 of IoU and at every step. The image
// has no text (infer/ has no font yet); report.md names each curve's colour (curve_colour_name).
#pragma once
#include <string>
#include <vector>

#include "core/image.h"

namespace sfa::infer {

// curves[k][t - 1] = IoU after step t of method k; non-finite points are skipped.
// `names` (optional, one per curve) label a legend; the axes are labelled (part IoU % over the steps).
core::Image plot_iou_curves(const std::vector<std::vector<double>>& curves, int width = 640, int height = 400,
                            const std::vector<std::string>& names = {});
Eigen::Vector3f curve_colour(int k);
const char* curve_colour_name(int k);  // "blue", "orange", ...

}  // namespace sfa::infer
