#include "infer/episode.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "core/random.h"
#include "datagen/episodes/episode.h"
#include "datagen/episodes/joint_motion.h"
#include "datagen/episodes/part_labels.h"
#include "datagen/episodes/surface_history.h"
#include "datagen/objects/kinematics.h"
#include "datagen/render/camera_rig.h"
#include "datagen/render/depth_noise.h"
#include "datagen/render/rasterizer.h"
#include "datagen/render/triangle_soup.h"
#include "datagen/sim/simulation.h"
#include "infer/part_matching.h"

namespace sfa::infer {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Seed streams of one inference episode.
enum Stream : uint64_t { kInitialState = 1, kCameras = 2, kPipeline = 3, kPolicy = 4, kNoise = 1000, kSampling = 2000 };

std::vector<int32_t> dense_labels(const datagen::dataset::SparseVolume& s, int64_t v) {
  std::vector<int32_t> out(v * v * v, 0);
  for (size_t m = 0; m < s.size(); ++m)
    out[(int64_t(s.ijk[3 * m]) * v + s.ijk[3 * m + 1]) * v + s.ijk[3 * m + 2]] = s.labels[m];
  return out;
}

// The rows of the observation whose link belongs to the base (no movable joint above it).
std::vector<int> base_rows(const std::vector<int>& owner, const datagen::Observation& obs) {
  std::vector<int> rows;
  for (int i = 0; i < obs.num_points; ++i)
    if (owner[obs.link[i]] < 0) rows.push_back(i);
  return rows;
}

// GT-Act: push a not-yet-discovered part (all parts once every one is discovered) where it turns most easily —
// the visible point farthest from a revolute axis, along the tangent of the rotation (any point along the axis
// for a prismatic one) — towards the farther limit; hold a visible point of the base.
bool oracle_action(const datagen::ArticulatedObject& obj, const std::vector<int>& owner, const std::vector<char>& discovered,
                   const std::vector<double>& q, const std::vector<Eigen::Isometry3d>& poses,
                   const datagen::Observation& obs, nn::Rng& rng, Action& out) {
  std::vector<int> candidates;
  for (int j : datagen::plannable_joints(obj))
    if (!discovered[j]) candidates.push_back(j);
  if (candidates.empty()) candidates = datagen::plannable_joints(obj);
  for (size_t i = candidates.size(); i > 1; --i) std::swap(candidates[i - 1], candidates[rng.randint(i)]);
  const int n = obs.num_points;
  auto point = [&](int i) { return Eigen::Vector3f(obs.points[9 * i], obs.points[9 * i + 1], obs.points[9 * i + 2]); };
  const std::vector<int> base_points = base_rows(owner, obs);
  for (int j : candidates) {
    const datagen::Joint& joint = obj.joints[j];
    const datagen::WorldAxis wa = datagen::joint_axis_world(obj, poses, j);
    int best = -1;
    double best_lever = -1;
    for (int i = 0; i < n; ++i) {
      if (owner[obs.link[i]] != j) continue;
      const Eigen::Vector3d r = point(i).cast<double>() - wa.pivot;
      const double lever = joint.type == datagen::JointType::Revolute ? (r - r.dot(wa.axis) * wa.axis).norm() : 1.0;
      if (lever > best_lever) {
        best_lever = lever;
        best = i;
      }
    }
    if (best < 0 || best_lever < 0.05) continue;
    // The push net's canonical target at that point (towards the farther limit): the same rule as the dataset's.
    const datagen::PushMove move = datagen::push_flow_move(joint, wa, q[j], 0.0);
    out.push_index = best;
    out.push_point = point(best);
    out.push_direction = move.flow_at(point(best).cast<double>()).normalized().cast<float>();
    out.hold_index = base_points.empty() ? -1 : base_points[rng.randint(base_points.size())];
    out.hold_point = out.hold_index >= 0 ? point(out.hold_index) : out.push_point;
    return true;
  }
  return false;
}

// The action against the ground truth before it runs (StepRecord's diagnosis fields). A part counts as movable
// both ways when each side has room for a move the simulator calls "moved" (SimConfig thresholds).
void diagnose_action(const datagen::ArticulatedObject& obj, const std::vector<int>& owner,
                     const std::vector<char>& discovered, const std::vector<double>& q,
                     const std::vector<Eigen::Isometry3d>& poses, const datagen::Observation& obs,
                     const datagen::SimConfig& sim, const Action& a, StepRecord& rec) {
  auto joint_at = [&](int i) { return i >= 0 && i < obs.num_points ? owner[obs.link[i]] : -1; };
  rec.push_joint = joint_at(a.push_index);
  rec.hold_joint = joint_at(a.hold_index);
  const int j = rec.push_joint;
  if (j < 0) return;
  bool all_discovered = true;
  for (int k : datagen::plannable_joints(obj)) all_discovered = all_discovered && discovered[k];
  rec.push_on_target = !discovered[j] || all_discovered;
  const datagen::Joint& joint = obj.joints[j];
  const double room = joint.type == datagen::JointType::Revolute ? sim.moved_revolute : sim.moved_prismatic;
  const datagen::PushMove move = datagen::push_flow_move(joint, datagen::joint_axis_world(obj, poses, j), q[j], room);
  const Eigen::Vector3d f = move.flow_at(a.push_point.cast<double>());
  const Eigen::Vector3d d = a.push_direction.cast<double>();
  if (f.norm() < 1e-9 || d.norm() < 1e-9) return;  // on a revolute axis: no motion to compare with
  double c = f.normalized().dot(d.normalized());
  if (move.reversible) c = std::abs(c);
  rec.push_direction_error_deg = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
}

TriangleMesh posed_part_mesh(const datagen::ArticulatedObject& obj, const std::vector<Eigen::Isometry3d>& poses,
                             const std::vector<int>& link_part, int part) {
  TriangleMesh m;
  for (size_t l = 0; l < obj.links.size(); ++l) {
    if (link_part[l] != part) continue;
    const datagen::Mesh& mesh = obj.links[l].visual;
    const int base = static_cast<int>(m.vertices.size());
    for (const Eigen::Vector3f& p : mesh.vertices) m.vertices.push_back((poses[l] * p.cast<double>()).cast<float>());
    for (const Eigen::Vector3i& f : mesh.faces) m.triangles.push_back(f + Eigen::Vector3i::Constant(base));
  }
  return m;
}

}  // namespace

