# Model preset paper: the reference Point Transformer segmentation widths (Zhao et al. 2021) and v = 96 (paper §III).
# Format: models/README.md. `blocks` counts Point Transformer blocks after each TransitionDown, so the reference's
# [2, 3, 4, 6, 3] (which count the TransitionDown too) is [1, 2, 3, 5, 2] here.
grid:
  resolution: 96
  min: [-1.5, -1.5, -1.5]
  extent: 3.0
hold:
  point_transformer: &point_transformer
    planes: [32, 64, 128, 256, 512]
    blocks: [1, 2, 3, 5, 2]
    strides: [1, 4, 4, 4, 4]  # 2048 -> 512 -> 128 -> 32 -> 8 points
    nsample: [8, 16, 16, 16, 16]
    share_planes: 8
push:
  point_transformer: *point_transformer
aggregation:
  unet:
    widths: [32, 64, 128, 256]  # 96^3 -> 48^3 -> 24^3 -> 12^3
    norm: batch               # batch | group | none (group: backend dense only)
    groups: 8                 # GroupNorm groups, used with norm: group
    backend: sparse           # dense | sparse (models/README.md "Backends")
    site_margin: 0            # sites H_(t-1) not free + V_(t-1) + V_t hold 96-97 % of H_t's voxels
joint:
  unet:
    widths: [32, 64, 128, 256]
    norm: batch
    groups: 8
    backend: sparse
    site_margin: 1            # V_(t-1) + V_t grown by 1: 95-99 % of the moved part's voxels (79-88 % at 0)
