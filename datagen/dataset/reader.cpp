#include "datagen/dataset/reader.h"

#include <cmath>
#include <stdexcept>

#include "datagen/dataset/downsample.h"

namespace sfa::datagen::dataset {
namespace {

std::array<float, 3> as_array3(const std::vector<float>& v, const std::string& name, const std::string& where) {
  if (v.size() != 3) throw std::runtime_error(where + ": attribute '" + name + "' must have 3 values");
  return {v[0], v[1], v[2]};
}

SparseVolume read_volume(hid_t g, const std::string& prefix, bool labels, int resolution, const std::string& where) {
  SparseVolume vol;
  vol.resolution = resolution;
  std::vector<hsize_t> dims;
  vol.ijk = core::h5::read_dataset<uint16_t>(g, prefix + "_ijk", {-1, 3}, where, &dims);
  const int64_t m = static_cast<int64_t>(dims[0]);
  for (uint16_t x : vol.ijk)
    if (x >= resolution)
      throw std::runtime_error(where + ": " + prefix + "_ijk holds index " + std::to_string(x) +
                               " outside the grid of resolution " + std::to_string(resolution));
  if (labels) {
    vol.labels = core::h5::read_dataset<uint8_t>(g, "history_label", {m}, where);
  } else {
    const std::vector<float> stored =
        core::h5::read_dataset<float>(g, "voxel_features", {m, kVoxelChannels - 1}, where);
    vol.features.resize(static_cast<size_t>(m) * kVoxelChannels);
    for (int64_t i = 0; i < m; ++i) {
      vol.features[i * kVoxelChannels] = 1.0f;  // occupancy is implicit on disk
      for (int c = 1; c < kVoxelChannels; ++c)
        vol.features[i * kVoxelChannels + c] = stored[i * (kVoxelChannels - 1) + (c - 1)];
    }
  }
  return vol;
}

}  // namespace

DatasetReader::DatasetReader(const std::filesystem::path& path, int downsample)
    : path_(path.string()), downsample_(downsample) {
  file_ = core::h5::open_file_readonly(path_);
  const hid_t f = file_.id();
  if (!core::h5::has_attribute(f, "format_version"))
    throw std::runtime_error(path_ + ": not an sfa dataset (no format_version attribute)");
  header_.format_version = static_cast<int>(core::h5::read_int_attr(f, "format_version", path_));
  if (header_.format_version != kFormatVersion)
    throw std::runtime_error(path_ + ": dataset format version " + std::to_string(header_.format_version) +
                             (header_.format_version == 1 ? " (written by an older sfa, without checksums)" : "") +
                             ", this sfa reads version " + std::to_string(kFormatVersion) +
                             " (regenerate it with this sfa datagen)");
  header_.resolution = static_cast<int>(core::h5::read_int_attr(f, "resolution", path_));
  header_.grid_min = as_array3(core::h5::read_float_array_attr(f, "grid_min", path_), "grid_min", path_);
  header_.grid_extent = static_cast<float>(core::h5::read_double_attr(f, "grid_extent", path_));
  header_.num_points = static_cast<int>(core::h5::read_int_attr(f, "num_points", path_));
  header_.num_cameras = static_cast<int>(core::h5::read_int_attr(f, "num_cameras", path_));
  header_.num_steps = static_cast<int>(core::h5::read_int_attr(f, "num_steps", path_));
  header_.hold_epsilon = static_cast<float>(core::h5::read_double_attr(f, "hold_epsilon", path_));
  header_.config_yaml = core::h5::read_string_attr(f, "generator_config", path_);
  header_.git_revision = core::h5::read_string_attr(f, "git_revision", path_);
  const auto expect = [&](const char* name, int64_t value) {
    const int64_t got = core::h5::read_int_attr(f, name, path_);
    if (got != value)
      throw std::runtime_error(path_ + ": attribute '" + name + "' is " + std::to_string(got) + ", expected " +
                               std::to_string(value));
  };
  expect("num_labels", kNumLabels);
  expect("point_channels", kPointChannels);
  expect("voxel_channels", kVoxelChannels);
  if (header_.resolution <= 0 || header_.resolution > 65535 || header_.num_points <= 0 || header_.num_steps <= 0 ||
      !(header_.grid_extent > 0))
    throw std::runtime_error(path_ + ": invalid root attributes (resolution, num_points, num_steps or grid_extent)");
  if (downsample_ < 1 || header_.resolution % downsample_ != 0)
    throw std::runtime_error(path_ + ": downsample factor " + std::to_string(downsample_) +
                             " does not divide the stored resolution " + std::to_string(header_.resolution));
  episodes_ = core::h5::open_group(f, "episodes", path_);
  names_ = core::h5::child_names(episodes_.id(), path_);
}

EpisodeRecord DatasetReader::read_episode_info(size_t e) const {
  if (e >= names_.size())
    throw std::out_of_range(path_ + ": episode " + std::to_string(e) + " out of range (file has " +
                            std::to_string(names_.size()) + ")");
  const std::string where = path_ + ": episode " + names_[e];
  core::h5::Handle g = core::h5::open_group(episodes_.id(), names_[e], path_);
  EpisodeRecord ep;
  ep.object_id = core::h5::read_string_attr(g.id(), "object_id", where);
  ep.category = core::h5::read_string_attr(g.id(), "category", where);
  ep.source = core::h5::read_string_attr(g.id(), "source", where);
  ep.split = core::h5::read_string_attr(g.id(), "split", where);
  ep.seed = static_cast<uint64_t>(core::h5::read_int_attr(g.id(), "seed", where));
  ep.num_links = static_cast<int>(core::h5::read_int_attr(g.id(), "num_links", where));
  std::vector<hsize_t> dims;
  ep.joint_type = core::h5::read_dataset<int32_t>(g.id(), "joint_type", {-1}, where, &dims);
  const int64_t J = static_cast<int64_t>(dims[0]);
  ep.joint_parent_link = core::h5::read_dataset<int32_t>(g.id(), "joint_parent_link", {J}, where);
  ep.joint_child_link = core::h5::read_dataset<int32_t>(g.id(), "joint_child_link", {J}, where);
  ep.joint_lower = core::h5::read_dataset<double>(g.id(), "joint_lower", {J}, where);
  ep.joint_upper = core::h5::read_dataset<double>(g.id(), "joint_upper", {J}, where);
  ep.q = core::h5::read_dataset<double>(g.id(), "q", {header_.num_steps + 1, J}, where);
  ep.discovery_order = core::h5::read_dataset<int32_t>(g.id(), "discovery_order", {-1}, where);
  for (int64_t j = 0; j < J; ++j) {
    if (ep.joint_type[j] < 0 || ep.joint_type[j] > 2) throw std::runtime_error(where + ": joint_type not in 0..2");
    if (ep.joint_child_link[j] < 0 || ep.joint_child_link[j] >= ep.num_links ||
        ep.joint_parent_link[j] < 0 || ep.joint_parent_link[j] >= ep.num_links)
      throw std::runtime_error(where + ": joint " + std::to_string(j) + " names a link outside 0.." +
                               std::to_string(ep.num_links - 1));
  }
  return ep;
}

StepRecord DatasetReader::read_step(size_t e, int t) const {
  if (e >= names_.size())
    throw std::out_of_range(path_ + ": episode " + std::to_string(e) + " out of range (file has " +
                            std::to_string(names_.size()) + ")");
  if (t < 0 || t > header_.num_steps)
    throw std::out_of_range(path_ + ": step " + std::to_string(t) + " out of range 0.." +
                            std::to_string(header_.num_steps));
  const std::string step = "step_" + std::to_string(t);
  const std::string where = path_ + ": episode " + names_[e] + " " + step;
  core::h5::Handle eg = core::h5::open_group(episodes_.id(), names_[e], path_);
  core::h5::Handle g = core::h5::open_group(eg.id(), step, where);
  const int64_t n = header_.num_points;
  StepRecord s;
  s.points = core::h5::read_dataset<float>(g.id(), "points", {n, kPointChannels}, where);
  s.link = core::h5::read_dataset<int16_t>(g.id(), "link", {n}, where);
  s.label = core::h5::read_dataset<uint8_t>(g.id(), "label", {n}, where);
  s.voxels = read_volume(g.id(), "voxel", false, header_.resolution, where);
  s.history = read_volume(g.id(), "history", true, header_.resolution, where);
  if (downsample_ > 1) {
    s.voxels = downsample_volume(s.voxels, downsample_);
    s.history = downsample_volume(s.history, downsample_);
  }
  s.has_move = core::h5::read_int_attr(g.id(), "has_move", where) != 0;
  if (s.has_move != (t < header_.num_steps))
    throw std::runtime_error(where + ": has_move must be 1 on steps 0..T-1 and 0 on step T");
  if (!s.has_move) return s;
  s.flow = core::h5::read_dataset<float>(g.id(), "flow", {n, 3}, where);
  s.hold = core::h5::read_dataset<uint8_t>(g.id(), "hold", {n}, where);
  s.flow_all = core::h5::read_dataset<float>(g.id(), "flow_all", {n, 3}, where);
  s.push_flow = core::h5::read_dataset<float>(g.id(), "push_flow", {n, 3}, where);
  s.push_reversible = core::h5::read_dataset<uint8_t>(g.id(), "push_reversible", {n}, where);
  MoveRecord& m = s.move;
  m.joint = static_cast<int>(core::h5::read_int_attr(g.id(), "move_joint", where));
  m.link = static_cast<int>(core::h5::read_int_attr(g.id(), "move_link", where));
  m.label = static_cast<int>(core::h5::read_int_attr(g.id(), "move_label", where));
  m.joint_type = static_cast<int>(core::h5::read_int_attr(g.id(), "move_joint_type", where));
  m.first_move = core::h5::read_int_attr(g.id(), "move_first", where) != 0;
  m.axis = as_array3(core::h5::read_float_array_attr(g.id(), "move_axis", where), "move_axis", where);
  m.pivot = as_array3(core::h5::read_float_array_attr(g.id(), "move_pivot", where), "move_pivot", where);
  m.amount = core::h5::read_double_attr(g.id(), "move_amount", where);
  m.q_before = core::h5::read_double_attr(g.id(), "move_q_before", where);
  m.q_after = core::h5::read_double_attr(g.id(), "move_q_after", where);
  return s;
}

EpisodeRecord DatasetReader::read_episode(size_t e) const {
  EpisodeRecord ep = read_episode_info(e);
  for (int t = 0; t <= header_.num_steps; ++t) ep.steps.push_back(read_step(e, t));
  return ep;
}

}  // namespace sfa::datagen::dataset
