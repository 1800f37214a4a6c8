// A part seen moving again must not become a second part (this project's deviation, docs/infer.md "Same hinge").
// A small push turns a flip-top cap by a few degrees; the aggregation net then often gives the arrival a fresh
// label instead of the cap's, and one cap ends up as three parts with nearly the same hinge. A new part is taken
// for a known one when
//  * both turn (revolute: the step's estimate and the known part's fused joint), about axes at most
//    kSameHingeAxisDeg apart, the step's pivot at most kSameHingeLineDistance off the known part's axis line, and
//  * at least kSameHingeTouching of the new part's voxels touch (26-neighbourhood) the known part's.
// Two doors of a double door, two temples or two lids have distinct hinge lines; stacked drawers are prismatic.
#pragma once
#include <map>
#include <vector>

#include "infer/perception.h"
#include "models/voxel_volume.h"

namespace sfa::infer {

constexpr double kSameHingeAxisDeg = 30.0;
constexpr double kSameHingeLineDistance = 0.3;  // normalised units
constexpr double kSameHingeTouching = 0.4;

// The known part (a key of `known`, each with its step estimates) that the new part `label` of `history`
// ([7, v, v, v]) with this step's joint is, or -1.
int same_hinge_part(const Tensor& history, int label, const StepJoint& joint,
                    const std::map<int, std::vector<StepJoint>>& known, const models::VoxelGrid& grid);

// Channel `from` of `history` added onto channel `into` and zeroed (the per-voxel distribution stays one).
void merge_part_channel(Tensor& history, int from, int into);

}  // namespace sfa::infer
