# Model preset cpu-small: the four SfA nets sized for training on a few CPU cores (v = 48).
# Format: models/README.md. `blocks` counts Point Transformer blocks after each TransitionDown.
grid:
  resolution: 48              # v; the grid covers [min, min + extent]^3 (SPEC §2)
  min: [-1.5, -1.5, -1.5]
  extent: 3.0
hold:
  point_transformer: &point_transformer
    planes: [16, 32, 64, 128]
    blocks: [1, 1, 1, 1]
    strides: [1, 4, 4, 4]     # 2048 -> 512 -> 128 -> 32 points
    nsample: [8, 16, 16, 16]
    share_planes: 8
push:
  point_transformer: *point_transformer
aggregation:
  unet: &unet
    widths: [16, 32, 64]      # 48^3 -> 24^3 -> 12^3
    norm: batch               # batch | group | none
    groups: 8                 # GroupNorm groups, used with norm: group
joint:
  unet: *unet
