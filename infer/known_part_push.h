// Pushing a part whose joint perception has already estimated (this project's deviation, docs/infer.md).
// The push net's direction on unseen kinds is often far off a part's motion (a Lighter's cap lifted straight up
// about a hinge at its back edge, 65-90 deg off): the cap rises a little and falls back, perception sees the
// motion and reads the hinge, and the next push, made as the net says, fails again. Once a part has a joint, the
// way it moves at a point is known: about a hinge, axis × (point − pivot); along a slide, the axis.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include <vector>

#include "infer/articulated_model.h"
#include "infer/failed_push.h"

namespace sfa::infer {

// How a push on a part with a joint estimate is directed:
//  * Net (the paper): as the push net predicts, like any other push;
//  * Joint: along the part's joint motion at the point (joint_push_direction).
enum class KnownPartPush { Net, Joint };
const char* known_part_push_name(KnownPartPush k);
KnownPartPush parse_known_part_push(const std::string& name);  // "net" | "joint"; throws otherwise

struct KnownPart {
  int label = 2;  // history label (2..6)
  PartJoint joint;  // fused from the part's step estimates so far; `motion` = its signed motion since first seen
  int last_moved_step = 0;  // the step perception last saw it move at (1-based)
};

// The unit push direction that moves `joint`'s part at `point`: revolute axis × (point − pivot) (nullopt when the
// point lies within `min_lever` of the axis: no push there turns the part), prismatic the axis. Its sign, with
// `small` = `small_turn` (rad) or `small_slide` (normalised units) and positions taken from where the part was
// first seen (`motion` = now, the observed range around it):
//  * the part has only moved a little (its observed range under `small`): carry on the way it went (a cap that
//    rose and fell back);
//  * it has moved more and is back near where it started (within small / 2: a limit, the rest state): towards
//    where it has been (a door opened and closed again is not pushed into its frame);
//  * else the side the net chose (`net_direction`'s), now along the motion.
std::optional<Eigen::Vector3f> joint_push_direction(const PartJoint& joint, const Eigen::Vector3f& point,
                                                    const Eigen::Vector3f& net_direction, double small_turn,
                                                    double small_slide, double min_lever);

// Which ways along the part's joint have failed on it since it last moved: bit 1 = the positive way (axis ×
// (point − pivot), or the axis), bit 2 = the negative one. A failed push counts when it was made on the part
// (its label), after the part's last move, within 60° of the joint's motion at its own point.
int failed_ways(const KnownPart& part, const std::vector<FailedPush>& failed, double min_lever);

// The known-part push at `point`: joint_push_direction, turned the other way when that way has failed on the
// part since it last moved (failed_ways) and the other has not; nullopt (the net's push) when both have, or
// when joint_push_direction gives none.
std::optional<Eigen::Vector3f> known_part_direction(const KnownPart& part, const Eigen::Vector3f& point,
                                                    const Eigen::Vector3f& net_direction,
                                                    const std::vector<FailedPush>& failed, double small_turn,
                                                    double small_slide, double min_lever);

}  // namespace sfa::infer
