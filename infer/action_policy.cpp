#include "infer/action_policy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "models/point_input.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"

namespace sfa::infer {
namespace {

Eigen::Vector3f point_of(const Frame& f, int i) {
  const float* p = f.points.data<float>() + 9 * static_cast<int64_t>(i);
  return {p[0], p[1], p[2]};
}

Eigen::Vector3f random_direction(nn::Rng& rng) {
  for (;;) {  // rejection sampling in the unit ball: uniform directions, portable
    const Eigen::Vector3f d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const float n = d.norm();
    if (n > 1e-3f && n <= 1.0f) return d / n;
  }
}

void check_frame(const Frame& f) {
  if (!f.points.defined() || f.points.dim() != 2 || f.points.size(1) != 9 || f.points.size(0) < 2)
    throw std::invalid_argument("action: the observation needs at least 2 points of 9 channels, got " +
                                (f.points.defined() ? f.points.str() : std::string("none")));
}

// The surface normal of row i (channels 3..5).
Eigen::Vector3f normal_of(const Frame& f, int i) {
  const float* p = f.points.data<float>() + 9 * static_cast<int64_t>(i);
  return {p[3], p[4], p[5]};
}

// The history label at row i: argmax over the channels of H_t sampled at the points ([n, 7]).
int label_at(const Tensor& at_points, int i) {
  const int64_t c = at_points.size(1);
  const float* h = at_points.data<float>() + c * static_cast<int64_t>(i);
  return static_cast<int>(std::max_element(h, h + c) - h);
}

// The frame's points as a PCL cloud (for a kd-tree over them).
pcl::PointCloud<pcl::PointXYZ>::Ptr xyz_cloud(const Frame& f) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int64_t i = 0; i < f.points.size(0); ++i) {
    const Eigen::Vector3f p = point_of(f, static_cast<int>(i));
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  return cloud;
}

}  // namespace

std::vector<double> smoothed_scores(const Frame& frame, const std::vector<double>& scores, double radius) {
  const int64_t n = frame.points.size(0);
  if (static_cast<int64_t>(scores.size()) != n)
    throw std::invalid_argument("smoothed_scores: " + std::to_string(scores.size()) + " scores for " +
                                std::to_string(n) + " points");
  if (radius <= 0) return scores;
  const auto cloud = xyz_cloud(frame);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<double> out(n);
  std::vector<int> near;
  std::vector<float> distances;
  for (int64_t i = 0; i < n; ++i) {
    tree.radiusSearch((*cloud)[i], radius, near, distances);
    double sum = 0;
    for (int j : near) sum += scores[j];
    out[i] = near.empty() ? scores[i] : sum / static_cast<double>(near.size());
  }
  return out;
}

RodGeometry rod_geometry(const Frame& frame, double radius, double ratio) {
  const int64_t n = frame.points.size(0);
  const auto cloud = xyz_cloud(frame);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  RodGeometry g;
  g.rod.assign(n, 0);
  g.axis.assign(n, Eigen::Vector3f::Zero());
  std::vector<int> near;
  std::vector<float> distances;
  for (int64_t i = 0; i < n; ++i) {
    tree.radiusSearch((*cloud)[i], radius, near, distances);
    if (near.size() < 5) continue;  // too few neighbours to tell a line
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j : near) mean += point_of(frame, j).cast<double>();
    mean /= static_cast<double>(near.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int j : near) {
      const Eigen::Vector3d d = point_of(frame, j).cast<double>() - mean;
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);  // eigenvalues ascending
    const Eigen::Vector3d ev = pca.eigenvalues();
    g.axis[i] = pca.eigenvectors().col(2).cast<float>();
    g.rod[i] = ev(2) >= ratio * std::max(ev(1), 1e-12);
  }
  return g;
}

const char* push_direction_name(PushDirection d) { return d == PushDirection::Flow ? "flow" : "normal"; }

PushDirection parse_push_direction(const std::string& name) {
  if (name == "flow") return PushDirection::Flow;
  if (name == "normal") return PushDirection::Normal;
  throw std::invalid_argument("unknown push direction '" + name + "' (flow or normal)");
}

void discount_failed_directions(const std::vector<float>& flow, const std::vector<FailedPush>& failed,
                                float cos_within, double factor, std::vector<double>& scores) {
  if (flow.size() != 3 * scores.size())
    throw std::invalid_argument("discount_failed_directions: " + std::to_string(flow.size()) + " flow values for " +
                                std::to_string(scores.size()) + " scores");
  for (size_t i = 0; i < scores.size(); ++i) {
    const Eigen::Vector3f d(flow[3 * i], flow[3 * i + 1], flow[3 * i + 2]);
    if (d.norm() <= 1e-9f) continue;  // no direction predicted: nothing to compare
    const Eigen::Vector3f u = d.normalized();
    for (const FailedPush& f : failed)
      if (f.direction.dot(u) >= cos_within) scores[i] *= factor;  // once per failed push that went this way
  }
}