const char* policy_name(ActionPolicy p) {
  switch (p) {
    case ActionPolicy::Learned: return "learned";
    case ActionPolicy::Oracle: return "gt";
    case ActionPolicy::Random: return "random";
  }
  return "?";
}

ActionPolicy parse_policy(const std::string& name) {
  if (name == "learned") return ActionPolicy::Learned;
  if (name == "gt") return ActionPolicy::Oracle;
  if (name == "random") return ActionPolicy::Random;
  throw std::invalid_argument("unknown policy '" + name + "' (learned, gt or random)");
}

void apply_datagen_config(const datagen::DatagenConfig& config, EpisodeOptions& options) {
  options.cameras = config.cameras;
  options.raster = config.raster;
  options.depth_noise = config.depth_noise;
  options.pipeline.observation = config.observation;
  options.history_leaf = config.history_leaf;
  options.random_initial_state = config.episode.random_initial_state;
}

EpisodeResult run_episode(const datagen::ArticulatedObject& obj, const InferenceNets& nets,
                          const EpisodeOptions& opt, std::unique_ptr<Perception> perception) {
  const Clock::time_point t_start = Clock::now();
  if (opt.steps < 1) throw std::invalid_argument("episode: steps must be >= 1");
  const models::VoxelGrid& grid = nets.grid();
  const int64_t v = grid.resolution;
  const uint64_t seed = opt.seed;
  const int J = static_cast<int>(obj.joints.size());
  if (datagen::plannable_joints(obj).empty())
    throw std::invalid_argument("object '" + obj.id + "' (" + obj.dir.string() + "): no movable joint with a range");

  EpisodeResult res;
  res.object_id = obj.id;
  res.category = obj.category;
  res.policy = policy_name(opt.policy);
  res.seed = seed;
  res.resolution = static_cast<int>(v);

  // Ground-truth parts: 1 = the base, 2 + k for the k-th movable joint (joint index order).
  const std::vector<int> owner = datagen::owning_joint_of_links(obj);
  std::vector<int> joint_part(J, -1);
  res.truth_parts.push_back(GroundTruthPart{});
  for (int j : obj.movable_joints()) {
    joint_part[j] = static_cast<int>(res.truth_parts.size()) + 1;
    GroundTruthPart p;
    p.part_id = joint_part[j];
    p.joint = j;
    p.joint_type = obj.joints[j].type == datagen::JointType::Prismatic ? kPrismatic : kRevolute;
    res.truth_parts.push_back(p);
  }
  std::vector<uint8_t> link_part(obj.links.size());
  std::vector<int> link_part_int(obj.links.size());
  for (size_t l = 0; l < obj.links.size(); ++l) {
    link_part_int[l] = owner[l] < 0 ? 1 : joint_part[owner[l]];
    link_part[l] = static_cast<uint8_t>(std::min(link_part_int[l], 255));
  }

  datagen::Simulation sim(obj, opt.sim);
  std::vector<double> q0 = datagen::rest_state(obj);
  if (opt.random_initial_state) {
    nn::Rng r(core::derive_seed(seed, kInitialState));
    for (int j : datagen::plannable_joints(obj)) q0[j] = r.uniform(obj.joints[j].lower, obj.joints[j].upper);
  }
  sim.set_joint_positions(q0);
  const std::vector<datagen::Camera> cameras = datagen::make_camera_rig(opt.cameras, core::derive_seed(seed, kCameras));
  Pipeline pipe(nets, opt.pipeline, core::derive_seed(seed, kPipeline), std::move(perception));
  nn::Rng rng(core::derive_seed(seed, kPolicy));
  datagen::SurfaceHistory seen(obj.links.size(), opt.history_leaf);

  // Render the current state, fold it into the GT history, hand it to the pipeline.
  auto observe = [&](int t, StepRecord* rec) {
    const Clock::time_point t0 = Clock::now();
    const std::vector<double> q = sim.joint_positions();
    const std::vector<Eigen::Isometry3d> poses = sim.link_poses();
    std::vector<datagen::RenderedView> views = datagen::render_views(datagen::posed_soup(obj, q), cameras, opt.raster);
    if (opt.depth_noise.enabled())
      for (size_t c = 0; c < views.size(); ++c)
        datagen::add_depth_noise(views[c], opt.depth_noise, core::derive_seed(seed, kNoise + t * views.size() + c));
    datagen::Observation obs;
    try {
      obs = datagen::make_observation(views, cameras, opt.pipeline.observation,
                                      static_cast<uint32_t>(core::derive_seed(seed, kSampling + t)));
    } catch (const std::exception& e) {
      throw std::runtime_error("object '" + obj.id + "' step " + std::to_string(t) + ": " + e.what());
    }
    seen.add(obs.dense, poses);
    res.step_truth_labels.push_back(dense_labels(seen.volume(poses, link_part, grid), v));
    const Frame frame = frame_from_observation(obs, grid);
    if (rec) rec->seconds_observe = seconds_since(t0);
    const Clock::time_point t1 = Clock::now();
    PerceptionStep ps = pipe.observe(frame);
    if (rec) {
      rec->seconds_perception = seconds_since(t1);
      rec->perceived_motion = ps.moved;
      rec->part_label = ps.has_joint ? ps.part_label : -1;
      if (ps.has_joint) {
        rec->joint_type = ps.joint.type;
        rec->joint_axis = ps.joint.axis;
        rec->joint_pivot = ps.joint.pivot;
        rec->joint_amount = ps.joint.amount;
      }
    }
    res.step_predicted_labels.push_back(pipe.history_labels());
    res.step_points.push_back(obs.points);
    if (rec) {  // mean IoU over the GT parts seen so far, after the one-to-one matching (infer/part_matching.h)
      const std::vector<PartMatch> m = match_parts(res.step_predicted_labels.back(), res.step_truth_labels.back());
      double sum = 0;
      for (const PartMatch& p : m) sum += p.iou;
      rec->part_iou_after = m.empty() ? 0 : sum / static_cast<double>(m.size());
    }
    return obs;
  };

  datagen::Observation obs = observe(0, nullptr);
  std::vector<char> discovered(J, 0);
  for (int t = 1; t <= opt.steps; ++t) {
    StepRecord rec;
    rec.t = t;
    const Clock::time_point t0 = Clock::now();
    Action a;
    bool have_action = true;
    switch (opt.policy) {
      case ActionPolicy::Learned: {
        int hold = -1;
        if (opt.oracle_hold) {
          const std::vector<int> base = base_rows(owner, obs);
          if (!base.empty()) hold = base[rng.randint(base.size())];
        }
        a = pipe.next_action(hold);
        break;
      }
      case ActionPolicy::Random: a = random_action(pipe.frame(), rng); break;
      case ActionPolicy::Oracle:
        have_action = oracle_action(obj, owner, discovered, sim.joint_positions(), sim.link_poses(), obs, rng, a);
        if (!have_action) {
          a = random_action(pipe.frame(), rng);
          have_action = true;
        }
        break;
    }
    rec.seconds_policy = seconds_since(t0);
    rec.hold_point = a.hold_point;
    rec.push_point = a.push_point;
    rec.push_direction = a.push_direction;
    diagnose_action(obj, owner, discovered, sim.joint_positions(), sim.link_poses(), obs, opt.sim, a, rec);

    const Clock::time_point t1 = Clock::now();
    sim.release_holds();
    if (a.hold_index >= 0) {
      try {
        sim.hold(a.hold_point.cast<double>());
      } catch (const std::invalid_argument&) {  // the point is off every surface (a stray point): push unheld
      }
    }
    datagen::PushResult pushed;
    try {
      pushed = sim.push(a.push_point.cast<double>(), a.push_direction.cast<double>());
    } catch (const std::invalid_argument&) {  // push point off every surface: nothing moves
    }
    sim.release_holds();
    rec.seconds_sim = seconds_since(t1);

    bool all_discovered = true;
    for (int j : datagen::plannable_joints(obj)) all_discovered = all_discovered && discovered[j];
    for (int j : pushed.moved_joints) {
      rec.moved_joints.push_back(j);
      rec.moved_amounts.push_back(pushed.dq[j]);
      if (!discovered[j] || all_discovered) rec.optimal = true;
      discovered[j] = 1;
    }
    obs = observe(t, &rec);
    if (!opt.quiet)
      std::fprintf(stderr, "  step %d/%d: %s%s%s\n", t, opt.steps,
                   rec.moved_joints.empty() ? "nothing moved" : ("moved joint " + std::to_string(rec.moved_joints[0])).c_str(),
                   rec.perceived_motion ? ", motion seen" : "",
                   rec.part_label >= 2 ? (", part " + std::to_string(rec.part_label) +
                                          (rec.joint_type == kPrismatic ? " prismatic" : " revolute")).c_str()
                                       : "");
    res.steps.push_back(rec);
  }

  const Clock::time_point t_model = Clock::now();
  res.model = pipe.model(obj.id);
  res.seconds_model = seconds_since(t_model);
  res.model.scale = obj.scale;
  res.model.offset = obj.offset;
  res.predicted_labels = pipe.history_labels();
  res.truth_labels = res.step_truth_labels.back();
  const std::vector<double> q_final = sim.joint_positions();
  const std::vector<Eigen::Isometry3d> poses = sim.link_poses();
  for (GroundTruthPart& p : res.truth_parts) {
    p.mesh = posed_part_mesh(obj, poses, link_part_int, p.part_id);
    if (p.joint < 0) continue;
    const datagen::WorldAxis wa = datagen::joint_axis_world(obj, poses, p.joint);
    p.axis = wa.axis;
    p.pivot = wa.pivot;
    p.motion = q_final[p.joint] - q0[p.joint];
  }
  res.seconds_total = seconds_since(t_start);
  return res;
}

}  // namespace sfa::infer
