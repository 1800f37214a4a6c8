// The learned perception of paper §III-B/C: H_t = softmax(AggregationNet(H_{t-1} ⊕ V_{t-1} ⊕ V_t)), and, when a
// tracked part moved, the joint of the step read back from JointNet(V_{t-1} ⊕ V_t) over that part's voxels
// (models/joint_geometry.h estimate_joint) plus the amount it moved (infer/motion_amount.h).
//
// Which part moved (the issue leaves it open; this is the rule): the voxels newly occupied at t (occupied in V_t,
// free in V_{t-1}) are where a moving part went. Motion is perceived when the occupancy change (newly occupied +
// vacated voxels) is at least `min_changed_fraction` of the occupied union; the moved part is the discovered
// label (2..6) that H_t gives to the most newly occupied voxels, if it has at least `min_part_voxels` of them.
#pragma once
#include <memory>

#include "infer/heuristic_perception.h"
#include "infer/perception.h"
#include "models/volume_nets.h"

namespace sfa::infer {

// Where the step's joint comes from once the aggregation net has said which part moved:
//  * Net (the paper): JointNet's per-voxel type / axis / pivot distance read back over the part's voxels;
//  * Geometric (this project's deviation, docs/infer.md): the rigid motion of the moved surface between P_{t-1}
//    and P_t (ICP, the heuristic baseline's registration, infer/heuristic_perception.h) decomposed into a screw
//    axis; the net's estimate when the registration finds no motion;
//  * Hybrid: the registration's joint, unless JointNet says prismatic (its mean probability over the part) where
//    the registration found a rotation and a translation alone (HeuristicPerception::translation_of_change)
//    explains at least kTranslationScoreShare of what the rotation does (surface_explained_fraction): then
//    prismatic along that translation. The rigid registration of a drawer sliding along itself finds a spurious rotation, which the
//    geometric read-out took for a hinge.
//  * Fit (the default): Hybrid, and where it gives the registration's hinge and JointNet reads a hinge more than
//    kFitMinAxisDeg off it, the one whose motion (JointNet's with its own amount) explains more of the changed
//    surface (infer/joint_fit.h). The registration starts from the identity and settles on a wrong screw on some
//    re-moves (a lid opened again: 40 deg off, where JointNet and the first opening agree). And a large turn that
//    a translation explains at least kTranslationScoreShare as well is a slide (slide_instead_of_turn,
//    infer/joint_fit.h: a drawer registered as a 90 deg flip of itself, read as a hinge by JointNet too).
//    Where the registration cannot run because one side of the change is too small (HeuristicPerception::
//    one_sided: a drawer pulled out from under a table top leaves its sides in the voxels of its old front), a
//    translation of the change that explains more of it than JointNet's reading is a slide along it (JointNet
//    read such drawers as hinges 40-90 deg off).
enum class JointReadout { Net, Geometric, Hybrid, Fit };
const char* joint_readout_name(JointReadout r);
JointReadout parse_joint_readout(const std::string& name);  // "net" | "geometric" | "hybrid" | "fit"; throws otherwise
constexpr double kTranslationScoreShare = 0.8;
constexpr double kFitMinAxisDeg = 10.0;

// Which part moved, once motion is seen:
//  * Net (the paper): the discovered label the aggregation net gives the most newly occupied voxels;
//  * Vacated (this project's deviation, docs/infer.md): the same, unless that label is a known part that stayed —
//    fewer than kStayedVacatedFraction of its voxels visible at t-1 left at t, and the voxels that left were more
//    often base (1) than that part at t-1 — in which case an undiscovered part moved and its voxels (those the net
//    newly labels so) get the first unused label. The shipped aggregation net gives nearly every moving part the
//    first discovered label, so a second drawer or temple merged into the first.
//  * Carried (this project's deviation, the default): first, the known part that left — the label >= 2 of most of
//    the voxels that left at t, if at least kStayedVacatedFraction of its voxels visible at t-1 did and more of
//    its voxels left than base ones — is the part that moved (also when the net labels none of the arrival a
//    part), and the voxels the net newly gives its own label take that part's; otherwise the Vacated rule. A door
//    closing again after a rack was pulled got the rack's label, a drawer pushed back in a new one, a temple
//    folded back no label at all.
enum class MovedPart { Net, Vacated, Carried };
const char* moved_part_name(MovedPart m);
MovedPart parse_moved_part(const std::string& name);  // "net" | "vacated" | "carried"; throws otherwise
constexpr double kStayedVacatedFraction = 0.2;

// The Vacated rule on H_t (`history` [7, v, v, v], its argmax `labels` [v, v, v]) for the net's `label`: returns
// the label the step's part gets, and when that is a new one, moves the part's voxels to it in both. A label with
// fewer than `min_voxels` voxels in argmax H_{t-1} counts as unused.
int split_new_part(const Tensor& history_prev, const Frame& prev, const Frame& cur, int label, int min_voxels,
                   Tensor& history, Tensor& labels);

// The first half of the Carried rule: the known part (>= `min_voxels` voxels in argmax H_{t-1}, at least
// `min_voxels` of them and kStayedVacatedFraction of those visible at t-1 left at t) with the most voxels that left,
// or -1 when none did or more base voxels than its own left (then it was hidden, not moved). When it is not the
// net's `label` (-1: the net gave the arrival no part label), the voxels the net newly gives `label` move to it in
// `history` and `labels` (their two channels swapped).
int carried_part(const Tensor& history_prev, const Frame& prev, const Frame& cur, int label, int min_voxels,
                 Tensor& history, Tensor& labels);

// carry_part: the voxels argmax H_{t-1} gives `label`, moved by `motion` (voxel centres), that land on a voxel
// newly occupied at t (occupied in `cur`, free in `prev`) which argmax `history` (H_t) calls base or free become
// one-hot `label` in `history`. Only newly occupied voxels: a joint estimate that is off then cannot take the
// base's static surface.
void carry_part_voxels(const Tensor& history_prev, const Frame& prev, const Frame& cur, int label,
                       const RigidMotion& motion, const models::VoxelGrid& grid, Tensor& history);

// keep_unmoved_parts: on the voxels occupied at t that argmax H_{t-1} gives a known part (label >= 2) other than
// `moved`, H_t = H_{t-1}. The part did not move, so there is nothing to relabel; the net redraws such labels
// (a door closed in front of a rack pushed back reads as base).
void keep_unmoved_parts(const Tensor& history_prev, const Frame& cur, int moved, Tensor& history);

struct LearnedPerceptionConfig {
  double min_changed_fraction = 0.02;
  int min_part_voxels = 4;
  bool zero_history = false;  // the NoHistory ablation: the aggregation net sees H_{t-1} = 0
  JointReadout joint_readout = JointReadout::Fit;  // measured best of the four (docs/infer.md)
  MovedPart moved_part = MovedPart::Carried;
  // When no tracked part is seen moving, H_t = H_{t-1} (the net's output only on voxels H_{t-1} had free) instead
  // of the net's H_t: nothing moved, so there is nothing to relabel (docs/infer.md "keep the history").
  bool keep_history_without_motion = true;
  // Once the step's joint is known, the voxels H_{t-1} gives the moved part are carried along the joint's motion
  // (rotation by its amount about the axis through the pivot, or translation by it along the axis), and those that
  // land on a voxel occupied at t which H_t calls base or free take the part's label (docs/infer.md "carry the
  // part"): a door closing again looks like the base's front to the aggregation net.
  bool carry_part = true;
  // When a part moved, the other known parts keep their H_{t-1} labels where they are still seen
  // (keep_unmoved_parts; docs/infer.md "keep the parts that stayed").
  bool keep_unmoved_parts = true;
};

// Occupancy change between two V volumes [7, v, v, v] (channel 0 > 0 = occupied).
struct OccupancyChange {
  std::vector<uint8_t> appeared;  // [v^3] occupied now, free before
  int64_t appeared_count = 0, vacated_count = 0, union_count = 0;
  double changed_fraction() const {
    return union_count ? static_cast<double>(appeared_count + vacated_count) / static_cast<double>(union_count) : 0.0;
  }
};
OccupancyChange occupancy_change(const Tensor& voxels_prev, const Tensor& voxels);

// How H_t is made from the aggregation net's output: "net" (the paper: H_t is the net's, every step), "carry"
// (keep_history_without_motion and carry_part on, the default before 2026-12-25) or "geometric" (the default: those
// two and keep_unmoved_parts). Throws on another name.
void set_history_update(LearnedPerceptionConfig& config, const std::string& name);
const char* history_update_name(const LearnedPerceptionConfig& config);  // "net" | "carry" | "geometric" | "mixed"

// H_{t-1} with the net's H_t on the voxels H_{t-1} gives free (label 0): keep_history_without_motion.
Tensor kept_history(const Tensor& history_prev, const Tensor& history);

class LearnedPerception : public Perception {
 public:
  LearnedPerception(std::shared_ptr<models::AggregationNet> aggregation, std::shared_ptr<models::JointNet> joint,
                    const LearnedPerceptionConfig& config = {});
  const char* name() const override { return "learned"; }
  PerceptionStep update(const Tensor& history_prev, const Frame& prev, const Frame& cur) override;

 private:
  std::shared_ptr<models::AggregationNet> aggregation_;
  std::shared_ptr<models::JointNet> joint_;
  PerceptionStep keep_history(const Tensor& history_prev, PerceptionStep& step) const;
  PerceptionStep update_part(const Tensor& history_prev, const Frame& prev, const Frame& cur);
  LearnedPerceptionConfig config_;
  HeuristicPerception geometric_;
};

}  // namespace sfa::infer
