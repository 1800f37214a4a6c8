#!/usr/bin/python3
"""PyTorch side of `scripts/bench.sh train`: one training step of the same net as bench/bench_train.cpp.

Nets (the same architectures as sfa's models/, built from the same preset YAML):
  hold / push: the reference Point Transformer segmentation net (tests/fixtures/make_point_fixtures.py, pointops in
  plain PyTorch, kNN by one GEMM + topk as bench/torch_pt.py), 16 / 17 input channels, 1 / 3 outputs;
  aggregation / joint: the 3D U-Net of models/unet3d.h (two 3x3x3 conv + BatchNorm + ReLU per level, max pool,
  transposed-conv up, skip concat, 1x1x1 head), 21 -> 7 / 14 -> 5 channels.
Step = forward + the trainer's loss (BCE / MSE / weighted cross entropy / BCE + cosine + MSE on a voxel mask) +
backward + AdamW step, float32, train mode, on a synthetic batch of the real input shape.
Point nets are timed twice: `--reference as-written` keeps the reference's algorithm (a kNN search in every
layer, FPS looping over the clouds one at a time); `--reference fair` gives it sfa's algorithm: one kNN per level
(a topk search cached for the step and shared by the level's layers, grouping and interpolation) and FPS
vectorised over the clouds of the batch. The U-Nets have no such choice (both are the same computation).
Prints `torch_samples_per_s=<B / median wall s> cpu_samples_per_s=<B / median CPU s> peak_rss_mb=<MB>`.
"""
import argparse
import os
import resource
import sys
import time

import torch
import torch.nn as nn
import torch.nn.functional as F
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "fixtures"))
sys.path.insert(0, HERE)
import make_point_fixtures as ref  # noqa: E402
from torch_pt import topk_knn  # noqa: E402


def fair_point_ops():
    """kNN with distances by one GEMM + topk, cached per step (the level's layers reuse it), and batched FPS.
    Returns the cache to clear at the start of each step."""
    cache = {}

    def knn(k, xyz, new_xyz, offset, new_offset):
        key = (xyz.data_ptr(), new_xyz.data_ptr(), xyz.shape[0], new_xyz.shape[0], k)
        if key not in cache:
            idx, dist = [], []
            for (s, e), (ns, ne) in zip(ref.segments(offset), ref.segments(new_offset)):
                a, b = new_xyz[ns:ne], xyz[s:e]
                d2 = (a * a).sum(1, keepdim=True) + (b * b).sum(1)[None, :] - 2.0 * (a @ b.t())
                d, i = torch.topk(d2, k, dim=1, largest=False, sorted=True)
                idx.append(i + s)
                dist.append(d.clamp_min(0).sqrt())
            cache[key] = (torch.cat(idx, 0), torch.cat(dist, 0))
        return cache[key]

    def fps(xyz, offset, new_offset):
        seg, new_seg = ref.segments(offset), ref.segments(new_offset)
        n, m = seg[0][1] - seg[0][0], new_seg[0][1] - new_seg[0][0]
        if any(e - s != n for s, e in seg) or any(e - s != m for s, e in new_seg):
            return ref_fps(xyz, offset, new_offset)  # unequal clouds: one at a time
        p = xyz.reshape(len(seg), n, 3)
        rows = torch.arange(len(seg))
        min_d2 = torch.full((len(seg), n), 1e10, dtype=p.dtype)
        last = torch.zeros(len(seg), dtype=torch.int64)
        picks = [last]
        for _ in range(1, m):
            min_d2 = torch.minimum(min_d2, ((p - p[rows, last][:, None, :]) ** 2).sum(-1))
            last = torch.argmax(min_d2, dim=1)
            picks.append(last)
        return (torch.stack(picks, 1) + rows[:, None] * n).reshape(-1)

    ref_fps = ref.fps
    ref.knn = knn
    ref.fps = fps
    ref.PointTransformerLayer.knn = staticmethod(knn)
    return cache