namespace {

// The push given a hold (fills the push fields of `a`): the point of largest push score, with the push memory.
void choose_push(const models::PushNet& push, const Frame& frame, const Tensor& at_points,
                 const LearnedPolicyConfig& config, nn::Rng& rng, const std::vector<FailedPush>& failed,
                 const std::vector<KnownPart>& known, const RodGeometry* rods, Action& a) {
  const int64_t n = frame.points.size(0);
  const std::array<float, 3> h{a.hold_point.x(), a.hold_point.y(), a.hold_point.z()};
  const models::PushHead head = push.config().push_head;
  const Tensor output = push.forward(models::make_push_input(frame.points, at_points, h));
  const std::vector<float> flow = models::split_push_output(output, head).flow.to_vector<float>();
  auto flow_at = [&](int64_t i) { return Eigen::Vector3f(flow[3 * i], flow[3 * i + 1], flow[3 * i + 2]); };
  const float direction_cos = static_cast<float>(std::cos(config.direction_memory_deg * M_PI / 180.0));
  std::vector<double> raw = models::push_scores(output, head);
  if (config.push_memory && config.direction_discount != 1.0)
    discount_failed_directions(flow, failed, direction_cos, config.direction_discount, raw);
  const std::vector<double> scores = smoothed_scores(frame, raw, config.score_radius);
  // Push memory: near earlier failed pushes, +1 = push as predicted, -1 = the other sign (only the predicted
  // sign failed there), 0 = skip (both signs failed there, the point is on a failed push's face, or a failed push
  // nearby went the way this point's would).
  const float face_cos = static_cast<float>(std::cos(config.face_normal_deg * M_PI / 180.0));
  auto on_face = [&](const FailedPush& f, const Eigen::Vector3f& p, const Eigen::Vector3f& normal) {
    return config.face_memory && f.normal.squaredNorm() > 0.25f && std::abs(f.normal.dot(normal)) >= face_cos &&
           std::abs(f.normal.dot(p - f.point)) <= config.face_plane_offset;
  };
  auto same_direction_nearby = [&](const FailedPush& f, const Eigen::Vector3f& p, const Eigen::Vector3f& d) {
    return config.direction_memory_radius > 0 && (f.point - p).norm() <= config.direction_memory_radius &&
           d.norm() > 1e-9f && f.direction.dot(d.normalized()) >= direction_cos;
  };
  auto memory_sign = [&](int64_t i) {
    if (!config.push_memory || failed.empty()) return 1;
    const Eigen::Vector3f p = point_of(frame, static_cast<int>(i)), d = flow_at(i);
    const Eigen::Vector3f normal = normal_of(frame, static_cast<int>(i));
    bool same = false, opposite = false;
    for (const FailedPush& f : failed) {
      if (on_face(f, p, normal)) return 0;
      if (same_direction_nearby(f, p, d)) return 0;
      if ((f.point - p).norm() > config.memory_radius) continue;
      (f.direction.dot(d) >= 0 ? same : opposite) = true;
    }
    return same && opposite ? 0 : same ? -1 : 1;
  };
  double best = -1;
  int sign = 1;
  for (int pass = 0; pass < 2 && best < 0; ++pass)  // pass 1 only when memory ruled out every point
    for (int64_t i = 0; i < n; ++i) {
      if (i == a.hold_index) continue;
      const int s = pass == 0 ? memory_sign(i) : 1;
      if (s == 0 || scores[i] <= best) continue;
      best = scores[i];
      sign = s;
      a.push_index = static_cast<int>(i);
    }
  a.push_point = point_of(frame, a.push_index);
  a.push_score = best;
  Eigen::Vector3f d = flow_at(a.push_index) * static_cast<float>(sign);
  const Eigen::Vector3f normal = normal_of(frame, a.push_index);
  a.push_normal = normal;
  if (config.push_direction == PushDirection::Normal && normal.norm() > 1e-6f)
    d = normal.dot(d) < 0 ? Eigen::Vector3f(-normal) : normal;
  const int label = label_at(at_points, a.push_index);
  a.push_label = label;
  bool along_joint = false;
  if (config.known_part_push == KnownPartPush::Joint && !known.empty() && d.norm() > 1e-12f) {
    for (const KnownPart& k : known) {
      if (k.label != label) continue;
      std::optional<Eigen::Vector3f> along = known_part_direction(k, a.push_point, d, failed, config.small_turn,
                                                                  config.small_slide, config.min_lever);
      if (!along) break;
      // Near an unlabelled failed push that went this way, the other way (as the point memory does).
      for (const FailedPush& f : failed)
        if (config.push_memory && f.label < 0 && (f.point - a.push_point).norm() <= config.memory_radius &&
            f.direction.dot(*along) >= direction_cos) {
          *along = -*along;
          break;
        }
      d = *along;
      along_joint = true;
      break;
    }
  }
  if (config.rod_push && rods && !along_joint && rods->rod[a.push_index] && d.norm() > 1e-12f) {
    // A rod turns about a hinge at one end: push it horizontally across itself, on the net's side.
    const Eigen::Vector3f axis = rods->axis[a.push_index];
    if (std::abs(axis.z()) < 0.7f) {
      const Eigen::Vector3f across = Eigen::Vector3f::UnitZ().cross(axis).normalized();
      d = across.dot(d) < 0 ? Eigen::Vector3f(-across) : across;
    }
  }
  a.push_direction = d.norm() > 1e-12f ? Eigen::Vector3f(d.normalized()) : random_direction(rng);
}

}  // namespace

