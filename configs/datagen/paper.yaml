# sfa datagen preset "paper": the paper's settings (v = 96, n = 2048, K = 4, T = 5). Every key is listed;
# docs/dataset.md describes them. Volumes can be read at v = 48 with the reader's downsample factor 2.
episode:
  steps: 5                     # T moves per object (T + 1 observations)
  initial_state: closed        # closed | random
  min_move_revolute_deg: 15    # a move is at least this large (when the joint range allows)
  min_move_prismatic: 0.1      # normalised units (objects fit [-1, 1]^3)
  hold_epsilon: 0.001          # hold label = |flow| < epsilon
cameras:                       # K RGB-D cameras around the object, per-episode jitter
  count: 4
  width: 256
  height: 256
  fov_y_deg: 50
  distance: 4.5
  elevations_deg: [35, 20]
  azimuth_offset_deg: 30
  azimuth_jitter_deg: 10
  elevation_jitter_deg: 5
  distance_jitter: 0.3
  target_jitter: 0.05
  near_clip: 0.05
depth_noise:                   # sigma = base + per_depth2 * depth^2 (0 = off)
  sigma_base: 0
  sigma_per_depth2: 0
observation:
  points: 2048                 # n, farthest point sampled
  downsample_leaf: 0.02        # fused cloud voxel-downsampled before normals / FPS
  downsample_target_points: 10000
  normal_neighbours: 16
grid:                          # voxel grid of V_t and H_t^gt
  resolution: 96
  min: [-1.5, -1.5, -1.5]
  extent: 3.0
history:
  leaf: 0.01                   # seen surface kept once per cell of this size in each link frame
