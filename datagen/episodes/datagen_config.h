// The `sfa datagen` configuration (configs/datagen/*.yaml): episode rules, camera rig, observation, voxel grid.
// Every key is optional (defaults below = the `paper` preset except where noted); an unknown key, a wrong type
// or an out-of-range value is an error naming the file, the key and the line. The canonical YAML of a loaded
// config (every key, defaults filled in) is stored in each dataset so that a file says how it was made.
#pragma once
#include <filesystem>
#include <string>

#include "datagen/observe/observation.h"
#include "datagen/observe/voxelize.h"
#include "datagen/render/camera_rig.h"
#include "datagen/render/depth_noise.h"
#include "datagen/render/rasterizer.h"

namespace sfa::datagen {

struct EpisodeConfig {
  int steps = 5;                         // T moves per episode (T + 1 observations)
  bool random_initial_state = false;     // yaml initial_state: closed | random
  double min_move_revolute = 0.2617993877991494;  // radians (yaml min_move_revolute_deg: 15)
  double min_move_prismatic = 0.1;       // normalised units (the object spans 2)
  float hold_epsilon = 1e-3f;            // hold label = |flow| < epsilon
};

struct DatagenConfig {
  EpisodeConfig episode;
  CameraRigConfig cameras;
  RasterConfig raster;
  DepthNoiseConfig depth_noise;
  ObservationConfig observation;
  core::VoxelGrid grid;
  float history_leaf = 0.01f;  // seen surface points are kept once per cell of this size, in each link's frame
};

// Throws std::runtime_error "<source>: key 'a.b' ..." on any problem. `source` names the file in messages.
DatagenConfig parse_datagen_config(const std::string& yaml_text, const std::string& source);
DatagenConfig load_datagen_config(const std::filesystem::path& path);
// Every key with its value; parse_datagen_config(to_yaml(c)) == c.
std::string datagen_config_to_yaml(const DatagenConfig& config);

}  // namespace sfa::datagen