class ConvNormBlock3d(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.conv1 = nn.Conv3d(cin, cout, 3, padding=1, bias=False)
        self.norm1 = nn.BatchNorm3d(cout)
        self.conv2 = nn.Conv3d(cout, cout, 3, padding=1, bias=False)
        self.norm2 = nn.BatchNorm3d(cout)

    def forward(self, x):
        return F.relu(self.norm2(self.conv2(F.relu(self.norm1(self.conv1(x))))))


class UNet3d(nn.Module):
    def __init__(self, cin, cout, widths):
        super().__init__()
        self.enc = nn.ModuleList()
        c = cin
        for w in widths:
            self.enc.append(ConvNormBlock3d(c, w))
            c = w
        self.up = nn.ModuleList([nn.ConvTranspose3d(widths[l + 1], widths[l], 2, stride=2)
                                 for l in range(len(widths) - 1)])
        self.dec = nn.ModuleList([ConvNormBlock3d(2 * widths[l], widths[l]) for l in range(len(widths) - 1)])
        self.head = nn.Conv3d(widths[0], cout, 1)

    def forward(self, x):
        skips = []
        for l, block in enumerate(self.enc):
            x = block(x if l == 0 else F.max_pool3d(skips[-1], 2))
            skips.append(x)
        for l in reversed(range(len(self.dec))):
            x = self.dec[l](torch.cat([skips[l], self.up[l](x)], 1))
        return self.head(x)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--net", default="hold")
    ap.add_argument("--preset", default=os.path.join(HERE, "..", "configs", "models", "cpu-small.yaml"))
    ap.add_argument("--batch", type=int, default=0)
    ap.add_argument("--points", type=int, default=2048)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--reference", choices=["as-written", "fair"], default="fair",
                    help="point nets: the reference's own kNN/FPS, or sfa's algorithm (one kNN per level)")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    with open(a.preset) as f:
        preset = yaml.safe_load(f)
    v = preset["grid"]["resolution"]
    point_net = a.net in ("hold", "push")
    B = a.batch or (4 if point_net else 2)
    if point_net:
        knn_cache = fair_point_ops() if a.reference == "fair" else {}
        if a.reference == "as-written":
            ref.PointTransformerLayer.knn = staticmethod(topk_knn)
        pt = preset[a.net]["point_transformer"]
        cin = 17 if a.net == "push" else 16
        model = ref.PointTransformerSeg(cin, 1 if a.net == "hold" else 3, pt["planes"], pt["blocks"], pt["strides"],
                                        pt["nsample"], pt["share_planes"]).float().train()
        n = a.points
        p = torch.rand(B * n, 3) * 2 - 1
        x = torch.randn(B * n, cin - 3)
        o = torch.tensor([n * (b + 1) for b in range(B)], dtype=torch.int32)
        hold_t = (torch.rand(B * n) < 0.6).float()
        flow_t = (torch.rand(B * n, 3) - 0.5) * 0.2
    else:
        knn_cache = {}
        widths = preset[a.net]["unet"]["widths"]
        cin, cout = (21, 7) if a.net == "aggregation" else (14, 5)
        model = UNet3d(cin, cout, widths).float().train()
        occ = (torch.rand(B, 1, v, v, v) < 0.03).float()
        vin = torch.rand(B, cin, v, v, v) * occ
        agg_t = torch.where(torch.rand(B, v, v, v) < 0.97, torch.zeros(B, v, v, v, dtype=torch.long),
                            torch.randint(1, 4, (B, v, v, v)))
        mask = (torch.rand(B, 1, v, v, v) < 0.01).float()
        axis_t = torch.zeros(B, 3, v, v, v)
        axis_t[:, 2] = 1
        dist_t = torch.rand(B, 1, v, v, v)
    weights = torch.tensor([0.05, 1, 1, 1, 1, 1, 1])
    opt = torch.optim.AdamW(model.parameters(), lr=1e-3)

    def masked_mean(t, m):
        return (t * m).sum() / m.expand_as(t).sum().clamp_min(1)

    def step():
        knn_cache.clear()
        opt.zero_grad()
        if a.net == "hold":
            loss = F.binary_cross_entropy_with_logits(model(p, x, o).reshape(-1), hold_t)
        elif a.net == "push":
            loss = F.mse_loss(model(p, x, o), flow_t)
        elif a.net == "aggregation":
            loss = F.cross_entropy(model(vin), agg_t, weight=weights)
        else:
            out = model(vin)
            typ, ax, dist = out[:, :1], out[:, 1:4], out[:, 4:5]
            bce = masked_mean(F.binary_cross_entropy_with_logits(typ, torch.zeros_like(typ), reduction="none"), mask)
            cos = masked_mean((1 - F.cosine_similarity(ax, axis_t, dim=1)).unsqueeze(1), mask)
            mse = masked_mean((dist - dist_t) ** 2, mask)
            loss = bce + cos + mse
        loss.backward()
        opt.step()

    step()  # warm-up
    wall, cpu = [], []
    for _ in range(a.reps):
        t0, c0 = time.perf_counter(), time.process_time()
        step()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    wall.sort()
    cpu.sort()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print("torch_samples_per_s=%.4f cpu_samples_per_s=%.4f peak_rss_mb=%.1f"
          % (B / wall[len(wall) // 2], B / cpu[len(cpu) // 2], rss))


if __name__ == "__main__":
    sys.exit(main())
