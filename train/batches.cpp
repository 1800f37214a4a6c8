#include "train/batches.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/h5_file.h"
#include "models/record_input.h"
#include "tensor/ops.h"
#include "train/augment.h"

namespace sfa::train {

namespace ds = datagen::dataset;

namespace {

ds::StepRecord read_step(const ds::DatasetReader& reader, int episode, int step) {
  std::lock_guard<std::mutex> lock(core::h5::hdf5_mutex());
  return reader.read_step(episode, step);
}

std::string where(const ds::DatasetReader& r, const SampleRef& ref) {
  return r.path() + ": episode " + r.episode_name(ref.episode) + " step " + std::to_string(ref.step);
}

struct ActionTargets {
  std::vector<float> hold, flow_move, flow_all, flow_target, moving_target, target_reversible, push_flow,
      push_reversible;
};

void build_action_sample(const ds::DatasetReader& reader, const BatchSpec& spec, const SampleRef& ref, nn::Rng& rng,
                         std::vector<models::PointInput>& hold_in, std::vector<models::PointInput>& push_in,
                         ActionTargets& targets) {
  ds::StepRecord s = read_step(reader, ref.episode, ref.step);
  const size_t n = static_cast<size_t>(reader.header().num_points);
  const double eps = reader.header().hold_epsilon;
  const PushTarget kind = spec.config->action.push_target;
  if (s.flow_all.size() != s.flow.size() || s.push_flow.size() != s.flow.size() || s.push_reversible.size() != n)
    throw std::runtime_error(where(reader, ref) + ": flow_all / push_flow / push_reversible do not match flow's " +
                             std::to_string(s.flow.size() / 3) + " points");
  const PointAugment aug = draw_point_augment(spec.config->augment, spec.augment, rng);
  augment_points(aug, s.points, {s.flow.data(), s.flow_all.data(), s.push_flow.data()}, n, rng);
  auto magnitude = [](const std::vector<float>& f, size_t i) {
    return std::hypot(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
  };
  const std::vector<float>& target =
      kind == PushTarget::Canonical ? s.push_flow : kind == PushTarget::FlowAll ? s.flow_all : s.flow;
  // Hold candidates: still under the move; with flow_all / canonical also still under the target (holding a part
  // the target says to push would contradict it).
  std::vector<size_t> still, still_target;
  size_t least = 0;
  double least_flow = INFINITY;
  for (size_t i = 0; i < n; ++i) {
    if (s.hold[i]) still.push_back(i);
    if (s.hold[i] && magnitude(target, i) < eps) still_target.push_back(i);
    const double f = magnitude(s.flow, i);
    if (f < least_flow) least_flow = f, least = i;
  }
  const std::vector<size_t>& pool = kind != PushTarget::Move && !still_target.empty() ? still_target : still;
  const size_t hold = pool.empty() ? least : pool[rng.randint(static_cast<int64_t>(pool.size()))];
  try {
    models::ActionInputs in = models::record_action_inputs(s.points, s.label, hold);
    hold_in.push_back(std::move(in.hold));
    push_in.push_back(std::move(in.push));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(where(reader, ref) + ": " + e.what());
  }
  for (size_t i = 0; i < n; ++i) {
    targets.hold.push_back(s.hold[i] ? 1.0f : 0.0f);
    targets.moving_target.push_back(magnitude(target, i) >= eps ? 1.0f : 0.0f);
    targets.target_reversible.push_back(kind == PushTarget::Canonical && s.push_reversible[i] ? 1.0f : 0.0f);
    targets.push_reversible.push_back(s.push_reversible[i] ? 1.0f : 0.0f);
  }
  targets.push_flow.insert(targets.push_flow.end(), s.push_flow.begin(), s.push_flow.end());
  targets.flow_move.insert(targets.flow_move.end(), s.flow.begin(), s.flow.end());
  targets.flow_all.insert(targets.flow_all.end(), s.flow_all.begin(), s.flow_all.end());
  targets.flow_target.insert(targets.flow_target.end(), target.begin(), target.end());
}

}  // namespace

std::unique_ptr<Batch> build_batch(const ds::DatasetReader& reader, const BatchSpec& spec,
                                   const std::vector<SampleRef>& refs, int64_t first_position) {
  if (refs.empty()) throw std::invalid_argument("build_batch: no samples");
  const TrainConfig& cfg = *spec.config;
  const int64_t v = spec.grid.resolution;
  if (cfg.task != Task::Action && reader.resolution() != v)
    throw std::runtime_error(reader.path() + ": volumes read at resolution " + std::to_string(reader.resolution()) +
                             ", the net's grid is " + std::to_string(v));
  auto rng_of = [&](size_t i) {
    return nn::Rng(core::combine_seed(cfg.seed, spec.stream, static_cast<uint64_t>(spec.epoch),
                               static_cast<uint64_t>(first_position) + i));
  };

  if (cfg.task == Task::Action) {
    auto b = std::make_unique<ActionBatch>();
    std::vector<models::PointInput> hold_in, push_in;
    ActionTargets t;
    for (size_t i = 0; i < refs.size(); ++i) {
      nn::Rng rng = rng_of(i);
      build_action_sample(reader, spec, refs[i], rng, hold_in, push_in, t);
    }
    b->samples = static_cast<int64_t>(refs.size());
    b->hold_input = models::batch_points(hold_in);
    b->push_input = models::batch_points(push_in);
    const int64_t N = static_cast<int64_t>(t.hold.size());
    b->hold_target = Tensor::from_vector(t.hold, {N});
    b->flow_target = Tensor::from_vector(t.flow_target, {N, 3});
    b->moving_target = Tensor::from_vector(t.moving_target, {N, 1});
    b->flow_move = Tensor::from_vector(t.flow_move, {N, 3});
    b->flow_all = Tensor::from_vector(t.flow_all, {N, 3});
    b->target_reversible = Tensor::from_vector(t.target_reversible, {N});
    b->push_flow = Tensor::from_vector(t.push_flow, {N, 3});
    b->push_reversible = Tensor::from_vector(t.push_reversible, {N});
    b->hold_epsilon = reader.header().hold_epsilon;
    for (const SampleRef& r : refs) b->steps.push_back(r.step);
    return b;
  }

  if (cfg.task == Task::Aggregation) {
    auto b = std::make_unique<AggregationBatch>();
    std::vector<Tensor> inputs, targets;
    for (size_t i = 0; i < refs.size(); ++i) {
      nn::Rng rng = rng_of(i);
      const ds::StepRecord prev = read_step(reader, refs[i].episode, refs[i].step - 1);
      const ds::StepRecord cur = read_step(reader, refs[i].episode, refs[i].step);
      const VolumeAugment aug = draw_volume_augment(cfg.augment, spec.augment, rng);
      Tensor input = models::record_aggregation_input(
          augment_volume(aug, prev.history), augment_volume(aug, prev.voxels), augment_volume(aug, cur.voxels));
      soften_history(input, cfg.aggregation.history_noise, spec.augment, rng);
      inputs.push_back(input);
      targets.push_back(models::record_labels(augment_volume(aug, cur.history)));
    }
    b->samples = static_cast<int64_t>(refs.size());
    b->input = stack(inputs, 0);
    b->target = stack(targets, 0);
    return b;
  }

  auto b = std::make_unique<JointBatch>();
  const int64_t B = static_cast<int64_t>(refs.size()), vol = v * v * v;
  std::vector<Tensor> inputs;
  std::vector<float> type(B * vol, 0.0f), axis(B * 3 * vol, 0.0f), dist(B * vol, 0.0f), part(B * vol, 0.0f),
      pivot_mask(B * vol, 0.0f);
  for (int64_t s = 0; s < B; ++s) {
    nn::Rng rng = rng_of(static_cast<size_t>(s));
    const ds::StepRecord prev = read_step(reader, refs[s].episode, refs[s].step - 1);
    const ds::StepRecord cur = read_step(reader, refs[s].episode, refs[s].step);
    const VolumeAugment aug = draw_volume_augment(cfg.augment, spec.augment, rng);
    inputs.push_back(models::record_joint_input(augment_volume(aug, prev.voxels), augment_volume(aug, cur.voxels)));
    const ds::MoveRecord& m = prev.move;
    const double turn = aug.quarter_turns * M_PI / 2;
    const float flip = aug.mirror_y ? -1.0f : 1.0f;  // the mirror first, as augment_volume does
    const std::array<float, 3> ax = rotate_z({m.axis[0], flip * m.axis[1], m.axis[2]}, turn),
                               pv = rotate_z({m.pivot[0], flip * m.pivot[1], m.pivot[2]}, turn);
    JointTruth truth;
    truth.type = m.joint_type;
    truth.axis = models::canonical_axis({ax[0], ax[1], ax[2]});
    truth.pivot = {pv[0], pv[1], pv[2]};
    const ds::SparseVolume ht = augment_volume(aug, cur.history);
    if (m.label >= 2) {  // label 1 = the base and untracked parts: nothing to single out
      for (size_t e = 0; e < ht.size(); ++e) {
        if (ht.labels[e] != m.label) continue;
        truth.supervised = true;
        const uint16_t* ijk = &ht.ijk[3 * e];
        const int64_t x = (static_cast<int64_t>(ijk[0]) * v + ijk[1]) * v + ijk[2];
        const Vec3 c = spec.grid.centre_double(ijk[0], ijk[1], ijk[2]);
        part[s * vol + x] = 1.0f;
        type[s * vol + x] = static_cast<float>(m.joint_type);
        for (int a = 0; a < 3; ++a) axis[(s * 3 + a) * vol + x] = static_cast<float>(truth.axis[a]);
        if (m.joint_type == 0) {
          pivot_mask[s * vol + x] = 1.0f;
          dist[s * vol + x] = static_cast<float>(models::distance_to_line(c, truth.pivot, truth.axis));
        }
      }
    }
    b->truth.push_back(truth);
  }
  b->samples = B;
  b->input = stack(inputs, 0);
  b->targets.type = Tensor::from_vector(type, {B, 1, v, v, v});
  b->targets.axis = Tensor::from_vector(axis, {B, 3, v, v, v});
  b->targets.distance = Tensor::from_vector(dist, {B, 1, v, v, v});
  b->targets.part_mask = Tensor::from_vector(part, {B, 1, v, v, v});
  b->targets.pivot_mask = Tensor::from_vector(pivot_mask, {B, 1, v, v, v});
  return b;
}

}  // namespace sfa::train
