// One training batch per task, built from dataset records by the loader thread (train/loader.h):
//  * action: P_t ⊕ one-hot of each point's ground-truth history label (the value of H_t^gt at the point,
//    rotation-invariant so points may turn by any angle), the hold labels, and the push input with the hold point
//    drawn uniformly among the ground-truth no-flow points (the point of least flow when none has zero flow; with
//    push_target flow_all / canonical among the points that neither the move nor that target moves, when there
//    are any);
//  * aggregation: H_{t-1}^gt (one-hot, optionally mixed with noise) ⊕ V_{t-1} ⊕ V_t, target H_t^gt;
//  * joint: V_{t-1} ⊕ V_t and the dense per-voxel targets of the move t-1 -> t (train/losses.h).
// Sample i of a batch draws its augmentation from nn::Rng(core::combine_seed(seed, stream, epoch, position)),
// position = its place in the epoch's order, so a batch depends only on (config, seed, epoch, position).
#pragma once
#include <memory>
#include <mutex>
#include <vector>

#include "datagen/dataset/reader.h"
#include "models/model_config.h"
#include "models/point_input.h"
#include "models/joint_geometry.h"
#include "train/losses.h"
#include "train/sample_order.h"
#include "train/train_config.h"

namespace sfa::train {

using models::Vec3;  // the joint geometry lives in models/ (inference reads joints back with it too)

struct Batch {
  virtual ~Batch() = default;
  int64_t samples = 0;
};

struct ActionBatch : Batch {
  models::PointBatch hold_input;  // 16 channels
  models::PointBatch push_input;  // 17 channels
  Tensor hold_target;             // [N] float 0/1
  Tensor flow_target;             // [N, 3] the push net's target: flow_move, flow_all or push_flow (action.push_target)
  Tensor moving_target;           // [N, 1] float: 1 where |flow_target| >= hold_epsilon
  Tensor target_reversible;       // [N] float: 1 where either sign of flow_target is right (canonical only, else 0)
  Tensor flow_move, flow_all;     // [N, 3] the move's and every undiscovered part's drawn flow, for the metrics
  Tensor push_flow, push_reversible;  // [N, 3], [N]: the canonical target, for the metrics
  double hold_epsilon = 0;        // the dataset's |flow| threshold of "moves"
  std::vector<int> steps;         // [B] the observation index t of each sample (0 = the episode's initial state)
};

struct AggregationBatch : Batch {
  Tensor input;   // [B, 21, v, v, v]
  Tensor target;  // int64 [B, v, v, v]
};

struct JointTruth {
  bool supervised = false;  // the moved part has a tracked label (2..6) and voxels
  int type = 0;             // 0 revolute, 1 prismatic
  Vec3 axis{0, 0, 1};       // canonical
  Vec3 pivot{0, 0, 0};
};

struct JointBatch : Batch {
  Tensor input;  // [B, 14, v, v, v]
  JointTargets targets;
  std::vector<JointTruth> truth;  // per sample
};

struct BatchSpec {
  const TrainConfig* config = nullptr;
  models::VoxelGrid grid;  // of the net being trained
  bool augment = false;    // off for validation
  uint64_t stream = kTrainSampleStream;
  int64_t epoch = 0;
};

// refs[i] sits at epoch position first_position + i. Errors (bad labels, damaged records) name the file.
std::unique_ptr<Batch> build_batch(const datagen::dataset::DatasetReader& reader, const BatchSpec& spec,
                                   const std::vector<SampleRef>& refs, int64_t first_position);

}  // namespace sfa::train
