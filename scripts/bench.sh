#!/usr/bin/env bash
# Benchmarks (not tests). Each prints BENCH lines comparing sfa with a reference measured in the same run.
#   scripts/bench.sh gemm      sfa matmul vs OpenBLAS cblas_sgemm, 256..2048, 2 threads
#   scripts/bench.sh pt        PointTransformerBlock fwd+bwd, C = 32 and 128, n = 2048, k = 16, vs PyTorch
#   scripts/bench.sh all       every benchmark below
# Builds build/bench/* first (Release, -O3 -march=native). Threads: SFA_THREADS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
SFA_BENCH_DEPS=1 SFA_NO_BUILD=1 bash scripts/setup.sh >/dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
THREADS=${SFA_THREADS:-2}
export OMP_NUM_THREADS=$THREADS OMP_WAIT_POLICY=PASSIVE

run_gemm() {
  cmake --build build -j 2 --target bench_gemm >/dev/null
  # OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE are unset for the reference only (bench_gemm unsets them before it
  # loads OpenBLAS's kernels? no: OpenBLAS reads them at load time, so unset them for this process only).
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=$THREADS OPENBLAS_VERBOSE=2 \
    build/bench/bench_gemm --threads "$THREADS"
}

# One PointTransformerBlock forward+backward (float32, train mode, kNN included) in sfa (bench/bench_pt.cpp) and
# in plain PyTorch (bench/torch_pt.py, the fixture script's reference block), same threads, medians of 10 runs.
# Also prints (as comments) the kNN timing against PCL's KdTreeFLANN and the CPU-time ratio, which is the
# steadier figure when other processes share the cores.
run_pt() {
  cmake --build build -j 2 --target bench_pt >/dev/null
  build/bench/bench_pt --knn --threads "$THREADS" | sed 's/^/# /'
  local c sfa torch
  for c in 32 128; do
    sfa=$(build/bench/bench_pt --channels "$c" --threads "$THREADS" | grep '^sfa_s=')
    torch=$(/usr/bin/python3 bench/torch_pt.py --channels "$c" --threads "$THREADS" | grep '^torch_s=')
    awk -v c="$c" -v a="$sfa" -v b="$torch" 'BEGIN {
      split(a, x, /[ =]/); split(b, y, /[ =]/);   # x: sfa_s, cpu_s, peak_rss_mb values at 2, 4, 6
      printf "BENCH pt-block-c%s sfa_s=%s torch_s=%s speedup=%.2f peak_rss_mb=%s\n", c, x[2], y[2], y[2] / x[2], x[6];
      printf "# pt-block-c%s cpu: sfa_cpu_s=%s torch_cpu_s=%s cpu_speedup=%.2f torch_peak_rss_mb=%s\n", c, x[4], y[4], y[4] / x[4], y[6] }'
  done
}

case "${1:-}" in
  gemm) run_gemm ;;
  pt) run_pt ;;
  all) run_gemm; run_pt ;;
  *) sed -n '2,7p' "$0"; exit 2 ;;
esac
