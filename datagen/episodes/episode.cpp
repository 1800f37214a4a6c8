#include "datagen/episodes/episode.h"

#include <stdexcept>
#include <string>

#include "core/random.h"
#include "datagen/episodes/joint_motion.h"
#include "datagen/episodes/part_labels.h"
#include "datagen/episodes/surface_history.h"
#include "datagen/objects/kinematics.h"
#include "datagen/observe/observation.h"
#include "datagen/render/camera_rig.h"
#include "datagen/render/depth_noise.h"
#include "datagen/render/rasterizer.h"
#include "datagen/render/triangle_soup.h"

namespace sfa::datagen {
namespace {

using Rng = core::Mt19937Rng;  // the generator episodes have always drawn their plans from

// Seed streams of one episode.
enum Stream : uint64_t { kPlan = 1, kCameras = 2, kNoise = 1000, kSampling = 2000, kFlowAll = 3000 };

double min_move(const Joint& j, const EpisodeConfig& c) {
  return j.type == JointType::Revolute ? c.min_move_revolute : c.min_move_prismatic;
}

// Movable joints on the path from `link` up to the root, nearest first.
std::vector<int> movable_ancestors(const ArticulatedObject& obj, int link) {
  std::vector<int> out;
  for (int l = link; obj.links[l].parent_joint >= 0;) {
    const int j = obj.links[l].parent_joint;
    if (obj.joints[j].movable()) out.push_back(j);
    l = obj.joints[j].parent_link;
  }
  return out;
}

}  // namespace

std::vector<int> plannable_joints(const ArticulatedObject& obj) {
  std::vector<int> out;
  for (int j : obj.movable_joints())
    if (obj.joints[j].upper > obj.joints[j].lower) out.push_back(j);
  return out;
}

EpisodePlan plan_episode(const ArticulatedObject& obj, const EpisodeConfig& config, uint64_t seed) {
  const std::vector<int> movable = plannable_joints(obj);
  if (movable.empty())
    throw std::invalid_argument("object '" + obj.id + "' (" + obj.dir.string() +
                                "): no movable joint with a non-empty range, nothing to interact with");
  Rng rng(core::derive_seed(seed, kPlan));
  EpisodePlan plan;
  plan.q0 = rest_state(obj);
  if (config.random_initial_state)
    for (int j : movable) plan.q0[j] = rng.uniform(obj.joints[j].lower, obj.joints[j].upper);
  std::vector<int> order = movable;  // Fisher-Yates with the portable Rng
  for (int i = static_cast<int>(order.size()) - 1; i > 0; --i) std::swap(order[i], order[rng.uniform_int(0, i)]);
  std::vector<double> q = plan.q0;
  for (int t = 0; t < config.steps; ++t) {
    const int j = t < static_cast<int>(order.size()) ? order[t] : rng.pick(movable);
    const Joint& joint = obj.joints[j];
    const double target = draw_joint_target(q[j], joint.lower, joint.upper, min_move(joint, config), rng.uniform());
    plan.moves.push_back({j, target});
    q[j] = target;
  }
  return plan;
}

namespace {

void check_plan(const ArticulatedObject& obj, const EpisodePlan& plan) {
  const int J = static_cast<int>(obj.joints.size());
  if (static_cast<int>(plan.q0.size()) != J)
    throw std::invalid_argument("episode of '" + obj.id + "': plan has " + std::to_string(plan.q0.size()) +
                                " joint values for " + std::to_string(J) + " joints");
  for (const PlannedMove& m : plan.moves)
    if (m.joint < 0 || m.joint >= J || !obj.joints[m.joint].movable())
      throw std::invalid_argument("episode of '" + obj.id + "': plan moves joint " + std::to_string(m.joint) +
                                  ", which is not a movable joint");
}

// The episode's object description: ids and the joint table.
dataset::EpisodeRecord episode_header(const ArticulatedObject& obj, uint64_t seed) {
  dataset::EpisodeRecord ep;
  ep.object_id = obj.id;
  ep.category = obj.category;
  ep.source = obj.source;
  ep.seed = seed;
  ep.num_links = static_cast<int>(obj.links.size());
  for (const Joint& j : obj.joints) {
    ep.joint_type.push_back(static_cast<int32_t>(j.type));
    ep.joint_parent_link.push_back(j.parent_link);
    ep.joint_child_link.push_back(j.child_link);
    ep.joint_lower.push_back(j.lower);
    ep.joint_upper.push_back(j.upper);
  }
  return ep;
}

// Renders the object at state q from every camera (with depth noise) and fuses the views into P_t and the cloud.
Observation observe(const ArticulatedObject& obj, const std::vector<double>& q, const std::vector<Camera>& cameras,
                    const DatagenConfig& config, uint64_t seed, int t) {
  std::vector<RenderedView> views = render_views(posed_soup(obj, q), cameras, config.raster);
  if (config.depth_noise.enabled())
    for (size_t c = 0; c < views.size(); ++c)
      add_depth_noise(views[c], config.depth_noise, core::derive_seed(seed, kNoise + t * views.size() + c));
  try {
    return make_observation(views, cameras, config.observation,
                            static_cast<uint32_t>(core::derive_seed(seed, kSampling + t)));
  } catch (const std::exception& e) {
    throw std::runtime_error("object '" + obj.id + "' step " + std::to_string(t) + ": " + e.what());
  }
}

// The step's observation fields: P_t, each point's link and history label, V_t, and H_t^gt after adding obs.
dataset::StepRecord observed_step(const Observation& obs, const std::vector<Eigen::Isometry3d>& poses,
                                  const PartLabels& labels, SurfaceHistory& history, const DatagenConfig& config) {
  const int n = config.observation.num_points;
  dataset::StepRecord step;
  step.points = obs.points;
  step.link.assign(obs.link.begin(), obs.link.end());
  const std::vector<uint8_t> link_label = labels.link_labels();
  step.label.resize(n);
  for (int i = 0; i < n; ++i) step.label[i] = link_label.at(obs.link[i]);
  step.voxels = to_dataset_volume(voxelize(obs.dense, config.grid));
  history.add(obs.dense, poses);
  step.history = history.volume(poses, link_label, config.grid);
  return step;
}

// flow and hold of the move t -> t+1.
void move_flow(dataset::StepRecord& step, const std::vector<Eigen::Isometry3d>& poses,
               const std::vector<Eigen::Isometry3d>& poses_next, double hold_epsilon) {
  const size_t n = step.label.size();  // n, the observation's points
  step.flow = rigid_flow(step.points, dataset::kPointChannels, step.link, poses, poses_next);
  step.hold.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f f(step.flow[3 * i], step.flow[3 * i + 1], step.flow[3 * i + 2]);
    step.hold[i] = f.norm() < hold_epsilon ? 1 : 0;
  }
}

// flow_all: each point moves as its nearest still-undiscovered part would under a move of that part alone (the
// real move for the chosen part, a drawn one for the others). Once every part is discovered, all plannable parts
// count, since any move is then optimal (SPEC §6). push_flow: the same owner's motion under the canonical move of
// push_flow_move (datagen/episodes/joint_motion.h) — a fixed amount towards the farther limit, so the push net's
// target is a function of the state it sees, not of the drawn amount and side; push_reversible where both sides
// have room.
void undiscovered_part_flows(dataset::StepRecord& step, const ArticulatedObject& obj, const PartLabels& labels,
                             const std::vector<std::vector<int>>& ancestors, const std::vector<double>& q,
                             const std::vector<Eigen::Isometry3d>& poses, const PlannedMove& move,
                             const EpisodeConfig& config, uint64_t seed, int t) {
  const int J = static_cast<int>(obj.joints.size());
  const std::vector<int> movable = plannable_joints(obj);
  std::vector<char> candidate(J, 0);
  bool any_undiscovered = false;
  for (int j : movable)
    if (!labels.discovered(j)) candidate[j] = any_undiscovered = true;
  if (!any_undiscovered)
    for (int j : movable) candidate[j] = 1;
  Rng rng(core::derive_seed(seed, kFlowAll + t));
  std::vector<std::vector<Eigen::Isometry3d>> hypothetical(J);
  for (int j : movable) {
    if (!candidate[j]) continue;
    const Joint& joint = obj.joints[j];
    const double u = rng.uniform();  // drawn for every candidate, so the stream does not depend on the choice
    std::vector<double> qh = q;
    qh[j] = j == move.joint ? move.q_after
                            : draw_joint_target(q[j], joint.lower, joint.upper, min_move(joint, config), u);
    hypothetical[j] = link_poses(obj, qh);
  }
  std::vector<PushMove> canonical(J);
  for (int j : movable)
    if (candidate[j])
      canonical[j] =
          push_flow_move(obj.joints[j], joint_axis_world(obj, poses, j), q[j], min_move(obj.joints[j], config));
  const size_t n = step.label.size();  // n, the observation's points
  step.flow_all.assign(n * 3, 0.0f);
  step.push_flow.assign(n * 3, 0.0f);
  step.push_reversible.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    int owner = -1;
    for (int j : ancestors[step.link[i]])
      if (candidate[j]) {
        owner = j;
        break;
      }
    if (owner < 0) continue;
    const int l = step.link[i];
    const Eigen::Vector3d p(step.points[i * 9], step.points[i * 9 + 1], step.points[i * 9 + 2]);
    const Eigen::Vector3d f = hypothetical[owner][l] * (poses[l].inverse() * p) - p;
    for (int a = 0; a < 3; ++a) step.flow_all[3 * i + a] = static_cast<float>(f[a]);
    const Eigen::Vector3d g = canonical[owner].flow_at(p);
    for (int a = 0; a < 3; ++a) step.push_flow[3 * i + a] = static_cast<float>(g[a]);
    step.push_reversible[i] = canonical[owner].reversible ? 1 : 0;
  }
}

