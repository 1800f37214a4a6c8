// Choosing an action from an observation (paper §III-A, SPEC §4 "At inference"):
//  * learned: hold = a uniform draw among the top_k points of the hold score sigmoid(HoldNet(P_t ⊕ H_t(p)));
//    push = the point of largest push score (models::push_scores), direction = its predicted flow's;
//    with push memory (this project's deviation, docs/infer.md) a push that moved nothing is not repeated: near a
//    failed push the other sign is tried, and once both failed there the region is skipped; with face memory the
//    failed push's whole face is skipped at once, with direction memory the same direction nearby, and with the
//    direction discount that direction scores less everywhere; with score smoothing the push point is the one whose
//    neighbourhood scores highest, not a single point's spike;
//  * random (the Random-Act baseline): uniform hold and push points (distinct), a uniform direction on the sphere.
// `fixed_hold` >= 0: hold that row instead of drawing from the hold net (which then does not run).
// `known`: the parts perception has a joint for (used by LearnedPolicyConfig::known_part_push).
// The oracle (GT-Act) needs the simulator's ground truth and lives in the simulated driver (infer/episode.cpp).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "infer/known_part_push.h"
#include "infer/perception.h"
#include "models/action_nets.h"
#include "nn/init.h"

namespace sfa::infer {

struct Action {
  int hold_index = -1, push_index = -1;  // rows of P_t (-1 when the point is not one of P_t's)
  Eigen::Vector3f hold_point = Eigen::Vector3f::Zero();
  Eigen::Vector3f push_point = Eigen::Vector3f::Zero();
  Eigen::Vector3f push_direction = Eigen::Vector3f::UnitX();  // unit
  Eigen::Vector3f push_normal = Eigen::Vector3f::Zero();     // the observed surface normal at the push point
  double hold_score = 0, push_score = 0;  // sigmoid of the hold logit, flow magnitude (learned only)
  int push_label = -1;  // argmax H_t at the push point (learned only; -1 = not known)
};

// Where the push direction comes from once the push point is chosen:
//  * Flow (the paper): the predicted flow's direction at the point;
//  * Normal (this project's deviation, docs/infer.md): the surface normal at the point, with the sign that agrees
//    with the predicted flow. A door's, lid's or drawer's front moves along its normal, so the push needs the net
//    only for the side; measured in docs/results.md.
enum class PushDirection { Flow, Normal };
const char* push_direction_name(PushDirection d);
PushDirection parse_push_direction(const std::string& name);  // "flow" | "normal"; throws otherwise

// Which of the hold net's top_k candidates is held:
//  * Draw (the paper): a uniform draw;
//  * Far (this project's deviation, docs/infer.md): the one farthest from the push chosen given the drawn hold,
//    then the push is chosen again given it — a hold on the part to be pushed blocks it, and the farthest
//    candidate is the least likely to be on that part.
enum class HoldRule { Draw, Far };
const char* hold_rule_name(HoldRule r);
HoldRule parse_hold_rule(const std::string& name);  // "draw" | "far"; throws otherwise

struct LearnedPolicyConfig {
  int top_k = 100;            // paper: uniform among the 100 best hold scores
  bool zero_history = false;  // the NoHistory ablation: H_t at the points zeroed
  bool push_memory = true;    // remember pushes that moved nothing (false = the paper's memoryless policy)
  double memory_radius = 0.15;  // normalised units: a push point this close to a failed one is "the same place"
  // Face memory (this project's deviation, docs/infer.md; needs push_memory): a point on the plane of a failed
  // push — normal within face_normal_deg of the failed point's, at most face_plane_offset off its plane — is
  // skipped, whichever sign. A closed box's top that reads as a lid is then tried once, not five times. 60° and
  // not less: the normals of a face's points near its edges tilt towards the next face (PCA over 16 neighbours),
  // and a tighter cone left exactly those points, where the smoothed score then peaked.
  bool face_memory = true;
  double face_normal_deg = 60.0;
  double face_plane_offset = 0.05;
  // Direction memory (this project's deviation, docs/infer.md; needs push_memory; 0 = off): a point within this
  // radius of a failed push whose predicted direction is within direction_memory_deg of that push's is skipped.
  // A table top that reads as a lid is pushed up on its top, then on its rims: one "lift here" rule per region.
  double direction_memory_radius = 0.5;
  double direction_memory_deg = 30.0;
  // Direction discount (this project's deviation, docs/infer.md; needs push_memory; 1 = off): after each failed
  // push, the push score of every point whose predicted direction is within direction_memory_deg of that push's
  // is multiplied by this factor, wherever the point is. The push net reads a table top as a lid: lifted at one
  // corner and failed, the top's other corners (beyond direction_memory_radius) would be lifted next; with the
  // discount the drawer fronts, scored far lower, get their turn after one or two failed lifts.
  double direction_discount = 0.1;
  // Score smoothing (this project's deviation, docs/infer.md): the push point maximises the mean push score of
  // the points within this radius (normalised units) instead of the score of one point; 0 = the paper's argmax.
  double score_radius = 0.1;
  // Rod rules (this project's deviation, docs/infer.md "rod hold and rod push"): a point is rod-like where the points within
  // rod_radius spread along a line (their covariance's largest eigenvalue >= rod_ratio x the second; rod_geometry).
  //  * rod_hold: a rod-like point is held only when fewer than top_k others are left — the hold net holds an
  //    Eyeglasses temple, which turns, instead of the frame (a temple, a handle: rods are rarely the base) —
  //    unless rod_hold_max_share of the points or more are rod-like (scissors: the base is a rod too);
  //  * rod_push: a push on a rod-like point (not on a known part) goes horizontally across the rod, on the net's
  //    side — the push net pushes a temple along itself, as it would slide a knife's blade.
  // false = the paper's nets alone.
  bool rod_hold = true;
  double rod_hold_max_share = 0.33;  // no rod hold where this share of the points or more is rod-like
  bool rod_push = true;
  double rod_radius = 0.15;
  double rod_ratio = 5.0;
  PushDirection push_direction = PushDirection::Flow;
  HoldRule hold_rule = HoldRule::Draw;
  // Known-part push (this project's deviation, docs/infer.md; infer/known_part_push.h): a push whose point lies
  // on a part with a joint estimate (argmax H_t at the point) goes along that joint's motion there, carrying on
  // a motion under small_turn / small_slide, else on the net's side; within min_lever of a hinge, as the net says.
  KnownPartPush known_part_push = KnownPartPush::Joint;
  double small_turn = 0.3;    // rad
  double small_slide = 0.1;   // normalised units
  double min_lever = 0.05;    // normalised units
};


// Per point of `frame`: is it rod-like (the points within `radius` spread along a line: the largest eigenvalue of
// their covariance at least `ratio` times the second; fewer than 5 neighbours: no), and that line's direction.
struct RodGeometry {
  std::vector<char> rod;
  std::vector<Eigen::Vector3f> axis;  // unit; zero where too few neighbours
};
RodGeometry rod_geometry(const Frame& frame, double radius, double ratio);

// Each point's score replaced by the mean score of the points within `radius` of it (itself included; PCL's
// kd-tree). radius <= 0 returns the scores unchanged.
std::vector<double> smoothed_scores(const Frame& frame, const std::vector<double>& scores, double radius);

// The direction discount: scores[i] is multiplied by `factor` once for every failed push whose direction has a
// cosine of at least `cos_within` with point i's predicted flow (flow: 3 floats per point; a zero flow is left
// alone). Throws when flow and scores disagree in length.
void discount_failed_directions(const std::vector<float>& flow, const std::vector<FailedPush>& failed,
                                float cos_within, double factor, std::vector<double>& scores);

Action learned_action(const models::HoldNet& hold, const models::PushNet& push, const Frame& frame,
                      const Tensor& history, const LearnedPolicyConfig& config, nn::Rng& rng,
                      const std::vector<FailedPush>& failed = {}, int fixed_hold = -1,
                      const std::vector<KnownPart>& known = {});
Action random_action(const Frame& frame, nn::Rng& rng);

}  // namespace sfa::infer
