# Training config of the shipped joint net (scripts/train-default.sh, docs/training.md): cpu-small on 400
# training episodes.
task: joint
model: ../models/cpu-small.yaml   # model preset, relative to this file; a v = 96 dataset is read at v = 48
seed: 0
epochs: 4
batch_size: 2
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
  rotate_z: true                  # volumes: a multiple of 90 degrees; axis and pivot turn with them
  jitter: 0.0
  color_jitter: 0.05
joint:
  type_weight: 1.0                # BCE on the type logit (moved part's voxels)
  axis_weight: 1.0                # cosine loss on the axis (moved part's voxels)
  pivot_weight: 1.0               # MSE on the pivot distance (moved part's voxels, revolute only)
  type_pos_weight: 4.5            # BCE pos_weight of prismatic voxels: 82 % of the training moves are revolute (1 = paper)