// The move's record; discovers its part (labels change from here on).
dataset::MoveRecord move_record(const ArticulatedObject& obj, const std::vector<Eigen::Isometry3d>& poses,
                                const std::vector<double>& q, const PlannedMove& move, PartLabels& labels) {
  dataset::MoveRecord m;
  const Joint& joint = obj.joints[move.joint];
  const WorldAxis axis = joint_axis_world(obj, poses, move.joint);
  m.joint = move.joint;
  m.link = joint.child_link;
  m.joint_type = joint.type == JointType::Revolute ? 0 : 1;
  m.first_move = labels.discover(move.joint);
  m.label = labels.joint_label(move.joint);
  for (int a = 0; a < 3; ++a) {
    m.axis[a] = static_cast<float>(axis.axis[a]);
    m.pivot[a] = static_cast<float>(axis.pivot[a]);
  }
  m.q_before = q[move.joint];
  m.q_after = move.q_after;
  m.amount = m.q_after - m.q_before;
  return m;
}

}  // namespace

dataset::EpisodeRecord simulate_episode(const ArticulatedObject& obj, const EpisodePlan& plan,
                                        const DatagenConfig& config, uint64_t seed) {
  check_plan(obj, plan);
  dataset::EpisodeRecord ep = episode_header(obj, seed);
  const std::vector<Camera> cameras = make_camera_rig(config.cameras, core::derive_seed(seed, kCameras));
  PartLabels labels(obj);
  SurfaceHistory history(obj.links.size(), config.history_leaf);
  std::vector<std::vector<int>> ancestors(obj.links.size());
  for (size_t l = 0; l < obj.links.size(); ++l) ancestors[l] = movable_ancestors(obj, static_cast<int>(l));

  const int T = static_cast<int>(plan.moves.size());
  std::vector<double> q = plan.q0;
  for (int t = 0; t <= T; ++t) {
    ep.q.insert(ep.q.end(), q.begin(), q.end());
    const std::vector<Eigen::Isometry3d> poses = link_poses(obj, q);
    const Observation obs = observe(obj, q, cameras, config, seed, t);
    dataset::StepRecord step = observed_step(obs, poses, labels, history, config);
    if (t < T) {
      const PlannedMove& move = plan.moves[t];
      std::vector<double> q_next = q;
      q_next[move.joint] = move.q_after;
      step.has_move = true;
      move_flow(step, poses, link_poses(obj, q_next), config.episode.hold_epsilon);
      undiscovered_part_flows(step, obj, labels, ancestors, q, poses, move, config.episode, seed, t);
      step.move = move_record(obj, poses, q, move, labels);
      q = q_next;
    }
    ep.steps.push_back(std::move(step));
  }
  ep.discovery_order.assign(labels.discovery_order().begin(), labels.discovery_order().end());
  return ep;
}

}  // namespace sfa::datagen