const char* hold_rule_name(HoldRule r) { return r == HoldRule::Draw ? "draw" : "far"; }

HoldRule parse_hold_rule(const std::string& name) {
  if (name == "draw") return HoldRule::Draw;
  if (name == "far") return HoldRule::Far;
  throw std::invalid_argument("unknown hold rule '" + name + "' (draw or far)");
}

Action learned_action(const models::HoldNet& hold, const models::PushNet& push, const Frame& frame,
                      const Tensor& history, const LearnedPolicyConfig& config, nn::Rng& rng,
                      const std::vector<FailedPush>& failed, int fixed_hold,
                      const std::vector<KnownPart>& known) {
  check_frame(frame);
  NoGrad no_grad;
  const models::VoxelGrid& grid = hold.config().grid;
  const int64_t n = frame.points.size(0);
  Tensor at_points = models::sample_history(history, frame.points, grid);
  if (config.zero_history) at_points = Tensor::zeros(at_points.shape());

  Action a;
  RodGeometry rods;
  const RodGeometry* rods_ptr = nullptr;
  if (config.rod_hold || config.rod_push) {
    rods = rod_geometry(frame, config.rod_radius, config.rod_ratio);
    rods_ptr = &rods;
  }
  std::vector<int> top;  // the top_k hold candidates, best first
  std::vector<float> logits;
  if (fixed_hold >= 0) {
    if (fixed_hold >= n)
      throw std::out_of_range("action: hold row " + std::to_string(fixed_hold) + " of " + std::to_string(n) + " points");
    a.hold_index = fixed_hold;
    a.hold_score = std::numeric_limits<double>::quiet_NaN();  // not scored
  } else {
    logits = hold.forward(models::make_hold_input(frame.points, at_points)).to_vector<float>();
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    const int k = static_cast<int>(std::min<int64_t>(std::max(config.top_k, 1), n));
    // Highest scores first; equal scores by index, so the draw is reproducible. With the rod hold, rod-like
    // points come after all others (a rod is a temple or a handle: a part that turns, rarely the base) — unless a
    // third or more of the points are rod-like: then the base is made of rods too (scissors, a chair's frame).
    int64_t rod_points = 0;
    if (rods_ptr)
      for (char r : rods.rod) rod_points += r;
    const bool rod_hold = config.rod_hold && rods_ptr &&
                          static_cast<double>(rod_points) < config.rod_hold_max_share * static_cast<double>(n);
    auto rod = [&](int i) { return rod_hold && rods.rod[i]; };
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
      if (rod(a) != rod(b)) return !rod(a);
      return logits[a] > logits[b] || (logits[a] == logits[b] && a < b);
    });
    top.assign(order.begin(), order.begin() + k);
    a.hold_index = top[rng.randint(k)];
  }
  auto set_hold = [&](int i) {
    a.hold_index = i;
    a.hold_point = point_of(frame, i);
    if (!logits.empty()) a.hold_score = 1.0 / (1.0 + std::exp(-static_cast<double>(logits[i])));
  };
  set_hold(a.hold_index);
  choose_push(push, frame, at_points, config, rng, failed, known, rods_ptr, a);
  if (config.hold_rule == HoldRule::Far && !top.empty()) {
    // Of the hold candidates, the one farthest from that push (ties to the better score), then the push again.
    int far = top[0];
    for (int i : top)
      if ((point_of(frame, i) - a.push_point).squaredNorm() > (point_of(frame, far) - a.push_point).squaredNorm())
        far = i;
    if (far != a.hold_index) {
      set_hold(far);
      choose_push(push, frame, at_points, config, rng, failed, known, rods_ptr, a);
    }
  }
  return a;
}

Action random_action(const Frame& frame, nn::Rng& rng) {
  check_frame(frame);
  const int64_t n = frame.points.size(0);
  Action a;
  a.hold_index = static_cast<int>(rng.randint(n));
  a.push_index = static_cast<int>(rng.randint(n - 1));
  if (a.push_index >= a.hold_index) ++a.push_index;
  a.hold_point = point_of(frame, a.hold_index);
  a.push_point = point_of(frame, a.push_index);
  a.push_direction = random_direction(rng);
  return a;
}

}  // namespace sfa::infer
