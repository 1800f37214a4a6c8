#include "datagen/dataset/inspect.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace sfa::datagen::dataset {
namespace {

const char* joint_type_name(int t) { return t == 0 ? "revolute" : t == 1 ? "prismatic" : "fixed"; }

// Links that move with joint `j`: its child link and everything below it in the joint table.
std::vector<char> moving_links(const EpisodeRecord& ep, int j) {
  std::vector<char> moving(static_cast<size_t>(ep.num_links), 0);
  moving[ep.joint_child_link[j]] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (int k = 0; k < ep.num_joints(); ++k)
      if (moving[ep.joint_parent_link[k]] && !moving[ep.joint_child_link[k]]) moving[ep.joint_child_link[k]] = grew = 1;
  }
  return moving;
}

bool all_finite(const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

DatasetSummary summarize_dataset(const std::filesystem::path& path) {
  DatasetReader reader(path);
  DatasetSummary s;
  s.header = reader.header();
  s.file_bytes = std::filesystem::file_size(path);
  s.episodes = reader.num_episodes();
  size_t voxels = 0, history = 0;
  for (size_t e = 0; e < reader.num_episodes(); ++e) {
    const EpisodeRecord ep = reader.read_episode_info(e);
    ++s.episodes_per_category[ep.category];
    ++s.episodes_per_split[ep.split];
    ++s.episodes_per_source[ep.source];
    for (int t : ep.joint_type)
      if (t != 2) ++s.joints_per_type[t];
    for (int t = 0; t <= s.header.num_steps; ++t) {
      const StepRecord st = reader.read_step(e, t);
      ++s.steps;
      voxels += st.voxels.size();
      history += st.history.size();
      if (st.has_move) ++s.moves_per_type[st.move.joint_type];
    }
  }
  if (s.steps) {
    s.mean_voxels = static_cast<double>(voxels) / s.steps;
    s.mean_history_voxels = static_cast<double>(history) / s.steps;
  }
  return s;
}

std::string format_summary(const DatasetSummary& s) {
  std::ostringstream o;
  const DatasetHeader& h = s.header;
  o << "format version " << h.format_version << ", git " << h.git_revision << "\n";
  o << "grid v=" << h.resolution << " box [" << h.grid_min[0] << ", " << h.grid_min[0] + h.grid_extent
    << "]^3, n=" << h.num_points << " points, K=" << h.num_cameras << " cameras, T=" << h.num_steps
    << " moves (" << h.num_steps + 1 << " observations) per episode\n";
  char size[64];
  std::snprintf(size, sizeof size, "%.2f MB (%.3f MB per episode)", s.file_bytes / 1e6,
                s.episodes ? s.file_bytes / 1e6 / s.episodes : 0.0);
  o << "episodes " << s.episodes << ", steps " << s.steps << ", file " << size << "\n";
  o << "mean occupied voxels per step: V " << static_cast<long>(s.mean_voxels) << ", H^gt "
    << static_cast<long>(s.mean_history_voxels) << "\n";
  o << "per split:";
  for (const auto& [k, v] : s.episodes_per_split) o << " " << k << "=" << v;
  o << "\nper source:";
  for (const auto& [k, v] : s.episodes_per_source) o << " " << k << "=" << v;
  o << "\nmovable joints per type:";
  for (const auto& [k, v] : s.joints_per_type) o << " " << joint_type_name(k) << "=" << v;
  o << "\nmoves per type:";
  for (const auto& [k, v] : s.moves_per_type) o << " " << joint_type_name(k) << "=" << v;
  o << "\nepisodes per category:\n";
  for (const auto& [k, v] : s.episodes_per_category) o << "  " << k << " " << v << "\n";
  return o.str();
}

CheckReport check_dataset(const std::filesystem::path& path, double tol, size_t max_problems) {
  DatasetReader reader(path);
  const DatasetHeader& h = reader.header();
  CheckReport r;
  const auto problem = [&](const std::string& where, const std::string& what) {
    if (r.problems.size() < max_problems) r.problems.push_back(where + ": " + what);
    ++r.problem_count;
  };
  const float eps = h.hold_epsilon;
  for (size_t e = 0; e < reader.num_episodes(); ++e) {
    const EpisodeRecord ep = reader.read_episode_info(e);
    ++r.episodes;
    const int J = ep.num_joints();
    for (int t = 0; t <= h.num_steps; ++t) {
      const StepRecord s = reader.read_step(e, t);
      const std::string where = "episode " + reader.episode_name(e) + " step " + std::to_string(t);
      ++r.steps;
      r.points += static_cast<size_t>(h.num_points);
      if (!all_finite(s.points)) problem(where, "points hold a non-finite value");
      if (!all_finite(s.voxels.features)) problem(where, "voxel features hold a non-finite value");
      for (int i = 0; i < h.num_points; ++i) {
        if (s.link[i] < 0 || s.link[i] >= ep.num_links) {
          problem(where, "point " + std::to_string(i) + " has link " + std::to_string(s.link[i]));
          break;
        }
        if (s.label[i] < 1 || s.label[i] >= kNumLabels) {
          problem(where, "point " + std::to_string(i) + " has label " + std::to_string(s.label[i]));
          break;
        }
      }
      for (uint8_t l : s.history.labels)
        if (l < 1 || l >= kNumLabels) {
          problem(where, "history label " + std::to_string(l) + " not in 1..6");
          break;
        }
      if (!s.has_move) continue;
      if (!all_finite(s.flow) || !all_finite(s.flow_all) || !all_finite(s.push_flow))
        problem(where, "flow holds a non-finite value");
      for (uint8_t r : s.push_reversible)
        if (r > 1) {
          problem(where, "push_reversible holds " + std::to_string(r) + ", not 0 or 1");
          break;
        }
      const MoveRecord& m = s.move;
      if (m.joint < 0 || m.joint >= J || ep.joint_type[m.joint] == 2) {
        problem(where, "moved joint " + std::to_string(m.joint) + " is not a movable joint");
        continue;
      }
      if (m.joint_type != ep.joint_type[m.joint] || m.link != ep.joint_child_link[m.joint])
        problem(where, "move type/link disagree with the joint table");
      if (m.label < 1 || m.label >= kNumLabels) problem(where, "move label " + std::to_string(m.label));
      if (std::abs(m.q_after - m.q_before - m.amount) > 1e-9) problem(where, "amount != q_after - q_before");
      for (int j = 0; j < J; ++j) {
        const double before = ep.q[t * J + j], after = ep.q[(t + 1) * J + j];
        if (j == m.joint ? (before != m.q_before || after != m.q_after) : before != after)
          problem(where, "joint state table q disagrees with the move at joint " + std::to_string(j));
      }
      const Eigen::Vector3d axis(m.axis[0], m.axis[1], m.axis[2]), pivot(m.pivot[0], m.pivot[1], m.pivot[2]);
      if (std::abs(axis.norm() - 1.0) > 1e-5) problem(where, "move axis is not a unit vector");
      const Eigen::Matrix3d R = Eigen::AngleAxisd(m.amount, axis.normalized()).toRotationMatrix();
      const std::vector<char> moving = moving_links(ep, m.joint);
      size_t bad_flow = 0, bad_hold = 0;
      for (int i = 0; i < h.num_points; ++i) {
        const Eigen::Vector3d p(s.points[i * kPointChannels], s.points[i * kPointChannels + 1],
                                s.points[i * kPointChannels + 2]);
        const Eigen::Vector3d f(s.flow[3 * i], s.flow[3 * i + 1], s.flow[3 * i + 2]);
        Eigen::Vector3d expected = Eigen::Vector3d::Zero();
        if (moving[s.link[i]])
          expected = m.joint_type == 0 ? Eigen::Vector3d(pivot + R * (p - pivot) - p) : Eigen::Vector3d(m.amount * axis);
        if (moving[s.link[i]] ? (f - expected).norm() > tol : f.squaredNorm() != 0.0) ++bad_flow;
        if (s.hold[i] != (f.norm() < eps ? 1 : 0)) ++bad_hold;
      }
      if (bad_flow) problem(where, std::to_string(bad_flow) + " points whose flow disagrees with the stored joint motion");
      if (bad_hold) problem(where, std::to_string(bad_hold) + " points whose hold label disagrees with |flow| < epsilon");
    }
  }
  return r;
}

}  // namespace sfa::datagen::dataset
