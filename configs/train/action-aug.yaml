# An experiment, not shipped (docs/training.md "New proportions and handedness"): the shipped hold + push recipe
# (action-default.yaml) plus per-axis scaling and a y mirror of the training clouds. Better validation, worse loop.
task: action
model: ../models/cpu-small.yaml   # model preset, relative to this file
seed: 0                           # --seed overrides
epochs: 8
batch_size: 4                     # point clouds per step
max_train_samples: 0              # per epoch; 0 = every sample of --data
max_val_samples: 200              # 0 = every sample of --val
prefetch: 2                       # batches the loader thread keeps ready
checkpoint_every: 200             # steps; also after every epoch
optimizer:
  kind: adamw                     # sgd | adam | adamw
  lr: 0.001
  weight_decay: 0.0001
  grad_clip: 1.0                  # max global gradient norm; 0 = off
schedule:
  kind: cosine                    # constant | cosine | step (per epoch)
  min_lr: 0.00001
augment:
  rotate_z: true                  # a turn about Z for points, at most rotate_z_max_deg either way
  rotate_z_max_deg: 30            # keep the front (+x): a closed door then differs from the back (docs/training.md)
  jitter: 0.005                   # xyz noise std
  color_jitter: 0.05
  scale_xyz: 0.3
  mirror_y: true
action:
  hold_pos_weight: 1.0            # BCE pos_weight of the no-flow (hold) labels
  push_loss_weight: 1.0           # loss = hold BCE + w * push MSE
  push_target: canonical          # move (paper: the move's flow) | flow_all | canonical (train/README.md)
  push_moving_weight: 4.0         # MSE weight of the target's moving points (1 = the paper's plain MSE)
  push_direction_weight: 1.0      # + cosine loss of the flow on moving points (0 = off, the paper; train/README.md)
  top_k: 100                      # hold metric: precision of the top-k scores
