#include "synthetic_dataset.h"

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "datagen/dataset/writer.h"

namespace sfa::train::synthetic {

namespace ds = datagen::dataset;

namespace {

struct Pt {
  float p[3], n[3], c[3];
  int link;  // 0 base, 1 moving part
};

// Part points at joint value q: revolute = rotation about the vertical line x = y = 0.4; prismatic = shift along x.
void pose(bool revolute, double q, const float in[3], float out[3], bool normal) {
  if (revolute) {
    const double c = std::cos(q), s = std::sin(q);
    const double ox = normal ? 0 : 0.4, oy = normal ? 0 : 0.4;
    out[0] = static_cast<float>(ox + c * (in[0] - ox) - s * (in[1] - oy));
    out[1] = static_cast<float>(oy + s * (in[0] - ox) + c * (in[1] - oy));
    out[2] = in[2];
  } else {
    out[0] = static_cast<float>(in[0] + (normal ? 0 : q));
    out[1] = in[1];
    out[2] = in[2];
  }
}

ds::SparseVolume voxelise(const std::vector<Pt>& pts, const std::vector<uint8_t>* labels, int v) {
  const float size = 3.0f / v;
  std::map<std::tuple<int, int, int>, std::vector<size_t>> cells;
  for (size_t i = 0; i < pts.size(); ++i) {
    int idx[3];
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      idx[a] = static_cast<int>(std::floor((pts[i].p[a] + 1.5f) / size));
      inside = inside && idx[a] >= 0 && idx[a] < v;
    }
    if (inside) cells[{idx[0], idx[1], idx[2]}].push_back(i);
  }
  ds::SparseVolume out;
  out.resolution = v;
  for (const auto& [key, members] : cells) {
    out.ijk.push_back(static_cast<uint16_t>(std::get<0>(key)));
    out.ijk.push_back(static_cast<uint16_t>(std::get<1>(key)));
    out.ijk.push_back(static_cast<uint16_t>(std::get<2>(key)));
    if (labels) {
      uint8_t best = 0;
      for (size_t i : members) best = std::max(best, (*labels)[i]);
      out.labels.push_back(best);
    } else {
      float f[7] = {1, 0, 0, 0, 0, 0, 0};
      for (size_t i : members)
        for (int a = 0; a < 3; ++a) f[1 + a] += pts[i].n[a] / members.size(), f[4 + a] += pts[i].c[a] / members.size();
      out.features.insert(out.features.end(), f, f + 7);
    }
  }
  return out;
}

}  // namespace

