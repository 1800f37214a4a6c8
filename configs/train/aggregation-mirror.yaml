# An experiment, not shipped (docs/results.md, 2026-12-22): the shipped aggregation recipe
# (aggregation-default.yaml) plus a y mirror of the training volumes. Validation part IoU 0.756 -> 0.761, no gain
# in the loop.
task: aggregation
model: ../models/cpu-small.yaml   # model preset, relative to this file; a v = 96 dataset is read at v = 48
seed: 0
epochs: 6
batch_size: 2                     # volume pairs per step
max_train_samples: 0
max_val_samples: 200
prefetch: 2
checkpoint_every: 200
optimizer:
  kind: adamw
  lr: 0.001
  weight_decay: 0.0001
  grad_clip: 1.0
schedule:
  kind: cosine
  min_lr: 0.00001
augment:
  rotate_z: true                  # volumes: a multiple of 90 degrees (the grid stays exact)
  jitter: 0.0                     # points only; unused by the volume nets
  color_jitter: 0.05
  mirror_y: true
aggregation:
  class_weights: [0.05, 1, 1, 1, 1, 1, 1]  # free space, base, parts 2..6
  history_noise: 0.1              # H_{t-1} input: one-hot mixed with random distributions up to this weight
