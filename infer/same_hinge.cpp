#include "infer/same_hinge.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "infer/articulated_model.h"
#include "infer/joint_fusion.h"
#include "tensor/ops.h"

namespace sfa::infer {

namespace {

// The fraction of `label`'s voxels with a 26-neighbour labelled `other`.
double touching_fraction(const std::vector<int64_t>& labels, int label, int other, int64_t v) {
  int64_t n = 0, touching = 0;
  for (int64_t i = 0; i < v; ++i)
    for (int64_t j = 0; j < v; ++j)
      for (int64_t k = 0; k < v; ++k) {
        if (labels[(i * v + j) * v + k] != label) continue;
        ++n;
        bool near = false;
        for (int64_t a = std::max<int64_t>(i - 1, 0); a <= std::min(i + 1, v - 1) && !near; ++a)
          for (int64_t b = std::max<int64_t>(j - 1, 0); b <= std::min(j + 1, v - 1) && !near; ++b)
            for (int64_t c = std::max<int64_t>(k - 1, 0); c <= std::min(k + 1, v - 1) && !near; ++c)
              near = labels[(a * v + b) * v + c] == other;
        touching += near;
      }
  return n > 0 ? static_cast<double>(touching) / static_cast<double>(n) : 0.0;
}

}  // namespace

int same_hinge_part(const Tensor& history, int label, const StepJoint& joint,
                    const std::map<int, std::vector<StepJoint>>& known, const models::VoxelGrid& grid) {
  if (joint.type != kRevolute || known.empty()) return -1;
  const int64_t v = grid.resolution;
  if (!history.defined() || history.shape() != Shape{models::kHistoryChannels, v, v, v})
    throw std::invalid_argument("same_hinge_part: expected a history [7, " + std::to_string(v) + ", " +
                                std::to_string(v) + ", " + std::to_string(v) + "], got " +
                                (history.defined() ? history.str() : std::string("none")));
  const double min_cos = std::cos(kSameHingeAxisDeg * M_PI / 180.0);
  std::vector<int64_t> labels;
  int best = -1;
  double best_touching = 0;
  for (const auto& [part, steps] : known) {
    if (part == label || steps.empty()) continue;
    const PartJoint j = fuse_step_joints(steps);
    if (j.type != kRevolute) continue;
    const Eigen::Vector3d axis = j.axis.normalized();
    if (std::abs(axis.dot(joint.axis.normalized())) < min_cos) continue;
    if ((joint.pivot - j.pivot).cross(axis).norm() > kSameHingeLineDistance) continue;
    if (labels.empty()) labels = argmax(history, 0).to_vector<int64_t>();
    const double touching = touching_fraction(labels, label, part, v);
    if (touching >= kSameHingeTouching && touching > best_touching) best = part, best_touching = touching;
  }
  return best;
}

void merge_part_channel(Tensor& history, int from, int into) {
  if (!history.defined() || history.dim() != 4 || history.size(0) != models::kHistoryChannels)
    throw std::invalid_argument("merge_part_channel: expected a history [7, v, v, v]");
  if (from < 0 || into < 0 || from >= models::kHistoryChannels || into >= models::kHistoryChannels || from == into)
    throw std::invalid_argument("merge_part_channel: channels " + std::to_string(from) + " -> " +
                                std::to_string(into) + " out of [0, 7) or equal");
  const int64_t vol = history.numel() / models::kHistoryChannels;
  history = history.clone();  // the caller's step may share the storage
  float* h = history.data<float>();
  for (int64_t x = 0; x < vol; ++x) {
    h[into * vol + x] += h[from * vol + x];
    h[from * vol + x] = 0;
  }
}

}  // namespace sfa::infer