void write_synthetic_dataset(const std::string& path, const SyntheticSpec& spec) {
  ds::DatasetHeader h;
  h.resolution = spec.resolution;
  h.num_points = spec.num_points;
  h.num_cameras = 1;
  h.num_steps = spec.num_steps;
  h.hold_epsilon = 1e-4f;
  h.config_yaml = "synthetic: true\n";
  h.git_revision = "test";
  ds::DatasetWriter writer(path, h);
  std::mt19937 gen(spec.seed);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int e = 0; e < spec.episodes; ++e) {
    const bool revolute = e % 2 == 0;
    // Rest geometry: base plate z = -0.5 (normal +z), part slab in the plane y = 0.4 (door) or z = 0 (drawer).
    std::vector<Pt> rest(spec.num_points);
    const float tint = 0.2f + 0.1f * e;
    for (int i = 0; i < spec.num_points; ++i) {
      Pt& p = rest[i];
      p.link = i % 2;
      if (p.link == 0) {
        p.p[0] = u(gen), p.p[1] = u(gen), p.p[2] = -0.5f;
        p.n[0] = 0, p.n[1] = 0, p.n[2] = 1;
        p.c[0] = 0.8f, p.c[1] = tint, p.c[2] = 0.2f;
      } else if (revolute) {
        p.p[0] = 0.4f - 0.9f * (u(gen) + 1) / 2, p.p[1] = 0.4f, p.p[2] = 0.5f * u(gen);
        p.n[0] = 0, p.n[1] = 1, p.n[2] = 0;
        p.c[0] = 0.1f, p.c[1] = 0.3f, p.c[2] = 0.9f;
      } else {
        p.p[0] = 0.5f * u(gen), p.p[1] = 0.5f * u(gen), p.p[2] = 0.2f;
        p.n[0] = 0, p.n[1] = 0, p.n[2] = 1;
        p.c[0] = 0.1f, p.c[1] = 0.9f, p.c[2] = 0.3f;
      }
    }
    ds::EpisodeRecord ep;
    ep.object_id = "synthetic_" + std::to_string(e);
    ep.category = revolute ? "Door" : "Drawer";
    ep.source = "test";
    ep.split = "train";
    ep.seed = e;
    ep.num_links = 2;
    ep.joint_type = {revolute ? 0 : 1};
    ep.joint_parent_link = {0};
    ep.joint_child_link = {1};
    ep.joint_lower = {0};
    ep.joint_upper = {revolute ? 1.5 : 0.6};
    ep.discovery_order = {0};
    std::vector<double> q(spec.num_steps + 1);
    for (int t = 0; t <= spec.num_steps; ++t) q[t] = (revolute ? 0.5 : 0.2) * t + 0.05 * e;
    ep.q = q;
    for (int t = 0; t <= spec.num_steps; ++t) {
      ds::StepRecord s;
      std::vector<Pt> now = rest;
      for (Pt& p : now)
        if (p.link == 1) {
          pose(revolute, q[t], p.p, p.p, false);
          pose(revolute, q[t], p.n, p.n, true);
        }
      std::vector<uint8_t> labels(spec.num_points);
      for (int i = 0; i < spec.num_points; ++i) {
        const Pt& p = now[i];
        s.points.insert(s.points.end(), {p.p[0], p.p[1], p.p[2], p.n[0], p.n[1], p.n[2], p.c[0], p.c[1], p.c[2]});
        s.link.push_back(static_cast<int16_t>(p.link));
        labels[i] = p.link == 1 && t >= 1 ? 2 : 1;  // discovered by the first move 0 -> 1
      }
      s.label = labels;
      s.voxels = voxelise(now, nullptr, spec.resolution);
      s.history = voxelise(now, &labels, spec.resolution);
      s.has_move = t < spec.num_steps;
      if (s.has_move) {
        for (int i = 0; i < spec.num_points; ++i) {
          float next[3] = {now[i].p[0], now[i].p[1], now[i].p[2]};
          if (now[i].link == 1) pose(revolute, q[t + 1], rest[i].p, next, false);
          float f[3];
          for (int a = 0; a < 3; ++a) f[a] = next[a] - now[i].p[a];
          s.flow.insert(s.flow.end(), f, f + 3);
          s.flow_all.insert(s.flow_all.end(), f, f + 3);
          s.push_flow.insert(s.push_flow.end(), f, f + 3);
          s.push_reversible.push_back(0);
          s.hold.push_back(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) < h.hold_epsilon ? 1 : 0);
        }
        ds::MoveRecord& m = s.move;
        m.joint = 0;
        m.link = 1;
        m.label = 2;
        m.joint_type = revolute ? 0 : 1;
        m.first_move = t == 0;
        m.axis = revolute ? std::array<float, 3>{0, 0, 1} : std::array<float, 3>{1, 0, 0};
        m.pivot = revolute ? std::array<float, 3>{0.4f, 0.4f, 0} : std::array<float, 3>{0, 0, 0.2f};
        m.amount = q[t + 1] - q[t];
        m.q_before = q[t];
        m.q_after = q[t + 1];
      }
      ep.steps.push_back(std::move(s));
    }
    writer.add_episode(ds::episode_group_name(e), ep);
  }
  writer.close();
}

std::string tiny_model_preset(int resolution) {
  const std::string v = std::to_string(resolution);
  return "grid:\n  resolution: " + v +
         "\n  min: [-1.5, -1.5, -1.5]\n  extent: 3.0\n"
         "hold:\n  point_transformer: &pt\n    planes: [16, 32]\n    blocks: [1, 1]\n    strides: [1, 4]\n"
         "    nsample: [8, 8]\n    share_planes: 8\n"
         "push:\n  point_transformer: *pt\n"
         "aggregation:\n  unet: &unet\n    widths: [8, 16]\n    norm: batch\n    groups: 8\n"
         "joint:\n  unet: *unet\n";
}

}  // namespace sfa::train::synthetic
