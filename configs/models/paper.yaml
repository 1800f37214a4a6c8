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
  unet: &unet
    widths: [32, 64, 128, 256]  # 96^3 -> 48^3 -> 24^3 -> 12^3
    norm: batch
    groups: 8
joint:
  unet: *unet
