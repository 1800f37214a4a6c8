#!/usr/bin/env bash
# Benchmarks (not tests). Each prints BENCH lines comparing sfa with a reference measured in the same run.
#   scripts/bench.sh gemm      sfa matmul vs OpenBLAS cblas_sgemm, 256..2048, 2 threads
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

case "${1:-}" in
  gemm) run_gemm ;;
  all) run_gemm ;;
  *) sed -n '2,6p' "$0"; exit 2 ;;
esac
