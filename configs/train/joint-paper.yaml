# Training config: joint estimation net (3D U-Net, v = 96), paper preset. Every key: train/README.md.
# From the paper: the net and its input (model: ../models/paper.yaml, v = 96), the BCE (type), cosine (axis) and
# MSE (pivot distance) losses. The paper gives no optimiser, learning rate, schedule, batch size, epochs,
# augmentation or loss weights: those values below are this project's choices.
task: joint
model: ../models/paper.yaml       # model preset, relative to this file
seed: 0
epochs: 100
batch_size: 2
max_train_samples: 0
max_val_samples: 0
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
  type_pos_weight: 1.0            # plain BCE, as the paper
