#!/usr/bin/python3
"""PyTorch side of `scripts/bench.sh pt`: one PointTransformerBlock forward+backward in plain PyTorch.

The block is the one the golden fixtures come from (tests/fixtures/make_point_fixtures.py, the reference model
with pointops written in PyTorch), in float32, train mode, one cloud of n points. Its kNN is the plain-PyTorch
way: squared distances to all points by one GEMM and topk (once per layer, like sfa). Loss = sum(out * R).
Prints `torch_s=<median wall seconds of one forward+backward> cpu_s=<median process CPU seconds> peak_rss_mb=<...>`.
"""
import argparse
import os
import resource
import sys
import time

import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures"))
import make_point_fixtures as ref  # noqa: E402


def topk_knn(k, xyz, new_xyz, offset, new_offset):
    """The fast plain-PyTorch kNN: |a|^2 + |b|^2 - 2 a.b by one GEMM, then topk (not a full sort)."""
    idx = []
    for (s, e), (ns, ne) in zip(ref.segments(offset), ref.segments(new_offset)):
        a, b = new_xyz[ns:ne], xyz[s:e]
        d2 = (a * a).sum(1, keepdim=True) + (b * b).sum(1)[None, :] - 2.0 * (a @ b.t())
        idx.append(torch.topk(d2, k, dim=1, largest=False, sorted=True)[1] + s)
    return torch.cat(idx, 0), None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--channels", type=int, default=32)
    ap.add_argument("--points", type=int, default=2048)
    ap.add_argument("--neighbours", type=int, default=16)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--reps", type=int, default=10)
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    ref.PointTransformerLayer.knn = staticmethod(topk_knn)
    block = ref.PointTransformerBlock(a.channels, 8, a.neighbours).float().train()
    p = torch.rand(a.points, 3) * 2 - 1
    x = torch.randn(a.points, a.channels, requires_grad=True)
    o = torch.tensor([a.points])
    R = torch.randn(a.points, a.channels)
    times, cpu = [], []
    for rep in range(a.reps + 2):  # two warm-up runs
        t0, c0 = time.perf_counter(), time.process_time()
        out = block(p, x, o)
        (out * R).sum().backward()
        t, c = time.perf_counter() - t0, time.process_time() - c0
        if rep >= 2:
            times.append(t)
            cpu.append(c)
        block.zero_grad()
        x.grad = None
    times.sort()
    cpu.sort()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print("torch_s=%.6f cpu_s=%.6f peak_rss_mb=%.1f" % (times[len(times) // 2], cpu[len(cpu) // 2], rss))


if __name__ == "__main__":
    main()
