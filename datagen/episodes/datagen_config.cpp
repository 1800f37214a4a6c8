#include "datagen/episodes/datagen_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

#include "core/text_file.h"
#include "core/yaml_section.h"

namespace sfa::datagen {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

}  // namespace

DatagenConfig parse_datagen_config(const std::string& text, const std::string& source) {
  const YAML::Node root = core::parse_yaml(text, source);
  DatagenConfig c;
  core::YamlSection top(root, "", source);

  core::YamlSection ep = top.child("episode");
  ep.get("steps", c.episode.steps);
  ep.check(c.episode.steps >= 1 && c.episode.steps <= 100, "steps", "must be in 1..100");
  std::string initial = c.episode.random_initial_state ? "random" : "closed";
  ep.get("initial_state", initial);
  ep.check(initial == "closed" || initial == "random", "initial_state", "must be 'closed' or 'random'");
  c.episode.random_initial_state = initial == "random";
  double min_deg = c.episode.min_move_revolute / kDegToRad;
  ep.get("min_move_revolute_deg", min_deg);
  ep.check(min_deg >= 0 && min_deg < 360, "min_move_revolute_deg", "must be in [0, 360)");
  c.episode.min_move_revolute = min_deg * kDegToRad;
  ep.get("min_move_prismatic", c.episode.min_move_prismatic);
  ep.check(c.episode.min_move_prismatic >= 0, "min_move_prismatic", "must be >= 0");
  ep.get("hold_epsilon", c.episode.hold_epsilon);
  ep.check(c.episode.hold_epsilon > 0, "hold_epsilon", "must be > 0");
  ep.finish();

  core::YamlSection cam = top.child("cameras");
  CameraRigConfig& r = c.cameras;
  cam.get("count", r.num_cameras);
  cam.check(r.num_cameras >= 1 && r.num_cameras <= 64, "count", "must be in 1..64");
  cam.get("width", r.width);
  cam.check(r.width >= 8 && r.width <= 4096, "width", "must be in 8..4096");
  cam.get("height", r.height);
  cam.check(r.height >= 8 && r.height <= 4096, "height", "must be in 8..4096");
  cam.get("fov_y_deg", r.fov_y_deg);
  cam.check(r.fov_y_deg > 1 && r.fov_y_deg < 170, "fov_y_deg", "must be in (1, 170)");
  cam.get("distance", r.distance);
  cam.check(r.distance > 0, "distance", "must be > 0");
  cam.get_list("elevations_deg", r.elevations_deg);
  cam.get("azimuth_offset_deg", r.azimuth_offset_deg);
  cam.get("azimuth_jitter_deg", r.azimuth_jitter_deg);
  cam.get("elevation_jitter_deg", r.elevation_jitter_deg);
  cam.get("distance_jitter", r.distance_jitter);
  cam.get("target_jitter", r.target_jitter);
  cam.check(r.azimuth_jitter_deg >= 0 && r.elevation_jitter_deg >= 0 && r.distance_jitter >= 0 && r.target_jitter >= 0,
              "azimuth_jitter_deg", "jitters must be >= 0");
  cam.get("near_clip", c.raster.near_clip);
  cam.check(c.raster.near_clip > 0, "near_clip", "must be > 0");
  cam.finish();

  core::YamlSection noise = top.child("depth_noise");
  noise.get("sigma_base", c.depth_noise.sigma_base);
  noise.get("sigma_per_depth2", c.depth_noise.sigma_per_depth2);
  noise.check(c.depth_noise.sigma_base >= 0 && c.depth_noise.sigma_per_depth2 >= 0, "sigma_base", "must be >= 0");
  noise.finish();

  core::YamlSection obs = top.child("observation");
  obs.get("points", c.observation.num_points);
  obs.check(c.observation.num_points >= 1 && c.observation.num_points <= 1 << 20, "points", "must be in 1..2^20");
  obs.get("downsample_leaf", c.observation.downsample.leaf_size);
  obs.check(c.observation.downsample.leaf_size > 0, "downsample_leaf", "must be > 0");
  obs.get("downsample_target_points", c.observation.downsample.target_points);
  obs.check(c.observation.downsample.target_points >= c.observation.num_points, "downsample_target_points",
              "must be >= observation.points");
  obs.get("normal_neighbours", c.observation.normals.neighbours);
  obs.check(c.observation.normals.neighbours >= 3, "normal_neighbours", "must be >= 3");
  obs.finish();

  core::YamlSection grid = top.child("grid");
  grid.get("resolution", c.grid.resolution);
  grid.check(c.grid.resolution >= 2 && c.grid.resolution <= 1024, "resolution", "must be in 2..1024");
  std::vector<double> min = {c.grid.min.x(), c.grid.min.y(), c.grid.min.z()};
  grid.get_list("min", min, 3);
  c.grid.min = Eigen::Vector3f(min[0], min[1], min[2]);
  grid.get("extent", c.grid.extent);
  grid.check(c.grid.extent > 0, "extent", "must be > 0");
  grid.finish();

  core::YamlSection hist = top.child("history");
  hist.get("leaf", c.history_leaf);
  hist.check(c.history_leaf > 0, "leaf", "must be > 0");
  hist.finish();

  top.finish();
  return c;
}

