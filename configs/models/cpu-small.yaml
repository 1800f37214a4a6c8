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
    strides: [1, 4, 4, 4]     # 1024 -> 256 -> 64 -> 16 points (cpu-small datagen writes n = 1024)
    nsample: [8, 16, 16, 16]
    share_planes: 8
push:
  head: score_flow            # flow (paper: |flow| is the push score) | score_flow (+ a movability logit; train/README.md)
  point_transformer: *point_transformer
aggregation:
  unet:
    widths: [16, 32, 64]      # 48^3 -> 24^3 -> 12^3
    norm: batch               # batch | group | none (group: backend dense only)
    groups: 8                 # GroupNorm groups, used with norm: group
    backend: sparse           # dense | sparse (models/README.md "Backends")
    site_margin: 0            # sites H_(t-1) not free + V_(t-1) + V_t hold 96-97 % of H_t's voxels
joint:
  unet:
    widths: [16, 32, 64]
    norm: batch
    groups: 8
    backend: sparse
    site_margin: 1            # V_(t-1) + V_t grown by 1: 95-99 % of the moved part's voxels (79-88 % at 0)
