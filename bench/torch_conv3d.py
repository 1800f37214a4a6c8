"""PyTorch reference for bench_conv3d: Conv3d 3x3x3 (stride 1, padding 1, bias) forward + backward, batch 1.
Prints "torch_s=<best wall seconds of one fwd+bwd> cpu_s=<best process CPU seconds> peak_rss_mb=..". Run with /usr/bin/python3 (Debian's torch), same threads as sfa.
    torch_conv3d.py --res 96 --cin 32 --cout 32 [--reps 3] [--threads 2]
"""
import argparse
import resource
import time

import torch


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--res", type=int, default=48)
    ap.add_argument("--cin", type=int, default=21)
    ap.add_argument("--cout", type=int, default=16)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    conv = torch.nn.Conv3d(a.cin, a.cout, 3, stride=1, padding=1, bias=True)
    x = torch.rand(1, a.cin, a.res, a.res, a.res, requires_grad=True)
    gy = torch.rand(1, a.cout, a.res, a.res, a.res)
    best = best_cpu = float("inf")
    for r in range(a.reps + 1):  # first run warms up oneDNN's primitive cache
        x.grad = None
        conv.zero_grad()
        c0, t0 = time.process_time(), time.perf_counter()
        conv(x).backward(gy)
        dt, dc = time.perf_counter() - t0, time.process_time() - c0
        if r > 0:
            best, best_cpu = min(best, dt), min(best_cpu, dc)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"torch_s={best:.4f} cpu_s={best_cpu:.4f} peak_rss_mb={rss:.0f}")


if __name__ == "__main__":
    main()