DatagenConfig load_datagen_config(const std::filesystem::path& path) {
  return parse_datagen_config(core::read_text(path), path.string());
}

std::string datagen_config_to_yaml(const DatagenConfig& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e.SetFloatPrecision(9);
  e << YAML::BeginMap;
  e << YAML::Key << "episode" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "steps" << YAML::Value << c.episode.steps;
  e << YAML::Key << "initial_state" << YAML::Value << (c.episode.random_initial_state ? "random" : "closed");
  e << YAML::Key << "min_move_revolute_deg" << YAML::Value << c.episode.min_move_revolute / kDegToRad;
  e << YAML::Key << "min_move_prismatic" << YAML::Value << c.episode.min_move_prismatic;
  e << YAML::Key << "hold_epsilon" << YAML::Value << c.episode.hold_epsilon;
  e << YAML::EndMap;
  const CameraRigConfig& r = c.cameras;
  e << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "count" << YAML::Value << r.num_cameras;
  e << YAML::Key << "width" << YAML::Value << r.width;
  e << YAML::Key << "height" << YAML::Value << r.height;
  e << YAML::Key << "fov_y_deg" << YAML::Value << r.fov_y_deg;
  e << YAML::Key << "distance" << YAML::Value << r.distance;
  e << YAML::Key << "elevations_deg" << YAML::Value << YAML::Flow << r.elevations_deg;
  e << YAML::Key << "azimuth_offset_deg" << YAML::Value << r.azimuth_offset_deg;
  e << YAML::Key << "azimuth_jitter_deg" << YAML::Value << r.azimuth_jitter_deg;
  e << YAML::Key << "elevation_jitter_deg" << YAML::Value << r.elevation_jitter_deg;
  e << YAML::Key << "distance_jitter" << YAML::Value << r.distance_jitter;
  e << YAML::Key << "target_jitter" << YAML::Value << r.target_jitter;
  e << YAML::Key << "near_clip" << YAML::Value << c.raster.near_clip;
  e << YAML::EndMap;
  e << YAML::Key << "depth_noise" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "sigma_base" << YAML::Value << c.depth_noise.sigma_base;
  e << YAML::Key << "sigma_per_depth2" << YAML::Value << c.depth_noise.sigma_per_depth2;
  e << YAML::EndMap;
  e << YAML::Key << "observation" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "points" << YAML::Value << c.observation.num_points;
  e << YAML::Key << "downsample_leaf" << YAML::Value << c.observation.downsample.leaf_size;
  e << YAML::Key << "downsample_target_points" << YAML::Value << c.observation.downsample.target_points;
  e << YAML::Key << "normal_neighbours" << YAML::Value << c.observation.normals.neighbours;
  e << YAML::EndMap;
  e << YAML::Key << "grid" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "resolution" << YAML::Value << c.grid.resolution;
  e << YAML::Key << "min" << YAML::Value << YAML::Flow
    << std::vector<float>{c.grid.min.x(), c.grid.min.y(), c.grid.min.z()};
  e << YAML::Key << "extent" << YAML::Value << c.grid.extent;
  e << YAML::EndMap;
  e << YAML::Key << "history" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "leaf" << YAML::Value << c.history_leaf;
  e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace sfa::datagen
