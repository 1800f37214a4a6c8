# Training config: action nets (hold + push), paper preset (reference Point Transformer widths). Every key: train/README.md.
# From the paper: the nets and their inputs (model: ../models/paper.yaml, n = 2048), the hold BCE and push MSE
# losses. The paper gives no optimiser, learning rate, schedule, batch size, epochs, augmentation or loss weights:
# those values below are this project's choices.
task: action
model: ../models/paper.yaml      # model preset, relative to this file
seed: 0                           # --seed overrides
epochs: 100
batch_size: 8                     # point clouds per step
max_train_samples: 0              # per epoch; 0 = every sample of --data
max_val_samples: 0                # 0 = every sample of --val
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
  rotate_z: true                  # any angle about Z for points
  jitter: 0.005                   # xyz noise std
  color_jitter: 0.05
action:
  hold_pos_weight: 1.0            # BCE pos_weight of the no-flow (hold) labels
  push_loss_weight: 1.0           # loss = hold BCE + w * push MSE
  push_target: move               # the paper: the move's flow (cpu-small uses canonical, train/README.md)
  push_moving_weight: 1.0         # plain MSE, as the paper
  top_k: 100                      # hold metric: precision of the top-k scores
