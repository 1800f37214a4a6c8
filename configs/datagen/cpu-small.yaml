# sfa datagen preset "cpu-small": v = 48, n = 1024, smaller images, for training on a 2-core CPU. Same keys as
# paper.yaml (docs/dataset.md).
episode:
  steps: 5
  initial_state: closed
  min_move_revolute_deg: 15
  min_move_prismatic: 0.1
  hold_epsilon: 0.001
cameras:
  count: 4
  width: 128
  height: 128
  fov_y_deg: 50
  distance: 4.5
  elevations_deg: [35, 20]
  azimuth_offset_deg: 30
  azimuth_jitter_deg: 10
  elevation_jitter_deg: 5
  distance_jitter: 0.3
  target_jitter: 0.05
  near_clip: 0.05
depth_noise:
  sigma_base: 0
  sigma_per_depth2: 0
observation:
  points: 1024
  downsample_leaf: 0.03
  downsample_target_points: 6000
  normal_neighbours: 16
grid:
  resolution: 48
  min: [-1.5, -1.5, -1.5]
  extent: 3.0
history:
  leaf: 0.02
