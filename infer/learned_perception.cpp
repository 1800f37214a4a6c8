#include "infer/learned_perception.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "infer/articulated_model.h"
#include "infer/joint_fit.h"
#include "infer/motion_amount.h"
#include "models/joint_geometry.h"
#include "models/voxel_volume.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"

namespace sfa::infer {

OccupancyChange occupancy_change(const Tensor& voxels_prev, const Tensor& voxels) {
  if (voxels_prev.shape() != voxels.shape() || voxels.dim() != 4 || voxels.size(0) != 7)
    throw std::invalid_argument("occupancy_change: expected two [7, v, v, v] volumes, got " + voxels_prev.str() +
                                " and " + voxels.str());
  const int64_t vol = voxels.numel() / 7;
  const float* a = voxels_prev.data<float>();
  const float* b = voxels.data<float>();
  OccupancyChange c;
  c.appeared.assign(vol, 0);
  for (int64_t x = 0; x < vol; ++x) {
    const bool was = a[x] > 0, is = b[x] > 0;
    c.union_count += was || is;
    if (is && !was) {
      c.appeared[x] = 1;
      ++c.appeared_count;
    }
    c.vacated_count += was && !is;
  }
  return c;
}

const char* joint_readout_name(JointReadout r) {
  switch (r) {
    case JointReadout::Net: return "net";
    case JointReadout::Geometric: return "geometric";
    case JointReadout::Hybrid: return "hybrid";
    case JointReadout::Fit: break;
  }
  return "fit";
}

JointReadout parse_joint_readout(const std::string& name) {
  if (name == "net") return JointReadout::Net;
  if (name == "geometric") return JointReadout::Geometric;
  if (name == "hybrid") return JointReadout::Hybrid;
  if (name == "fit") return JointReadout::Fit;
  throw std::invalid_argument("unknown joint read-out '" + name + "' (net, geometric, hybrid or fit)");
}

namespace {
std::shared_ptr<models::AggregationNet> checked(std::shared_ptr<models::AggregationNet> a) {
  if (!a) throw std::invalid_argument("LearnedPerception: needs the aggregation and joint nets");
  return a;
}
}  // namespace

LearnedPerception::LearnedPerception(std::shared_ptr<models::AggregationNet> aggregation,
                                     std::shared_ptr<models::JointNet> joint, const LearnedPerceptionConfig& config)
    : aggregation_(checked(std::move(aggregation))),
      joint_(std::move(joint)),
      config_(config),
      geometric_(aggregation_->config().grid) {
  if (!joint_) throw std::invalid_argument("LearnedPerception: needs the aggregation and joint nets");
}

void set_history_update(LearnedPerceptionConfig& config, const std::string& name) {
  if (name != "net" && name != "carry" && name != "geometric")
    throw std::invalid_argument("unknown history update '" + name + "' (net, carry or geometric)");
  config.keep_history_without_motion = config.carry_part = name != "net";
  config.keep_unmoved_parts = name == "geometric";
}

const char* history_update_name(const LearnedPerceptionConfig& config) {
  const bool kept = config.keep_history_without_motion && config.carry_part;
  if (kept && config.keep_unmoved_parts) return "geometric";
  if (kept) return "carry";
  if (!config.keep_history_without_motion && !config.carry_part && !config.keep_unmoved_parts) return "net";
  return "mixed";
}

const char* moved_part_name(MovedPart m) {
  return m == MovedPart::Net ? "net" : m == MovedPart::Vacated ? "vacated" : "carried";
}

MovedPart parse_moved_part(const std::string& name) {
  if (name == "net") return MovedPart::Net;
  if (name == "vacated") return MovedPart::Vacated;
  if (name == "carried") return MovedPart::Carried;
  throw std::invalid_argument("unknown moved-part rule '" + name + "' (net, vacated or carried)");
}

namespace {
// The voxels the net newly gives `from` (labelled otherwise at t-1) move to `to`: their two channels swapped.
void relabel_new_voxels(const int64_t* before, int from, int to, int64_t vol, Tensor& history, Tensor& labels) {
  float* h = history.data<float>();
  int64_t* now = labels.data<int64_t>();
  for (int64_t x = 0; x < vol; ++x)
    if (now[x] == from && before[x] != from) {
      std::swap(h[from * vol + x], h[to * vol + x]);
      now[x] = to;
    }
}

// Per label of argmax H_{t-1}: its voxels, those of them occupied at t-1 (visible) and those of these free at t
// (left). The counts both moved-part rules decide on.
struct LabelChange {
  Tensor labels;  // argmax H_{t-1} [v, v, v]
  int64_t size[models::kHistoryChannels] = {0}, visible[models::kHistoryChannels] = {0},
          left[models::kHistoryChannels] = {0};
};

LabelChange label_change(const Tensor& history_prev, const Frame& prev, const Frame& cur) {
  LabelChange c;
  c.labels = argmax(history_prev, 0);
  const int64_t* before = c.labels.data<int64_t>();
  const float* occ_prev = prev.voxels.data<float>();  // channel 0: occupancy
  const float* occ_cur = cur.voxels.data<float>();
  for (int64_t x = 0; x < c.labels.numel(); ++x) {
    ++c.size[before[x]];
    if (occ_prev[x] > 0) {
      ++c.visible[before[x]];
      c.left[before[x]] += occ_cur[x] <= 0;
    }
  }
  return c;
}
}  // namespace

int split_new_part(const Tensor& history_prev, const Frame& prev, const Frame& cur, int label, int min_voxels,
                   Tensor& history, Tensor& labels) {
  const LabelChange c = label_change(history_prev, prev, cur);
  const int64_t* before = c.labels.data<int64_t>();
  const int64_t vol = c.labels.numel();
  const int64_t* size = c.size;  // fewer than min_voxels: unused
  const int64_t visible = c.visible[label], vacated = c.left[label], vacated_base = c.left[1];
  if (size[label] < min_voxels) return label;  // the label's first part
  const bool stayed = static_cast<double>(vacated) < kStayedVacatedFraction * static_cast<double>(visible);
  if (!stayed || vacated_base <= vacated) return label;
  int fresh = -1;
  for (int l = 2; l < models::kHistoryChannels && fresh < 0; ++l)
    if (size[l] < min_voxels) fresh = l;
  if (fresh < 0) return label;  // every channel taken: the net's label stays
  // The voxels the net newly gives `label` are the new part's.
  relabel_new_voxels(before, label, fresh, vol, history, labels);
  return fresh;
}

Tensor kept_history(const Tensor& history_prev, const Tensor& history) {
  const int64_t vol = history.numel() / models::kHistoryChannels;
  Tensor out = history_prev.clone();
  float* h = out.data<float>();
  const float* net = history.data<float>();
  const Tensor prev_labels = argmax(history_prev, 0);
  const int64_t* before = prev_labels.data<int64_t>();
  for (int64_t x = 0; x < vol; ++x)
    if (before[x] == 0)
      for (int c = 0; c < models::kHistoryChannels; ++c) h[c * vol + x] = net[c * vol + x];
  return out;
}

PerceptionStep LearnedPerception::keep_history(const Tensor& history_prev, PerceptionStep& step) const {
  if (config_.keep_history_without_motion && !config_.zero_history)
    step.history = kept_history(history_prev, step.history);
  return step;
}

void carry_part_voxels(const Tensor& history_prev, const Frame& prev, const Frame& cur, int label,
                       const RigidMotion& motion, const models::VoxelGrid& grid, Tensor& history) {
  const float* occ_prev = prev.voxels.data<float>();
  const Tensor prev_labels = argmax(history_prev, 0);
  const int64_t* before = prev_labels.data<int64_t>();
  const float* occ_cur = cur.voxels.data<float>();
  const int64_t vol = grid.num_voxels();
  const Tensor now_labels = argmax(history, 0);
  const int64_t* now = now_labels.data<int64_t>();
  std::vector<int64_t> targets;
  for (int64_t x = 0; x < vol; ++x) {
    if (before[x] != label) continue;
    const Eigen::Vector3i ijk = grid.ijk(x);
    const std::array<double, 3> c = grid.centre_double(ijk[0], ijk[1], ijk[2]);
    const Eigen::Vector3d moved = motion.rotation * Eigen::Vector3d(c[0], c[1], c[2]) + motion.translation;
    Eigen::Vector3i to;
    if (!grid.locate(moved.cast<float>(), to)) continue;
    const int64_t y = grid.linear_index(to[0], to[1], to[2]);
    if (occ_cur[y] > 0 && occ_prev[y] <= 0 && now[y] <= 1) targets.push_back(y);
  }
  float* h = history.data<float>();
  for (int64_t y : targets)
    for (int c = 0; c < models::kHistoryChannels; ++c) h[c * vol + y] = c == label ? 1.0f : 0.0f;
}

int carried_part(const Tensor& history_prev, const Frame& prev, const Frame& cur, int label, int min_voxels,
                 Tensor& history, Tensor& labels) {
  const LabelChange c = label_change(history_prev, prev, cur);
  const int64_t *size = c.size, *visible = c.visible, *left = c.left;
  int moved = -1;
  for (int l = 2; l < models::kHistoryChannels; ++l) {
    const bool known = size[l] >= min_voxels;
    const bool went = left[l] >= min_voxels && static_cast<double>(left[l]) >= kStayedVacatedFraction * visible[l];
    if (known && went && (moved < 0 || left[l] > left[moved])) moved = l;
  }
  // More base than part left: the part was hidden (by the one that moved in front of it), not moved.
  if (moved >= 0 && left[moved] <= left[1]) moved = -1;
  if (moved >= 0 && label >= 0 && moved != label)
    relabel_new_voxels(c.labels.data<int64_t>(), label, moved, c.labels.numel(), history, labels);
  return moved;
}

void keep_unmoved_parts(const Tensor& history_prev, const Frame& cur, int moved, Tensor& history) {
  const Tensor prev_labels = argmax(history_prev, 0);
  const int64_t* before = prev_labels.data<int64_t>();
  const float* occ_cur = cur.voxels.data<float>();  // channel 0: occupancy
  const float* kept = history_prev.data<float>();
  float* h = history.data<float>();
  const int64_t vol = prev_labels.numel();
  for (int64_t x = 0; x < vol; ++x)
    if (before[x] >= 2 && before[x] != moved && occ_cur[x] > 0)
      for (int c = 0; c < models::kHistoryChannels; ++c) h[c * vol + x] = kept[c * vol + x];
}

PerceptionStep LearnedPerception::update(const Tensor& history_prev, const Frame& prev, const Frame& cur) {
  PerceptionStep step = update_part(history_prev, prev, cur);
  // Before carry_part, which then stamps the moved part only onto voxels no kept part holds.
  if (config_.keep_unmoved_parts && !config_.zero_history && step.moved && step.part_label >= 2)
    keep_unmoved_parts(history_prev, cur, step.part_label, step.history);
  if (config_.carry_part && !config_.zero_history && step.has_joint && step.part_label >= 2)
    carry_part_voxels(history_prev, prev, cur, step.part_label, motion_of_step_joint(step.joint),
                      aggregation_->config().grid, step.history);
  return step;
}

PerceptionStep LearnedPerception::update_part(const Tensor& history_prev, const Frame& prev, const Frame& cur) {
  NoGrad no_grad;
  const models::VoxelGrid& grid = aggregation_->config().grid;
  const int64_t v = grid.resolution, vol = v * v * v;
  PerceptionStep step;
  const Tensor h_in = config_.zero_history ? Tensor::zeros(history_prev.shape()) : history_prev;
  const Tensor logits = aggregation_->forward(unsqueeze(models::make_aggregation_input(h_in, prev.voxels, cur.voxels), 0));
  step.history = squeeze(softmax(logits, 1), 0).clone();

  const OccupancyChange change = occupancy_change(prev.voxels, cur.voxels);
  step.moved = change.changed_fraction() >= config_.min_changed_fraction;
  if (!step.moved) return keep_history(history_prev, step);

  Tensor labels = argmax(step.history, 0);  // [v, v, v]
  int64_t count[models::kHistoryChannels] = {0};
  for (int64_t x = 0; x < vol; ++x)
    if (change.appeared[x]) ++count[labels.data<int64_t>()[x]];
  int best = -1;
  for (int l = 2; l < models::kHistoryChannels; ++l)
    if (count[l] >= config_.min_part_voxels && (best < 0 || count[l] > count[best])) best = l;
  // Carried: the known part that left, also where the net gave none of the arrival a part label (a temple or a
  // door that closed again reads as base); its voxels at t then come from carry_part.
  const int carried = config_.moved_part == MovedPart::Carried
                          ? carried_part(h_in, prev, cur, best, config_.min_part_voxels, step.history, labels)
                          : -1;
  if (carried >= 0) best = carried;
  else if (best < 0) return keep_history(history_prev, step);
  else if (config_.moved_part != MovedPart::Net)
    best = split_new_part(h_in, prev, cur, best, config_.min_part_voxels, step.history, labels);
  step.part_label = best;
  const int64_t* lab = labels.data<int64_t>();

  // The geometric read-outs start from the moved surface's rigid registration (the heuristic's ICP).
  PerceptionStep g;
  if (config_.joint_readout != JointReadout::Net) g = geometric_.update(history_prev, prev, cur);
  if (config_.joint_readout == JointReadout::Geometric && g.has_joint) {
    step.has_joint = true;
    step.joint = g.joint;
    return step;
  }
  const Tensor out = joint_->forward(unsqueeze(models::make_joint_input(prev.voxels, cur.voxels), 0));
  std::vector<float> mask(vol, 0.0f);
  for (int64_t x = 0; x < vol; ++x) mask[x] = lab[x] == best ? 1.0f : 0.0f;
  const models::JointEstimate e = models::estimate_joint(out.data<float>(), mask.data(), grid);
  if (!e.valid) {
    step.has_joint = g.has_joint;
    step.joint = g.joint;
    return step;
  }
  step.has_joint = true;
  StepJoint& j = step.joint;
  j.prismatic_probability = e.prismatic_probability;
  j.type = e.prismatic_probability > 0.5 ? kPrismatic : kRevolute;
  j.axis = Eigen::Vector3d(e.axis[0], e.axis[1], e.axis[2]).normalized();
  // A prismatic joint has no line: its "pivot" is the part's centre.
  auto part_centre = [&]() {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    int64_t n = 0;
    for (int64_t x = 0; x < vol; ++x)
      if (mask[x] > 0) {
        const Eigen::Vector3i ijk = grid.ijk(x);
        const std::array<double, 3> centre = grid.centre_double(ijk[0], ijk[1], ijk[2]);
        c += Eigen::Vector3d(centre[0], centre[1], centre[2]);
        ++n;
      }
    return Eigen::Vector3d(c / static_cast<double>(n));
  };
  j.pivot = j.type == kRevolute ? Eigen::Vector3d(e.pivot[0], e.pivot[1], e.pivot[2]) : part_centre();
  // The part's points at t that appeared at t: the moved surface.
  const std::vector<Eigen::Vector3f> moved_points =
      points_in_voxels(cur.points, grid, [&](int64_t x) { return lab[x] == best && change.appeared[x]; });
  std::vector<uint8_t> occupied_prev(vol);
  {
    const float* occ = prev.voxels.data<float>();
    for (int64_t x = 0; x < vol; ++x) occupied_prev[x] = occ[x] > 0;
  }
  auto amount_of = [&](StepJoint c) {
    c.amount = estimate_motion_amount(moved_points, occupied_prev, grid, c.type, c.axis, c.pivot).amount;
    return c;
  };
  // A prismatic reading along a registered translation (the net's type probability kept).
  auto slide_along = [&](const Eigen::Vector3d& translation) {
    StepJoint c = j;
    c.type = kPrismatic;
    c.axis = translation.normalized();
    c.pivot = part_centre();
    return amount_of(c);
  };
  // The step's changed surface (HeuristicPerception::change_region), made once, when a check below needs it.
  std::optional<ChangeRegion> change_region;
  auto step_change = [&]() -> const ChangeRegion& {
    if (!change_region) change_region = geometric_.change_region(prev, cur);
    return *change_region;
  };
  StepJoint chosen;
  const bool hybrid_like = config_.joint_readout == JointReadout::Hybrid || config_.joint_readout == JointReadout::Fit;
  if (hybrid_like && g.has_joint) {
    // The registration's joint, unless the net says prismatic and a translation alone explains the change about
    // as well as the registration's rotation does: a drawer sliding along itself fits a spurious rotation.
    const std::optional<Translation> t = j.type == kPrismatic && g.joint.type == kRevolute
                                             ? geometric_.translation_of_change(step_change())
                                             : std::nullopt;
    if (!t || t->score < kTranslationScoreShare *
                             geometric_.surface_explained_fraction(step_change(), motion_of_step_joint(g.joint))) {
      chosen = g.joint;
      chosen.prismatic_probability = e.prismatic_probability;
    } else {
      chosen = slide_along(t->translation);
    }
  } else {
    chosen = amount_of(j);
    // Fit, with no registration because one side of the change is too small for it (a drawer pulled out from
    // under a table top vacates few voxels: its sides fill those of its old front): a translation of the change
    // that explains more of it than JointNet's reading is the step's slide. Not where both sides are large and the
    // registration still found nothing: a Lighter that rocked under a failed push read as a slide of its cap.
    if (config_.joint_readout == JointReadout::Fit && geometric_.one_sided(step_change()))
      if (const std::optional<Translation> t = geometric_.translation_of_change(step_change());
          t && t->score > geometric_.surface_explained_fraction(step_change(), motion_of_step_joint(chosen)))
        chosen = slide_along(t->translation);
  }
  // Fit: a large turn that a translation explains about as well is a slide, whatever JointNet's type.
  if (config_.joint_readout == JointReadout::Fit && chosen.type == kRevolute &&
      std::abs(chosen.amount) > kSlideMinTurnRad)  // (checked again inside; skips the change region)
    if (const std::optional<Eigen::Vector3d> t =
            slide_instead_of_turn(geometric_, step_change(), chosen, kTranslationScoreShare))
      chosen = slide_along(*t);
  // Fit: JointNet's hinge where the registration's is off it, if its motion explains more of the change.
  if (config_.joint_readout == JointReadout::Fit && g.has_joint && j.type == kRevolute && chosen.type == kRevolute &&
      std::acos(std::min(1.0, std::abs(j.axis.dot(chosen.axis)))) * 180.0 / M_PI > kFitMinAxisDeg) {
    const StepJoint net = amount_of(j);
    if (best_fitting_joint(geometric_, step_change(), {chosen, net}).index == 1) chosen = net;
  }
  step.joint = chosen;
  return step;
}

}  // namespace sfa::infer
