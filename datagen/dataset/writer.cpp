#include "datagen/dataset/writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sfa::datagen::dataset {
namespace {

std::vector<float> as_vector(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

void write_root_attributes(hid_t file, const DatasetHeader& h) {
  core::h5::write_attr(file, "format_version", static_cast<int64_t>(h.format_version));
  core::h5::write_attr(file, "resolution", static_cast<int64_t>(h.resolution));
  core::h5::write_attr(file, "grid_min", as_vector(h.grid_min));
  core::h5::write_attr(file, "grid_extent", static_cast<double>(h.grid_extent));
  core::h5::write_attr(file, "num_points", static_cast<int64_t>(h.num_points));
  core::h5::write_attr(file, "num_cameras", static_cast<int64_t>(h.num_cameras));
  core::h5::write_attr(file, "num_steps", static_cast<int64_t>(h.num_steps));
  core::h5::write_attr(file, "num_labels", static_cast<int64_t>(kNumLabels));
  core::h5::write_attr(file, "point_channels", static_cast<int64_t>(kPointChannels));
  core::h5::write_attr(file, "voxel_channels", static_cast<int64_t>(kVoxelChannels));
  core::h5::write_attr(file, "hold_epsilon", static_cast<double>(h.hold_epsilon));
  core::h5::write_attr(file, "generator_config", h.config_yaml);
  core::h5::write_attr(file, "git_revision", h.git_revision);
}

// Voxel indices as uint8 while they fit (v <= 256): a third of the int32 size before compression.
void write_ijk(hid_t group, const std::string& name, const SparseVolume& vol, const std::string& where) {
  const std::vector<hsize_t> dims = {vol.size(), 3};
  if (vol.resolution <= 256) {
    std::vector<uint8_t> small(vol.ijk.begin(), vol.ijk.end());
    core::h5::write_dataset(group, name, small, dims, where);
  } else {
    core::h5::write_dataset(group, name, vol.ijk, dims, where);
  }
}

void write_step(hid_t group, const StepRecord& s, const DatasetHeader& h, const std::string& where) {
  const hsize_t n = static_cast<hsize_t>(h.num_points);
  core::h5::write_dataset(group, "points", s.points, {n, kPointChannels}, where);
  core::h5::write_dataset(group, "link", s.link, {n}, where);
  core::h5::write_dataset(group, "label", s.label, {n}, where);
  write_ijk(group, "voxel_ijk", s.voxels, where);
  // Occupancy is 1 on every stored voxel, so only the 6 mean normal / colour channels go to disk.
  std::vector<float> features(s.voxels.size() * (kVoxelChannels - 1));
  for (size_t m = 0; m < s.voxels.size(); ++m)
    for (int c = 1; c < kVoxelChannels; ++c)
      features[m * (kVoxelChannels - 1) + (c - 1)] = s.voxels.features[m * kVoxelChannels + c];
  core::h5::write_dataset(group, "voxel_features", features, {s.voxels.size(), kVoxelChannels - 1}, where);
  write_ijk(group, "history_ijk", s.history, where);
  core::h5::write_dataset(group, "history_label", s.history.labels, {s.history.size()}, where);
  core::h5::write_attr(group, "has_move", static_cast<int64_t>(s.has_move ? 1 : 0));
  if (!s.has_move) return;
  core::h5::write_dataset(group, "flow", s.flow, {n, 3}, where);
  core::h5::write_dataset(group, "hold", s.hold, {n}, where);
  core::h5::write_dataset(group, "flow_all", s.flow_all, {n, 3}, where);
  core::h5::write_dataset(group, "push_flow", s.push_flow, {n, 3}, where);
  core::h5::write_dataset(group, "push_reversible", s.push_reversible, {n}, where);
  const MoveRecord& m = s.move;
  core::h5::write_attr(group, "move_joint", static_cast<int64_t>(m.joint));
  core::h5::write_attr(group, "move_link", static_cast<int64_t>(m.link));
  core::h5::write_attr(group, "move_label", static_cast<int64_t>(m.label));
  core::h5::write_attr(group, "move_joint_type", static_cast<int64_t>(m.joint_type));
  core::h5::write_attr(group, "move_first", static_cast<int64_t>(m.first_move ? 1 : 0));
  core::h5::write_attr(group, "move_axis", as_vector(m.axis));
  core::h5::write_attr(group, "move_pivot", as_vector(m.pivot));
  core::h5::write_attr(group, "move_amount", m.amount);
  core::h5::write_attr(group, "move_q_before", m.q_before);
  core::h5::write_attr(group, "move_q_after", m.q_after);
}

void check_volume(const SparseVolume& v, bool labels, const DatasetHeader& h, const std::string& where) {
  if (v.resolution != h.resolution)
    throw std::invalid_argument(where + ": resolution " + std::to_string(v.resolution) + " but the dataset has " +
                                std::to_string(h.resolution));
  if (v.ijk.size() % 3) throw std::invalid_argument(where + ": ijk is not [m, 3]");
  for (uint16_t x : v.ijk)
    if (x >= h.resolution) throw std::invalid_argument(where + ": voxel index outside the grid");
  if (labels) {
    if (v.labels.size() != v.size()) throw std::invalid_argument(where + ": labels and ijk differ in length");
    for (uint8_t l : v.labels)
      if (l < 1 || l >= kNumLabels) throw std::invalid_argument(where + ": label " + std::to_string(l) + " not in 1..6");
  } else if (v.features.size() != v.size() * kVoxelChannels) {
    throw std::invalid_argument(where + ": features are not [m, 7]");
  }
}

}  // namespace

std::string episode_group_name(size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", index);
  return buf;
}

void validate_episode(const EpisodeRecord& e, const DatasetHeader& h, const std::string& where) {
  const size_t n = static_cast<size_t>(h.num_points);
  const int J = e.num_joints();
  if (e.joint_parent_link.size() != (size_t)J || e.joint_child_link.size() != (size_t)J ||
      e.joint_lower.size() != (size_t)J || e.joint_upper.size() != (size_t)J)
    throw std::invalid_argument(where + ": joint table columns differ in length");
  if (e.steps.size() != static_cast<size_t>(h.num_steps) + 1)
    throw std::invalid_argument(where + ": " + std::to_string(e.steps.size()) + " steps, expected T + 1 = " +
                                std::to_string(h.num_steps + 1));
  if (e.q.size() != e.steps.size() * J) throw std::invalid_argument(where + ": q is not [T + 1, J]");
  for (size_t t = 0; t < e.steps.size(); ++t) {
    const StepRecord& s = e.steps[t];
    const std::string w = where + " step " + std::to_string(t);
    if (s.points.size() != n * kPointChannels || s.link.size() != n || s.label.size() != n)
      throw std::invalid_argument(w + ": points/link/label are not [n = " + std::to_string(n) + "]");
    check_volume(s.voxels, false, h, w + " voxels");
    check_volume(s.history, true, h, w + " history");
    if (s.has_move != (t + 1 < e.steps.size()))
      throw std::invalid_argument(w + ": every step but the last carries a move");
    if (s.has_move && (s.flow.size() != n * 3 || s.hold.size() != n || s.flow_all.size() != n * 3 ||
                       s.push_flow.size() != n * 3 || s.push_reversible.size() != n))
      throw std::invalid_argument(w + ": flow/hold/flow_all/push_flow/push_reversible are not [n]");
    if (s.has_move && (s.move.joint < 0 || s.move.joint >= J))
      throw std::invalid_argument(w + ": moved joint " + std::to_string(s.move.joint) + " not in the joint table");
  }
}

DatasetWriter::DatasetWriter(const std::filesystem::path& path, const DatasetHeader& header)
    : path_(path.string()), header_(header) {
  if (header.resolution <= 0 || header.num_points <= 0 || header.num_steps <= 0 || !(header.grid_extent > 0))
    throw std::invalid_argument(path_ + ": invalid dataset header (resolution, num_points, num_steps, grid)");
  file_ = core::h5::create_file(path_);
  write_root_attributes(file_.id(), header_);
  episodes_ = core::h5::create_group(file_.id(), "episodes", path_);
}

void DatasetWriter::add_episode(const std::string& name, const EpisodeRecord& e) {
  const std::string where = path_ + ": episode " + name;
  validate_episode(e, header_, where);
  core::h5::Handle g = core::h5::create_group(episodes_.id(), name, path_);
  core::h5::write_attr(g.id(), "object_id", e.object_id);
  core::h5::write_attr(g.id(), "category", e.category);
  core::h5::write_attr(g.id(), "source", e.source);
  core::h5::write_attr(g.id(), "split", e.split);
  core::h5::write_attr(g.id(), "seed", static_cast<int64_t>(e.seed));
  core::h5::write_attr(g.id(), "num_links", static_cast<int64_t>(e.num_links));
  const hsize_t J = static_cast<hsize_t>(e.num_joints());
  core::h5::write_dataset(g.id(), "joint_type", e.joint_type, {J}, where);
  core::h5::write_dataset(g.id(), "joint_parent_link", e.joint_parent_link, {J}, where);
  core::h5::write_dataset(g.id(), "joint_child_link", e.joint_child_link, {J}, where);
  core::h5::write_dataset(g.id(), "joint_lower", e.joint_lower, {J}, where);
  core::h5::write_dataset(g.id(), "joint_upper", e.joint_upper, {J}, where);
  core::h5::write_dataset(g.id(), "q", e.q, {e.steps.size(), J}, where);
  core::h5::write_dataset(g.id(), "discovery_order", e.discovery_order, {e.discovery_order.size()}, where);
  for (size_t t = 0; t < e.steps.size(); ++t) {
    core::h5::Handle sg = core::h5::create_group(g.id(), "step_" + std::to_string(t), path_);
    write_step(sg.id(), e.steps[t], header_, where + " step " + std::to_string(t));
  }
}

void DatasetWriter::copy_episode(const std::filesystem::path& source, const std::string& name) {
  core::h5::Handle src = core::h5::open_file_readonly(source.string());
  const std::string path = "episodes/" + name;
  if (!core::h5::has_object(src.id(), path)) throw std::runtime_error(source.string() + ": has no group /" + path);
  if (H5Ocopy(src.id(), path.c_str(), episodes_.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
    throw std::runtime_error(path_ + ": cannot copy /" + path + " from " + source.string());
}

void DatasetWriter::close() {
  episodes_.reset();
  if (file_.valid()) {
    if (H5Fflush(file_.id(), H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error(path_ + ": flush failed (disk full?)");
    file_.reset();
  }
}

}  // namespace sfa::datagen::dataset
