#include "infer/joint_fit.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "infer/articulated_model.h"

namespace sfa::infer {

RigidMotion motion_of_step_joint(const StepJoint& j) {
  RigidMotion m;
  if (j.type == kRevolute) {
    m.rotation = Eigen::AngleAxisd(j.amount, j.axis.normalized()).toRotationMatrix();
    m.translation = j.pivot - m.rotation * j.pivot;
  } else {
    m.translation = j.amount * j.axis.normalized();
  }
  return m;
}

JointFit best_fitting_joint(const HeuristicPerception& geometric, const ChangeRegion& change,
                            const std::vector<StepJoint>& candidates, double margin) {
  if (candidates.empty()) throw std::invalid_argument("best_fitting_joint: no candidate joint");
  JointFit fit;
  for (const StepJoint& c : candidates)
    fit.fractions.push_back(geometric.surface_explained_fraction(change, motion_of_step_joint(c)));
  double best = fit.fractions[0];
  for (size_t i = 1; i < candidates.size(); ++i)
    if (fit.fractions[i] > best + margin) {
      best = fit.fractions[i];
      fit.index = static_cast<int>(i);
    }
  return fit;
}

std::optional<Eigen::Vector3d> slide_instead_of_turn(const HeuristicPerception& geometric, const ChangeRegion& change,
                                                     const StepJoint& turn, double share) {
  if (turn.type != kRevolute || std::abs(turn.amount) <= kSlideMinTurnRad) return std::nullopt;
  const double explained = geometric.surface_explained_fraction(change, motion_of_step_joint(turn));
  if (explained < kSlideMinExplained) return std::nullopt;
  const std::optional<Translation> t = geometric.translation_of_change(change);
  if (!t || t->score < share * explained) return std::nullopt;
  return t->translation;
}

}  // namespace sfa::infer
