// The step joint that fits the observed change best. A step's joint has up to three readings: the rigid
// registration of the moved surface (HeuristicPerception), JointNet's read-out over the moved part, and, when a
// known part moves again, the joint that part was found to have so far. The registration starts from the identity
// and can settle on a wrong screw when a part moves back or moves again (a lid re-opened: 40 deg off while JointNet
// and the first opening agree), so each reading's rigid motion is scored on the changed surface
// (HeuristicPerception::surface_explained_fraction) and the best one is kept.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "infer/heuristic_perception.h"
#include "infer/perception.h"

namespace sfa::infer {

// The rigid motion of a step joint: the rotation by `amount` about the axis through the pivot (revolute), or the
// translation by `amount` along the axis (prismatic).
RigidMotion motion_of_step_joint(const StepJoint& j);

struct JointFit {
  int index = 0;                   // the chosen candidate
  std::vector<double> fractions;   // each candidate's explained fraction
};

// candidates[0] is the default reading; another replaces it only where it explains more than `margin` more of
// the change (ties keep the earlier one). Throws std::invalid_argument on no candidate.
JointFit best_fitting_joint(const HeuristicPerception& geometric, const ChangeRegion& change,
                            const std::vector<StepJoint>& candidates, double margin = 0.0);

// A drawer slid out can register as a 90-180 deg flip of itself (a box's half-turn about the vertical midway
// between its old and new places maps one onto the other) and JointNet may read a hinge too. A revolute reading
// turning more than kSlideMinTurnRad whose motion explains at least kSlideMinExplained of the change is a slide
// when a translation of the change (HeuristicPerception::translation_of_change) explains at least `share` as
// much: that translation, else nullopt. A turn explaining less says nothing against a hinge (a lid's amount off),
// and a small turn is nearly a translation anyway.
constexpr double kSlideMinTurnRad = 0.5;
constexpr double kSlideMinExplained = 0.5;
std::optional<Eigen::Vector3d> slide_instead_of_turn(const HeuristicPerception& geometric, const ChangeRegion& change,
                                                     const StepJoint& turn, double share);

}  // namespace sfa::infer
